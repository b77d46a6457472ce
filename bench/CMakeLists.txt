find_package(benchmark REQUIRED)
# One benchmark program per file: bench/<name>_bench.cpp.
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(_b ${_benches})
  get_filename_component(_name ${_b} NAME_WE)
  add_executable(${_name} ${_b} ${PROJECT_SOURCE_DIR}/tests/shapes.cpp)
  target_include_directories(${_name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${_name} PRIVATE hquad::hquad benchmark::benchmark)
endforeach()
