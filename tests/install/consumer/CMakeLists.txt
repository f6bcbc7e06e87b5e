# A project of someone else's that uses the installed engine: find_package(ctrlsweep).
cmake_minimum_required(VERSION 3.25)
project(ctrlsweep_consumer LANGUAGES CXX)
# No language standard set here: ctrlsweep::engine requires C++20 itself.
find_package(ctrlsweep 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE ctrlsweep::engine)
