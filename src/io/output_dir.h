// Outputs filled all at once: files are written into a hidden staging folder inside the target folder and
// moved to their final names only when the whole job has succeeded, so an error midway (or Ctrl-C)
// leaves no file under a final name, and an old set replaced with --overwrite is never mixed with the new.
//
// The swap (FileSwap): fsync the new files and the staging folder; write a manifest into a backup folder
// `.tinopt-backup.PID.TAG`; move the old files into it; move the new files in; fsync the folder; remove
// the manifest, then the backup. Recovery rule, applied by the next writer into the folder when PID is
// dead: with a manifest, the swap did not finish: the old files go back and the new ones the manifest
// names are removed (the old set, complete); without one, it finished: the backup is removed.
#pragma once
#include <memory>
#include <string>
#include <vector>

namespace tinopt {

// The files that hold (or would hold) the dataset at `path` for an OGR driver: the path itself and its
// sidecars (for a shapefile: the same stem with .shp .shx .dbf .prj .cpg .qix .sbn .sbx .shp.xml, any case;
// for a GeoPackage: -wal -shm -journal). Only those that exist.
std::vector<std::string> existing_dataset_files(const std::string& path, const std::string& driver);

// Moves the files `names` from the folder `from` into `dir`, replacing the files `replaced` (names in dir:
// older versions and stale sidecars), as the header comment says. tag names the backup folder.
class FileSwap {
 public:
  FileSwap(std::string dir, std::string from, std::vector<std::string> names, std::vector<std::string> replaced,
           const std::string& tag);
  ~FileSwap();  // rolls back when applied and not finished
  FileSwap(const FileSwap&) = delete;
  FileSwap& operator=(const FileSwap&) = delete;

  void apply();      // the new set in place (the backup kept); on error rolls back and throws Error
  void finish();     // removes the backup: the swap cannot be undone any more
  void roll_back();  // after apply(): the old set back

 private:
  std::string dir_, from_, backup_;
  std::vector<std::string> names_, replaced_, moved_old_, moved_new_;
  bool applied_ = false;
};

// Applies the recovery rule to every backup folder of a dead process in dir.
void recover_interrupted_swaps(const std::string& dir);

// Test hook: the n-th rename of the swaps from now on fails (0: none).
void fail_swap_rename_for_testing(int n);

class OutputDir {
 public:
  // Creates `dir` when missing, takes its lock (a second run into it fails: "another tinopt run is writing
  // here"), recovers interrupted swaps and removes staging folders left by killed runs. Throws Error when
  // it exists, is not empty and overwrite is false, or cannot be created or written.
  OutputDir(std::string dir, bool overwrite);
  ~OutputDir();  // removes the staging folder and what is left in it; releases the lock
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  const std::string& dir() const { return dir_; }
  // Where to write the file that will be called `name` in dir() (inside the staging folder).
  std::string staged(const std::string& name) const;
  // The final path of `name`.
  std::string final_path(const std::string& name) const;

  // Moves every staged file into dir(). Old files with the same stem as a new one (say a stale
  // contours.prj next to a new contours.shp) are replaced too. Returns the final paths, sorted.
  std::vector<std::string> commit();

 private:
  friend class OutputFiles;
  struct FilesMode {};
  OutputDir(std::string dir, FilesMode);
  std::unique_ptr<FileSwap> prepare(bool by_stem);

  std::string dir_, staging_;
  int lock_fd_ = -1;
  std::unique_ptr<class CleanupOnSignal> cleanup_;
};

// The outputs of one command, in any folders, moved into place together (optimize's TIN and report).
class OutputFiles {
 public:
  explicit OutputFiles(bool overwrite);
  ~OutputFiles();
  // Checks `path` now (it exists without overwrite; its folder is missing or cannot be written) and
  // returns where to write it. A shapefile's sidecars are staged beside it and replace the old ones.
  std::string add(const std::string& path);
  void commit();  // every new file in place, or on error every old file back (then throws Error)

 private:
  bool overwrite_;
  std::vector<std::unique_ptr<OutputDir>> dirs_;
};

}  // namespace tinopt
