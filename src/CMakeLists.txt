# The tinopt library. CGAL is confined to delaunay.cpp and predicates.cpp (its headers are slow to compile);
# GDAL/OGR only in the readers and writers at the edges.
add_library(tinopt_lib
  atomic_file.cpp
  contour.cpp
  contour_simplify.cpp
  base64.cpp
  contour_frame.cpp
  contour_interval.cpp
  output_dir.cpp
  report_html.cpp
  run_pipeline.cpp
  tin_diff.cpp
  delaunay.cpp
  anneal.cpp
  crs.cpp
  duplicates.cpp
  energy.cpp
  frame.cpp
  gdal_util.cpp
  geodesic.cpp
  geotiff_writer.cpp
  greedy.cpp
  landxml.cpp
  las_crs.cpp
  las_reader.cpp
  metric_frame.cpp
  obj.cpp
  ogr_points.cpp
  optimize.cpp
  off.cpp
  ply.cpp
  predicates.cpp
  point_reader.cpp
  progress.cpp
  rasterize.cpp
  raster_points.cpp
  regions.cpp
  render.cpp
  render_cairo.cpp
  render_chart.cpp
  render_difference.cpp
  render_map.cpp
  reorder.cpp
  text_reader.cpp
  tin.cpp
  tin_io.cpp
  tin_sample.cpp
  stats_json.cpp
  swap.cpp
  tin_stats.cpp
  vector_writer.cpp
  ogr_dataset.cpp
  validate.cpp
)
set_target_properties(tinopt_lib PROPERTIES OUTPUT_NAME tinopt)
target_include_directories(tinopt_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tinopt_lib
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL GDAL::GDAL ${GeographicLib_LIBRARIES} Threads::Threads)
target_include_directories(tinopt_lib PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(tinopt_lib PRIVATE PkgConfig::CAIRO)  # the renderer (render_*.cpp)
target_compile_definitions(tinopt_lib PRIVATE TINOPT_VERSION="${PROJECT_VERSION}")
