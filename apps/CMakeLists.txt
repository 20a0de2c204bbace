add_executable(tinopt
  main.cpp
  cmd_contour.cpp
  cmd_optimize.cpp
  cmd_rasterize.cpp
  cmd_render.cpp
  cmd_run.cpp
  options.cpp
  cmd_stats.cpp
  cmd_triangulate.cpp
)
target_link_libraries(tinopt PRIVATE tinopt_lib CLI11::CLI11)
target_compile_definitions(tinopt PRIVATE TINOPT_VERSION="${PROJECT_VERSION}")
