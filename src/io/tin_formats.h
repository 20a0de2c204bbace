// Internal to the TIN readers and writers: per-format entry points and the buffered I/O they share.
#pragma once
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/tin.h"

namespace tinopt {

class InputBuffer;
class OutputBuffer;

inline constexpr std::uint64_t kMaxVertices = INT32_MAX;
inline constexpr std::uint64_t kMaxTriangles = INT32_MAX / 3;  // half-edge ids 3*t+i must fit in an Index

// Each reader fills vertices, triangles and crs (neighbours are built by the caller) and checks every
// index against the vertex count; each writer assumes a validated Tin.
void read_ply(InputBuffer& in, Tin& tin);
void read_obj(InputBuffer& in, Tin& tin);
void read_off(InputBuffer& in, Tin& tin);
void write_ply(const Tin& tin, OutputBuffer& out, bool ascii);
void write_obj(const Tin& tin, OutputBuffer& out);
void write_off(const Tin& tin, OutputBuffer& out);

// Reads a stream in large blocks, as lines (text formats, PLY header) or as raw bytes (binary PLY),
// keeping the line number and byte offset that error messages need.
class InputBuffer {
 public:
  InputBuffer(std::istream& in, std::string name);

  const std::string& name() const { return name_; }

  // Next line without its "\n" or "\r\n"; false at the end of the input.
  bool next_line(std::string_view& line);
  std::uint64_t line() const { return line_; }  // 1-based number of the last line returned

  // Pointer to the next n bytes (valid until the next call), or nullptr when fewer than n remain.
  const char* take(std::size_t n) {
    if (end_ - pos_ < n && !fill(n)) return nullptr;
    const char* p = buf_.data() + pos_;
    pos_ += n;
    return p;
  }
  bool skip(std::uint64_t n);
  std::uint64_t offset() const { return base_ + pos_; }  // bytes consumed so far
  std::optional<std::uint64_t> remaining() const;        // bytes left, when the stream size is known

  [[noreturn]] void fail_line(const std::string& what) const { fail_line(line_, what); }  // "name:LINE: what"
  [[noreturn]] void fail_line(std::uint64_t line, const std::string& what) const;
  [[noreturn]] void fail_byte(std::uint64_t at, const std::string& what) const;  // "name: byte N: what"
  [[noreturn]] void fail(const std::string& what) const;  // "name: what"

 private:
  bool fill(std::size_t want);  // makes at least `want` bytes available from pos_ if the input has them

  std::istream& in_;
  std::string name_;
  std::vector<char> buf_;
  std::size_t pos_ = 0, end_ = 0;
  std::uint64_t base_ = 0;  // file offset of buf_[0]
  std::uint64_t line_ = 0;
  std::optional<std::uint64_t> size_;  // total stream length from its start position, when seekable
  bool eof_ = false;
};

// Collects output in a large block so each value costs a memcpy or to_chars, not a stream call.
class OutputBuffer {
 public:
  explicit OutputBuffer(std::ostream& out);
  OutputBuffer(const OutputBuffer&) = delete;
  OutputBuffer& operator=(const OutputBuffer&) = delete;

  // n writable bytes at the end of the buffer (n must be small, at most kChunk).
  char* append(std::size_t n) {
    if (buf_.size() - used_ < n) flush();
    char* p = buf_.data() + used_;
    used_ += n;
    return p;
  }
  void put(std::string_view s);
  void put(char c) { *append(1) = c; }
  void put_double(double v) {  // shortest representation that reads back to the same bits
    char* p = append(kMaxNumber);
    used_ -= kMaxNumber - static_cast<std::size_t>(std::to_chars(p, p + kMaxNumber, v).ptr - p);
  }
  void put_int(std::int64_t v) {
    char* p = append(kMaxNumber);
    used_ -= kMaxNumber - static_cast<std::size_t>(std::to_chars(p, p + kMaxNumber, v).ptr - p);
  }
  void put_xyz_line(const Vec3& v);                             // "x y z\n"
  void put_corners_line(const Triangle& t, std::int64_t base);  // "a b c\n", indices plus base
  void flush();  // hands the buffer to the stream; the caller checks the stream state

  static constexpr std::size_t kChunk = std::size_t{1} << 20;

 private:
  static constexpr std::size_t kMaxNumber = 32;  // longer than any shortest double or int64
  std::ostream& out_;
  std::vector<char> buf_;
  std::size_t used_ = 0;
};

// Little-endian stores for the binary writer; a no-op swap on little-endian machines.
template <class T>
inline void store_le(char* p, T v) {
  static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big);
  std::memcpy(p, &v, sizeof v);
  if constexpr (std::endian::native == std::endian::big)
    for (std::size_t i = 0; i < sizeof v / 2; ++i) std::swap(p[i], p[sizeof v - 1 - i]);
}

// Blank-separated tokens (space, tab, CR, VT, FF); returns an empty view when none is left.
std::string_view next_token(std::string_view& s);
// Whole-token numbers: a leading '+' is allowed, trailing junk is not.
bool parse_double(std::string_view token, double& value);
bool parse_int(std::string_view token, std::int64_t& value);
// Three coordinates from the front of `rest`; returns the problem, or an empty view when they are fine.
std::string_view parse_xyz(std::string_view& rest, Vec3& v);

// A piece of input for a message, quoted, short and printable even when the file is binary junk.
std::string quote(std::string_view text);

// The WKT on one line, for a comment line; and the CRS from "crs WKT" comment text, if it is one.
std::string one_line(std::string_view text);
bool parse_crs_comment(std::string_view comment, std::string& crs);

}  // namespace tinopt
