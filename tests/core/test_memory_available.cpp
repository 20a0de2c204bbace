#include "core/memory_available.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "test_util.h"

namespace {

using tinopt::memory_available;
using tinopt::MemorySources;

void write(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << text;
}

TEST(MemoryAvailable, ParsesMeminfoAndTheCgroupV2Line) {
  EXPECT_EQ(tinopt::parse_mem_available("MemTotal:       24000000 kB\nMemFree:  1000 kB\n"
                                        "MemAvailable:    8000000 kB\nBuffers: 10 kB\n"),
            std::uint64_t{8000000} * 1024);
  EXPECT_FALSE(tinopt::parse_mem_available("MemTotal: 24000000 kB\nMemFree: 1000 kB\n"));  // kernels before 3.14
  EXPECT_FALSE(tinopt::parse_mem_available("MemAvailable: many kB\n"));
  EXPECT_FALSE(tinopt::parse_mem_available("MemAvailable: 8000000 MB\n"));  // not the unit the kernel writes
  const tinopt::CgroupPaths both = tinopt::parse_cgroup_paths("12:memory:/slurm/job_7\n0::/system.slice/job_7/step_0\n");
  EXPECT_EQ(both.v2, "/system.slice/job_7/step_0");
  EXPECT_EQ(both.v1_memory, "/slurm/job_7");
  const tinopt::CgroupPaths v1 = tinopt::parse_cgroup_paths("4:cpu,cpuacct:/a\n9:name=systemd:/\n3:memory,hugetlb:/b\n");
  EXPECT_FALSE(v1.v2);  // v1 only
  EXPECT_EQ(v1.v1_memory, "/b");
  EXPECT_FALSE(tinopt::parse_cgroup_paths("4:cpu:/a\ngarbage\n").v1_memory);
}

TEST(MemoryAvailable, IsTheLeastOfTheMachineAndEveryCgroupAbove) {
  tinopt::test::TempDir tmp;
  MemorySources s{tmp / "meminfo", tmp / "cgroup", tmp / "fs"};
  write(s.meminfo, "MemAvailable:    8000000 kB\n");
  EXPECT_EQ(memory_available(s), std::uint64_t{8192000000});  // no cgroup file: the machine's
  // A Slurm job's cgroup holds the limit; its step has none ("max") and the root no file.
  write(s.proc_cgroup, "0::/job_7/step_0\n");
  write(tmp / "fs/job_7/memory.max", "2000000000\n");
  write(tmp / "fs/job_7/memory.current", "500000000\n");
  write(tmp / "fs/job_7/step_0/memory.max", "max\n");
  write(tmp / "fs/job_7/step_0/memory.current", "400000000\n");
  EXPECT_EQ(memory_available(s), std::uint64_t{1500000000});
  // A lower limit on the step wins; a cgroup already over its limit leaves nothing.
  write(tmp / "fs/job_7/step_0/memory.max", "1000000000\n");
  EXPECT_EQ(memory_available(s), std::uint64_t{600000000});
  write(tmp / "fs/job_7/memory.current", "2100000000\n");
  EXPECT_EQ(memory_available(s), std::uint64_t{0});
  // Page cache the kernel can drop first does not count as used.
  write(tmp / "fs/job_7/memory.stat", "anon 100\nfile 900000000\ninactive_file 800000000\nactive_file 100000000\n");
  EXPECT_EQ(memory_available(s), std::uint64_t{600000000});  // the step's limit again: 2 GB - 1.3 GB = 700 MB here
  write(tmp / "fs/job_7/memory.stat", "inactive_file 2500000000\n");  // more than the use: nothing held
  EXPECT_EQ(memory_available(s), std::uint64_t{600000000});
  // cgroup v1 (many clusters): the memory controller's hierarchy, with "no limit" as a huge number.
  write(s.proc_cgroup, "4:memory:/slurm/job_8\n0::/\n");
  write(tmp / "fs/memory/slurm/memory.limit_in_bytes", "9223372036854771712\n");
  write(tmp / "fs/memory/slurm/job_8/memory.limit_in_bytes", "3000000000\n");
  write(tmp / "fs/memory/slurm/job_8/memory.usage_in_bytes", "1000000000\n");
  EXPECT_EQ(memory_available(s), std::uint64_t{2000000000});
  write(tmp / "fs/memory/slurm/job_8/memory.stat", "cache 600000000\ninactive_file 1\ntotal_inactive_file 500000000\n");
  EXPECT_EQ(memory_available(s), std::uint64_t{2500000000});
  // Neither source: nothing is known.
  EXPECT_FALSE(memory_available({tmp / "none", tmp / "none", tmp / "none"}));
}

TEST(MemoryAvailable, ThisMachineSaysSomething) {
  if (!std::filesystem::exists("/proc/meminfo")) GTEST_SKIP() << "no /proc/meminfo";
  const auto v = memory_available();
  ASSERT_TRUE(v.has_value());
  EXPECT_GT(*v, std::uint64_t{1} << 20);
}

TEST(MemoryAvailable, ShortfallNamesTheStepAndBothAmounts) {
  EXPECT_EQ(tinopt::memory_shortfall("job: the merge", "its estimate", 2000000000, 2000000000), "");
  EXPECT_EQ(tinopt::memory_shortfall("job: the merge", "its estimate", 2000000000, std::nullopt), "");
  EXPECT_EQ(tinopt::memory_shortfall("job: the merge", "its estimate", 2000000000, 1500000000),
            "job: the merge needs about 2.00 GB (its estimate), and 1.50 GB are available here: it may be killed "
            "for lack of memory (free some, or run it on a larger machine)");
}

}  // namespace
