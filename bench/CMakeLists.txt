# Benchmarks: built with the project, run by hand (scripts/bench.sh), never by ctest.
add_executable(tinopt_bench
  bench_contour.cpp
  bench_las_reader.cpp
  bench_laz.cpp
  bench_optimize.cpp
  bench_point_inputs.cpp
  bench_rasterize.cpp
  bench_render.cpp
  bench_text_reader.cpp
  bench_triangulate.cpp
)
target_link_libraries(tinopt_bench PRIVATE tinopt_lib tinopt_terrains CGAL::CGAL benchmark::benchmark_main)
target_link_libraries(tinopt_bench PRIVATE GDAL::GDAL)  # bench_point_inputs.cpp writes its GeoTIFF
# bench_laz.cpp drives the LAZ decoder directly on the shared samples, with the tests' sample and encoder helpers.
target_link_libraries(tinopt_bench PRIVATE tinopt_laz)
target_include_directories(tinopt_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(tinopt_bench PRIVATE TINOPT_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

# Not a Google Benchmark: a table of vertical RMSE against analytic ground truth (docs/optimizer.md).
add_executable(tinopt_quality quality.cpp)
target_link_libraries(tinopt_quality PRIVATE tinopt_lib tinopt_terrains)

# Hold-out cross-validation on real lidar: RMSE at withheld ground points, Delaunay vs optimised TINs.
add_executable(tinopt_holdout holdout.cpp)
target_link_libraries(tinopt_holdout PRIVATE tinopt_lib tinopt_terrains)
target_compile_definitions(tinopt_holdout PRIVATE TINOPT_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

# The measurement behind the default hull-sliver rule (docs/architecture.md, "Hull slivers").
add_executable(tinopt_hull_slivers hull_slivers.cpp)
target_link_libraries(tinopt_hull_slivers PRIVATE tinopt_lib)
