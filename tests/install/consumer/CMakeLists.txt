# A project using an installed meshfit the way any other would: find_package and one target.
cmake_minimum_required(VERSION 3.25)
project(meshfit_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(meshfit 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE meshfit::meshfit)
