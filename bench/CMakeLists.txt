# Benchmarks: built with the project, run by hand (scripts/bench.sh), never by ctest.
add_executable(tinopt_bench
  bench_text_reader.cpp
  bench_triangulate.cpp
)
target_link_libraries(tinopt_bench PRIVATE tinopt_lib tinopt_terrains CGAL::CGAL benchmark::benchmark_main)
