// Outputs are complete or absent: write to a temporary name in the target folder, rename on commit().
#pragma once
#include <memory>
#include <string>

namespace tinopt {

class CleanupOnSignal;

// Throws Error at construction when `path` exists and overwrite is false, or its folder is missing.
class AtomicFile {
 public:
  AtomicFile(std::string path, bool overwrite);
  ~AtomicFile();  // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return temp_; }
  void commit();  // fsyncs temp_path(), renames it to path(), fsyncs the folder; throws Error on failure

 private:
  std::string path_, temp_;
  bool committed_ = false;
  std::unique_ptr<CleanupOnSignal> cleanup_;  // Ctrl-C removes the temporary file
};

// The error AtomicFile would throw for `path`, checked early so a long job fails before it starts: it
// exists without overwrite, is not a regular file (a device such as /dev/full, a folder), or its folder is
// missing.
void check_output_path(const std::string& path, bool overwrite);

}  // namespace tinopt
