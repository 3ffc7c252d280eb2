# install.cmake -- what `cmake --install` puts under the prefix (docs/install.md):
#   bin/scanplane                      the program
#   LIBDIR/libscanplane.so.0.1.0, .so.0, .so, libscanplane.a
#   INCLUDEDIR/scanplane.h, INCLUDEDIR/scanplane/*.h
#   LIBDIR/pkgconfig/scanplane.pc      pkg-config
#   LIBDIR/cmake/Scanplane/            find_package(Scanplane)
#   MANDIR/man1/scanplane.1            the manual page (docs/scanplane.1)
#   SP_PYTHON_DIR/scanplane/           the Python package (ctypes)

install(TARGETS scanplane RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS scanplane_shared EXPORT ScanplaneTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        NAMELINK_COMPONENT Development)
install(TARGETS scanplane_static EXPORT ScanplaneStaticTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${CMAKE_SOURCE_DIR}/include/scanplane.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/scanplane
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_SOURCE_DIR}/docs/scanplane.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

# --- pkg-config ------------------------------------------------------------
# Requires.private / Libs.private: what a static link needs, from the stage
# dependencies (sp_pkg modules, OpenMP, plain libraries).
get_property(sp_pkg_modules GLOBAL PROPERTY SP_PKG_MODULES)
set(SP_PC_REQUIRES "")
set(SP_PC_LIBS "")
foreach(dep ${SP_STAGE_DEPS})
  if(dep MATCHES "^PkgConfig::(.*)$")
    set(var ${CMAKE_MATCH_1})
    foreach(vm ${sp_pkg_modules})
      if(vm MATCHES "^${var}=(.*)$")
        list(APPEND SP_PC_REQUIRES ${CMAKE_MATCH_1})
      endif()
    endforeach()
  elseif(dep STREQUAL "OpenMP::OpenMP_C")
    list(APPEND SP_PC_LIBS ${OpenMP_C_FLAGS})
  elseif(dep MATCHES "/lib([^/]+)\\.(so|a)$")
    list(APPEND SP_PC_LIBS -l${CMAKE_MATCH_1})
  elseif(NOT dep MATCHES "::")
    list(APPEND SP_PC_LIBS -l${dep})
  else()
    message(FATAL_ERROR "scanplane.pc: no pkg-config spelling for dependency ${dep} (cmake/install.cmake)")
  endif()
endforeach()
list(REMOVE_DUPLICATES SP_PC_REQUIRES)
list(REMOVE_DUPLICATES SP_PC_LIBS)
string(REPLACE ";" " " SP_PC_REQUIRES "${SP_PC_REQUIRES}")
string(REPLACE ";" " " SP_PC_LIBS "${SP_PC_LIBS}")
# The prefix is the one given at install time (cmake --install --prefix P),
# so the file is configured then, from a template filled now.
set(SP_PC_PREFIX "@SP_PC_PREFIX@")
configure_file(${CMAKE_SOURCE_DIR}/cmake/scanplane.pc.in
               ${CMAKE_BINARY_DIR}/pkgconfig/scanplane.pc.in @ONLY)
install(CODE "
  set(SP_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
  configure_file(\"${CMAKE_BINARY_DIR}/pkgconfig/scanplane.pc.in\"
                 \"${CMAKE_BINARY_DIR}/pkgconfig/scanplane.pc\" @ONLY)")
install(FILES ${CMAKE_BINARY_DIR}/pkgconfig/scanplane.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# --- CMake package -----------------------------------------------------------
include(CMakePackageConfigHelpers)
set(SP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Scanplane)
install(EXPORT ScanplaneTargets NAMESPACE Scanplane:: DESTINATION ${SP_CMAKE_DIR})
install(EXPORT ScanplaneStaticTargets NAMESPACE Scanplane:: DESTINATION ${SP_CMAKE_DIR})
set(SP_CONFIG_PKG_MODULES "${sp_pkg_modules}")
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/ScanplaneConfig.cmake.in
  ${CMAKE_BINARY_DIR}/cmake/ScanplaneConfig.cmake INSTALL_DESTINATION ${SP_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/ScanplaneConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/ScanplaneConfig.cmake
              ${CMAKE_BINARY_DIR}/cmake/ScanplaneConfigVersion.cmake
        DESTINATION ${SP_CMAKE_DIR})

# --- Python package (docs/python.md) -----------------------------------------
# Where Debian's /usr/bin/python3 looks without PYTHONPATH: for the prefix
# /usr, lib/python3/dist-packages; for any other prefix,
# lib/python3.X/dist-packages (Debian's python3 searches
# /usr/local/lib/python3.X/dist-packages; elsewhere put that folder on
# PYTHONPATH).  Override with -DSP_PYTHON_DIR=DIR (relative to the prefix).
if(NOT DEFINED SP_PYTHON_DIR)
  set(sp_pydir lib/python3/dist-packages)
  if(NOT CMAKE_INSTALL_PREFIX STREQUAL "/usr" AND EXISTS /usr/bin/python3)
    execute_process(COMMAND /usr/bin/python3 -c "import sys; print('%d.%d' % sys.version_info[:2])"
                    OUTPUT_VARIABLE sp_pyver OUTPUT_STRIP_TRAILING_WHITESPACE
                    RESULT_VARIABLE sp_pyrc)
    if(sp_pyrc EQUAL 0 AND sp_pyver MATCHES "^3\\.[0-9]+$")
      set(sp_pydir lib/python${sp_pyver}/dist-packages)
    endif()
  endif()
  set(SP_PYTHON_DIR ${sp_pydir} CACHE STRING
      "Python package folder, relative to the install prefix (docs/python.md)")
endif()
# The package finds the library relative to itself (so that --prefix at
# install time works), else at the configured absolute path.
set(sp_lib_file libscanplane.so.${PROJECT_VERSION_MAJOR})
if(IS_ABSOLUTE "${SP_PYTHON_DIR}")
  set(sp_pkg_dir "${SP_PYTHON_DIR}/scanplane")
else()
  set(sp_pkg_dir "/PREFIX/${SP_PYTHON_DIR}/scanplane")
endif()
file(RELATIVE_PATH SP_PY_LIB_RELATIVE "${sp_pkg_dir}" "/PREFIX/${CMAKE_INSTALL_LIBDIR}/${sp_lib_file}")
set(SP_PY_LIB_ABSOLUTE "${CMAKE_INSTALL_FULL_LIBDIR}/${sp_lib_file}")
configure_file(${CMAKE_SOURCE_DIR}/cmake/_paths.py.in ${CMAKE_BINARY_DIR}/python/_paths.py @ONLY)
file(GLOB SP_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/python/scanplane/*.py)
install(FILES ${SP_PY_SOURCES} ${CMAKE_BINARY_DIR}/python/_paths.py
        DESTINATION ${SP_PYTHON_DIR}/scanplane)
