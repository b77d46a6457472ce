find_package(GTest REQUIRED)
include(GoogleTest)

# Procedural shapes (grid, sphere, cylinder, torus, genus-2, ...) shared by all tests.
add_library(hquad_test_shapes STATIC shapes.cpp)
target_include_directories(hquad_test_shapes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hquad_test_shapes PUBLIC hquad_mesh)

# One test program per module directory: tests/<module>/*_test.cpp.
function(hquad_add_tests module)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT _src)
    return()
  endif()
  add_executable(hquad_${module}_tests ${_src})
  target_link_libraries(hquad_${module}_tests PRIVATE hquad_test_shapes ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(hquad_${module}_tests PRIVATE
    HQUAD_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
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
hquad_add_tests(remesh hquad_core)
hquad_add_tests(api hquad_core)
hquad_add_tests(cli hquad_core)
hquad_add_tests(robustness hquad_core)
hquad_add_tests(batch hquad_core)
if(TARGET hquad_cli)
  foreach(t hquad_cli_tests hquad_robustness_tests hquad_batch_tests)
    if(TARGET ${t})
      add_dependencies(${t} hquad_cli)
    endif()
  endforeach()
endif()
