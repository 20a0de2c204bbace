#include "stats_json.h"

namespace tinopt {

nlohmann::json to_json(const TinStats& s) {
  return {
      {"vertices", s.vertices},
      {"faces", s.faces},
      {"interior_edges", s.interior_edges},
      {"boundary_edges", s.boundary_edges},
      {"bbox", {{"xmin", s.min.x}, {"ymin", s.min.y}, {"xmax", s.max.x}, {"ymax", s.max.y}}},
      {"xy_area", s.xy_area},
      {"surface_area", s.surface_area},
      {"zmin", s.min.z},
      {"zmax", s.max.z},
  };
}

nlohmann::json to_json(const Validation& v) {
  return {
      {"ok", v.ok},
      {"problem_count", v.problem_count},
      {"problems", v.problems},
      {"boundary_loops", v.boundary_loops},
      {"components", v.components},
      {"unused_vertices", v.unused_vertices},
      {"euler", v.euler},
  };
}

}  // namespace tinopt
