# The subcommands as a library, so the tests can register them on a CLI::App of their own and compare the
# defaults they show with the library's.
add_library(tinopt_cli STATIC
  cmd_contour.cpp
  cmd_optimize.cpp
  cmd_rasterize.cpp
  cmd_render.cpp
  cmd_run.cpp
  options.cpp
  cmd_stats.cpp
  cmd_tiles.cpp
  cmd_tiles_slurm.cpp
  cmd_triangulate.cpp
)
target_link_libraries(tinopt_cli PUBLIC tinopt_lib CLI11::CLI11)
target_include_directories(tinopt_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(tinopt main.cpp)
target_link_libraries(tinopt PRIVATE tinopt_cli)
target_compile_definitions(tinopt PRIVATE TINOPT_VERSION="${PROJECT_VERSION}")
