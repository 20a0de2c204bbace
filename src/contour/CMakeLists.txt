# Height curves: marching triangles, levels, simplification (CGAL only in contour_simplify.cpp).
tinopt_layer(contour
  FILES contour.cpp contour_interval.cpp contour_pieces.cpp contour_simplify.cpp
  PUBLIC tinopt_core
  PRIVATE CGAL::CGAL)
