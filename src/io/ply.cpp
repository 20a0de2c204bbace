// PLY (Stanford polygon file): ascii, binary_little_endian and binary_big_endian in; ascii or little-endian out.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <optional>

#include "io/tin_formats.h"

#ifndef TINOPT_VERSION
#define TINOPT_VERSION "dev"
#endif

namespace tinopt {

namespace {

enum class Type : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct TypeInfo {
  std::string_view old_name, new_name;
  std::size_t size;
};
// Ceiling: a PLY header of at most 1 MiB (real ones are a few hundred bytes), so a header of a million
// element lines is refused before it costs memory.
constexpr std::uint64_t kMaxHeaderBytes = std::uint64_t{1} << 20;

constexpr TypeInfo kTypes[] = {  // in the order of Type
    {"char", "int8", 1},   {"uchar", "uint8", 1},  {"short", "int16", 2},   {"ushort", "uint16", 2},
    {"int", "int32", 4},   {"uint", "uint32", 4},  {"float", "float32", 4}, {"double", "float64", 8}};

std::size_t size_of(Type t) { return kTypes[static_cast<int>(t)].size; }
bool is_integer(Type t) { return t != Type::Float32 && t != Type::Float64; }

template <class T>
T load(const char* p, bool swap) {
  char b[sizeof(T)];
  std::memcpy(b, p, sizeof b);
  if (swap) std::reverse(b, b + sizeof b);
  T v;
  std::memcpy(&v, b, sizeof v);
  return v;
}

template <class R>
R load_as(const char* p, Type t, bool swap) {
  switch (t) {
    case Type::Int8: return static_cast<R>(load<std::int8_t>(p, swap));
    case Type::UInt8: return static_cast<R>(load<std::uint8_t>(p, swap));
    case Type::Int16: return static_cast<R>(load<std::int16_t>(p, swap));
    case Type::UInt16: return static_cast<R>(load<std::uint16_t>(p, swap));
    case Type::Int32: return static_cast<R>(load<std::int32_t>(p, swap));
    case Type::UInt32: return static_cast<R>(load<std::uint32_t>(p, swap));
    case Type::Float32: return static_cast<R>(load<float>(p, swap));
    case Type::Float64: return static_cast<R>(load<double>(p, swap));
  }
  return R{};
}

// What a property means to us; X, Y, Z double as indices into a coordinate array.
enum class Role : std::uint8_t { X, Y, Z, Corners, Skip };

struct Property {
  std::string name;
  Type type = Type::UInt8;  // the item type for a list
  bool list = false;
  Type count_type = Type::UInt8;
  Role role = Role::Skip;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::uint64_t line = 0;  // header line, for messages
  std::vector<Property> props;
};

enum class Encoding { Ascii, Little, Big };
enum class Kind { Other, Vertex, Face };

struct Header {
  Encoding encoding = Encoding::Ascii;
  std::vector<Element> elements;
  std::string crs;
};

std::uint64_t sat_mul(std::uint64_t a, std::uint64_t b) {  // saturates so a huge count just fails to skip
  std::uint64_t r;
  return __builtin_mul_overflow(a, b, &r) ? UINT64_MAX : r;
}

bool is_blank_line(std::string_view line) { return next_token(line).empty(); }

Type parse_type(const InputBuffer& in, std::string_view token) {
  for (std::size_t i = 0; i < std::size(kTypes); ++i)
    if (token == kTypes[i].old_name || token == kTypes[i].new_name) return static_cast<Type>(i);
  in.fail_line("unknown PLY property type " + quote(token));
}

Header read_header(InputBuffer& in) {
  Header h;
  std::string_view line;
  if (!in.next_line(line) || next_token(line) != "ply" || !is_blank_line(line))
    in.fail("not a PLY file (the first line is not 'ply')");
  bool have_format = false;
  for (;;) {
    if (!in.next_line(line)) in.fail_line("unexpected end of file in the PLY header (no end_header line)");
    if (in.offset() > kMaxHeaderBytes)
      in.fail_line("PLY header longer than " + std::to_string(kMaxHeaderBytes) + " bytes (no end_header line?)");
    std::string_view rest = line;
    const std::string_view key = next_token(rest);
    if (key.empty() || key == "obj_info") continue;
    if (key == "comment") {
      parse_crs_comment(rest, h.crs);
      continue;
    }
    if (key == "end_header") break;
    if (key == "format") {
      const std::string_view encoding = next_token(rest);
      if (encoding == "ascii") h.encoding = Encoding::Ascii;
      else if (encoding == "binary_little_endian") h.encoding = Encoding::Little;
      else if (encoding == "binary_big_endian") h.encoding = Encoding::Big;
      else in.fail_line("unsupported PLY format " + quote(encoding) +
                        " (expected ascii, binary_little_endian or binary_big_endian)");
      if (next_token(rest).empty()) in.fail_line("bad PLY header line " + quote(line) + " (no version)");
      have_format = true;
    } else if (key == "element") {
      Element e;
      e.name = std::string(next_token(rest));
      e.line = in.line();
      const std::string_view count = next_token(rest);
      const auto [ptr, ec] = std::from_chars(count.data(), count.data() + count.size(), e.count);
      if (e.name.empty() || count.empty() || ec != std::errc() || ptr != count.data() + count.size() ||
          !is_blank_line(rest))
        in.fail_line("bad PLY header line " + quote(line));
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) in.fail_line("PLY property before any element");
      Property p;
      const std::string_view type = next_token(rest);
      if (type == "list") {
        p.list = true;
        const std::string_view count_type = next_token(rest);
        p.count_type = parse_type(in, count_type);
        if (!is_integer(p.count_type))  // a float count would be converted to an integer out of its range
          in.fail_line("PLY list count type " + quote(count_type) + " is not an integer type");
        p.type = parse_type(in, next_token(rest));
      } else {
        p.type = parse_type(in, type);
      }
      p.name = std::string(next_token(rest));
      if (p.name.empty()) in.fail_line("bad PLY header line " + quote(line) + " (no property name)");
      h.elements.back().props.push_back(std::move(p));
    } else {
      in.fail_line("bad PLY header line " + quote(line));
    }
  }
  if (!have_format) in.fail_line("the PLY header has no format line");
  return h;
}

// Marks x, y, z and the face corner list; returns the positions of the vertex and face elements.
std::pair<std::size_t, std::size_t> assign_roles(const InputBuffer& in, Header& h) {
  auto find = [&](std::string_view name) {
    return std::find_if(h.elements.begin(), h.elements.end(), [&](const Element& e) { return e.name == name; });
  };
  const auto vertex = find("vertex");
  if (vertex == h.elements.end()) in.fail("the PLY header has no vertex element");
  if (vertex->count > kMaxVertices)
    in.fail_line(vertex->line, "too many vertices (" + std::to_string(vertex->count) + ") for 32-bit indices");
  for (Role role : {Role::X, Role::Y, Role::Z}) {
    const std::string name(1, static_cast<char>('x' + static_cast<int>(role)));
    const auto p = std::find_if(vertex->props.begin(), vertex->props.end(),
                                [&](const Property& q) { return q.name == name; });
    if (p == vertex->props.end() || p->list)
      in.fail_line(vertex->line, "the PLY vertex element has no scalar '" + name + "' property");
    p->role = role;
  }
  const auto face = find("face");
  if (face == h.elements.end()) return {vertex - h.elements.begin(), h.elements.size()};
  if (face->count > kMaxTriangles)
    in.fail_line(face->line, "too many faces (" + std::to_string(face->count) + ")");
  const auto p = std::find_if(face->props.begin(), face->props.end(), [](const Property& q) {
    return q.name == "vertex_indices" || q.name == "vertex_index";
  });
  if (p == face->props.end() || !p->list)
    in.fail_line(face->line, "the PLY face element has no vertex_indices list");
  if (!is_integer(p->count_type) || !is_integer(p->type))
    in.fail_line(face->line, "the PLY face vertex list must have integer count and index types");
  p->role = Role::Corners;
  return {vertex - h.elements.begin(), face - h.elements.begin()};
}

// Smallest possible encoding of one instance (one digit and a separator per ascii value).
std::uint64_t min_instance_bytes(const Element& e, bool ascii) {
  std::uint64_t each = 0;
  for (const Property& p : e.props) {
    const std::uint64_t corners = p.role == Role::Corners ? 3 : 0;
    if (ascii) each += 2 + 2 * corners;
    else each += p.list ? size_of(p.count_type) + corners * size_of(p.type) : size_of(p.type);
  }
  return each;
}

// Room for the instances the rest of the file can hold, so a header claiming billions of vertices in a
// small file ends in "unexpected end of file" rather than a huge allocation; unknown size: grow as data arrives.
std::size_t reserve_hint(const InputBuffer& in, const Element& e, bool ascii) {
  const std::optional<std::uint64_t> left = in.remaining();
  const std::uint64_t fit = left ? *left / std::max<std::uint64_t>(1, min_instance_bytes(e, ascii)) + 1 : 1 << 20;
  return static_cast<std::size_t>(std::min(e.count, fit));
}

std::string corner_count_message(std::uint64_t face, std::int64_t n) {
  return "face " + std::to_string(face) + " has " + std::to_string(n) + " corners; only triangles are supported";
}

std::string index_message(std::uint64_t face, std::int64_t v, std::uint64_t nv) {
  return "face " + std::to_string(face) + " refers to vertex " + std::to_string(v) + " but there are only " +
         std::to_string(nv) + " vertices";
}

std::string nan_message(std::uint64_t vertex) {
  return "vertex " + std::to_string(vertex) + " has a coordinate that is not a finite number";
}

[[noreturn]] void truncated(const InputBuffer& in, std::uint64_t at, const Element& e, std::uint64_t i) {
  in.fail_byte(at, "unexpected end of file in " + e.name + " " + std::to_string(i));
}

// Where the values we keep sit in one binary record. Records have one size (`fixed`) when the only list
// is the corner list, whose count must be 3 anyway.
struct RecordLayout {
  bool fixed = true;
  std::size_t stride = 0;       // bytes per record, when fixed
  std::size_t offset[3] = {};   // x, y, z
  Type type[3] = {};
  const Property* corners = nullptr;
  std::size_t corners_at = 0;   // where the corner list's count sits
};

RecordLayout record_layout(const Element& e) {
  RecordLayout l;
  for (const Property& p : e.props) {
    if (p.role <= Role::Z) {
      l.offset[static_cast<int>(p.role)] = l.stride;
      l.type[static_cast<int>(p.role)] = p.type;
    }
    if (p.role == Role::Corners) {
      l.corners = &p;
      l.corners_at = l.stride;
      l.stride += size_of(p.count_type) + 3 * size_of(p.type);
    } else {
      l.fixed = l.fixed && !p.list;
      l.stride += size_of(p.type);
    }
  }
  return l;
}

// Checks that `v`, corner of face i, names one of the nv vertices.
Index corner_index(const InputBuffer& in, std::uint64_t at, std::uint64_t face, std::int64_t v, std::uint64_t nv) {
  if (v < 0 || static_cast<std::uint64_t>(v) >= nv) in.fail_byte(at, index_message(face, v, nv));
  return static_cast<Index>(v);
}

// Fixed-size records we don't need: skipped in one go.
void skip_fixed_records(InputBuffer& in, const Element& e, std::size_t stride) {
  const std::uint64_t start = in.offset();
  if (!in.skip(sat_mul(e.count, stride))) {
    const std::uint64_t i = (in.offset() - start) / stride;
    truncated(in, start + i * stride, e, i);
  }
}

// The common vertex case: one fixed-size record per vertex.
void read_fixed_vertices(InputBuffer& in, const Element& e, const RecordLayout& l, bool swap, Tin& tin) {
  for (std::uint64_t i = 0; i < e.count; ++i) {
    const std::uint64_t at = in.offset();
    const char* p = in.take(l.stride);
    if (!p) truncated(in, at, e, i);
    const Vec3 v{load_as<double>(p + l.offset[0], l.type[0], swap), load_as<double>(p + l.offset[1], l.type[1], swap),
                 load_as<double>(p + l.offset[2], l.type[2], swap)};
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) in.fail_byte(at, nan_message(i));
    tin.vertices.push_back(v);
  }
}

// The common face case: "3 a b c" plus scalars.
void read_fixed_faces(InputBuffer& in, const Element& e, const RecordLayout& l, bool swap, std::uint64_t nv,
                      Tin& tin) {
  const Property& corners = *l.corners;
  const std::size_t item = size_of(corners.type), first = l.corners_at + size_of(corners.count_type);
  for (std::uint64_t i = 0; i < e.count; ++i) {
    const std::uint64_t at = in.offset();
    const char* p = in.take(l.stride);
    if (!p) truncated(in, at, e, i);
    if (const auto n = load_as<std::int64_t>(p + l.corners_at, corners.count_type, swap); n != 3)
      in.fail_byte(at, corner_count_message(i, n));
    Triangle t;
    for (int k = 0; k < 3; ++k)
      t[k] = corner_index(in, at, i, load_as<std::int64_t>(p + first + k * item, corners.type, swap), nv);
    tin.triangles.push_back(t);
  }
}

// Any other element: property by property, lists of any length (skipped unless they are the corners).
void read_variable_records(InputBuffer& in, const Element& e, Kind kind, bool swap, std::uint64_t nv, Tin& tin) {
  for (std::uint64_t i = 0; i < e.count; ++i) {
    const std::uint64_t at = in.offset();
    double xyz[3] = {};
    Triangle t{};
    for (const Property& p : e.props) {
      const char* q = in.take(size_of(p.list ? p.count_type : p.type));
      if (!q) truncated(in, at, e, i);
      if (!p.list) {
        if (p.role <= Role::Z) xyz[static_cast<int>(p.role)] = load_as<double>(q, p.type, swap);
        continue;
      }
      const auto n = load_as<std::int64_t>(q, p.count_type, swap);
      const std::size_t item = size_of(p.type);
      if (p.role == Role::Corners) {
        if (n != 3) in.fail_byte(at, corner_count_message(i, n));
        const char* r = in.take(3 * item);
        if (!r) truncated(in, at, e, i);
        for (int k = 0; k < 3; ++k) t[k] = corner_index(in, at, i, load_as<std::int64_t>(r + k * item, p.type, swap), nv);
      } else if (n < 0) {
        in.fail_byte(at, "negative list length in " + e.name + " " + std::to_string(i));
      } else if (!in.skip(sat_mul(static_cast<std::uint64_t>(n), item))) {
        truncated(in, at, e, i);
      }
    }
    if (kind == Kind::Vertex) {
      if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
        in.fail_byte(at, nan_message(i));
      tin.vertices.push_back({xyz[0], xyz[1], xyz[2]});
    } else if (kind == Kind::Face) {
      tin.triangles.push_back(t);
    }
  }
}

void read_binary_element(InputBuffer& in, const Element& e, Kind kind, bool swap, std::uint64_t nv, Tin& tin) {
  const RecordLayout layout = record_layout(e);
  if (kind == Kind::Vertex) tin.vertices.reserve(reserve_hint(in, e, false));
  if (kind == Kind::Face) tin.triangles.reserve(reserve_hint(in, e, false));
  if (!layout.fixed) return read_variable_records(in, e, kind, swap, nv, tin);
  switch (kind) {
    case Kind::Other: return skip_fixed_records(in, e, layout.stride);
    case Kind::Vertex: return read_fixed_vertices(in, e, layout, swap, tin);
    case Kind::Face: return read_fixed_faces(in, e, layout, swap, nv, tin);
  }
}

void read_ascii_element(InputBuffer& in, const Element& e, Kind kind, std::uint64_t nv, Tin& tin) {
  if (e.props.empty()) return;  // nothing to read: such instances have no values, so no lines
  if (kind == Kind::Vertex) tin.vertices.reserve(reserve_hint(in, e, true));
  if (kind == Kind::Face) tin.triangles.reserve(reserve_hint(in, e, true));
  for (std::uint64_t i = 0; i < e.count; ++i) {
    auto where = [&] { return " in " + e.name + " " + std::to_string(i); };
    std::string_view rest;
    do {
      if (!in.next_line(rest)) in.fail_line("unexpected end of file" + where());
    } while (is_blank_line(rest));
    auto token = [&] {
      const std::string_view t = next_token(rest);
      if (t.empty()) in.fail_line("too few values" + where());
      return t;
    };
    auto integer = [&] {
      const std::string_view t = token();
      std::int64_t v;
      double d;
      if (parse_int(t, v)) return v;
      if (parse_double(t, d) && d == std::floor(d) && std::abs(d) < 9e15) return static_cast<std::int64_t>(d);
      in.fail_line("expected an integer, found " + quote(t) + where());
    };
    double xyz[3] = {};
    Triangle t{};
    for (const Property& p : e.props) {
      if (!p.list) {
        const std::string_view value = token();
        if (p.role <= Role::Z && !parse_double(value, xyz[static_cast<int>(p.role)]))
          in.fail_line("bad number " + quote(value) + where());
        continue;
      }
      const std::int64_t n = integer();
      if (p.role == Role::Corners) {
        if (n != 3) in.fail_line(corner_count_message(i, n));
        for (int k = 0; k < 3; ++k) {
          const std::int64_t v = integer();
          if (v < 0 || static_cast<std::uint64_t>(v) >= nv) in.fail_line(index_message(i, v, nv));
          t[k] = static_cast<Index>(v);
        }
      } else {
        if (n < 0) in.fail_line("negative list length" + where());
        for (std::int64_t k = 0; k < n; ++k) token();
      }
    }
    if (kind == Kind::Vertex) {
      if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2])) in.fail_line(nan_message(i));
      tin.vertices.push_back({xyz[0], xyz[1], xyz[2]});
    } else if (kind == Kind::Face) {
      tin.triangles.push_back(t);
    }
  }
}

}  // namespace

void read_ply(InputBuffer& in, Tin& tin) {
  Header h = read_header(in);
  const auto [vertex, face] = assign_roles(in, h);
  tin.crs = h.crs;
  const bool swap = (h.encoding == Encoding::Big) != (std::endian::native == std::endian::big);
  const std::uint64_t nv = h.elements[vertex].count;
  for (std::size_t k = 0; k < h.elements.size(); ++k) {
    const Kind kind = k == vertex ? Kind::Vertex : k == face ? Kind::Face : Kind::Other;
    if (h.encoding == Encoding::Ascii) read_ascii_element(in, h.elements[k], kind, nv, tin);
    else read_binary_element(in, h.elements[k], kind, swap, nv, tin);
  }
}

void write_ply(const Tin& tin, OutputBuffer& out, bool ascii) {
  out.put("ply\nformat ");
  out.put(ascii ? "ascii" : "binary_little_endian");
  out.put(" 1.0\ncomment written by tinopt " TINOPT_VERSION "\n");
  if (const std::string crs = one_line(tin.crs); !crs.empty()) {
    out.put("comment crs ");
    out.put(crs);
    out.put('\n');
  }
  out.put("element vertex ");
  out.put_int(static_cast<std::int64_t>(tin.vertices.size()));
  out.put("\nproperty double x\nproperty double y\nproperty double z\nelement face ");
  out.put_int(static_cast<std::int64_t>(tin.triangles.size()));
  out.put("\nproperty list uchar int vertex_indices\nend_header\n");

  if (ascii) {
    for (const Vec3& v : tin.vertices) out.put_xyz_line(v);
    for (const Triangle& t : tin.triangles) {
      out.put("3 ");
      out.put_corners_line(t, 0);
    }
    return;
  }
  for (const Vec3& v : tin.vertices) {
    char* p = out.append(3 * sizeof(double));
    store_le(p, v.x);
    store_le(p + 8, v.y);
    store_le(p + 16, v.z);
  }
  for (const Triangle& t : tin.triangles) {
    char* p = out.append(1 + 3 * sizeof(std::int32_t));
    p[0] = 3;
    store_le<std::int32_t>(p + 1, t[0]);
    store_le<std::int32_t>(p + 5, t[1]);
    store_le<std::int32_t>(p + 9, t[2]);
  }
}

}  // namespace tinopt
