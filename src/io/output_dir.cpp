#include "io/output_dir.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <algorithm>
#include <filesystem>
#include <set>
#include <system_error>

#include "core/error.h"

namespace fs = std::filesystem;

namespace tinopt {
namespace {

// "contours.shp" and "contours.prj" share the stem "contours"; a dot-file is its own stem.
std::string stem_of(const fs::path& p) { return p.stem().string(); }

constexpr const char* kStagingPrefix = ".tinopt-staging.";

// Staging folders of runs that were killed (Ctrl-C, out of memory) hold no final file: remove them.
void remove_stale_staging(const std::string& dir) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_directory() || name.rfind(kStagingPrefix, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + std::strlen(kStagingPrefix), nullptr, 10);
    if (pid > 0 && kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
  }
}

bool only_staging(const std::string& dir) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().rfind(kStagingPrefix, 0) != 0) return false;
  return true;
}

}  // namespace

OutputDir::OutputDir(std::string dir, bool overwrite) : dir_(std::move(dir)) {
  std::error_code ec;
  if (fs::exists(dir_, ec)) {
    if (!fs::is_directory(dir_, ec)) throw Error(dir_ + ": exists and is not a folder");
    remove_stale_staging(dir_);
    if (!overwrite && !only_staging(dir_))
      throw Error(dir_ + ": output folder is not empty; use --overwrite to replace its files");
  } else if (!fs::create_directories(dir_, ec) || ec) {
    throw Error(dir_ + ": cannot create the output folder: " + ec.message());
  }
  // The pid keeps two runs into one folder apart; the leading dot keeps the folder out of listings.
  staging_ = (fs::path(dir_) / (kStagingPrefix + std::to_string(getpid()))).string();
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec)
    throw Error(dir_ + ": cannot write into the output folder: " + (ec ? ec.message() : std::string("exists")));
}

OutputDir::~OutputDir() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

std::string OutputDir::staged(const std::string& name) const { return (fs::path(staging_) / name).string(); }

std::string OutputDir::final_path(const std::string& name) const { return (fs::path(dir_) / name).string(); }

std::vector<std::string> OutputDir::commit() {
  std::error_code ec;
  std::vector<fs::path> staged_files;
  for (const fs::directory_entry& e : fs::directory_iterator(staging_, ec))
    if (e.is_regular_file()) staged_files.push_back(e.path());
  if (ec) throw Error(dir_ + ": cannot list the staging folder: " + ec.message());
  std::set<std::string> stems;
  for (const fs::path& p : staged_files) stems.insert(stem_of(p));
  for (const fs::directory_entry& e : fs::directory_iterator(dir_, ec))
    if (e.is_regular_file() && stems.count(stem_of(e.path()))) fs::remove(e.path(), ec);
  std::vector<std::string> out;
  for (const fs::path& p : staged_files) {
    const fs::path target = fs::path(dir_) / p.filename();
    fs::rename(p, target, ec);
    if (ec) throw Error(target.string() + ": cannot move finished output into place: " + ec.message());
    out.push_back(target.string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace tinopt
