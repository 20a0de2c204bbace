// What a TIN must follow besides its points: breaklines and boundary rings (value types; read by
// io/constraint_reader.h, honoured by triangulate/constrained.cpp).
#pragma once
#include <string>
#include <vector>

#include "core/tin.h"
#include "core/vec3.h"

namespace tinopt {

// A polyline the TIN must follow: each segment becomes a chain of TIN edges (a constrained edge).
struct ConstraintLine {
  std::vector<Vec3> points;  // in the frame of the points; at least 2
  bool has_z = true;         // false: the heights are taken from the TIN of the points (draped)
  std::string where;         // "roads.gpkg: layer kerbs, feature 12", for messages
};

// What the TIN must follow besides its points. Rings are closed implicitly (last point != first); the
// TIN is clipped to the inside of the rings by the even-odd rule, so a ring inside another is a hole.
struct Constraints {
  std::vector<ConstraintLine> breaklines;
  std::vector<ConstraintLine> boundary;  // rings
  bool draped = false;  // the 2D lines' z hold their heights on the TIN of every point already (tiled runs
                        // drape in the plan); false: draped when triangulated
  bool empty() const { return breaklines.empty() && boundary.empty(); }
};

// The lines a TIN was built with, by its vertex indices, for the writers that keep them (LandXML <SourceData>).
struct SourceLines {
  std::vector<std::vector<Index>> breaklines;  // chains of vertices along TIN edges
  bool boundary = false;                       // write the TIN's boundary loops (outer rings and voids)
  bool empty() const { return breaklines.empty() && !boundary; }
};

}  // namespace tinopt
