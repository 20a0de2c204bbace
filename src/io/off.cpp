// OFF (Geomview Object File Format), ASCII: header, counts, one vertex per line, faces "3 a b c" (0-based).
#include "io/tin_formats.h"

namespace tinopt {

namespace {

bool has_data(std::string_view s) { return !next_token(s).empty(); }

// The next line holding data, with any '#' comment cut off; a "# crs WKT" comment line sets crs.
bool next_data_line(InputBuffer& in, std::string_view& line, std::string& crs) {
  while (in.next_line(line)) {
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
      if (!has_data(line.substr(0, hash))) parse_crs_comment(line.substr(hash + 1), crs);
      line = line.substr(0, hash);
    }
    if (has_data(line)) return true;
  }
  return false;
}

std::uint64_t read_count(const InputBuffer& in, std::string_view token, const char* what, std::uint64_t max) {
  std::int64_t n;
  if (!parse_int(token, n) || n < 0)
    in.fail_line("bad OFF counts line: expected 'vertices faces edges', found " + quote(token));
  if (static_cast<std::uint64_t>(n) > max)
    in.fail_line("too many " + std::string(what) + " (" + std::string(token) + ")");
  return static_cast<std::uint64_t>(n);
}

}  // namespace

void read_off(InputBuffer& in, Tin& tin) {
  std::string_view line;
  if (!next_data_line(in, line, tin.crs)) in.fail("empty file (expected an OFF header)");
  std::string_view rest = line;
  const std::string_view key = next_token(rest);
  std::int64_t number;
  if (key.size() >= 3 && key.substr(key.size() - 3) == "OFF") {
    // Prefixes ST (texture), C (colour) and N (normal) only add values after x y z on each vertex line.
    const std::string_view prefix = key.substr(0, key.size() - 3);
    if (prefix.find_first_of("4n") != std::string_view::npos)
      in.fail_line("unsupported OFF variant " + quote(key) + " (only 3D vertices are supported)");
    if (prefix.find_first_not_of("STCN") != std::string_view::npos)
      in.fail_line("not an OFF file: bad header " + quote(key));
    std::string_view after = rest;
    if (next_token(after) == "BINARY") in.fail_line("binary OFF is not supported");
    if (!has_data(rest)) {  // the counts usually have a line of their own
      if (!next_data_line(in, line, tin.crs)) in.fail_line("unexpected end of file: expected the OFF counts line");
      rest = line;
    }
  } else if (parse_int(key, number)) {
    rest = line;  // the header keyword is optional
  } else {
    in.fail_line("not an OFF file: expected an 'OFF' header, found " + quote(key));
  }
  const std::uint64_t nv = read_count(in, next_token(rest), "vertices", kMaxVertices);
  const std::uint64_t nf = read_count(in, next_token(rest), "faces", kMaxTriangles);
  // A vertex line takes at least "0 0 0\n" and a face "3 0 1 2\n": reserve no more than the file can hold.
  const auto left = in.remaining();
  tin.vertices.reserve(std::min<std::uint64_t>(nv, left ? *left / 6 + 1 : 1 << 20));
  tin.triangles.reserve(std::min<std::uint64_t>(nf, left ? *left / 8 + 1 : 1 << 20));

  for (std::uint64_t i = 0; i < nv; ++i) {
    if (!next_data_line(in, line, tin.crs)) in.fail_line("unexpected end of file in vertex " + std::to_string(i));
    Vec3 v;
    if (const std::string_view problem = parse_xyz(line, v); !problem.empty())
      in.fail_line("bad vertex " + std::to_string(i) + ": " + std::string(problem));
    tin.vertices.push_back(v);
  }
  for (std::uint64_t i = 0; i < nf; ++i) {
    if (!next_data_line(in, line, tin.crs)) in.fail_line("unexpected end of file in face " + std::to_string(i));
    auto face = [i] { return "face " + std::to_string(i); };
    std::int64_t n;
    if (!parse_int(next_token(line), n)) in.fail_line("bad " + face() + ": expected its corner count");
    if (n != 3) in.fail_line(face() + " has " + std::to_string(n) + " corners; only triangles are supported");
    Triangle t{};
    for (Index& corner : t) {  // face colours may follow; they are ignored
      std::int64_t v;
      const std::string_view token = next_token(line);
      if (!parse_int(token, v)) in.fail_line("bad " + face() + ": bad vertex index " + quote(token));
      if (v < 0 || static_cast<std::uint64_t>(v) >= nv)
        in.fail_line(face() + " refers to vertex " + std::to_string(v) + " but there are only " +
                     std::to_string(nv) + " vertices");
      corner = static_cast<Index>(v);
    }
    tin.triangles.push_back(t);
  }
}

void write_off(const Tin& tin, OutputBuffer& out) {
  out.put("OFF\n");
  if (const std::string crs = one_line(tin.crs); !crs.empty()) {
    out.put("# crs ");
    out.put(crs);
    out.put('\n');
  }
  out.put_int(static_cast<std::int64_t>(tin.vertices.size()));
  out.put(' ');
  out.put_int(static_cast<std::int64_t>(tin.triangles.size()));
  out.put(" 0\n");
  for (const Vec3& v : tin.vertices) out.put_xyz_line(v);
  for (const Triangle& t : tin.triangles) {
    out.put("3 ");
    out.put_corners_line(t, 0);
  }
}

}  // namespace tinopt
