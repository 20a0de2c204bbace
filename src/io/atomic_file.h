// Outputs are complete or absent: write to a temporary name in the target folder, rename on commit().
#pragma once
#include <string>

namespace tinopt {

// Throws Error at construction when `path` exists and overwrite is false, or its folder is missing.
class AtomicFile {
 public:
  AtomicFile(std::string path, bool overwrite);
  ~AtomicFile();  // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return temp_; }
  void commit();  // renames temp_path() to path(); throws Error on failure

 private:
  std::string path_, temp_;
  bool committed_ = false;
};

// The error AtomicFile would throw for `path`, checked early so a long job fails before it starts.
void check_output_path(const std::string& path, bool overwrite);

}  // namespace tinopt
