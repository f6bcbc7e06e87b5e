# The installed tree and the Debian package (see install_test.cmake). Runs after the
# whole build: it installs what the build made.
string(JOIN " " _consumer_flags ${CTRLSWEEP_SANITIZER_FLAGS})
add_test(NAME InstallTree.ConsumerFindsTheEngineAndTheProgramRunsTheInstalledDemo
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch -DCXX=${CMAKE_CXX_COMPILER} "-DCXX_FLAGS=${_consumer_flags}"
          -DMPI_PLUGIN=${CTRLSWEEP_HAVE_MPI} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(InstallTree.ConsumerFindsTheEngineAndTheProgramRunsTheInstalledDemo PROPERTIES
  LABELS install TIMEOUT 600 RUN_SERIAL TRUE)
