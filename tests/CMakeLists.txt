add_subdirectory(engine)
add_subdirectory(storage)
add_subdirectory(reports)
add_subdirectory(sweeps)
