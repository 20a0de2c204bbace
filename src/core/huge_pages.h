// Transparent huge pages for large arrays. The optimiser, CGAL, the statistics and the pictures read
// arrays of hundreds of MB at random; with 4 KiB pages nearly every such read also misses the TLB, and
// filling an array faults it in 4 KiB at a time. Where the kernel gives 2 MiB pages on request (THP
// "madvise", Debian's default, or "always"), asking for them is a hint: nothing fails without them.
#pragma once
#include <cstddef>
#include <cstdint>

namespace tinopt {

constexpr std::size_t kHugePage = std::size_t{2} << 20;

// The whole 2 MiB pages inside [begin, begin + bytes): the part that can be advised. Empty when none fits.
struct HugePageRange {
  std::uintptr_t begin = 0, end = 0;
  bool empty() const { return end <= begin; }
};
HugePageRange huge_page_range(std::uintptr_t begin, std::size_t bytes);

// Asks for huge pages over the whole 2 MiB pages of an array not touched yet (madvise MADV_HUGEPAGE).
// A hint: nothing happens where the kernel or the platform has no such pages.
void advise_huge_pages(void* data, std::size_t bytes);

}  // namespace tinopt
