# install.cmake -- what `cmake --install` puts under the prefix (docs/install.md):
#   bin/scanplane                      the program
#   LIBDIR/libscanplane.so.0.1.0, .so.0, .so, libscanplane.a
#   INCLUDEDIR/scanplane.h, INCLUDEDIR/scanplane/*.h
#   LIBDIR/pkgconfig/scanplane.pc      pkg-config
#   LIBDIR/cmake/Scanplane/            find_package(Scanplane)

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
