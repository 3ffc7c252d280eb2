# mpi.cmake -- MPI for the program (docs/mpi.md).  When CMake finds MPI (and
# SP_MPI is ON, the default), `scanplane` is built with src/cli/par/par_mpi.c
# and linked to MPI; otherwise with par_serial.c: the same verbs, one
# process.  The library (libscanplane) never links MPI.
#   mpi/compare   1, 2 and 3 ranks (oversubscribed) against the plain run,
#                 byte for byte: `render` of an animated scene and `fringe`
#                 (tests/mpi/compare.sh).  Not in the sanitizer build (the
#                 MPI runtime's own allocations would count as leaks).
option(SP_MPI "Distribute render and fringe over MPI processes when MPI is found" ON)
if(SP_MPI)
  find_package(MPI COMPONENTS C QUIET)
endif()
set(SP_PAR_DIR ${CMAKE_SOURCE_DIR}/src/cli/par)
target_sources(scanplane PRIVATE ${SP_PAR_DIR}/par_common.c)
if(SP_MPI AND MPI_C_FOUND)
  message(STATUS "MPI found (${MPI_C_LIBRARIES}): render and fringe run under mpirun")
  target_sources(scanplane PRIVATE ${SP_PAR_DIR}/par_mpi.c)
  target_link_libraries(scanplane PRIVATE MPI::MPI_C)
  find_program(SP_MPIEXEC NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE})
  if(SP_MPIEXEC AND NOT SP_SANITIZE)
    add_test(NAME mpi/compare
             COMMAND bash ${CMAKE_SOURCE_DIR}/tests/mpi/compare.sh ${SP_MPIEXEC}
                     $<TARGET_FILE:scanplane>)
    set_tests_properties(mpi/compare PROPERTIES LABELS full TIMEOUT 300
                         ENVIRONMENT "${SP_TEST_ENV}")
  endif()
else()
  message(STATUS "MPI not used: scanplane runs as one process")
  target_sources(scanplane PRIVATE ${SP_PAR_DIR}/par_serial.c)
endif()
