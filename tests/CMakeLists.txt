include(GoogleTest)

# One executable for the whole suite keeps link time low; ctest still lists every test case.
add_executable(tinopt_tests
  test_cli.cpp
  test_contour.cpp
  test_crs.cpp
  test_delaunay.cpp
  test_duplicates.cpp
  test_energy.cpp
  test_landxml.cpp
  test_las_reader.cpp
  test_ogr_points.cpp
  test_optimize.cpp
  test_output_dir.cpp
  test_report_pieces.cpp
  test_run.cpp
  test_raster_points.cpp
  test_rasterize.cpp
  test_render.cpp
  test_reorder.cpp
  test_swap.cpp
  test_terrains.cpp
  test_text_reader.cpp
  test_truth.cpp
  test_tin.cpp
  test_tin_io.cpp
  test_validate.cpp
  test_vector_writer.cpp
)
target_link_libraries(tinopt_tests PRIVATE tinopt_lib tinopt_terrains GTest::gtest_main)
target_link_libraries(tinopt_tests PRIVATE PkgConfig::CAIRO)  # test_render.cpp reads PNGs back
# test_raster_points / test_ogr_points write their inputs with GDAL; test_crs checks against GeographicLib.
target_link_libraries(tinopt_tests PRIVATE GDAL::GDAL ${GeographicLib_LIBRARIES})
target_include_directories(tinopt_tests PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_compile_definitions(tinopt_tests PRIVATE
  TINOPT_EXE="$<TARGET_FILE:tinopt>"
  TINOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TINOPT_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
add_dependencies(tinopt_tests tinopt)
gtest_discover_tests(tinopt_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
