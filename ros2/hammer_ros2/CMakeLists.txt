# hammer_ros2 as a ROS 2 package: colcon builds it beside hammer_msgs.
#
#   colcon build --packages-select hammer_msgs hammer_ros2
#   ros2 run hammer_ros2 hammer-ros2 --ros-args -r __node:=hammer_ros2
#   ros2 launch hammer_ros2 hammer.launch.py
#
# The node is HAMMER's own hammer-ros2, built from the HAMMER tree this
# package lives in (HAMMER_SOURCE_DIR, by default two levels up); the tree
# installs it in ROS 2's layout (component hammer_ros2 of ros2/CMakeLists.txt:
# lib/hammer_ros2/hammer-ros2, share/hammer_ros2/{launch,config,package.xml}
# and the ament index entry).
cmake_minimum_required(VERSION 3.16)
project(hammer_ros2 LANGUAGES C CXX)

find_package(ament_cmake REQUIRED)

set(HAMMER_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../.." CACHE PATH "The HAMMER source tree")
# ament_package() below installs package.xml and the ament index entry.
set(HAMMER_ROS2_AMENT_PACKAGE ON)
set(HAMMER_BUILD_TOOLS ON CACHE BOOL "" FORCE)
set(HAMMER_BUILD_LIVE ON CACHE BOOL "" FORCE)
set(HAMMER_WITH_ROS2 ON CACHE BOOL "" FORCE)
set(HAMMER_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(HAMMER_BUILD_EXAMPLES OFF CACHE BOOL "" FORCE)
set(HAMMER_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
set(HAMMER_WITH_PYTHON OFF CACHE BOOL "" FORCE)
add_subdirectory(${HAMMER_SOURCE_DIR} hammer)

ament_package()
