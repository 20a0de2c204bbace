// Decoding the point records of a LAZ file chunk by chunk (optionally two chunks at a time on two threads).
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "io/laz/laz_vlr.h"

namespace tinopt::laz {

// Thread-safe random access to the file.
struct ByteSource {
  virtual ~ByteSource() = default;
  virtual std::uint64_t size() const = 0;
  // Reads n bytes at `offset`; throws tinopt::Error on truncation (`what` names the data for the message).
  virtual void read_at(std::uint64_t offset, void* buffer, std::size_t n, const std::string& what) const = 0;
};

// Decodes the `point_count` records (of `record_length` bytes) of the compressed point data that starts at
// `point_data_offset` and ends before `points_end` (the first EVLR, or the file size), and hands them to
// `sink` chunk by chunk, in order, on the calling thread: sink(index of the first record, records, count).
// threads: 1, or 2 to decode two chunks at a time. Memory: one compressed and one decoded chunk per thread.
// Throws tinopt::Error naming the file, the byte offset and the problem for corrupt or unsupported data.
void decode_laz_points(const std::string& path, const ByteSource& file, const LazVlr& vlr, std::uint64_t point_data_offset,
                       std::uint64_t points_end, std::uint64_t point_count, std::uint16_t record_length, int threads,
                       const std::function<void(std::uint64_t first_record, const std::uint8_t* records, std::size_t n)>& sink);

}  // namespace tinopt::laz
