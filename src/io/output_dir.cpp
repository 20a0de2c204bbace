#include "io/output_dir.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <system_error>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/cleanup.h"

namespace fs = std::filesystem;

namespace tinopt {
namespace {

// "contours.shp" and "contours.prj" share the stem "contours"; a dot-file is its own stem.
std::string stem_of(const fs::path& p) { return p.stem().string(); }

constexpr const char* kStagingPrefix = ".tinopt-staging.";
constexpr const char* kBackupPrefix = ".tinopt-backup.";
constexpr const char* kManifest = ".tinopt-manifest";

const char* const kShapeSidecars[] = {".shp", ".shx", ".dbf", ".prj", ".cpg", ".qix", ".sbn", ".sbx", ".shp.xml", ".qpj"};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// The pid in ".tinopt-staging.PID" or ".tinopt-backup.PID.TAG" is dead: what it left is ours to clean.
bool owner_is_dead(const std::string& name, const char* prefix) {
  const long pid = std::strtol(name.c_str() + std::strlen(prefix), nullptr, 10);
  return pid > 0 && kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

void remove_stale_staging(const std::string& dir) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_directory() && starts_with(name, kStagingPrefix) && owner_is_dead(name, kStagingPrefix))
      fs::remove_all(e.path(), ec);
  }
}

// Our own hidden folders are not content.
bool only_ours(const std::string& dir) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (!starts_with(name, kStagingPrefix) && !starts_with(name, kBackupPrefix)) return false;
  }
  return true;
}

std::vector<std::string> regular_files_in(const std::string& dir) {
  std::error_code ec;
  std::vector<std::string> out;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file()) out.push_back(e.path().filename().string());
  if (ec) throw Error(dir + ": cannot list the folder: " + ec.message());
  std::sort(out.begin(), out.end());
  return out;
}

int g_fail_at = 0;  // fail_swap_rename_for_testing

void rename_or_throw(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (g_fail_at > 0 && --g_fail_at == 0) ec = std::make_error_code(std::errc::io_error);
  else fs::rename(from, to, ec);
  if (ec) throw Error(to.string() + ": cannot move " + from.filename().string() + " into place: " + ec.message());
}

std::string make_staging(const std::string& dir) {
  // The pid keeps two writers into one folder apart; the leading dot keeps the folder out of listings.
  const std::string staging = (fs::path(dir) / (kStagingPrefix + std::to_string(getpid()))).string();
  std::error_code ec;
  fs::remove_all(staging, ec);
  if (!fs::create_directory(staging, ec) || ec)
    throw Error(dir + ": cannot write into the output folder: " + (ec ? ec.message() : std::string("exists")));
  return staging;
}

}  // namespace

std::vector<std::string> existing_dataset_files(const std::string& path, const std::string& driver) {
  std::vector<std::string> out;
  std::error_code ec;
  const fs::path p(path);
  if (driver == "ESRI Shapefile") {
    // The same stem with any sidecar extension in any case: GDAL would pick up a stray STEM.PRJ too.
    const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    const std::string stem = p.stem().string();
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (name.size() <= stem.size() || name.compare(0, stem.size(), stem) != 0) continue;
      const std::string rest = lower(name.substr(stem.size()));
      if (std::find(std::begin(kShapeSidecars), std::end(kShapeSidecars), rest) != std::end(kShapeSidecars))
        out.push_back((p.parent_path() / name).string());
    }
    std::sort(out.begin(), out.end());
    return out;
  }
  std::vector<std::string> candidates{path};
  if (driver == "GPKG")
    for (const char* s : {"-wal", "-shm", "-journal"}) candidates.push_back(path + s);
  for (const std::string& c : candidates)
    if (fs::exists(c, ec)) out.push_back(c);
  return out;
}

void fail_swap_rename_for_testing(int n) { g_fail_at = n; }

FileSwap::FileSwap(std::string dir, std::string from, std::vector<std::string> names, std::vector<std::string> replaced,
                   const std::string& tag)
    : dir_(dir.empty() ? "." : std::move(dir)), from_(std::move(from)), names_(std::move(names)),
      replaced_(std::move(replaced)) {
  backup_ = (fs::path(dir_) / (kBackupPrefix + std::to_string(getpid()) + "." + tag)).string();
}

FileSwap::~FileSwap() {
  if (!applied_) return;
  try {
    roll_back();
  } catch (const Error&) {  // a destructor cannot throw; the recovery rule applies on the next run
  }
}

void FileSwap::apply() {
  SignalsHeld held;  // Ctrl-C now would leave a mix: it waits until the swap is done
  for (const std::string& n : names_) sync_file((fs::path(from_) / n).string());
  sync_folder(from_);
  std::error_code ec;
  fs::remove_all(backup_, ec);
  if (!fs::create_directory(backup_, ec) || ec) throw Error(backup_ + ": cannot create the backup folder: " + ec.message());
  {
    // "+NAME": a new file with no old one, removed when the swap is undone.
    const std::set<std::string> old(replaced_.begin(), replaced_.end());
    std::ofstream manifest(fs::path(backup_) / kManifest);
    for (const std::string& n : names_)
      if (!old.count(n) || !fs::exists(fs::path(dir_) / n, ec)) manifest << "+" << n << "\n";
    if (!manifest.flush()) throw Error(backup_ + ": cannot write the swap manifest");
  }
  sync_file((fs::path(backup_) / kManifest).string());
  sync_folder(backup_);
  sync_folder(dir_);
  try {
    for (const std::string& n : replaced_) {
      if (!fs::exists(fs::path(dir_) / n, ec)) continue;
      rename_or_throw(fs::path(dir_) / n, fs::path(backup_) / n);
      moved_old_.push_back(n);
    }
    for (const std::string& n : names_) {
      if (fs::is_directory(fs::path(dir_) / n, ec)) throw Error(dir_ + "/" + n + ": a folder is in the way");
      rename_or_throw(fs::path(from_) / n, fs::path(dir_) / n);
      moved_new_.push_back(n);
    }
    sync_folder(dir_);
  } catch (const Error&) {
    applied_ = true;
    roll_back();
    throw;
  }
  applied_ = true;
}

void FileSwap::roll_back() {
  if (!applied_) return;
  SignalsHeld held;
  applied_ = false;
  std::error_code ec;
  const std::set<std::string> had_old(moved_old_.begin(), moved_old_.end());
  for (const std::string& n : moved_new_)
    if (!had_old.count(n)) fs::remove(fs::path(dir_) / n, ec);
  for (const std::string& n : moved_old_) fs::rename(fs::path(backup_) / n, fs::path(dir_) / n, ec);
  sync_folder(dir_);
  fs::remove_all(backup_, ec);
}

void FileSwap::finish() {
  if (!applied_) return;
  applied_ = false;
  std::error_code ec;
  fs::remove(fs::path(backup_) / kManifest, ec);  // from here on the recovery rule keeps the new set
  fs::remove_all(backup_, ec);
}

void recover_interrupted_swaps(const std::string& dir) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir.empty() ? "." : dir, ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_directory() || !starts_with(name, kBackupPrefix) || !owner_is_dead(name, kBackupPrefix)) continue;
    const fs::path manifest = e.path() / kManifest;
    if (fs::exists(manifest, ec)) {
      std::ifstream in(manifest);
      for (std::string line; std::getline(in, line);)
        if (line.size() > 1 && line[0] == '+') fs::remove(fs::path(dir) / line.substr(1), ec);
      for (const std::string& n : regular_files_in(e.path().string()))
        if (n != kManifest) fs::rename(e.path() / n, fs::path(dir) / n, ec);
    }
    fs::remove_all(e.path(), ec);
  }
}

OutputDir::OutputDir(std::string dir, bool overwrite) : dir_(std::move(dir)) {
  std::error_code ec;
  if (fs::exists(dir_, ec)) {
    if (!fs::is_directory(dir_, ec)) throw Error(dir_ + ": exists and is not a folder");
  } else {
    fs::create_directories(dir_, ec);  // another run may make it first: then it simply exists
    if (!fs::is_directory(dir_)) throw Error(dir_ + ": cannot create the output folder" + (ec ? ": " + ec.message() : ""));
  }
  // Held for the whole run and released by the kernel when the process ends, however it ends.
  lock_fd_ = open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (lock_fd_ < 0) throw Error(dir_ + ": cannot open the output folder: " + std::strerror(errno));
  if (flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    close(lock_fd_);
    lock_fd_ = -1;
    throw Error(dir_ + (err == EWOULDBLOCK ? std::string(": another tinopt run is writing here")
                                           : ": cannot lock the output folder: " + std::string(std::strerror(err))));
  }
  recover_interrupted_swaps(dir_);
  remove_stale_staging(dir_);
  if (!overwrite && !only_ours(dir_)) {
    close(lock_fd_);
    throw Error(dir_ + ": output folder is not empty; use --overwrite to replace its files");
  }
  try {
    staging_ = make_staging(dir_);
  } catch (const Error&) {
    close(lock_fd_);
    throw;
  }
  cleanup_ = std::make_unique<CleanupOnSignal>(staging_, true);
}

OutputDir::OutputDir(std::string dir, FilesMode) : dir_(std::move(dir)) {
  recover_interrupted_swaps(dir_);
  remove_stale_staging(dir_);
  staging_ = make_staging(dir_);
  cleanup_ = std::make_unique<CleanupOnSignal>(staging_, true);
}

OutputDir::~OutputDir() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
  if (lock_fd_ >= 0) close(lock_fd_);
}

std::string OutputDir::staged(const std::string& name) const { return (fs::path(staging_) / name).string(); }

std::string OutputDir::final_path(const std::string& name) const { return (fs::path(dir_) / name).string(); }

std::unique_ptr<FileSwap> OutputDir::prepare(bool by_stem) {
  const std::vector<std::string> names = regular_files_in(staging_);
  std::set<std::string> stems, replaced;
  for (const std::string& n : names) stems.insert(stem_of(n));
  if (by_stem) {
    for (const std::string& n : regular_files_in(dir_))
      if (stems.count(stem_of(n))) replaced.insert(n);
  } else {
    // Only the outputs' own names, and a new shapefile's old sidecars: the folder holds the user's files too.
    for (const std::string& n : names) {
      replaced.insert(n);
      if (lower(fs::path(n).extension().string()) == ".shp")
        for (const std::string& old : existing_dataset_files(final_path(n), "ESRI Shapefile"))
          replaced.insert(fs::path(old).filename().string());
    }
  }
  return std::make_unique<FileSwap>(dir_, staging_, names, std::vector<std::string>(replaced.begin(), replaced.end()),
                                    "dir");
}

std::vector<std::string> OutputDir::commit() {
  std::vector<std::string> out;
  for (const std::string& n : regular_files_in(staging_)) out.push_back(final_path(n));
  std::unique_ptr<FileSwap> swap = prepare(true);
  swap->apply();
  swap->finish();
  return out;
}

OutputFiles::OutputFiles(bool overwrite) : overwrite_(overwrite) {}
OutputFiles::~OutputFiles() = default;

std::string OutputFiles::add(const std::string& path) {
  check_output_path(path, overwrite_);
  const fs::path p(path);
  const std::string dir = p.parent_path().empty() ? "." : p.parent_path().string();
  for (const auto& d : dirs_)
    if (fs::equivalent(d->dir(), dir)) return d->staged(p.filename().string());
  try {
    dirs_.push_back(std::unique_ptr<OutputDir>(new OutputDir(dir, OutputDir::FilesMode{})));
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  return dirs_.back()->staged(p.filename().string());
}

void OutputFiles::commit() {
  SignalsHeld held;  // one signal must not split the folders' swaps
  std::vector<std::unique_ptr<FileSwap>> swaps;
  for (const auto& d : dirs_) swaps.push_back(d->prepare(false));
  // All folders swapped, or (a swap throws) the earlier ones rolled back by their destructors.
  for (const auto& s : swaps) s->apply();
  for (const auto& s : swaps) s->finish();
}

}  // namespace tinopt
