# The LAZ decoder: standard library only (plus the project's error type), so it builds and tests in isolation.
add_library(tinopt_laz STATIC
  laz_arithmetic.cpp
  laz_integer.cpp
  laz_vlr.cpp
  laz_chunks.cpp
  laz_items_v2.cpp
  laz_decoder.cpp
  laz_items_v3.cpp
)
# Headers are included as "io/laz/...", the error type as "core/error.h": both relative to src/.
target_include_directories(tinopt_laz PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tinopt_laz PUBLIC Threads::Threads)
