// Throughput of the LAS reader on a 10 M-point LAS 1.2 point-format-1 file (28-byte records, 280 MB) in /tmp.
// The file is written on first use and removed at exit. The first iteration may read from disk, later
// ones from the page cache; the figure (wall-clock) is the reader's speed, not the disk's.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "io/las_reader.h"

namespace {

constexpr std::uint32_t kPoints = 10'000'000;
constexpr std::size_t kHeader = 227, kRecord = 28;

template <class T>
void put(unsigned char* b, T v) {
  std::memcpy(b, &v, sizeof v);
}

// UTM-like millimetre coordinates with a mix of classes and returns, written in 1 MiB pieces.
struct LasFile {
  std::string path = (std::filesystem::temp_directory_path() /
                      ("tinopt_bench_las_" + std::to_string(::getpid()) + ".las")).string();
  LasFile() {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return;
    unsigned char h[kHeader] = {};
    std::memcpy(h, "LASF", 4);
    h[24] = 1;
    h[25] = 2;
    put<std::uint16_t>(h + 94, kHeader);
    put<std::uint32_t>(h + 96, kHeader);
    h[104] = 1;
    put<std::uint16_t>(h + 105, kRecord);
    put<std::uint32_t>(h + 107, kPoints);
    for (int i = 0; i < 3; ++i) put<double>(h + 131 + 8 * i, 0.001);
    put<double>(h + 155, 500000.0);
    put<double>(h + 163, 5400000.0);
    std::fwrite(h, 1, sizeof h, f);
    std::vector<unsigned char> block;
    std::uint64_t state = 42;
    for (std::uint32_t i = 0; i < kPoints; ++i) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      unsigned char r[kRecord] = {};
      put<std::int32_t>(r, static_cast<std::int32_t>(state >> 44) * 30);
      put<std::int32_t>(r + 4, static_cast<std::int32_t>((state >> 24) & 0xfffff) * 30);
      put<std::int32_t>(r + 8, static_cast<std::int32_t>(state & 0xfffff));
      r[14] = static_cast<unsigned char>(1 | (1 << 3));
      r[15] = static_cast<unsigned char>(1 + (i % 2));
      block.insert(block.end(), r, r + kRecord);
      if (block.size() >= (std::size_t{1} << 20)) {
        std::fwrite(block.data(), 1, block.size(), f);
        block.clear();
      }
    }
    std::fwrite(block.data(), 1, block.size(), f);
    std::fclose(f);
  }
  ~LasFile() { std::filesystem::remove(path); }
};

const std::string& las_file() {
  static const LasFile file;
  return file.path;
}

void run(benchmark::State& state, const tinopt::LasReadOptions& options) {
  const std::string& path = las_file();
  for (auto _ : state) benchmark::DoNotOptimize(tinopt::read_las_points(path, options));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(kHeader + std::size_t{kPoints} * kRecord));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kPoints);  // points/s
}

void BM_LasReadAll(benchmark::State& state) { run(state, {}); }
BENCHMARK(BM_LasReadAll)->Unit(benchmark::kMillisecond)->UseRealTime();

// Half the points are class 2: the filter path, with half the output.
void BM_LasReadGround(benchmark::State& state) {
  tinopt::LasReadOptions options;
  options.classes = {2};
  run(state, options);
}
BENCHMARK(BM_LasReadGround)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
