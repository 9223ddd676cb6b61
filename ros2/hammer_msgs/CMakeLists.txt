# The HAMMER messages as a ROS 2 package: put this directory in a colcon
# workspace's src/ and run `colcon build --packages-select hammer_msgs`.
# It is not part of HAMMER's own build (which needs no ROS 2).
cmake_minimum_required(VERSION 3.8)
project(hammer_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Confidences.msg"
  "msg/Event.msg"
  "msg/Skeleton.msg"
  DEPENDENCIES std_msgs geometry_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
