# The tinopt library. CGAL is confined to delaunay.cpp and predicates.cpp (its headers are slow to compile);
# GDAL/OGR only in the readers and writers at the edges.
add_library(tinopt_lib
  atomic_file.cpp
  base64.cpp
  contour_interval.cpp
  report_html.cpp
  tin_diff.cpp
  delaunay.cpp
  anneal.cpp
  duplicates.cpp
  energy.cpp
  greedy.cpp
  obj.cpp
  optimize.cpp
  off.cpp
  ply.cpp
  predicates.cpp
  point_reader.cpp
  progress.cpp
  regions.cpp
  reorder.cpp
  text_reader.cpp
  tin.cpp
  tin_io.cpp
  tin_sample.cpp
  stats_json.cpp
  swap.cpp
  tin_stats.cpp
  validate.cpp
)
set_target_properties(tinopt_lib PROPERTIES OUTPUT_NAME tinopt)
target_include_directories(tinopt_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tinopt_lib
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL GDAL::GDAL ${GeographicLib_LIBRARIES} Threads::Threads)
target_include_directories(tinopt_lib PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_compile_definitions(tinopt_lib PRIVATE TINOPT_VERSION="${PROJECT_VERSION}")
