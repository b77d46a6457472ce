# libFuzzer harnesses (issue 6). Built only with clang:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 \
#         -DHQUAD_BUILD_FUZZ=ON -DHQUAD_BUILD_TESTS=OFF -DHQUAD_BUILD_BENCH=OFF
# Each harness runs as `build-fuzz/fuzz/<name> fuzz/corpus/<name>`; see scripts/test.sh.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "HQUAD_BUILD_FUZZ needs clang (libFuzzer); fuzz harnesses are not built with ${CMAKE_CXX_COMPILER_ID}")
  return()
endif()

set(HQUAD_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -gline-tables-only)
# Instrument the library itself for coverage and the sanitizers.
foreach(lib hquad_mesh hquad_io hquad_field hquad_spacing hquad_trace hquad_extract hquad_postprocess hquad_core)
  if(TARGET ${lib})
    target_compile_options(${lib} PRIVATE ${HQUAD_FUZZ_FLAGS})
  endif()
endforeach()

function(hquad_add_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE hquad::hquad)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -gline-tables-only)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_compile_definitions(${name} PRIVATE ${ARGN})
endfunction()

foreach(fmt Obj Off Ply Stl)
  string(TOLOWER ${fmt} lower)
  hquad_add_fuzzer(fuzz_read_${lower} fuzz_mesh_reader.cpp HQUAD_FUZZ_FORMAT=${fmt})
endforeach()
hquad_add_fuzzer(fuzz_read_gltf fuzz_read_gltf.cpp)
hquad_add_fuzzer(fuzz_constraints fuzz_constraints.cpp)
hquad_add_fuzzer(fuzz_pipeline fuzz_pipeline.cpp)

# The program links the instrumented libraries too, so it needs the runtimes.
if(TARGET hquad_cli)
  target_link_options(hquad_cli PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
endif()
