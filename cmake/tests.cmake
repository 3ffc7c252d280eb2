# tests.cmake -- tests that are scripts rather than C executables.
#   install/exports   libscanplane.so exports exactly the public headers'
#                     functions (GCC only: it reads them with -aux-info)
#   install/manpage   docs/scanplane.1 describes every verb and every option
#                     of each verb's --help, and nothing that does not exist
#   python/pytest     the Python package over the build tree
# The installed tree itself (example programs through pkg-config and
# find_package, the Python package) is tested by scripts/test-install.sh,
# which scripts/test.sh runs after ctest.
find_program(SP_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(SP_NM nm)
if(SP_PYTHON3)
  add_test(NAME install/manpage
           COMMAND ${SP_PYTHON3} ${CMAKE_SOURCE_DIR}/tests/install/check_manpage.py
                   --cli $<TARGET_FILE:scanplane> --man ${CMAKE_SOURCE_DIR}/docs/scanplane.1)
  set_tests_properties(install/manpage PROPERTIES LABELS quick ENVIRONMENT "${SP_TEST_ENV}")
endif()
if(SP_PYTHON3 AND SP_NM AND CMAKE_C_COMPILER_ID STREQUAL "GNU")
  add_test(NAME install/exports
           COMMAND ${SP_PYTHON3} ${CMAKE_SOURCE_DIR}/tests/install/check_exports.py
                   --cc ${CMAKE_C_COMPILER} --include ${CMAKE_SOURCE_DIR}/include
                   --lib $<TARGET_FILE:scanplane_shared>)
  set_tests_properties(install/exports PROPERTIES LABELS quick ENVIRONMENT "${SP_TEST_ENV}")
endif()

# python/pytest: the Python package (python/scanplane) over the build tree's
# libscanplane.so, with Debian's python3-numpy and python3-pytest.  Not in
# the sanitizer build (an ASan library cannot be loaded into python3
# without preloading the runtime).
if(SP_PYTHON3 AND NOT SP_SANITIZE)
  execute_process(COMMAND ${SP_PYTHON3} -c "import numpy, pytest"
                  RESULT_VARIABLE sp_py_ok OUTPUT_QUIET ERROR_QUIET)
  if(sp_py_ok EQUAL 0)
    add_test(NAME python/pytest
             COMMAND ${SP_PYTHON3} -m pytest -q -p no:cacheprovider
                     ${CMAKE_SOURCE_DIR}/tests/python)
    set_tests_properties(python/pytest PROPERTIES LABELS quick ENVIRONMENT
      "${SP_TEST_ENV};PYTHONPATH=${CMAKE_SOURCE_DIR}/python;SCANPLANE_LIBRARY=$<TARGET_FILE:scanplane_shared>")
  else()
    message(STATUS "python3-numpy or python3-pytest missing: python/pytest not registered "
                   "(scripts/install-deps.sh installs them)")
  endif()
endif()

# occlude/test_occlude_fast_turns: the fast occlusion tests against a build
# of occlude_fast.c whose grid of slow masks holds only 16 cells, so that a
# group's points are taken in turns of one or two (the path that large
# groups with many slow masks take; GRID_MAX in occlude_fast.c), with 3
# event bits per word, so that slow pieces of more than 3 masks take several
# words (EV_BITS; 64 in the library: the path of pieces of > 64 masks).  The
# program's own occlude_fast.o replaces the library's: that file defines
# nothing else outside itself.
add_executable(test_occlude_fast_turns ${CMAKE_SOURCE_DIR}/tests/occlude/test_occlude_fast.c
               ${CMAKE_SOURCE_DIR}/src/occlude/occlude_fast.c)
target_compile_definitions(test_occlude_fast_turns PRIVATE GRID_MAX=16 EV_BITS=3)
target_link_libraries(test_occlude_fast_turns PRIVATE scanplane_static OpenMP::OpenMP_C)
add_test(NAME occlude/test_occlude_fast_turns COMMAND test_occlude_fast_turns
         WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
set_tests_properties(occlude/test_occlude_fast_turns PROPERTIES LABELS quick
                     ENVIRONMENT "${SP_TEST_ENV}")
