// The outline of the valid nodes of a regular grid (a raster's valid pixel centres): the rings a TIN of the
// grid is clipped to, so that its border and its holes follow the grid whatever the grid's CRS.
//
// The region is made of the grid's own triangles: a cell (four neighbouring nodes) with four valid corners
// gives two triangles, one with three gives the triangle of those three; a cell with fewer gives nothing.
// Where two parts of the region would touch at a single node (a one-pixel diagonal staircase), the
// triangles of all but the largest fan around it are dropped, so the region is a manifold and its
// boundary is made of simple rings that neither cross nor touch. Valid nodes left in no triangle (single
// pixels, one-pixel lines) are `isolated`: they cannot be part of a TIN clipped to the outline.
#pragma once
#include <cstddef>
#include <vector>

namespace tinopt {

struct GridOutline {
  // Each ring lists every boundary node (row * width + col) in order, closed implicitly: consecutive nodes
  // are neighbours in the grid (across a side or a cell diagonal). The outer rings and the holes run in
  // opposite directions; the TIN is clipped to them by the even-odd rule.
  std::vector<std::vector<std::size_t>> rings;
  std::vector<std::size_t> isolated;  // valid nodes in no triangle, ascending
  std::size_t triangles = 0;          // triangles of the region
  std::size_t pinch_triangles = 0;    // of the cells' triangles, dropped where parts touched at one node
};

// `valid` has width * height entries, row by row (non-zero: valid). Deterministic: the rings start at
// their lowest node, in ascending order of it.
GridOutline grid_outline(const std::vector<char>& valid, std::size_t width, std::size_t height);

}  // namespace tinopt
