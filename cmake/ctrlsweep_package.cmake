# Installation and packaging beyond the targets' own install() rules:
#   - the CMake package (find_package(ctrlsweep) -> ctrlsweep::engine) in lib/cmake/ctrlsweep;
#   - the shipped sweep specs in share/ctrlsweep/specs, the docs and README in share/doc/ctrlsweep;
#   - a Debian package through CPack (`cpack -G DEB` in the build directory).
include(CMakePackageConfigHelpers)

set(CTRLSWEEP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ctrlsweep)
install(TARGETS ctrlsweep_fmt EXPORT ctrlsweepTargets)
set_target_properties(ctrlsweep_fmt PROPERTIES EXPORT_NAME fmt_header_only)
install(EXPORT ctrlsweepTargets NAMESPACE ctrlsweep:: DESTINATION ${CTRLSWEEP_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ctrlsweepConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ctrlsweepConfig.cmake INSTALL_DESTINATION ${CTRLSWEEP_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ctrlsweepConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ctrlsweepConfig.cmake ${PROJECT_BINARY_DIR}/ctrlsweepConfigVersion.cmake
  DESTINATION ${CTRLSWEEP_CMAKE_DIR})

install(DIRECTORY ${PROJECT_SOURCE_DIR}/sweeps/specs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ctrlsweep/specs
  FILES_MATCHING PATTERN "*.toml")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sweeps/cluster/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ctrlsweep/cluster
  USE_SOURCE_PERMISSIONS)
# The tour (README.md) beside docs/ as in the source tree, so that docs' links to
# ../README.md hold installed; the licence as Debian's copyright file too.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/CITATION.cff
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME copyright)

set(CPACK_PACKAGE_NAME ctrlsweep)
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGE_VENDOR "ctrlsweep developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Parameter-sweep benchmarking of control designs (DIDF vs adaptive cancellation, CRA vs CDM)")
set(CPACK_PACKAGE_CONTACT "ctrlsweep developers <ctrlsweep@localhost>")
set(CPACK_PACKAGE_INSTALL_DIRECTORY ctrlsweep)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The program links libstdc++, SQLite, SUNDIALS and libgomp statically; dpkg-shlibdeps
# finds what is left (libc, and Open MPI for the plug-in).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox, sqlite3")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "openmpi-bin, libeigen3-dev, libsundials-dev, libfmt-dev")
include(CPack)
