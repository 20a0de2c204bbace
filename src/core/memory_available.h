// How much memory this process can still take before the kernel or its cgroup kills it: the smaller of the
// machine's MemAvailable (/proc/meminfo) and, for every memory cgroup above the process (Slurm's job and
// step, a container), its limit less its use but the page cache it could drop (inactive_file of
// memory.stat): memory.max and memory.current in cgroup v2, memory.limit_in_bytes and memory.usage_in_bytes
// under memory/ in v1. Read before a step whose need is known ahead (a tile, the merge), to warn where it
// cannot fit instead of being killed after minutes of work.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

namespace tinopt {

// "MemAvailable:   8000000 kB" of /proc/meminfo, in bytes; none when the line is absent or malformed.
std::optional<std::uint64_t> parse_mem_available(const std::string& meminfo);
// The process's cgroups from /proc/self/cgroup: the v2 path ("0::/system.slice/x.scope") and the v1
// memory controller's ("4:memory:/slurm/uid_1/job_7"); each none when absent.
struct CgroupPaths {
  std::optional<std::string> v2, v1_memory;
};
CgroupPaths parse_cgroup_paths(const std::string& proc_cgroup);

// Where the files are; the defaults are the live system's. Tests point them at a tree of their own.
struct MemorySources {
  std::string meminfo = "/proc/meminfo";
  std::string proc_cgroup = "/proc/self/cgroup";
  std::string cgroup_root = "/sys/fs/cgroup";
};
// The bytes available now (see above); none when no source says.
std::optional<std::uint64_t> memory_available(const MemorySources& sources = {});

// A warning for a step that needs about `need` bytes where `available` are left, or "" when it fits.
// `step` names it ("job: the merge"), `estimate` says where the need comes from ("the plan's estimate"),
// `remedy` what the user can do.
inline constexpr const char* kMoreMemory = "free some, or run it on a larger machine";
std::string memory_shortfall(const std::string& step, const std::string& estimate, std::uint64_t need,
                             std::optional<std::uint64_t> available, const std::string& remedy = kMoreMemory);

}  // namespace tinopt
