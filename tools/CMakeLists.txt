# Analytic terrains: the generator of testdata/ and the ground truth the tests compare against.
add_library(tinopt_terrains terrains.cpp)
target_include_directories(tinopt_terrains PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tinopt_terrains PUBLIC tinopt_lib)

add_executable(make_testdata make_testdata.cpp)
target_link_libraries(make_testdata PRIVATE tinopt_terrains)
