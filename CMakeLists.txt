cmake_minimum_required(VERSION 3.18)
# The version lives in one place, include/scanplane.h (SP_VERSION_STRING).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/scanplane.h SP_VERSION_LINE
     REGEX "^#define SP_VERSION_STRING \"[0-9]+\\.[0-9]+\\.[0-9]+\"")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" SP_VERSION "${SP_VERSION_LINE}")
project(scanplane VERSION ${SP_VERSION} LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
include(GNUInstallDirs)

option(SP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SP_WERROR "Treat warnings as errors" OFF)

add_compile_options(-Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes
                    -Wno-unused-parameter)
if(SP_WERROR)
  add_compile_options(-Werror)
endif()
if(SP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
option(SP_FUZZ "Build the libFuzzer harnesses (clang; instruments the whole library)" OFF)
if(SP_FUZZ)
  # -O1 after the build type's -O0: twice the executions, the same reports
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -g -O1)
  add_link_options(-fsanitize=address,undefined)
endif()
# POSIX + XSI: rename, mkstemp, fileno, isatty, M_PI.
add_compile_definitions(_XOPEN_SOURCE=700)

# ---------------------------------------------------------------------------
# Dependencies.  sp_pkg(VAR module) finds a pkg-config module as the target
# PkgConfig::VAR and records it, so that scanplane.pc (Requires.private) and
# the CMake package (for the static library) name it too.
# ---------------------------------------------------------------------------
find_package(PkgConfig REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS C)
find_library(M_LIB m REQUIRED)
macro(sp_pkg var module)
  pkg_check_modules(${var} REQUIRED IMPORTED_TARGET ${module})
  set_property(GLOBAL APPEND PROPERTY SP_PKG_MODULES "${var}=${module}")
endmacro()
sp_pkg(FYAML libfyaml)
sp_pkg(ASSIMP assimp)
sp_pkg(FFTW fftw3)
sp_pkg(FFTWF fftw3f)
sp_pkg(PNG libpng)
sp_pkg(ZLIB zlib)
sp_pkg(GIF libgif)
sp_pkg(CERF libcerf)

include_directories(${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests)

# ---------------------------------------------------------------------------
# Stages: one folder of sources each (src/<stage>/*.c), built once as an
# object library and joined into ONE library, libscanplane, shared and
# static.  A new stage is one line:
#     sp_stage(shade)                      # src/shade/*.c
#     sp_stage(facet DEPS PkgConfig::CERF) # with its own dependencies
#     sp_stage(occlude DIRS slice occlude) # several folders
# Everything is compiled with -fvisibility=hidden: only what the public
# headers declare between SP_BEGIN_DECLS and SP_END_DECLS (include/) is
# exported from the shared library (tests/install/check_exports.py checks).
# ---------------------------------------------------------------------------
function(sp_stage name)
  cmake_parse_arguments(ST "" "" "DIRS;DEPS" ${ARGN})
  if(NOT ST_DIRS)
    set(ST_DIRS ${name})
  endif()
  set(srcs "")
  foreach(d ${ST_DIRS})
    file(GLOB s CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${d}/*.c)
    list(APPEND srcs ${s})
  endforeach()
  if(NOT srcs)
    message(STATUS "stage ${name}: no sources yet in src/${ST_DIRS}")
    return()
  endif()
  add_library(sp_${name} OBJECT ${srcs})
  set_target_properties(sp_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON
                        C_VISIBILITY_PRESET hidden)
  target_link_libraries(sp_${name} PUBLIC ${ST_DEPS})
  set_property(GLOBAL APPEND PROPERTY SP_STAGES sp_${name})
  set_property(GLOBAL APPEND PROPERTY SP_STAGE_DEPS ${ST_DEPS})
endfunction()

sp_stage(core    DEPS PkgConfig::FYAML m)
sp_stage(io      DEPS PkgConfig::PNG PkgConfig::ZLIB OpenMP::OpenMP_C)
sp_stage(facet   DEPS PkgConfig::CERF m)
sp_stage(fringe  DEPS OpenMP::OpenMP_C)
sp_stage(scene   DEPS PkgConfig::ASSIMP PkgConfig::FYAML)
sp_stage(preview)
sp_stage(shade)
sp_stage(aniso)
sp_stage(occlude DIRS slice occlude dense DEPS OpenMP::OpenMP_C)
sp_stage(view    DEPS PkgConfig::FFTW PkgConfig::FFTWF PkgConfig::GIF OpenMP::OpenMP_C)
sp_stage(flat)
# The hot loop is built at -O3 whatever the build type; the vector width is
# picked at run time inside the kernel (target_clones), not by -march.
target_compile_options(sp_fringe PRIVATE -O3 -fno-math-errno)
target_compile_options(sp_facet PRIVATE -O2 -fno-math-errno)
# The views' table loops take square roots of non-negative arguments only:
# without errno they vectorise.
target_compile_options(sp_view PRIVATE -fno-math-errno)
# Generator of src/facet/erf45_table.h (run by hand; see the file).
add_executable(gen_erf45 EXCLUDE_FROM_ALL ${CMAKE_SOURCE_DIR}/tools/gen_erf45.c)
target_link_libraries(gen_erf45 PRIVATE PkgConfig::CERF ${M_LIB})
# Prints the error tables of docs/facet.md (run by hand).
add_executable(facet_tables EXCLUDE_FROM_ALL ${CMAKE_SOURCE_DIR}/tools/facet_tables.c)
target_link_libraries(facet_tables PRIVATE scanplane_static)

# The library: libscanplane.so (target scanplane_shared, exported as
# Scanplane::scanplane) and libscanplane.a (target scanplane_static, exported
# as Scanplane::scanplane_static): the same objects.  Tests and the CLI link
# the static one (they may use internal functions).
get_property(SP_STAGES GLOBAL PROPERTY SP_STAGES)
get_property(SP_STAGE_DEPS GLOBAL PROPERTY SP_STAGE_DEPS)
list(REMOVE_DUPLICATES SP_STAGE_DEPS)
set(SP_OBJECTS "")
foreach(st ${SP_STAGES})
  list(APPEND SP_OBJECTS $<TARGET_OBJECTS:${st}>)
endforeach()
add_library(scanplane_shared SHARED ${SP_OBJECTS})
add_library(scanplane_static STATIC ${SP_OBJECTS})
set_target_properties(scanplane_shared PROPERTIES OUTPUT_NAME scanplane EXPORT_NAME scanplane
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
set_target_properties(scanplane_static PROPERTIES OUTPUT_NAME scanplane)
foreach(lib scanplane_shared scanplane_static)
  target_link_libraries(${lib} PRIVATE ${SP_STAGE_DEPS})
  target_include_directories(${lib} INTERFACE
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endforeach()
# The shared library must be complete: no symbol left for the program to supply.
target_link_options(scanplane_shared PRIVATE -Wl,--no-undefined)
add_library(Scanplane::scanplane ALIAS scanplane_shared)
add_library(Scanplane::scanplane_static ALIAS scanplane_static)

# The program (target scanplane).
file(GLOB CLI_SRCS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.c)
add_executable(scanplane ${CLI_SRCS})
target_link_libraries(scanplane PRIVATE scanplane_static)
include(cmake/mpi.cmake)  # MPI for render and fringe, when found (docs/mpi.md)

include(cmake/install.cmake)

# ---------------------------------------------------------------------------
# Tests: tests/<folder>/test_*.c, one executable each, linked to the static
# library.  Label "quick" by default; a file whose name ends in _full.c is
# "full".  Script tests (install, python, man page) are in cmake/tests.cmake.
# ---------------------------------------------------------------------------
enable_testing()
set(SP_TEST_ENV "SP_SOURCE_DIR=${CMAKE_SOURCE_DIR};SP_BINARY_DIR=${CMAKE_BINARY_DIR};SP_CLI=$<TARGET_FILE:scanplane>")
file(GLOB TEST_DIRS LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/tests/*)
foreach(td ${TEST_DIRS})
  if(IS_DIRECTORY ${td})
    get_filename_component(stage ${td} NAME)
    file(GLOB tsrcs CONFIGURE_DEPENDS ${td}/test_*.c)
    foreach(t ${tsrcs})
      get_filename_component(tname ${t} NAME_WE)
      add_executable(${tname} ${t})
      target_link_libraries(${tname} PRIVATE scanplane_static)
      add_test(NAME ${stage}/${tname} COMMAND ${tname}
               WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
      if(tname MATCHES "_full$")
        set_tests_properties(${stage}/${tname} PROPERTIES LABELS full)
      else()
        set_tests_properties(${stage}/${tname} PROPERTIES LABELS quick)
      endif()
      # exit status 77: skipped (e.g. a test model package is not installed)
      set_tests_properties(${stage}/${tname} PROPERTIES SKIP_RETURN_CODE 77)
      set_tests_properties(${stage}/${tname} PROPERTIES ENVIRONMENT "${SP_TEST_ENV}")
    endforeach()
  endif()
endforeach()
include(cmake/tests.cmake)
if(SP_FUZZ)
  include(cmake/fuzz.cmake)
endif()
