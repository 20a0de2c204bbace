// Temporary outputs removed on SIGINT / SIGTERM: the writers register their temporary files and staging
// folders here, and the handler that apps/main.cpp installs removes them and dies of the signal (exit
// status 130 / 143). Limits: at most kSlots paths at once (more go unregistered and are removed only by
// the next run's stale-staging sweep); a folder is emptied to kMaxDepth levels; SIGKILL and power loss
// leave what they leave (OutputDir's recovery rule then applies).
#pragma once
#include <string>

namespace tinopt {

// Installs the SIGINT / SIGTERM handler (a signal the parent set to be ignored stays ignored).
void install_signal_cleanup();

// A path removed by the handler while the object lives: a file, or a folder with everything in it.
class CleanupOnSignal {
 public:
  CleanupOnSignal(const std::string& path, bool folder);
  ~CleanupOnSignal();
  CleanupOnSignal(const CleanupOnSignal&) = delete;
  CleanupOnSignal& operator=(const CleanupOnSignal&) = delete;

 private:
  int slot_ = -1;
};

// While one lives, SIGINT / SIGTERM wait: the renames of a commit run to the end (a complete new set),
// then the signal takes effect as usual.
class SignalsHeld {
 public:
  SignalsHeld();
  ~SignalsHeld();
  SignalsHeld(const SignalsHeld&) = delete;
  SignalsHeld& operator=(const SignalsHeld&) = delete;
};

// fsync of a file's data, or of a folder's entries (after renames); throw Error naming the path.
void sync_file(const std::string& path);
void sync_folder(const std::string& dir);

}  // namespace tinopt
