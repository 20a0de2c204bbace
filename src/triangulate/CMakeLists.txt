# The 2D Delaunay triangulation (CGAL).
tinopt_layer(triangulate
  FILES delaunay.cpp
  PUBLIC tinopt_core
  PRIVATE CGAL::CGAL)
