#include "io/cleanup.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

#include "core/error.h"

namespace tinopt {
namespace {

constexpr int kSlots = 64;
constexpr int kMaxDepth = 4;  // staging folder / OGR temporary folder / GDAL's own: deep enough
constexpr std::size_t kPathMax = 4096;

enum SlotState : int { kFree = 0, kFilling = 1, kReady = 2 };

struct Slot {
  std::atomic<int> state{kFree};
  bool folder = false;
  char path[kPathMax] = {};
};
Slot g_slots[kSlots];

std::atomic<int> g_held{0};      // SignalsHeld objects alive
std::atomic<int> g_pending{0};   // a signal that came while held

struct linux_dirent64 {
  ino64_t d_ino;
  off64_t d_off;
  unsigned short d_reclen;
  unsigned char d_type;
  char d_name[];
};

// Empties and removes a folder with getdents64 / unlinkat only: no allocation, no locks (opendir has both).
void remove_tree_at(int parent, const char* name, int depth) {
  const int fd = openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd >= 0) {
    alignas(8) char buf[2048];
    for (;;) {
      const long n = syscall(SYS_getdents64, fd, buf, sizeof buf);
      if (n <= 0) break;
      for (long at = 0; at < n;) {
        const auto* d = reinterpret_cast<const linux_dirent64*>(buf + at);
        at += d->d_reclen;
        if (std::strcmp(d->d_name, ".") == 0 || std::strcmp(d->d_name, "..") == 0) continue;
        if (d->d_type == DT_DIR) {
          if (depth > 0) remove_tree_at(fd, d->d_name, depth - 1);
        } else {
          unlinkat(fd, d->d_name, 0);
        }
      }
    }
    close(fd);
  }
  unlinkat(parent, name, AT_REMOVEDIR);
}

void remove_registered() {
  for (Slot& s : g_slots) {
    if (s.state.load(std::memory_order_acquire) != kReady) continue;
    if (s.folder)
      remove_tree_at(AT_FDCWD, s.path, kMaxDepth);
    else
      unlink(s.path);
  }
}

void die_of(int sig) {
  remove_registered();
  signal(sig, SIG_DFL);
  raise(sig);  // the default action: the exit status tells the shell which signal (128 + n)
}

void on_signal(int sig) {
  if (g_held.load() > 0) {
    g_pending.store(sig);  // SignalsHeld's destructor delivers it
    return;
  }
  die_of(sig);
}

}  // namespace

void install_signal_cleanup() {
  for (int sig : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    sigaction(sig, nullptr, &old);
    if (old.sa_handler == SIG_IGN) continue;  // nohup, background jobs: the user asked not to be stopped by it
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaddset(&sa.sa_mask, SIGINT);
    sigaddset(&sa.sa_mask, SIGTERM);
    sigaction(sig, &sa, nullptr);
  }
}

CleanupOnSignal::CleanupOnSignal(const std::string& path, bool folder) {
  if (path.size() >= kPathMax) return;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (!g_slots[i].state.compare_exchange_strong(expected, kFilling)) continue;
    g_slots[i].folder = folder;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    g_slots[i].state.store(kReady, std::memory_order_release);
    slot_ = i;
    return;
  }
}

CleanupOnSignal::~CleanupOnSignal() {
  if (slot_ >= 0) g_slots[slot_].state.store(kFree, std::memory_order_release);
}

SignalsHeld::SignalsHeld() { g_held.fetch_add(1); }

SignalsHeld::~SignalsHeld() {
  if (g_held.fetch_sub(1) == 1)
    if (const int sig = g_pending.exchange(0); sig != 0) die_of(sig);
}

namespace {

void sync_fd_of(const std::string& path, int flags, const char* what) {
  const int fd = open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) throw Error(path + ": cannot open to sync " + what + ": " + std::strerror(errno));
  const int rc = fsync(fd);
  const int err = errno;
  close(fd);
  if (rc != 0) throw Error(path + ": cannot sync " + what + " to disk: " + std::strerror(err));
}

}  // namespace

void sync_file(const std::string& path) { sync_fd_of(path, O_RDONLY, "the file"); }

void sync_folder(const std::string& dir) { sync_fd_of(dir.empty() ? "." : dir, O_RDONLY | O_DIRECTORY, "the folder"); }

}  // namespace tinopt
