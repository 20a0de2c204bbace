#include "core/memory_available.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace tinopt {
namespace {

std::optional<std::string> read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A cgroup file holding one number ("max", or a missing file: none).
std::optional<std::uint64_t> read_number(const std::filesystem::path& path) {
  const std::optional<std::string> text = read_text(path.string());
  if (!text) return std::nullopt;
  std::istringstream in(*text);
  std::uint64_t v = 0;
  if (!(in >> v)) return std::nullopt;
  return v;
}

// The value of `key` in a memory.stat ("inactive_file 1234" lines); 0 when absent.
std::uint64_t stat_value(const std::filesystem::path& path, const std::string& key) {
  const std::optional<std::string> text = read_text(path.string());
  if (!text) return 0;
  std::istringstream in(*text);
  std::string k;
  std::uint64_t v = 0;
  while (in >> k >> v)
    if (k == key) return v;
  return 0;
}

std::string gb(std::uint64_t bytes) {
  char s[32];
  std::snprintf(s, sizeof s, "%.2f GB", static_cast<double>(bytes) / 1e9);
  return s;
}

}  // namespace

std::optional<std::uint64_t> parse_mem_available(const std::string& meminfo) {
  std::istringstream in(meminfo);
  std::string key, unit;
  for (std::string line; std::getline(in, line);) {
    std::istringstream l(line);
    std::uint64_t kib = 0;
    if (l >> key && key == "MemAvailable:" && l >> kib && l >> unit && unit == "kB" && kib <= UINT64_MAX / 1024)
      return kib * 1024;
  }
  return std::nullopt;
}

CgroupPaths parse_cgroup_paths(const std::string& proc_cgroup) {
  CgroupPaths r;
  std::istringstream in(proc_cgroup);
  for (std::string line; std::getline(in, line);) {
    const std::size_t a = line.find(':'), b = a == std::string::npos ? a : line.find(':', a + 1);
    if (b == std::string::npos) continue;
    std::string controllers(1, ',');  // ",cpu,memory," so that the search matches whole names
    controllers.append(line, a + 1, b - a - 1).push_back(',');
    if (line.compare(0, a, "0") == 0 && controllers == ",,") r.v2 = line.substr(b + 1);
    else if (controllers.find(",memory,") != std::string::npos) r.v1_memory = line.substr(b + 1);
  }
  return r;
}

std::optional<std::uint64_t> memory_available(const MemorySources& src) {
  std::optional<std::uint64_t> best;
  const auto take = [&best](std::uint64_t v) { best = best ? std::min(*best, v) : v; };
  if (const std::optional<std::string> text = read_text(src.meminfo))
    if (const std::optional<std::uint64_t> v = parse_mem_available(*text)) take(*v);
  const std::optional<std::string> text = read_text(src.proc_cgroup);
  if (!text) return best;
  // Every cgroup from the process's up to the root limits it: Slurm sets the job's, a step's may be lower.
  // Its use counts the page cache of the files it read; the inactive part goes before anything is killed.
  const auto walk = [&take](const std::filesystem::path& root, const std::string& path, const char* limit,
                            const char* use, const char* inactive) {
    for (std::filesystem::path p = std::filesystem::path(path).relative_path();; p = p.parent_path()) {
      const std::optional<std::uint64_t> max = read_number(root / p / limit);
      if (max) {  // v1's "no limit" is a number near 2^63: harmless
        const std::uint64_t used = read_number(root / p / use).value_or(0);
        const std::uint64_t held = used - std::min(used, stat_value(root / p / "memory.stat", inactive));
        take(*max - std::min(*max, held));
      }
      if (p.empty()) break;
    }
  };
  const CgroupPaths cg = parse_cgroup_paths(*text);
  if (cg.v2) walk(src.cgroup_root, *cg.v2, "memory.max", "memory.current", "inactive_file");
  if (cg.v1_memory)
    walk(std::filesystem::path(src.cgroup_root) / "memory", *cg.v1_memory, "memory.limit_in_bytes",
         "memory.usage_in_bytes", "total_inactive_file");
  return best;
}

std::string memory_shortfall(const std::string& step, const std::string& estimate, std::uint64_t need,
                             std::optional<std::uint64_t> available, const std::string& remedy) {
  if (!available || *available >= need) return "";
  return step + " needs about " + gb(need) + " (" + estimate + "), and " + gb(*available) +
         " are available here: it may be killed for lack of memory (" + remedy + ")";
}

}  // namespace tinopt
