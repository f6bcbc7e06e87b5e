# The installed tree, as a user gets it: `cmake --install` of this build into a scratch
# prefix; a consumer project built against it with find_package(ctrlsweep) and run; the
# installed program running the demo spec from the installed share folder; and the
# Debian package CPack makes of the same tree, with its contents listed.
#
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DSCRATCH=... -DCXX=... [-DCXX_FLAGS=...]
#         [-DMPI_PLUGIN=ON] -P install_test.cmake
cmake_minimum_required(VERSION 3.25)
foreach(required IN ITEMS BUILD_DIR SOURCE_DIR SCRATCH CXX)
  if(NOT DEFINED ${required})
    message(FATAL_ERROR "install_test: -D${required}=... is required")
  endif()
endforeach()

function(run_checked what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install_test: ${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

function(expect_file path)
  if(NOT EXISTS "${path}")
    message(FATAL_ERROR "install_test: ${path} was not installed")
  endif()
endfunction()

file(REMOVE_RECURSE "${SCRATCH}")
set(prefix "${SCRATCH}/prefix")
run_checked("cmake --install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")

include(GNUInstallDirs)  # the same relative folders as the build's
expect_file("${prefix}/${CMAKE_INSTALL_BINDIR}/ctrlsweep")
expect_file("${prefix}/${CMAKE_INSTALL_DATADIR}/ctrlsweep/specs/demo_didf_frequency.toml")
expect_file("${prefix}/${CMAKE_INSTALL_DATADIR}/doc/ctrlsweep/README.md")
expect_file("${prefix}/${CMAKE_INSTALL_DATADIR}/doc/ctrlsweep/docs/README.md")
expect_file("${prefix}/${CMAKE_INSTALL_DATADIR}/doc/ctrlsweep/docs/metrics.md")
expect_file("${prefix}/${CMAKE_INSTALL_DATADIR}/doc/ctrlsweep/copyright")
expect_file("${prefix}/${CMAKE_INSTALL_DATADIR}/doc/ctrlsweep/LICENSE")
expect_file("${prefix}/${CMAKE_INSTALL_DATADIR}/doc/ctrlsweep/CITATION.cff")
# The tour and the docs' index are two files (they once overwrote each other).
file(READ "${prefix}/${CMAKE_INSTALL_DATADIR}/doc/ctrlsweep/README.md" installed_tour)
file(READ "${SOURCE_DIR}/README.md" source_tour)
if(NOT installed_tour STREQUAL source_tour)
  message(FATAL_ERROR "install_test: the installed README.md is not the top-level README")
endif()
expect_file("${prefix}/${CMAKE_INSTALL_INCLUDEDIR}/ctrlsweep/engine/transient/transient_analysis.hpp")
expect_file("${prefix}/${CMAKE_INSTALL_INCLUDEDIR}/ctrlsweep/engine/README.md")  # the map of the rooms
expect_file("${prefix}/${CMAKE_INSTALL_LIBDIR}/cmake/ctrlsweep/ctrlsweepConfig.cmake")
expect_file("${prefix}/${CMAKE_INSTALL_DATADIR}/bash-completion/completions/ctrlsweep")
file(READ "${prefix}/${CMAKE_INSTALL_DATADIR}/bash-completion/completions/ctrlsweep" completion)
if(NOT completion MATCHES "complete -o filenames -F _ctrlsweep ctrlsweep")
  message(FATAL_ERROR "install_test: the installed bash completion is not the generated script")
endif()
if(MPI_PLUGIN)
  expect_file("${prefix}/${CMAKE_INSTALL_LIBDIR}/ctrlsweep/libctrlsweep_mpi.so")
endif()

# Someone else's project against the installed tree only.
set(consumer_build "${SCRATCH}/consumer")
run_checked("configuring the consumer" ${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/install/consumer" -B "${consumer_build}"
            -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX} "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
            "-DCMAKE_EXE_LINKER_FLAGS=${CXX_FLAGS}" -DCMAKE_BUILD_TYPE=Release)
run_checked("building the consumer" ${CMAKE_COMMAND} --build "${consumer_build}")
run_checked("running the consumer" "${consumer_build}/consumer")
message(STATUS "consumer:\n${last_output}")

# The installed program with the installed demo spec.
set(installed "${prefix}/${CMAKE_INSTALL_BINDIR}/ctrlsweep")
run_checked("the installed ctrlsweep" "${installed}" run
            "${prefix}/${CMAKE_INSTALL_DATADIR}/ctrlsweep/specs/demo_didf_frequency.toml" --db "${SCRATCH}/demo.db" --quiet)
run_checked("status" "${installed}" status --db "${SCRATCH}/demo.db")
if(NOT last_output MATCHES "demo-didf-frequency +didf_ex1 +finished +105 ")
  message(FATAL_ERROR "install_test: the demo sweep did not finish:\n${last_output}")
endif()

# The Debian package of the same tree.
run_checked("cpack" cpack -G DEB -B "${SCRATCH}/package" --config "${BUILD_DIR}/CPackConfig.cmake")
file(GLOB debs "${SCRATCH}/package/*.deb")
list(LENGTH debs count)
if(NOT count EQUAL 1)
  message(FATAL_ERROR "install_test: expected one .deb, found: ${debs}")
endif()
run_checked("dpkg-deb -c" dpkg-deb -c ${debs})
foreach(path IN ITEMS "./usr/bin/ctrlsweep" "./usr/share/ctrlsweep/specs/demo_didf_frequency.toml"
                      "./usr/share/doc/ctrlsweep/README.md" "./usr/share/doc/ctrlsweep/copyright"
                      "./usr/share/doc/ctrlsweep/docs/README.md" "./usr/include/ctrlsweep/engine/design/cra.hpp"
                      "./usr/share/bash-completion/completions/ctrlsweep"
                      "cmake/ctrlsweep/ctrlsweepConfig.cmake")
  string(FIND "${last_output}" "${path}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "install_test: the package lacks ${path}:\n${last_output}")
  endif()
endforeach()
run_checked("dpkg-deb -f" dpkg-deb -f ${debs} Package Version Depends)
if(NOT last_output MATCHES "Package: ctrlsweep" OR NOT last_output MATCHES "Depends:[^\n]*libc6")
  message(FATAL_ERROR "install_test: unexpected package fields:\n${last_output}")
endif()
message(STATUS "package ${debs}:\n${last_output}")

# Passed: the scratch tree (an installed copy and a package of ~100 MB with debug info)
# is not kept.
file(REMOVE_RECURSE "${SCRATCH}")
