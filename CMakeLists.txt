cmake_minimum_required(VERSION 3.20)
project(hquad VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DNDEBUG")

option(HQUAD_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HQUAD_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(HQUAD_STRICT "Treat warnings as errors" OFF)
option(HQUAD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HQUAD_BUILD_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only)" OFF)
option(HQUAD_BUILD_PYTHON "Build the Python module (python/) when Python 3 and pybind11 are found" ON)
# The viewer's web page (web/, built with npm and esbuild) for `hquad serve`;
# on by default where npm and node are found.
find_program(HQUAD_NPM npm)
find_program(HQUAD_NODE NAMES node nodejs)
if(HQUAD_NPM AND HQUAD_NODE)
  set(_hquad_web_default ON)
else()
  set(_hquad_web_default OFF)
endif()
option(HQUAD_BUILD_WEB "Build the viewer's web page (web/) with npm; needs node and npm" ${_hquad_web_default})

add_compile_options(-Wall -Wextra -Wshadow)
if(HQUAD_STRICT)
  add_compile_options(-Werror)
endif()
if(HQUAD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SuiteSparse REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(Threads REQUIRED)
# Debian's libtinygltf-dev: header only as hquad uses it (src/hquad/io/tinygltf.h
# compiles the implementation once, without images), on nlohmann json.
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h)
if(NOT TINYGLTF_INCLUDE_DIR)
  message(FATAL_ERROR "tiny_gltf.h not found: install libtinygltf-dev (scripts/install-deps.sh)")
endif()

# The Python module links the static libraries into a shared object, so they
# are built position-independent when it is built (decided before any
# library is added). Debian's pybind11 and numpy are for Debian's
# interpreter, so that one is preferred over another python3 on PATH.
if(HQUAD_BUILD_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  set(PYBIND11_FINDPYTHON ON)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    message(STATUS "hquad: building the Python module for ${Python3_EXECUTABLE}")
  else()
    message(STATUS "hquad: Python 3 development files or pybind11 not found; no Python module")
    set(HQUAD_BUILD_PYTHON OFF)
  endif()
endif()

# One static library per pipeline stage, so a stage builds and tests alone;
# `hquad::hquad` links them all. Sources are listed by directory.
function(hquad_add_module name)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/hquad/${name}/*.cpp)
  if(NOT _src)
    # A stage whose sources are still being written builds as an empty library.
    set(_src ${CMAKE_CURRENT_BINARY_DIR}/empty_${name}.cpp)
    file(WRITE ${_src} "")
  endif()
  add_library(hquad_${name} STATIC ${_src})
  target_include_directories(hquad_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(hquad_${name} PUBLIC Eigen3::Eigen ${ARGN})
endfunction()

hquad_add_module(mesh TBB::tbb)
hquad_add_module(io hquad_mesh nlohmann_json::nlohmann_json)
hquad_add_module(field hquad_mesh SuiteSparse::SuiteSparse TBB::tbb ${CMAKE_DL_LIBS})
hquad_add_module(spacing hquad_field TBB::tbb)
hquad_add_module(trace hquad_mesh TBB::tbb)
hquad_add_module(extract hquad_trace)
hquad_add_module(postprocess hquad_extract)
# Mirror symmetry: the cut by a plane, the mirror and weld, the mirror distance.
hquad_add_module(symmetry hquad_mesh)
# Batch runs (job lists, results files, the worker process pool): no pipeline code.
hquad_add_module(batch hquad_io nlohmann_json::nlohmann_json)

# hquad_core: the pipeline (remesh.cpp) and the API layer front ends call
# (src/hquad/api/, umbrella header hquad/hquad.h).
file(GLOB _top_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/hquad/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/hquad/api/*.cpp)
add_library(hquad_core STATIC ${_top_src})
target_include_directories(hquad_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hquad_core PUBLIC hquad_batch hquad_symmetry hquad_postprocess hquad_extract hquad_trace hquad_spacing hquad_field hquad_io hquad_mesh nlohmann_json::nlohmann_json)
add_library(hquad::hquad ALIAS hquad_core)

file(GLOB _cli_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/hquad/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/apps/hquad/server/*.cpp)
add_executable(hquad_cli ${_cli_src})
set_target_properties(hquad_cli PROPERTIES OUTPUT_NAME hquad RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(hquad_cli PRIVATE hquad::hquad nlohmann_json::nlohmann_json TBB::tbb)
if(TARGET CLI11::CLI11)
  target_link_libraries(hquad_cli PRIVATE CLI11::CLI11)
endif()
# `hquad serve`: Debian's cpp-httplib, a compiled library whose pkg-config
# flags (its TLS and compression options) must match how it was built.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)
target_link_libraries(hquad_cli PRIVATE PkgConfig::HTTPLIB Threads::Threads)

if(HQUAD_BUILD_WEB)
  if(NOT HQUAD_NPM OR NOT HQUAD_NODE)
    message(FATAL_ERROR "HQUAD_BUILD_WEB needs node and npm (scripts/install-deps.sh installs them)")
  endif()
  include(web)
endif()

if(HQUAD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HQUAD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(HQUAD_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(HQUAD_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# `cmake --install`: the program into bin/ and, with HQUAD_BUILD_WEB, its page
# into share/hquad/web (cmake/web.cmake), where `hquad serve` looks for it
# beside the installed binary.
install(TARGETS hquad_cli RUNTIME DESTINATION bin)
