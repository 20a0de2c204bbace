# The tinopt library, one static library per layer (docs/architecture.md). Each links only what its layer
# may use; tinopt_check_layers() below fails the build when a file includes a header its layer may not.
set(TINOPT_SRC ${CMAKE_CURRENT_SOURCE_DIR})

# tinopt_layer(NAME FILES... [LINKS libs...]): the library tinopt_NAME, includes relative to src/.
function(tinopt_layer name)
  cmake_parse_arguments(L "" "" "FILES;PUBLIC;PRIVATE" ${ARGN})
  add_library(tinopt_${name} STATIC ${L_FILES})
  target_include_directories(tinopt_${name} PUBLIC ${TINOPT_SRC})
  target_link_libraries(tinopt_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  target_compile_definitions(tinopt_${name} PRIVATE TINOPT_VERSION="${PROJECT_VERSION}")
endfunction()

add_subdirectory(core)
add_subdirectory(optimize)
add_subdirectory(triangulate)
add_subdirectory(contour)
add_subdirectory(crs)
add_subdirectory(io)
add_subdirectory(render)
add_subdirectory(report)
add_subdirectory(pipeline)

# Everything, for the command, the tests and the benchmarks.
add_library(tinopt_lib INTERFACE)
target_link_libraries(tinopt_lib INTERFACE tinopt_pipeline)

# The layer rules (cmake/layers.cmake) checked on every build: a forbidden include is a build error.
file(GLOB_RECURSE TINOPT_LAYER_SOURCES CONFIGURE_DEPENDS ${TINOPT_SRC}/*.h ${TINOPT_SRC}/*.cpp)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/layers.stamp
  COMMAND ${CMAKE_COMMAND} -DROOT=${TINOPT_SRC} -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/layers.stamp
  DEPENDS ${TINOPT_LAYER_SOURCES} ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
  COMMENT "Checking the layer rules of src/")
add_custom_target(tinopt_layers ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/layers.stamp)
foreach(layer core optimize triangulate contour crs io render report pipeline)
  add_dependencies(tinopt_${layer} tinopt_layers)
endforeach()
