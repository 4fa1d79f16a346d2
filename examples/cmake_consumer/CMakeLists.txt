# A project that uses an installed flatflight through find_package.
cmake_minimum_required(VERSION 3.20)
project(flatflight_consumer LANGUAGES CXX)
find_package(flatflight REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE flatflight::core)
