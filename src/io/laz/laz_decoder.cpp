// The LAZ driver: chunk table, then each chunk read, decoded and handed on, on one or two threads.
#include "io/laz/laz_decoder.h"

#include <memory>
#include <vector>

#include "core/error.h"
#include "core/fork_join.h"
#include "io/laz/laz_chunks.h"
#include "io/laz/laz_items_v2.h"
#include "io/laz/laz_items_v3.h"

namespace tinopt::laz {
namespace {

std::string num(std::uint64_t v) { return std::to_string(v); }

// A chunk decoding to more than this is corrupt (LASzip writes 50 000 points, a few MiB); refusing it
// keeps a bogus chunk size or point count from allocating unbounded memory.
constexpr std::uint64_t kMaxDecodedChunkBytes = std::uint64_t{1} << 30;

// One thread's buffers and decoder state, reused from chunk to chunk.
struct Worker {
  std::vector<std::uint8_t> compressed, decoded;
  std::unique_ptr<PointwiseChunkDecoder> pointwise;
};

void decode_chunk(const std::string& path, const ByteSource& file, const LazVlr& vlr, const LazChunkTable& table,
                  std::size_t index, std::uint16_t record_length, Worker& w) {
  const LazChunk& c = table.chunks[index];
  const std::string name = "LAZ chunk " + num(index + 1) + " of " + num(table.chunks.size());
  if (c.points * record_length > kMaxDecodedChunkBytes)
    throw Error(path + ": byte " + num(c.offset) + ": " + name + " claims " + num(c.points) +
                " points, more than a chunk can plausibly hold");
  w.compressed.resize(static_cast<std::size_t>(c.bytes));
  file.read_at(c.offset, w.compressed.data(), w.compressed.size(), name);
  w.decoded.resize(static_cast<std::size_t>(c.points) * record_length);
  if (vlr.compressor == kCompressorPointwiseChunked) {
    if (!w.pointwise) w.pointwise = std::make_unique<PointwiseChunkDecoder>(vlr);
    w.pointwise->decode_chunk(path, w.compressed.data(), w.compressed.size(), c.offset, c.points, record_length,
                              w.decoded.data());
  } else {
    decode_layered_chunk(path, vlr, w.compressed.data(), w.compressed.size(), c.offset, static_cast<std::uint32_t>(c.points),
                         record_length, w.decoded.data());
  }
}

}  // namespace

void decode_laz_points(const std::string& path, const ByteSource& file, const LazVlr& vlr, std::uint64_t point_data_offset,
                       std::uint64_t points_end, std::uint64_t point_count, std::uint16_t record_length, int threads,
                       const std::function<void(std::uint64_t first_record, const std::uint8_t* records, std::size_t n)>& sink) {
  if (vlr.compressor != kCompressorPointwiseChunked && vlr.compressor != kCompressorLayeredChunked)
    throw Error(path + ": LAZ compressor " + num(vlr.compressor) + " is not supported");
  const LazChunkTable table = read_laz_chunk_table(path, file, vlr, point_data_offset, points_end, point_count);
  const std::size_t chunks = table.chunks.size();
  const auto emit = [&](std::size_t i, const Worker& w) {
    if (table.chunks[i].points != 0) sink(table.chunks[i].first_record, w.decoded.data(), static_cast<std::size_t>(table.chunks[i].points));
  };

  // Two at a time with two threads: chunk i here, chunk i + 1 on the second thread, then both handed on in
  // order; each thread holds one compressed and one decoded chunk.
  Worker mine, other;
  const bool two = threads >= 2;
  for (std::size_t i = 0; i < chunks; i += two ? 2 : 1) {
    const bool pair = two && i + 1 < chunks;
    in_halves(pair, [&](int k) { decode_chunk(path, file, vlr, table, i + k, record_length, k ? other : mine); });
    emit(i, mine);
    if (pair) emit(i + 1, other);
  }
}

}  // namespace tinopt::laz
