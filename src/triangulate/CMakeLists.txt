# The 2D Delaunay triangulation (CGAL).
tinopt_layer(triangulate
  FILES constrained.cpp delaunay.cpp line_arrangement.cpp trim.cpp
  PUBLIC tinopt_core
  PRIVATE CGAL::CGAL)
