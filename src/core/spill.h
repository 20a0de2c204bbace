// Arrays parked on disk while another stage needs the memory: the optimiser's way back to its input, and
// `run`'s Delaunay TIN while the optimised one is made. The bytes go to an unlinked file in $TMPDIR (else
// /tmp), so nothing is left behind whatever happens. When that file cannot be written (no space, no
// folder), the array simply stays in memory: parking saves memory, it never fails a run.
#pragma once
#include <cstddef>
#include <optional>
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

// Two TINs over the same vertices (a run's Delaunay and optimised TINs), and with `lean` only one of them in
// memory at a time: use(k) parks the other's triangles and neighbours and hands its vertices to TIN k (the
// bits are the same), so a stage on one TIN does not hold both (72 bytes a point less). Without `lean` both
// stay and use(k) only returns TIN k. A TIN may come in without vertices when the other has them.
class TinPair {
 public:
  TinPair(Tin& a, Tin& b, bool lean) : tins_{&a, &b}, lean_(lean) {}
  Tin& use(int k);

 private:
  Tin* tins_[2];
  bool lean_;
  int in_memory_ = -1;  // -1: both as they were given
  std::optional<ParkedTin> parked_[2];
};

}  // namespace tinopt
