# A program built against an installed Scanplane through its CMake package:
#   cmake -S examples/link -B build-example -DCMAKE_PREFIX_PATH=PREFIX
# example links the shared library (Scanplane::scanplane), example_static
# the static one (Scanplane::scanplane_static, when its dependencies are
# installed; -DREQUIRE_STATIC=ON makes that an error otherwise).
cmake_minimum_required(VERSION 3.18)
project(scanplane_example LANGUAGES C)
option(REQUIRE_STATIC "fail when the static library cannot be used" OFF)
if(REQUIRE_STATIC)
  find_package(Scanplane 0.1 REQUIRED COMPONENTS static)
else()
  find_package(Scanplane 0.1 REQUIRED)
endif()
find_library(M_LIB m)
add_executable(example example.c)
target_link_libraries(example PRIVATE Scanplane::scanplane ${M_LIB})
if(TARGET Scanplane::scanplane_static)
  add_executable(example_static example.c)
  target_link_libraries(example_static PRIVATE Scanplane::scanplane_static ${M_LIB})
endif()
