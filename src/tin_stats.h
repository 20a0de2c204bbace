// Summary measures of a TIN (what `tinopt stats` prints).
#pragma once
#include <cstddef>

#include "tin.h"

namespace tinopt {

struct TinStats {
  std::size_t vertices = 0, faces = 0;
  std::size_t interior_edges = 0, boundary_edges = 0;
  Vec3 min{}, max{};         // bounding box (z: min/max height)
  double xy_area = 0;        // plan area of the triangles
  double surface_area = 0;   // 3D area of the triangles
};

TinStats compute_stats(const Tin& tin);

}  // namespace tinopt
