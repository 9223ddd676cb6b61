cmake_minimum_required(VERSION 3.16)
project(hammer_consumer LANGUAGES CXX)

find_package(hammer 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE hammer::hammer hammer::skeleton)
