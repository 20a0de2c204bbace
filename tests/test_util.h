// Small helpers shared by the tests: deterministic random points, temp folders, running the CLI.
#pragma once
#include <cstdint>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "core/vec3.h"

namespace tinopt::test {

using Rng = tinopt::Rng;

inline std::vector<Vec3> random_points(std::size_t n, std::uint64_t seed, double size = 100.0) {
  Rng rng(seed);
  std::vector<Vec3> p(n);
  for (Vec3& v : p) v = {rng.uniform(0, size), rng.uniform(0, size), rng.uniform(0, size / 10)};
  return p;
}

// A fresh empty folder under the system temp dir, removed by the destructor.
// A small tmpfs at `dir` for as long as the object lives (root only; empty `error` when mounted).
struct SmallDisk {
  std::string dir, error;
  SmallDisk(const std::string& d, const char* options) : dir(d) {
    std::filesystem::create_directories(dir);
    if (mount("tmpfs", dir.c_str(), "tmpfs", 0, options) != 0) error = std::strerror(errno);
  }
  ~SmallDisk() {
    if (error.empty()) umount2(dir.c_str(), MNT_DETACH);
  }
};

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    static int counter = 0;
    path = std::filesystem::temp_directory_path() /
           ("tinopt-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

// What `f` throws as tinopt::Error, or "(no error)".
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const tinopt::Error& e) {
    return e.what();
  }
  return "(no error)";
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

struct RunResult {
  int status = -1;
  std::string out, err;
};

// Runs the shell command `cmd` (already quoted) from /bin/sh, capturing stdout and stderr.
inline RunResult run_command(const std::string& cmd, const TempDir& tmp) {
  const std::string out = tmp / "stdout.txt", err = tmp / "stderr.txt";
  const int rc = std::system((cmd + " >'" + out + "' 2>'" + err + "' </dev/null").c_str());
  RunResult r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

// Runs the tinopt executable with `args` (already shell-quoted), capturing stdout and stderr.
inline RunResult run_tinopt(const std::string& args, const TempDir& tmp) {
  return run_command(std::string("'") + TINOPT_EXE + "' " + args, tmp);
}

}  // namespace tinopt::test
