# A user project that finds the installed library with find_package(msd).
cmake_minimum_required(VERSION 3.16)
project(msd_consumer C)
find_package(msd REQUIRED)
add_executable(consumer main.c)
target_link_libraries(consumer PRIVATE msd::msd)
