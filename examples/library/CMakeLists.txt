cmake_minimum_required(VERSION 3.22)
project(skinbot_consumer LANGUAGES CXX)

find_package(skinbot 0.1 REQUIRED)
add_executable(body_size body_size.cpp)
target_link_libraries(body_size PRIVATE skinbot::skinbot)
