find_package(GTest REQUIRED)
include(GoogleTest)

# Shared by all tests: procedural shapes (grid, sphere, cylinder, torus,
# genus-2, ...) and the one way of running the built program (cli_runner.h).
add_library(hquad_test_shapes STATIC shapes.cpp cli_runner.cpp)
target_include_directories(hquad_test_shapes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hquad_test_shapes PUBLIC hquad_mesh GTest::gtest)

# The shared real meshes live beside the repository, outside it
# (../shared/data); tests on them go through tests/shared_data.h, which skips
# loudly where the data is absent and fails in CI. CI always has the data, so
# its absence there stops the configuration already.
set(HQUAD_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "Directory holding data/meshes and data/awkward")
set(_hquad_ci "$ENV{CI}")
if(NOT EXISTS "${HQUAD_SHARED_DIR}/data/meshes")
  if(_hquad_ci AND NOT _hquad_ci STREQUAL "0" AND NOT _hquad_ci STREQUAL "false")
    message(FATAL_ERROR "CI=${_hquad_ci} but the shared data ${HQUAD_SHARED_DIR}/data/meshes is missing: "
                        "the tests on the shared real meshes cannot run")
  else()
    message(WARNING "No shared data at ${HQUAD_SHARED_DIR}/data/meshes: the tests on the shared real meshes "
                    "will be skipped (set HQUAD_SHARED_DIR to where it is)")
  endif()
endif()

# One test program per module directory: tests/<module>/*_test.cpp.
function(hquad_add_tests module)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT _src)
    return()
  endif()
  add_executable(hquad_${module}_tests ${_src})
  target_link_libraries(hquad_${module}_tests PRIVATE hquad_test_shapes ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(hquad_${module}_tests PRIVATE
    HQUAD_SHARED_DIR="${HQUAD_SHARED_DIR}"
    HQUAD_CLI_PATH="$<TARGET_FILE:hquad_cli>"
    HQUAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(hquad_${module}_tests DISCOVERY_TIMEOUT 60)
endfunction()

hquad_add_tests(mesh hquad_mesh)
hquad_add_tests(io hquad_io)
hquad_add_tests(field hquad_field)
hquad_add_tests(spacing hquad_spacing)
hquad_add_tests(trace hquad_trace hquad_field)
hquad_add_tests(extract hquad_extract hquad_field)
hquad_add_tests(postprocess hquad_postprocess hquad_field)
hquad_add_tests(symmetry hquad_core)
hquad_add_tests(remesh hquad_core)
hquad_add_tests(api hquad_core)
hquad_add_tests(cli hquad_core)
hquad_add_tests(robustness hquad_core)
hquad_add_tests(batch hquad_core)
# The robustness tests replay fuzz findings through the harness's own decoder.
if(TARGET hquad_robustness_tests)
  target_include_directories(hquad_robustness_tests PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
endif()
if(TARGET hquad_cli)
  # These run the built binary (the remesh tests: determinism_test.cpp; the io tests: glTF round trips).
  foreach(t hquad_cli_tests hquad_robustness_tests hquad_remesh_tests hquad_io_tests hquad_batch_tests)
    if(TARGET ${t})
      add_dependencies(${t} hquad_cli)
    endif()
  endforeach()
endif()
