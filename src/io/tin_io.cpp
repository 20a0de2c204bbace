#include "io/tin_io.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <new>
#include <ostream>
#include <stdexcept>

#include "io/atomic_file.h"
#include "core/error.h"
#include "io/path_util.h"
#include "io/landxml.h"
#include "io/tin_formats.h"
#include "io/vector_writer.h"

namespace tinopt {

namespace {

constexpr std::size_t kBlock = std::size_t{1} << 20;
// Ceiling: a line of a text TIN (or of a PLY header) at most 64 MiB; a longer "line" means a binary or broken file.
constexpr std::size_t kMaxLine = std::size_t{64} << 20;

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

// Refuses a TIN whose triangles point outside its vertices, so no writer produces a corrupt file.
void validate_for_writing(const Tin& tin, const std::string& name) {
  if (tin.vertices.size() > kMaxVertices) throw Error(name + ": too many vertices for 32-bit indices");
  const auto nv = static_cast<Index>(tin.vertices.size());
  for (std::size_t t = 0; t < tin.triangles.size(); ++t)
    for (Index v : tin.triangles[t])
      if (v < 0 || v >= nv)
        throw Error(name + ": cannot write triangle " + std::to_string(t) + ": it refers to vertex " +
                    std::to_string(v) + " of " + std::to_string(nv));
}

void write_stream(const Tin& tin, std::ostream& out, TinFormat format, const TinWriteOptions& options,
                  const std::string& name) {
  validate_for_writing(tin, name);
  OutputBuffer buffer(out);
  switch (format) {
    case TinFormat::Ply: write_ply(tin, buffer, options.ascii); break;
    case TinFormat::Obj: write_obj(tin, buffer); break;
    case TinFormat::Off: write_off(tin, buffer); break;
    case TinFormat::LandXml: {
      std::string surface = options.name;
      if (surface.empty()) surface = name == "TIN output" ? "TIN" : std::filesystem::path(name).stem().string();
      write_landxml(tin, buffer, surface, options.source);
      break;
    }
    case TinFormat::OgrPolygons: throw Error(name + ": polygon layers are written to a path by GDAL, not to a stream");
  }
  buffer.flush();
  out.flush();
}

std::string write_only() { return "write-only format, use " + tin_extensions(true, "/", "/"); }

}  // namespace

// ---- InputBuffer ----

InputBuffer::InputBuffer(std::istream& in, std::string name) : in_(in), name_(std::move(name)) {
  const std::istream::pos_type start = in_.tellg();
  if (start != std::istream::pos_type(-1)) {
    in_.seekg(0, std::ios::end);
    const std::istream::pos_type stop = in_.tellg();
    in_.seekg(start);
    if (in_ && stop != std::istream::pos_type(-1) && stop >= start)
      size_ = static_cast<std::uint64_t>(stop - start);
    else
      in_.clear();
  }
  buf_.resize(size_ ? std::min<std::uint64_t>(*size_ + 1, kBlock) : kBlock);  // small files, small buffer
}

std::optional<std::uint64_t> InputBuffer::remaining() const {
  if (!size_) return std::nullopt;
  return *size_ > offset() ? *size_ - offset() : 0;
}

bool InputBuffer::fill(std::size_t want) {
  if (pos_ > 0) {  // keep the unread tail at the front so a record never straddles the buffer end
    std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
    base_ += pos_;
    end_ -= pos_;
    pos_ = 0;
  }
  if (buf_.size() < want) buf_.resize(std::max(want, 2 * buf_.size()));
  while (end_ < want && !eof_) {
    in_.read(buf_.data() + end_, static_cast<std::streamsize>(buf_.size() - end_));
    const auto got = static_cast<std::size_t>(in_.gcount());
    end_ += got;
    if (in_.bad()) fail("read error");
    if (!in_ || got == 0) eof_ = true;
  }
  return end_ >= want;
}

bool InputBuffer::next_line(std::string_view& line) {
  std::size_t scanned = 0;  // bytes after pos_ already known to hold no newline
  for (;;) {
    const char* begin = buf_.data() + pos_;
    const std::size_t avail = end_ - pos_;
    if (const void* nl = std::memchr(begin + scanned, '\n', avail - scanned)) {
      std::size_t len = static_cast<const char*>(nl) - begin;
      pos_ += len + 1;
      if (len > 0 && begin[len - 1] == '\r') --len;
      line = std::string_view(begin, len);
      ++line_;
      return true;
    }
    if (eof_) {
      if (avail == 0) return false;
      std::size_t len = avail;
      pos_ = end_;
      if (begin[len - 1] == '\r') --len;
      line = std::string_view(begin, len);
      ++line_;
      return true;
    }
    if (avail >= kMaxLine) fail_line(line_ + 1, "line longer than " + std::to_string(kMaxLine) + " bytes (not a text file?)");
    scanned = avail;
    fill(avail + 1);
  }
}

bool InputBuffer::skip(std::uint64_t n) {
  while (n > 0) {
    if (pos_ == end_ && !fill(1)) return false;
    const std::size_t k = static_cast<std::size_t>(std::min<std::uint64_t>(n, end_ - pos_));
    pos_ += k;
    n -= k;
  }
  return true;
}

void InputBuffer::fail_line(std::uint64_t line, const std::string& what) const {
  throw Error(name_ + ":" + std::to_string(line) + ": " + what);
}
void InputBuffer::fail_byte(std::uint64_t at, const std::string& what) const {
  throw Error(name_ + ": byte " + std::to_string(at) + ": " + what);
}
void InputBuffer::fail(const std::string& what) const { throw Error(name_ + ": " + what); }

// ---- OutputBuffer ----

OutputBuffer::OutputBuffer(std::ostream& out) : out_(out), buf_(kChunk) {}

void OutputBuffer::put(std::string_view s) {
  if (s.size() > kChunk / 2) {  // rare (a huge CRS): bypass the buffer
    flush();
    out_.write(s.data(), static_cast<std::streamsize>(s.size()));
    return;
  }
  std::memcpy(append(s.size()), s.data(), s.size());
}

void OutputBuffer::put_xyz_line(const Vec3& v) {
  put_double(v.x);
  put(' ');
  put_double(v.y);
  put(' ');
  put_double(v.z);
  put('\n');
}

void OutputBuffer::put_corners_line(const Triangle& t, std::int64_t base) {
  put_int(t[0] + base);
  put(' ');
  put_int(t[1] + base);
  put(' ');
  put_int(t[2] + base);
  put('\n');
}

void OutputBuffer::flush() {
  if (used_ > 0) out_.write(buf_.data(), static_cast<std::streamsize>(used_));
  used_ = 0;
}

// ---- token helpers ----

std::string_view next_token(std::string_view& s) {
  std::size_t i = 0;
  while (i < s.size() && is_blank(s[i])) ++i;
  std::size_t j = i;
  while (j < s.size() && !is_blank(s[j])) ++j;
  const std::string_view token = s.substr(i, j - i);
  s.remove_prefix(j);
  return token;
}

bool parse_double(std::string_view token, double& value) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && ptr == token.data() + token.size() && !token.empty();
}

bool parse_int(std::string_view token, std::int64_t& value) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && ptr == token.data() + token.size() && !token.empty();
}

std::string_view parse_xyz(std::string_view& rest, Vec3& v) {
  double* out[3] = {&v.x, &v.y, &v.z};
  for (double* c : out) {
    const std::string_view token = next_token(rest);
    if (!parse_double(token, *c)) return token.empty() ? "expected three coordinates" : "bad coordinate";
    if (!std::isfinite(*c)) return "coordinate is not a finite number";
  }
  return {};
}

std::string quote(std::string_view s) {
  std::string q = "'";
  for (char c : s.substr(0, 60)) q += (c >= 32 && c < 127) ? c : '?';
  return q + (s.size() > 60 ? "...'" : "'");
}

std::string one_line(std::string_view text) {
  std::string s(trim(text));
  std::replace_if(s.begin(), s.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  return s;
}

bool parse_crs_comment(std::string_view comment, std::string& crs) {
  std::string_view rest = comment;
  if (next_token(rest) != "crs") return false;
  crs = std::string(trim(rest));
  return true;
}

// ---- public interface ----

std::string tin_extensions(bool readable, std::string_view sep, std::string_view last) {
  std::vector<std::string> v;
  for (const TinFileFormat& f : kTinFormats.rows)
    if (f.readable == readable) v.emplace_back(f.extension);
  return join(v, sep, last);
}

const TinFileFormat& tin_file_format(const std::string& path) {
  const std::string ext = lower_extension(path);
  for (const TinFileFormat& f : kTinFormats.rows)
    if (ext == f.extension) return f;
  throw Error(path + ": unknown TIN format '" + ext + "' (use " + tin_extensions(true) + "; " +
              tin_extensions(false) + " for polygons, output only)");
}

TinFormat tin_format_from_path(const std::string& path) { return tin_file_format(path).format; }

void write_tin(const Tin& tin, std::ostream& out, TinFormat format, const TinWriteOptions& options) {
  write_stream(tin, out, format, options, "TIN output");
  out.flush();  // a full disk shows on the last buffer, not before
  if (!out) throw Error("TIN output: write failed");
}

void write_tin(const Tin& tin, const std::string& path, const TinWriteOptions& options) {
  const TinFormat format = tin_format_from_path(path);
  if (format == TinFormat::OgrPolygons) {
    validate_for_writing(tin, path);
    // One POLYGON Z per triangle through OGR, with slope and aspect (vector_writer.cpp).
    write_tin_polygons(tin, path, {.driver = "", .crs = tin.crs, .overwrite = options.overwrite});
    return;
  }
  AtomicFile file(path, options.overwrite);
  std::ofstream out(file.temp_path(), std::ios::binary | std::ios::trunc);
  if (!out) throw Error(path + ": cannot create " + file.temp_path() + ": " + std::strerror(errno));
  write_stream(tin, out, format, options, path);
  out.close();
  // A full disk shows up here, on the last write or the close; the temporary is then removed.
  if (!out) throw Error(path + ": write failed (disk full?): " + std::strerror(errno));
  file.commit();
}

Tin read_tin(std::istream& in, TinFormat format, const std::string& name) {
  Tin tin;
  try {
    InputBuffer buffer(in, name);
    switch (format) {
      case TinFormat::Ply: read_ply(buffer, tin); break;
      case TinFormat::Obj: read_obj(buffer, tin); break;
      case TinFormat::Off: read_off(buffer, tin); break;
      case TinFormat::LandXml: read_landxml(buffer, tin); break;
      case TinFormat::OgrPolygons: buffer.fail(write_only());
    }
  } catch (const std::bad_alloc&) {
    throw Error(name + ": out of memory while reading");
  } catch (const std::length_error&) {
    throw Error(name + ": out of memory while reading");
  }
  build_neighbours(tin, name);
  return tin;
}

Tin read_tin(const std::string& path) {
  const TinFormat format = tin_format_from_path(path);
  if (format == TinFormat::OgrPolygons) throw Error(path + ": " + write_only());
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open: " + std::strerror(errno));
  return read_tin(in, format, path);
}

}  // namespace tinopt
