#include "core/huge_pages.h"

#include <sys/mman.h>

namespace tinopt {

HugePageRange huge_page_range(std::uintptr_t begin, std::size_t bytes) {
  constexpr std::uintptr_t mask = kHugePage - 1;
  if (bytes > UINTPTR_MAX - begin) return {};  // no such array: nothing to advise
  return {(begin + mask) & ~mask, (begin + bytes) & ~mask};
}

void advise_huge_pages(void* data, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  const HugePageRange r = huge_page_range(reinterpret_cast<std::uintptr_t>(data), bytes);
  if (!r.empty()) ::madvise(reinterpret_cast<void*>(r.begin), r.end - r.begin, MADV_HUGEPAGE);  // a hint: failure is fine
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace tinopt
