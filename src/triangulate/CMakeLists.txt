# The 2D Delaunay triangulation (CGAL).
tinopt_layer(triangulate
  FILES constrained.cpp delaunay.cpp trim.cpp
  PUBLIC tinopt_core
  PRIVATE CGAL::CGAL)
