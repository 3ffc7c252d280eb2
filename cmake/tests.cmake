# tests.cmake -- tests that are scripts rather than C executables.
#   install/exports   libscanplane.so exports exactly the public headers'
#                     functions (GCC only: it reads them with -aux-info)
# The installed tree itself (example programs through pkg-config and
# find_package, the Python package) is tested by scripts/test-install.sh,
# which scripts/test.sh runs after ctest.
find_program(SP_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(SP_NM nm)
if(SP_PYTHON3 AND SP_NM AND CMAKE_C_COMPILER_ID STREQUAL "GNU")
  add_test(NAME install/exports
           COMMAND ${SP_PYTHON3} ${CMAKE_SOURCE_DIR}/tests/install/check_exports.py
                   --cc ${CMAKE_C_COMPILER} --include ${CMAKE_SOURCE_DIR}/include
                   --lib $<TARGET_FILE:scanplane_shared>)
  set_tests_properties(install/exports PROPERTIES LABELS quick ENVIRONMENT "${SP_TEST_ENV}")
endif()
