# How ctrlsweep links its Debian-packaged dependencies.
#
# The command-line tool is started once per command, so its start-up is part of every
# `ctrlsweep query` or `status` a user types: loading ten shared libraries (libstdc++,
# fmt, toml++, SQLite, SUNDIALS, libgomp, ...) cost ~4 ms per start on the 2-core VM,
# against ~1.6 ms for /bin/true. Debian ships PIC static archives of SQLite, SUNDIALS and
# libgomp, and fmt and toml++ can be used header-only, so every target links those
# statically and the `ctrlsweep` executable adds -static-libstdc++/-static-libgcc: it
# then loads only libc and libm. (The test and benchmark executables keep the shared
# libstdc++ that GoogleTest and Google Benchmark are built against.)

# fmt, header-only (Debian has no libfmt.a).
add_library(ctrlsweep_fmt INTERFACE)
target_link_libraries(ctrlsweep_fmt INTERFACE fmt::fmt-header-only)

# toml++, header-only: the imported target would link libtomlplusplus.so and force
# TOML_HEADER_ONLY=0, so only its headers are used.
add_library(ctrlsweep_toml INTERFACE)
get_target_property(_toml_includes tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
if(_toml_includes)
  target_include_directories(ctrlsweep_toml SYSTEM INTERFACE ${_toml_includes})
endif()
target_compile_definitions(ctrlsweep_toml INTERFACE TOML_HEADER_ONLY=1)

# SQLite: the static archive where the -dev package ships it, else the shared library.
find_library(CTRLSWEEP_SQLITE3_ARCHIVE NAMES libsqlite3.a)
add_library(ctrlsweep_sqlite3 INTERFACE)
if(CTRLSWEEP_SQLITE3_ARCHIVE)
  target_include_directories(ctrlsweep_sqlite3 SYSTEM INTERFACE ${SQLite3_INCLUDE_DIRS})
  target_link_libraries(ctrlsweep_sqlite3 INTERFACE ${CTRLSWEEP_SQLITE3_ARCHIVE} m ${CMAKE_DL_LIBS} Threads::Threads)
else()
  target_link_libraries(ctrlsweep_sqlite3 INTERFACE SQLite::SQLite3)
endif()

# OpenMP (GCC): -fopenmp with libgomp's static archive where the compiler has one.
execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libgomp.a
                OUTPUT_VARIABLE _gomp_archive OUTPUT_STRIP_TRAILING_WHITESPACE)
add_library(ctrlsweep_openmp INTERFACE)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND IS_ABSOLUTE "${_gomp_archive}" AND EXISTS "${_gomp_archive}")
  target_compile_options(ctrlsweep_openmp INTERFACE -fopenmp)
  target_link_libraries(ctrlsweep_openmp INTERFACE ${_gomp_archive} Threads::Threads)
else()
  target_link_libraries(ctrlsweep_openmp INTERFACE OpenMP::OpenMP_CXX)
endif()

# SUNDIALS: the static variants of the modules the engine uses.
set(CTRLSWEEP_SUNDIALS_LIBS
  SUNDIALS::cvode_static SUNDIALS::arkode_static SUNDIALS::nvecserial_static
  SUNDIALS::sunlinsoldense_static SUNDIALS::sunmatrixdense_static SUNDIALS::sunnonlinsolfixedpoint_static)
foreach(_target IN LISTS CTRLSWEEP_SUNDIALS_LIBS)
  if(NOT TARGET ${_target})
    string(REPLACE "_static" "_shared" CTRLSWEEP_SUNDIALS_LIBS "${CTRLSWEEP_SUNDIALS_LIBS}")
    break()
  endif()
endforeach()
