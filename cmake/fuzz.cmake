# fuzz.cmake -- the libFuzzer harnesses (fuzz/fuzz_*.c), built with
# -DSP_FUZZ=ON by clang (the whole library is then instrumented:
# -fsanitize=fuzzer-no-link,address,undefined, set in CMakeLists.txt).
# Targets fuzz_points, fuzz_display, fuzz_scene, fuzz_mesh, fuzz_cloud,
# fuzz_npy; the
# umbrella target `fuzzers` builds them all.  Run them with scripts/fuzz.sh
# (docs/robustness.md "Fuzzing").
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SP_FUZZ needs clang (libFuzzer): CC=clang-14 cmake -DSP_FUZZ=ON ...")
endif()
add_custom_target(fuzzers)
foreach(t points display scene mesh cloud npy)
  add_executable(fuzz_${t} EXCLUDE_FROM_ALL ${CMAKE_SOURCE_DIR}/fuzz/fuzz_${t}.c)
  target_link_libraries(fuzz_${t} PRIVATE scanplane_static)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers fuzz_${t})
endforeach()
# the scene harness hands out its fixed good models from a cache
# (fuzz/fuzz_scene.c): every other model path still reaches the loader
target_link_options(fuzz_scene PRIVATE "LINKER:--wrap=sp_mesh_load_file")
