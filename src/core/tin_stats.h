// Summary measures of a TIN (what `tinopt stats` prints).
#pragma once
#include <cstddef>
#include <vector>

#include "core/tin.h"

namespace tinopt {

struct TinStats {
  std::size_t vertices = 0, faces = 0;
  std::size_t interior_edges = 0, boundary_edges = 0;
  Vec3 min{}, max{};         // bounding box (z: min/max height)
  double xy_area = 0;        // plan area of the triangles
  double surface_area = 0;   // 3D area of the triangles
};

TinStats compute_stats(const Tin& tin);

// Dihedral angles of the interior edges (degrees), the paper's suggested guide for choosing gamma.
struct DihedralHistogram {
  std::vector<double> edges_deg;    // bin boundaries, ascending: bin k is [edges_deg[k], edges_deg[k+1])
  std::vector<std::size_t> counts;  // one per bin (the last bin includes 180)
  std::size_t interior_edges = 0;
  std::size_t flat = 0;             // exactly coplanar neighbours (angle 0 after snapping)
  double max_deg = 0;
};
DihedralHistogram dihedral_histogram(const Tin& tin);
// The histogram's bins with nothing counted, one interior edge of `deg` degrees counted, and another
// histogram's counts added (for energy_table, which sees every interior edge's angle anyway).
DihedralHistogram empty_dihedral_histogram();
void count_dihedral(DihedralHistogram& h, double deg);
void add_dihedrals(DihedralHistogram& into, const DihedralHistogram& from);

}  // namespace tinopt
