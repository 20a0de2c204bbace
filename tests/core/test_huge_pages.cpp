#include "core/huge_pages.h"

#include <gtest/gtest.h>
#include <sys/mman.h>

#include <fstream>
#include <sstream>
#include <string>

namespace {

using tinopt::huge_page_range;
using tinopt::kHugePage;

TEST(HugePages, RangeIsTheWholeHugePagesInsideTheArray) {
  // glibc's large blocks start 16 bytes into a mapping: the first partial page is left out, as is the last.
  const auto r = huge_page_range(kHugePage + 16, 4 * kHugePage);
  EXPECT_EQ(r.begin, 2 * kHugePage);
  EXPECT_EQ(r.end, 5 * kHugePage);
  const auto aligned = huge_page_range(kHugePage, 2 * kHugePage);
  EXPECT_EQ(aligned.begin, kHugePage);
  EXPECT_EQ(aligned.end, 3 * kHugePage);
  EXPECT_TRUE(huge_page_range(kHugePage + 16, kHugePage).empty());  // no whole page inside
  EXPECT_TRUE(huge_page_range(16, 100).empty());
  EXPECT_TRUE(huge_page_range(UINTPTR_MAX - 100, 1000).empty());  // wraps around: nothing
}

// The VmFlags of the mapping that holds `address`, from /proc/self/smaps ("" when not found).
std::string vm_flags_at(std::uintptr_t address) {
  std::ifstream in("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    std::uintptr_t begin = 0, end = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> begin >> dash >> end && dash == '-' && line.find(':') > line.find(' ')) {
      inside = begin <= address && address < end;
    } else if (inside && line.rfind("VmFlags:", 0) == 0) {
      return line;
    }
  }
  return "";
}

TEST(HugePages, AdvisedArrayAsksTheKernelForHugePages) {
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  if (!std::getline(mode, modes) || modes.find("[never]") != std::string::npos)
    GTEST_SKIP() << "transparent huge pages are off on this machine";
  const std::size_t bytes = 8 * kHugePage;
  void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(p, MAP_FAILED);
  const auto r = huge_page_range(reinterpret_cast<std::uintptr_t>(p) + 16, bytes - 16);
  ASSERT_FALSE(r.empty());
  EXPECT_EQ(vm_flags_at(r.begin).find(" hg"), std::string::npos) << "advised before it was asked";
  tinopt::advise_huge_pages(static_cast<char*>(p) + 16, bytes - 16);
  const std::string flags = vm_flags_at(r.begin);
  EXPECT_NE(flags.find(" hg"), std::string::npos) << flags;
  ::munmap(p, bytes);
}

}  // namespace
