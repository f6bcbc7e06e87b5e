# A project of someone else's that uses the installed engine: find_package(ctrlsweep).
cmake_minimum_required(VERSION 3.25)
project(ctrlsweep_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(ctrlsweep 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE ctrlsweep::engine)
