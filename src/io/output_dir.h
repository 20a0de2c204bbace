// An output folder filled all at once: files are written into a hidden staging folder inside it and
// moved to their final names only when the whole job has succeeded, so an error midway (or Ctrl-C)
// leaves no file under a final name.
#pragma once
#include <string>
#include <vector>

namespace tinopt {

class OutputDir {
 public:
  // Creates `dir` when missing, and removes staging folders left by killed runs. Throws Error when it exists, is not empty and overwrite is false, or
  // cannot be created or written.
  OutputDir(std::string dir, bool overwrite);
  ~OutputDir();  // removes the staging folder and what is left in it
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  const std::string& dir() const { return dir_; }
  // Where to write the file that will be called `name` in dir() (inside the staging folder).
  std::string staged(const std::string& name) const;
  // The final path of `name`.
  std::string final_path(const std::string& name) const;

  // Moves every staged file into dir(). Old files with the same stem as a new one (say a stale
  // contours.prj next to a new contours.shp) are removed first. Returns the final paths, sorted.
  std::vector<std::string> commit();

 private:
  std::string dir_, staging_;
};

}  // namespace tinopt
