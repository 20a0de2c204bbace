// Arrays parked on disk while another stage needs the memory: the optimiser's way back to its input, and
// `run`'s Delaunay TIN while the optimised one is made. The bytes go to an unlinked file in $TMPDIR (else
// /tmp), so nothing is left behind whatever happens. When that file cannot be written (no space, no
// folder), the array simply stays in memory: parking saves memory, it never fails a run.
#pragma once
#include <cstddef>
#include <type_traits>
#include <vector>

#include "core/tin.h"

namespace tinopt {

class SpillFile {
 public:
  SpillFile() = default;
  SpillFile(SpillFile&& other) noexcept;
  SpillFile& operator=(SpillFile&& other) noexcept;
  SpillFile(const SpillFile&) = delete;
  SpillFile& operator=(const SpillFile&) = delete;
  ~SpillFile();
  // Writes n bytes at the end; false (and the file closed) when it cannot.
  bool append(const void* data, std::size_t n);
  // Reads n bytes at `offset`; throws tinopt::Error when the file no longer gives them back.
  void read(std::size_t offset, void* data, std::size_t n) const;
  bool open() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
  std::size_t size_ = 0;
};

// One array, on disk when it could be written there, else kept as it was.
template <class T>
class Parked {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  // A copy of v, written out now; v itself is left to the caller (to move away or to free).
  explicit Parked(const std::vector<T>& v) : size_(v.size()) {
    if (!v.empty() && !file_.append(v.data(), v.size() * sizeof(T))) kept_ = v;  // nothing to park: no file
  }
  bool on_disk() const { return file_.open(); }
  // The array back (once).
  std::vector<T> take() {
    if (!file_.open()) return std::move(kept_);
    std::vector<T> v(size_);
    file_.read(0, v.data(), v.size() * sizeof(T));
    file_ = SpillFile();
    return v;
  }

 private:
  SpillFile file_;
  std::size_t size_ = 0;
  std::vector<T> kept_;
};

// A TIN's triangles and neighbours, and its vertices when asked, parked and freed until they are put back:
// for a stage that needs the memory and not that TIN.
class ParkedTin {
 public:
  ParkedTin(Tin& tin, bool with_vertices);
  void put_back(Tin& tin);

 private:
  bool with_vertices_;
  Parked<Vec3> vertices_;
  Parked<Triangle> triangles_, neighbours_;
};

}  // namespace tinopt
