// Throughput of the LAZ decoder on the shared samples (../shared/data/las), decoded from memory again and
// again: points/s and MB/s of compressed input, on 1 and 2 threads. The samples are one chunk each (two
// threads cannot help there), so "plane x20" repeats plane.laz's chunk 20 times (563 700 points, 20 chunks).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include "io/laz/laz_decoder.h"
#include "io/las_reader.h"
#include "io/laz_test_encoder.h"
#include "io/laz_test_files.h"

namespace {

namespace lt = tinopt::laz::test;

std::string sample(const std::string& name) { return std::string(TINOPT_SHARED_DATA_DIR) + "/las/" + name + ".laz"; }

// Samples by name, loaded once; "plane_x20" is built from plane.laz.
const lt::LazSample* get_sample(const std::string& name) {
  static std::map<std::string, lt::LazSample> cache;
  if (auto it = cache.find(name); it != cache.end()) return &it->second;
  if (name == "plane_x20") {
    const lt::LazSample* plane = get_sample("plane");
    if (!plane) return nullptr;
    const lt::Bytes chunk = lt::only_chunk(*plane);
    const std::uint32_t n = static_cast<std::uint32_t>(plane->layout.points);
    const std::vector<std::uint32_t> bytes(20, static_cast<std::uint32_t>(chunk.size()));
    lt::Bytes f = lt::rebuild(*plane, std::vector<lt::Bytes>(20, chunk), n, 20 * n, tinopt::laz::encode_chunk_table(bytes));
    return &cache.emplace(name, lt::lazsample(name, std::move(f))).first->second;
  }
  if (!std::filesystem::exists(sample(name))) return nullptr;
  return &cache.emplace(name, lt::lazsample(sample(name), lt::load(sample(name)))).first->second;
}

void BM_LazDecode(benchmark::State& state, const std::string& name) {
  const lt::LazSample* s = get_sample(name);
  if (!s) {
    state.SkipWithError(("shared sample " + name + ".laz not present").c_str());
    return;
  }
  const int threads = static_cast<int>(state.range(0));
  const lt::MemorySource src(s->file, s->path);
  std::uint64_t checksum = 0;
  for (auto _ : state) {
    tinopt::laz::decode_laz_points(s->path, src, s->vlr, s->layout.point_data_offset, s->layout.points_end, s->layout.points,
                                   s->layout.record_length, threads,
                                   [&](std::uint64_t, const std::uint8_t* r, std::size_t n) { checksum += r[n / 2]; });
  }
  benchmark::DoNotOptimize(checksum);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * s->layout.points));  // points/s
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * s->file.size()));     // compressed input
}

BENCHMARK_CAPTURE(BM_LazDecode, simple, std::string("simple"))->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_LazDecode, plane, std::string("plane"))->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_LazDecode, extra, std::string("extra"))->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_LazDecode, plane_x20, std::string("plane_x20"))->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_LazDecode, format6, std::string("1_4_w_evlr"))->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_LazDecode, copc, std::string("simple.copc"))->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_LazDecode, format8, std::string("append-bug"))->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();

// The whole reader (file, chunk table, decoding, record parsing and filters) on plane.laz against plane.las.
void BM_ReadLasPoints(benchmark::State& state, const std::string& file) {
  const std::string path = std::string(TINOPT_SHARED_DATA_DIR) + "/las/" + file;
  if (!std::filesystem::exists(path)) {
    state.SkipWithError((path + " not present").c_str());
    return;
  }
  std::size_t points = 0;
  for (auto _ : state) points = tinopt::read_las_points(path).points.size();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * points));
}
BENCHMARK_CAPTURE(BM_ReadLasPoints, plane_laz, std::string("plane.laz"))->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ReadLasPoints, plane_las, std::string("plane.las"))->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
