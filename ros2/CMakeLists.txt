# The ROS 2 bridge (docs/ros2.md): HAMMER on the ROS 2 wire through Cyclone
# DDS's C API, without ROS 2 installed.
#
#   hammer_ros2_types   C types that idlc generates at build time from idl/
#   hammer_ros2         the bridge library (sources and sinks on DDS topics)
#   hammer-ros2         the installed command
#   tests               the IDL checked against the .msg files, the marker
#                       conversion, and the bridge against a Fast DDS peer
#
# The core library never sees any of this: only hammer_ros2 links Cyclone DDS.

if(NOT TARGET hammer_macarena)
  message(FATAL_ERROR "HAMMER_WITH_ROS2 needs HAMMER_BUILD_EXAMPLES (the Macarena recogniser)")
endif()
enable_language(C)
find_package(CycloneDDS 0.10 REQUIRED)
find_program(HAMMER_IDLC idlc REQUIRED)

set(hammer_ros2_idl_dir ${CMAKE_CURRENT_SOURCE_DIR}/idl)
# Every interface the bridge speaks, as <package>/msg/<Type>; the IDL of each
# lives in idl/<package>/msg/dds_/<Type>_.idl, where rosidl_generator_dds_idl
# would write it.
set(hammer_ros2_interfaces
  builtin_interfaces/msg/Duration
  builtin_interfaces/msg/Time
  geometry_msgs/msg/Point
  geometry_msgs/msg/Pose
  geometry_msgs/msg/Quaternion
  geometry_msgs/msg/Vector3
  hammer_msgs/msg/Confidences
  hammer_msgs/msg/Event
  hammer_msgs/msg/Skeleton
  hri_msgs/msg/IdsList
  rmw_dds_common/msg/Gid
  rmw_dds_common/msg/NodeEntitiesInfo
  rmw_dds_common/msg/ParticipantEntitiesInfo
  sensor_msgs/msg/CompressedImage
  std_msgs/msg/ColorRGBA
  std_msgs/msg/Header
  trajectory_msgs/msg/JointTrajectory
  trajectory_msgs/msg/JointTrajectoryPoint
  visualization_msgs/msg/Marker
  visualization_msgs/msg/MarkerArray
  visualization_msgs/msg/MeshFile
  visualization_msgs/msg/UVCoordinate)
set(hammer_ros2_idl_files "")
foreach(interface IN LISTS hammer_ros2_interfaces)
  get_filename_component(dir ${interface} DIRECTORY)
  get_filename_component(name ${interface} NAME)
  list(APPEND hammer_ros2_idl_files ${hammer_ros2_idl_dir}/${dir}/dds_/${name}_.idl)
endforeach()
# Shared with the tests (the Fast DDS peer generates its types from the same files).
set(HAMMER_ROS2_IDL_DIR ${hammer_ros2_idl_dir} PARENT_SCOPE)

# ------------------------------------------------------- idlc (Cyclone DDS types)
# -t: no XTypes type information in the descriptors, as ROS 2's rmw_cyclonedds
# sends none; peers then match on the type name alone, as ROS 2 nodes do.
set(hammer_ros2_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/cyclone)
set(hammer_ros2_gen_sources "")
foreach(interface IN LISTS hammer_ros2_interfaces)
  get_filename_component(dir ${interface} DIRECTORY)
  get_filename_component(name ${interface} NAME)
  set(out ${hammer_ros2_gen_dir}/${dir}/dds_)
  # Every IDL file is a dependency: an included type that changes changes the code.
  add_custom_command(
    OUTPUT ${out}/${name}_.c ${out}/${name}_.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
    COMMAND ${HAMMER_IDLC} -t -x final -I ${hammer_ros2_idl_dir} -o ${out} ${hammer_ros2_idl_dir}/${dir}/dds_/${name}_.idl
    DEPENDS ${hammer_ros2_idl_files}
    COMMENT "idlc ${interface}"
    VERBATIM)
  list(APPEND hammer_ros2_gen_sources ${out}/${name}_.c)
endforeach()
add_library(hammer_ros2_types STATIC ${hammer_ros2_gen_sources})
target_include_directories(hammer_ros2_types PUBLIC ${hammer_ros2_gen_dir})
target_link_libraries(hammer_ros2_types PUBLIC CycloneDDS::ddsc)
set_target_properties(hammer_ros2_types PROPERTIES POSITION_INDEPENDENT_CODE ON C_STANDARD 99)

# ------------------------------------------------------------------ the bridge
add_library(hammer_ros2 STATIC
  src/bridge.cpp
  src/dds.cpp
  src/discovery_info.cpp
  src/markers.cpp
  src/messages.cpp)
add_library(hammer::ros2 ALIAS hammer_ros2)
target_include_directories(hammer_ros2 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hammer_ros2
  PUBLIC hammer_ros2_types hammer_macarena hammer_skeleton hammer
  PRIVATE hammer_build_flags)

add_executable(hammer-ros2 src/main.cpp)
target_link_libraries(hammer-ros2 PRIVATE hammer_ros2 hammer_build_flags)
install(TARGETS hammer-ros2 RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(HAMMER_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(HAMMER_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
