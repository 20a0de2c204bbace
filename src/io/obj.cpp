// Wavefront OBJ: 'v x y z' and 'f a b c' (1-based); everything else (vn, vt, groups, materials) is ignored.
#include "io/tin_formats.h"

#ifndef TINOPT_VERSION
#define TINOPT_VERSION "dev"
#endif

namespace tinopt {

void read_obj(InputBuffer& in, Tin& tin) {
  std::string_view line;
  std::int64_t max_index = -1;  // largest 0-based corner seen; forward references are checked at the end
  std::uint64_t max_line = 0;
  while (in.next_line(line)) {
    std::string_view rest = line;
    std::string_view key = next_token(rest);
    if (key.empty()) continue;
    if (key[0] == '#') {
      parse_crs_comment(line.substr(line.find('#') + 1), tin.crs);
      continue;
    }
    rest = rest.substr(0, rest.find('#'));
    if (key == "v") {
      if (tin.vertices.size() >= kMaxVertices) in.fail_line("too many vertices for 32-bit indices");
      Vec3 v;
      if (const std::string_view problem = parse_xyz(rest, v); !problem.empty())
        in.fail_line("bad vertex: " + std::string(problem));
      tin.vertices.push_back(v);  // a 4th value (w) or colours may follow; they are ignored
    } else if (key == "f") {
      Triangle t{};
      int corners = 0;
      for (std::string_view corner; !(corner = next_token(rest)).empty(); ++corners) {
        if (corners >= 3) continue;  // only counted, for the message below
        std::int64_t v;
        if (!parse_int(corner.substr(0, corner.find('/')), v) || v == 0)
          in.fail_line("bad face corner '" + std::string(corner) + "' (expected a vertex number from 1)");
        const auto nv = static_cast<std::int64_t>(tin.vertices.size());
        v = v < 0 ? nv + v : v - 1;  // negative numbers count back from the latest vertex
        if (v < 0)
          in.fail_line("face corner " + std::string(corner) + " refers before the first vertex");
        if (v >= static_cast<std::int64_t>(kMaxVertices))
          in.fail_line("face corner " + std::string(corner) + " is too large");
        if (v > max_index) {
          max_index = v;
          max_line = in.line();
        }
        t[corners] = static_cast<Index>(v);
      }
      if (corners != 3)
        in.fail_line("face has " + std::to_string(corners) + " corners; only triangles are supported");
      if (tin.triangles.size() >= kMaxTriangles) in.fail_line("too many faces");
      tin.triangles.push_back(t);
    }
  }
  if (max_index >= static_cast<std::int64_t>(tin.vertices.size()))
    in.fail_line(max_line, "face refers to vertex " + std::to_string(max_index + 1) + " but there are only " +
                               std::to_string(tin.vertices.size()) + " vertices");
}

void write_obj(const Tin& tin, OutputBuffer& out) {
  out.put("# written by tinopt " TINOPT_VERSION "\n");
  if (const std::string crs = one_line(tin.crs); !crs.empty()) {
    out.put("# crs ");
    out.put(crs);
    out.put('\n');
  }
  for (const Vec3& v : tin.vertices) {
    out.put("v ");
    out.put_xyz_line(v);
  }
  for (const Triangle& t : tin.triangles) {
    out.put("f ");
    out.put_corners_line(t, 1);
  }
}

}  // namespace tinopt
