// Throughput of the text point reader on ~1 M lines of UTM-like "x y z", from a file and from memory.
#include <benchmark/benchmark.h>

#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "io/text_reader.h"

namespace {

constexpr int kLines = 1'000'000;

void append_fixed(std::string& text, double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 3);
  text.append(buf, ec == std::errc() ? end : buf);
}

// "512345.123 5412345.456 123.456"-style lines with pseudo-random millimetre values.
std::string make_text() {
  std::string text;
  text.reserve(static_cast<std::size_t>(kLines) * 32);
  std::uint64_t state = 42;
  for (int i = 0; i < kLines; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    append_fixed(text, 500000.0 + static_cast<double>(state >> 44) / 1000.0 * 30.0);
    text += ' ';
    append_fixed(text, 5400000.0 + static_cast<double>((state >> 24) & 0xfffff) / 1000.0 * 30.0);
    text += ' ';
    append_fixed(text, 100.0 + static_cast<double>(state & 0xffffff) / 1000.0 / 20.0);
    text += '\n';
  }
  return text;
}

const std::string& text() {
  static const std::string text = make_text();
  return text;
}

// The text written once to a temp file, removed when the benchmark exits.
struct TextFile {
  std::string path = (std::filesystem::temp_directory_path() /
                      ("tinopt_bench_text_" + std::to_string(::getpid()) + ".xyz")).string();
  TextFile() { std::ofstream(path, std::ios::binary) << text(); }
  ~TextFile() { std::filesystem::remove(path); }
};

const std::string& text_file() {
  static const TextFile file;
  return file.path;
}

void BM_TextReadFile(benchmark::State& state) {
  const std::string& path = text_file();
  for (auto _ : state) benchmark::DoNotOptimize(tinopt::read_text_points(path, {}));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(text().size()));
}
BENCHMARK(BM_TextReadFile)->Unit(benchmark::kMillisecond);

void BM_TextParseMemory(benchmark::State& state) {
  const std::string& data = text();
  for (auto _ : state) benchmark::DoNotOptimize(tinopt::parse_text_points(data, "bench.xyz", {}));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(data.size()));
}
BENCHMARK(BM_TextParseMemory)->Unit(benchmark::kMillisecond);

}  // namespace
