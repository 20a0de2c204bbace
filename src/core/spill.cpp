#include "core/spill.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>

#include "core/error.h"

namespace tinopt {
namespace {

// An unlinked file in $TMPDIR or /tmp: the kernel removes it when it is closed, even after a crash.
int anonymous_file() {
  const char* dir = std::getenv("TMPDIR");
  std::string path = std::string(dir && *dir ? dir : "/tmp") + "/tinopt-spill-XXXXXX";
  const int fd = ::mkstemp(path.data());
  if (fd >= 0) ::unlink(path.c_str());
  return fd;
}

}  // namespace

SpillFile::SpillFile(SpillFile&& other) noexcept : fd_(std::exchange(other.fd_, -1)), size_(other.size_) {}

SpillFile& SpillFile::operator=(SpillFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    size_ = other.size_;
  }
  return *this;
}

SpillFile::~SpillFile() {
  if (fd_ >= 0) ::close(fd_);
}

bool SpillFile::append(const void* data, std::size_t n) {
  if (fd_ < 0 && size_ == 0) fd_ = anonymous_file();
  const auto* p = static_cast<const char*>(data);
  for (std::size_t done = 0; fd_ >= 0 && done < n;) {
    const ssize_t w = ::pwrite(fd_, p + done, n - done, static_cast<off_t>(size_ + done));
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {  // full disk or I/O error: the caller keeps the data in memory
      ::close(fd_);
      fd_ = -1;
      return false;
    }
    done += static_cast<std::size_t>(w);
  }
  if (fd_ < 0) return false;
  size_ += n;
  return true;
}

void SpillFile::read(std::size_t offset, void* data, std::size_t n) const {
  auto* p = static_cast<char*>(data);
  for (std::size_t done = 0; done < n;) {
    const ssize_t r = ::pread(fd_, p + done, n - done, static_cast<off_t>(offset + done));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0)
      throw Error(std::string("cannot read back the data parked in $TMPDIR: ") + (r < 0 ? std::strerror(errno) : "file shrank"));
    done += static_cast<std::size_t>(r);
  }
}

namespace {
const std::vector<Vec3> kNoVertices;
}

ParkedTin::ParkedTin(Tin& tin, bool with_vertices)
    : with_vertices_(with_vertices),
      vertices_(with_vertices ? tin.vertices : kNoVertices),
      triangles_(tin.triangles),
      neighbours_(tin.neighbours) {
  if (with_vertices) std::vector<Vec3>().swap(tin.vertices);  // (`= {}` would keep the capacity)
  std::vector<Triangle>().swap(tin.triangles);
  std::vector<Triangle>().swap(tin.neighbours);
}

void ParkedTin::put_back(Tin& tin) {
  if (with_vertices_) tin.vertices = vertices_.take();
  tin.triangles = triangles_.take();
  tin.neighbours = neighbours_.take();
}

Tin& TinPair::use(int k) {
  Tin& tin = *tins_[k];
  if (!lean_ || in_memory_ == k) return tin;
  Tin& other = *tins_[1 - k];
  parked_[1 - k].emplace(other, false);
  if (tin.vertices.empty()) tin.vertices = std::move(other.vertices);
  std::vector<Vec3>().swap(other.vertices);
  if (parked_[k]) {
    parked_[k]->put_back(tin);
    parked_[k].reset();
  }
  in_memory_ = k;
  return tin;
}

}  // namespace tinopt
