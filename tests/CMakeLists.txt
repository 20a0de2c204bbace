include(GoogleTest)

# One executable for the whole suite keeps link time low; ctest still lists every test case.
# Its folders mirror src/ (and apps/, tools/).
add_executable(tinopt_tests
  apps/test_all_or_nothing.cpp
  apps/test_cli.cpp
  apps/test_options.cpp
  apps/test_tiles_slurm_cli.cpp
  contour/test_contour.cpp
  contour/test_contour_pieces.cpp
  core/test_duplicates.cpp
  core/test_enum_table.cpp
  core/test_holes.cpp
  core/test_energy.cpp
  core/test_exact_sum.cpp
  core/test_fork_join.cpp
  core/test_spill.cpp
  core/test_grid_outline.cpp
  core/test_huge_pages.cpp
  core/test_memory_available.cpp
  core/test_rasterize.cpp
  core/test_reorder.cpp
  core/test_tin_stats.cpp
  core/test_tin.cpp
  core/test_validate.cpp
  core/test_validate_halves.cpp
  crs/test_crs.cpp
  io/test_constraint_reader.cpp
  io/test_corpus.cpp
  io/test_landxml.cpp
  io/test_las_reader.cpp
  io/test_laz.cpp
  io/test_laz_layered.cpp
  io/test_ogr_reader.cpp
  io/test_output_dir.cpp
  io/test_raster_reader.cpp
  io/test_text_reader.cpp
  io/test_tin_io.cpp
  io/test_vector_writer.cpp
  optimize/test_optimize.cpp
  optimize/test_pilot.cpp
  optimize/test_swap.cpp
  optimize/test_truth.cpp
  pipeline/test_outline.cpp
  pipeline/test_run.cpp
  pipeline/test_voids.cpp
  pipeline/test_stages.cpp
  pipeline/test_tile_constraints.cpp
  pipeline/test_tiles.cpp
  pipeline/test_tiles_slurm.cpp
  render/test_render.cpp
  report/test_report_pieces.cpp
  tools/test_terrains.cpp
  triangulate/test_constrained.cpp
  triangulate/test_line_arrangement.cpp
  triangulate/test_delaunay.cpp
  triangulate/test_hull_slivers.cpp
)
target_link_libraries(tinopt_tests PRIVATE tinopt_lib tinopt_cli tinopt_terrains tinopt_fuzz_targets GTest::gtest_main)
target_link_libraries(tinopt_tests PRIVATE tinopt_laz)  # test_laz_*.cpp call the LAZ decoder directly
target_include_directories(tinopt_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tinopt_tests PRIVATE PkgConfig::CAIRO)  # test_render.cpp reads PNGs back
# test_raster_reader / test_ogr_reader write their inputs with GDAL; test_crs checks against GeographicLib.
target_link_libraries(tinopt_tests PRIVATE GDAL::GDAL ${GeographicLib_LIBRARIES})
target_include_directories(tinopt_tests PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_compile_definitions(tinopt_tests PRIVATE
  TINOPT_EXE="$<TARGET_FILE:tinopt>"
  TINOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TINOPT_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
add_dependencies(tinopt_tests tinopt)
gtest_discover_tests(tinopt_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The layer rules: they hold for src/, and they fail, naming each file, on a tree with planted violations.
add_test(NAME Layers.SourceTreeKeepsTheRules
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/src -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
add_test(NAME Layers.PlantedViolationsFailTheCheck
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layers/bad -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
set_tests_properties(Layers.PlantedViolationsFailTheCheck PROPERTIES
  PASS_REGULAR_EXPRESSION "layer rules broken \\(8\\).*core/uses_cairo.cpp: #include <cairo.h>.*core/uses_cairo.cpp: #include \"io/tin_io.h\".*core/uses_cgal.h.*core/uses_gdal.cpp.*io/laz/uses_vsi.cpp: #include <cpl_vsi.h>: this folder may not use GDAL.*io/uses_srs.cpp.*optimize/unqualified.cpp: #include \"swap.h\".*optimize/unqualified.cpp: #include <ogrsf_frmts.h>")

# scripts/tiles-parallel.sh with a stand-in tinopt (tests/scripts/); skipped (exit 77) without GNU parallel.
add_test(NAME Scripts.TilesParallel COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_tiles_parallel.sh)
set_tests_properties(Scripts.TilesParallel PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# The long benchmarks' scripts on a few thousand points, so they cannot rot (the figures come from full runs).
if(NOT TINOPT_SANITIZE)
  foreach(bench tiles_scale run_stages)
    add_test(NAME Bench.${bench}Smoke COMMAND ${CMAKE_COMMAND} -E env TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/bench-${bench}
             TINOPT=$<TARGET_FILE:tinopt> MAKE_TESTDATA=$<TARGET_FILE:make_testdata> TINOPT_BENCH_KERBS=20
             TINOPT_BENCH_PONDS=6
             bash ${PROJECT_SOURCE_DIR}/bench/${bench}.sh 3000 100)
    set_tests_properties(Bench.${bench}Smoke PROPERTIES TIMEOUT 300)
  endforeach()
  set_tests_properties(Bench.tiles_scaleSmoke PROPERTIES PASS_REGULAR_EXPRESSION "F tiles .* contour lines [0-9]+ vs [0-9]+.*line pieces per tile: most [0-9]+, mean [0-9]+, read at most [0-9]+")
  set_tests_properties(Bench.run_stagesSmoke PROPERTIES PASS_REGULAR_EXPRESSION "Maximum resident.*total +[0-9.]+ s")
  # The quality table on one small smooth terrain, three seeds of one chain: its rows, and their spread of RMSE
  # everywhere (a smooth terrain has no creases to take the median by).
  add_test(NAME Bench.qualitySmoke COMMAND $<TARGET_FILE:tinopt_quality> "c g4, 1 chain" "4 m grid")
  set_tests_properties(Bench.qualitySmoke PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION
                       "smooth hill, 4 m grid \\| anneal adaptive c g4, 1 chain \\| [0-9.]+ \\| - \\| - \\| [0-9.]+-[0-9.]+ \\| 0\\.[0-9]+ \\| [0-9]+ \\| [0-9.]+ \\| yes \\|")
  # One job through scripts/tiles-parallel.sh and its seams checked against `tinopt run` (GNU parallel needed).
  add_test(NAME Bench.tiles_jobSmoke COMMAND ${CMAKE_COMMAND} -E env TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/bench-tiles_job
           TINOPT=$<TARGET_FILE:tinopt> MAKE_TESTDATA=$<TARGET_FILE:make_testdata>
           bash ${PROJECT_SOURCE_DIR}/bench/tiles_job.sh 20000 150)
  set_tests_properties(Bench.tiles_jobSmoke PROPERTIES TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "peak of one tile at most.*seams checked: .*against run: .*: OK")
endif()

# scripts/fuzz.sh end to end (clang build of fuzz/, 5 s per target), so the fuzz harness cannot rot. Skipped
# (exit 77) where clang or libFuzzer is missing; only in the plain build, the fuzz targets carry their own ASan.
if(NOT TINOPT_SANITIZE)
  add_test(NAME Fuzz.ScriptRunsEveryTarget COMMAND ${CMAKE_COMMAND} -E env FUZZ_NO_INSTALL=1 FUZZ_SEED=1
           bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh 5)
  set_tests_properties(Fuzz.ScriptRunsEveryTarget PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1800)
endif()
