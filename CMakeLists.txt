cmake_minimum_required(VERSION 3.18)
project(scanplane VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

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
# POSIX + XSI: rename, mkstemp, fileno, isatty, M_PI.
add_compile_definitions(_XOPEN_SOURCE=700)

find_package(PkgConfig REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS C)
find_package(PNG REQUIRED)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)
find_library(GIF_LIB gif REQUIRED)
find_library(M_LIB m REQUIRED)

include_directories(${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests)

# One static library per pipeline stage (src/<folder>), so a stage and its
# tests build without the stages that come after it.
function(sp_stage name)
  cmake_parse_arguments(ST "" "" "DIRS;DEPS" ${ARGN})
  set(srcs "")
  foreach(d ${ST_DIRS})
    file(GLOB s CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${d}/*.c)
    list(APPEND srcs ${s})
  endforeach()
  if(NOT srcs)
    set(srcs ${CMAKE_SOURCE_DIR}/src/core/empty.c)
  endif()
  add_library(${name} STATIC ${srcs})
  target_link_libraries(${name} PUBLIC ${ST_DEPS})
endfunction()

sp_stage(sp_core    DIRS core    DEPS PkgConfig::FYAML ${M_LIB})
sp_stage(sp_io      DIRS io      DEPS sp_core PNG::PNG)
sp_stage(sp_fringe  DIRS fringe  DEPS sp_core OpenMP::OpenMP_C)
sp_stage(sp_scene   DIRS scene   DEPS sp_core PkgConfig::ASSIMP PkgConfig::FYAML)
sp_stage(sp_preview DIRS preview DEPS sp_scene sp_io)
sp_stage(sp_shade   DIRS shade   DEPS sp_core ${M_LIB})
sp_stage(sp_occlude DIRS slice occlude dense DEPS sp_scene sp_shade sp_io sp_fringe OpenMP::OpenMP_C)
sp_stage(sp_view    DIRS view    DEPS sp_io PkgConfig::FFTW ${GIF_LIB} OpenMP::OpenMP_C)
# The hot loop is built at -O3 whatever the build type; the vector width is
# picked at run time inside the kernel (target_clones), not by -march.
target_compile_options(sp_fringe PRIVATE -O3 -fno-math-errno)

file(GLOB CLI_SRCS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.c)
add_executable(scanplane ${CLI_SRCS})
target_link_libraries(scanplane PRIVATE sp_view sp_occlude sp_shade sp_preview sp_fringe
                      sp_scene sp_io sp_core)
install(TARGETS scanplane RUNTIME DESTINATION bin)

# Tests: tests/<stage>/test_*.c, one executable each, linked to that stage.
# Label "quick" by default; a file whose name ends in _full.c is "full".
enable_testing()
file(GLOB TEST_DIRS LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/tests/*)
foreach(td ${TEST_DIRS})
  if(IS_DIRECTORY ${td})
    get_filename_component(stage ${td} NAME)
    file(GLOB tsrcs CONFIGURE_DEPENDS ${td}/test_*.c)
    foreach(t ${tsrcs})
      get_filename_component(tname ${t} NAME_WE)
      add_executable(${tname} ${t})
      if(TARGET sp_${stage})
        target_link_libraries(${tname} PRIVATE sp_${stage})
      else()
        target_link_libraries(${tname} PRIVATE sp_view sp_occlude sp_shade sp_preview
                              sp_fringe sp_scene sp_io sp_core)
      endif()
      add_test(NAME ${stage}/${tname} COMMAND ${tname}
               WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
      if(tname MATCHES "_full$")
        set_tests_properties(${stage}/${tname} PROPERTIES LABELS full)
      else()
        set_tests_properties(${stage}/${tname} PROPERTIES LABELS quick)
      endif()
      set_tests_properties(${stage}/${tname} PROPERTIES
        ENVIRONMENT "SP_SOURCE_DIR=${CMAKE_SOURCE_DIR};SP_BINARY_DIR=${CMAKE_BINARY_DIR};SP_CLI=$<TARGET_FILE:scanplane>")
    endforeach()
  endif()
endforeach()
