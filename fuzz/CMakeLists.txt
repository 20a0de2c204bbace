# Fuzz targets: one libFuzzer program per parser of untrusted bytes; scripts/fuzz.sh builds and runs them.
# The reader calls are a library of their own so that the tests replay tests/corpus/ through the same calls.
add_library(tinopt_fuzz_targets STATIC fuzz_targets.cpp)
target_include_directories(tinopt_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tinopt_fuzz_targets PUBLIC tinopt_io tinopt_laz tinopt_pipeline)

if(TINOPT_FUZZ)
  add_custom_target(fuzz_all)
  foreach(name text las laz laz_chunks ply obj off landxml levels classes crs tile_points tile_originals tile_share tile_constraints pieces manifest)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE tinopt_fuzz_targets)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_all fuzz_${name})
  endforeach()
endif()
