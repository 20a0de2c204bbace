#include "io/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "core/error.h"
#include "io/cleanup.h"

namespace fs = std::filesystem;

namespace tinopt {

void check_output_path(const std::string& path, bool overwrite) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (fs::exists(st)) {
    if (!overwrite) throw Error(path + ": output exists; use --overwrite to replace it");
    // Renaming over a device or a folder would replace it, not write into it.
    if (!fs::is_regular_file(st)) throw Error(path + ": output exists and is not a regular file");
  }
  const fs::path dir = fs::path(path).parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec))
    throw Error(path + ": output folder " + dir.string() + " does not exist");
}

AtomicFile::AtomicFile(std::string path, bool overwrite) : path_(std::move(path)) {
  check_output_path(path_, overwrite);
  const fs::path p(path_);
  // Same folder so the rename is atomic; the pid keeps concurrent runs apart.
  std::string name = p.filename().string();  // built by appends: GCC 12 warns falsely on "." + string
  name.insert(0, 1, '.');
  name.append(".").append(std::to_string(getpid())).append(".tmp");
  temp_ = (p.parent_path() / name).string();
  cleanup_ = std::make_unique<CleanupOnSignal>(temp_, false);
}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicFile::commit() {
  sync_file(temp_);  // the data on disk before the name points at it
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) throw Error(path_ + ": cannot move finished output into place: " + ec.message());
  committed_ = true;
  sync_folder(fs::path(path_).parent_path().string());
}

}  // namespace tinopt
