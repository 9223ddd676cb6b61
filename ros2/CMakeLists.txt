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

if(NOT TARGET hammer_tools)
  message(FATAL_ERROR "HAMMER_WITH_ROS2 needs HAMMER_BUILD_TOOLS and HAMMER_BUILD_LIVE (the live recognisers of tools/common)")
endif()
enable_language(C)
find_package(CycloneDDS 0.10 REQUIRED)
find_program(HAMMER_IDLC idlc REQUIRED)
# ROS 2 parameter files (params.hpp), read as rcl_yaml_param_parser reads them.
find_package(yaml-cpp REQUIRED)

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
  geometry_msgs/msg/Transform
  geometry_msgs/msg/TransformStamped
  geometry_msgs/msg/Vector3
  hammer_msgs/msg/Confidences
  hammer_msgs/msg/Event
  hammer_msgs/msg/Skeleton
  hri_msgs/msg/IdsList
  rmw_dds_common/msg/Gid
  rmw_dds_common/msg/NodeEntitiesInfo
  rmw_dds_common/msg/ParticipantEntitiesInfo
  sensor_msgs/msg/CompressedImage
  sensor_msgs/msg/JointState
  std_msgs/msg/ColorRGBA
  std_msgs/msg/Header
  std_msgs/msg/String
  tf2_msgs/msg/TFMessage
  trajectory_msgs/msg/JointTrajectory
  trajectory_msgs/msg/JointTrajectoryPoint
  visualization_msgs/msg/Marker
  visualization_msgs/msg/MarkerArray
  visualization_msgs/msg/MeshFile
  visualization_msgs/msg/UVCoordinate)
# Types that are not ROS 2 messages of their own, in the same layout under
# idl_internal/: ROS 2 Jazzy's discovery information (16-byte Gids, in a
# renamed module; discovery_info.hpp) and the members of a group (group.hpp).
set(hammer_ros2_internal_idl_dir ${CMAKE_CURRENT_SOURCE_DIR}/idl_internal)
set(hammer_ros2_internal_interfaces
  hammer_group/msg/Member
  rmw_dds_common_jazzy/msg/Gid
  rmw_dds_common_jazzy/msg/NodeEntitiesInfo
  rmw_dds_common_jazzy/msg/ParticipantEntitiesInfo)
set(hammer_ros2_idl_files "")
set(hammer_ros2_all_interfaces "")
foreach(interface IN LISTS hammer_ros2_interfaces)
  get_filename_component(dir ${interface} DIRECTORY)
  get_filename_component(name ${interface} NAME)
  list(APPEND hammer_ros2_idl_files ${hammer_ros2_idl_dir}/${dir}/dds_/${name}_.idl)
  list(APPEND hammer_ros2_all_interfaces ${hammer_ros2_idl_dir}/${interface})
endforeach()
foreach(interface IN LISTS hammer_ros2_internal_interfaces)
  get_filename_component(dir ${interface} DIRECTORY)
  get_filename_component(name ${interface} NAME)
  list(APPEND hammer_ros2_idl_files ${hammer_ros2_internal_idl_dir}/${dir}/dds_/${name}_.idl)
  list(APPEND hammer_ros2_all_interfaces ${hammer_ros2_internal_idl_dir}/${interface})
endforeach()
# Shared with the tests (the Fast DDS peer generates its types from the same files).
set(HAMMER_ROS2_IDL_DIR ${hammer_ros2_idl_dir} PARENT_SCOPE)

# ------------------------------------------------------- idlc (Cyclone DDS types)
# -t: no XTypes type information in the descriptors, as ROS 2's rmw_cyclonedds
# sends none; peers then match on the type name alone, as ROS 2 nodes do.
set(hammer_ros2_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/cyclone)
set(hammer_ros2_gen_sources "")
foreach(path IN LISTS hammer_ros2_all_interfaces)
  get_filename_component(dir ${path} DIRECTORY)
  get_filename_component(root ${dir} DIRECTORY)
  get_filename_component(root ${root} DIRECTORY)
  file(RELATIVE_PATH dir ${root} ${dir})
  get_filename_component(name ${path} NAME)
  set(out ${hammer_ros2_gen_dir}/${dir}/dds_)
  # Every IDL file is a dependency: an included type that changes changes the code.
  add_custom_command(
    OUTPUT ${out}/${name}_.c ${out}/${name}_.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
    COMMAND ${HAMMER_IDLC} -t -x final -I ${hammer_ros2_idl_dir} -I ${hammer_ros2_internal_idl_dir} -o ${out}
      ${root}/${dir}/dds_/${name}_.idl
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
  src/execution.cpp
  src/group.cpp
  src/markers.cpp
  src/messages.cpp
  src/params.cpp
  src/recognition.cpp
  src/ros_args.cpp
  src/tf_bodies.cpp)
add_library(hammer::ros2 ALIAS hammer_ros2)
target_include_directories(hammer_ros2 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hammer_ros2
  PUBLIC hammer_tools hammer_live hammer_macarena hammer_skeleton hammer CycloneDDS::ddsc
  PRIVATE hammer_ros2_types yaml-cpp hammer_build_flags)



add_executable(hammer-ros2 src/main.cpp)
target_link_libraries(hammer-ros2 PRIVATE hammer_ros2 hammer_watch hammer_build_flags)
install(TARGETS hammer-ros2 RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# ROS 2's layout (component hammer_ros2), where `ros2 run hammer_ros2
# hammer-ros2` and `ros2 launch hammer_ros2 hammer.launch.py` find the node
# once the prefix is on AMENT_PREFIX_PATH (hammer_ros2/CMakeLists.txt builds
# the same from colcon).
install(TARGETS hammer-ros2 RUNTIME DESTINATION lib/hammer_ros2 COMPONENT hammer_ros2)
install(FILES hammer_ros2/launch/hammer.launch.py DESTINATION share/hammer_ros2/launch COMPONENT hammer_ros2)
install(FILES hammer_ros2/config/hammer.yaml DESTINATION share/hammer_ros2/config COMPONENT hammer_ros2)
# Under colcon, ament_package() installs the package.xml and registers the
# package in the ament index itself (HAMMER_ROS2_AMENT_PACKAGE, set by
# hammer_ros2/CMakeLists.txt); HAMMER's own build does both here.
if(NOT HAMMER_ROS2_AMENT_PACKAGE)
  install(FILES hammer_ros2/package.xml DESTINATION share/hammer_ros2 COMPONENT hammer_ros2)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/ament_index_hammer_ros2 "")
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ament_index_hammer_ros2 RENAME hammer_ros2
    DESTINATION share/ament_index/resource_index/packages COMPONENT hammer_ros2)
endif()

# ----------------------------------------------------------------------- tests
# The bridge is tested against an independent DDS implementation: a peer on
# Fast DDS whose types fastddsgen generates from the same IDL files. No
# -typeobject: Cyclone DDS 0.10 drops readers of Fast DDS writers that send
# XTypes type objects, and ROS 2's Fast DDS layer sends none either. -cs: IDL
# identifiers are case-insensitive, but ROS 2 names a field like its type
# (rmw_dds_common::msg::dds_::Gid_ gid_).
if(HAMMER_BUILD_TESTS OR HAMMER_BUILD_BENCHMARKS)
  find_package(fastrtps 2.9 REQUIRED)
  find_program(HAMMER_FASTDDSGEN fastddsgen REQUIRED)
  # fastddsgen writes every type of one run into one directory and includes
  # another package's type as "<pkg>/msg/dds_/<Type>_.h": the headers are
  # also copied into that layout so that those includes resolve. The
  # internal types run apart (their file names repeat ROS 2's: Gid_.h) and
  # are included through the tree only.
  set(peer_tree ${CMAKE_CURRENT_BINARY_DIR}/generated/fastdds_include)
  set(peer_sources "")
  foreach(set ros internal)
    if(set STREQUAL "ros")
      set(peer_flat ${CMAKE_CURRENT_BINARY_DIR}/generated/fastdds)
      set(root ${hammer_ros2_idl_dir})
      set(interfaces ${hammer_ros2_interfaces})
    else()
      set(peer_flat ${CMAKE_CURRENT_BINARY_DIR}/generated/fastdds_internal)
      set(root ${hammer_ros2_internal_idl_dir})
      set(interfaces ${hammer_ros2_internal_interfaces})
    endif()
    set(peer_outputs "")
    set(peer_copies "")
    set(peer_idl "")
    foreach(interface IN LISTS interfaces)
      get_filename_component(dir ${interface} DIRECTORY)
      get_filename_component(name ${interface} NAME)
      list(APPEND peer_idl ${root}/${dir}/dds_/${name}_.idl)
      foreach(suffix _.h _.cxx _PubSubTypes.h _PubSubTypes.cxx)
        list(APPEND peer_outputs ${peer_flat}/${name}${suffix})
      endforeach()
      list(APPEND peer_sources ${peer_flat}/${name}_.cxx ${peer_flat}/${name}_PubSubTypes.cxx)
      foreach(suffix _.h _PubSubTypes.h)
        list(APPEND peer_copies COMMAND ${CMAKE_COMMAND} -E copy ${peer_flat}/${name}${suffix}
          ${peer_tree}/${dir}/dds_/${name}${suffix})
      endforeach()
    endforeach()
    # A temporary directory per run: fastddsgen preprocesses each IDL into a
    # file named after it there, and both runs have a Gid_.idl, so two runs
    # sharing the system's temporary directory (ninja runs them side by side)
    # can read each other's.
    add_custom_command(
      OUTPUT ${peer_outputs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${peer_flat} ${peer_flat}.tmp
      COMMAND ${HAMMER_FASTDDSGEN} -replace -cs -I ${hammer_ros2_idl_dir} -I ${hammer_ros2_internal_idl_dir}
        -t ${peer_flat}.tmp -d ${peer_flat} ${peer_idl}
      ${peer_copies}
      DEPENDS ${hammer_ros2_idl_files}
      COMMENT "fastddsgen (Fast DDS types of the test peer, ${set})"
      VERBATIM)
  endforeach()
  set(peer_flat ${CMAKE_CURRENT_BINARY_DIR}/generated/fastdds)
  # The generated code alone, without compiling it: what clang-tidy needs
  # to read the tests (scripts/lint.sh).
  add_custom_target(hammer_ros2_fastdds_generated DEPENDS ${peer_sources})
  add_library(hammer_ros2_fastdds_types STATIC ${peer_sources})
  target_include_directories(hammer_ros2_fastdds_types PUBLIC ${peer_flat} ${peer_tree})
  target_link_libraries(hammer_ros2_fastdds_types PUBLIC fastrtps fastcdr)
  # Generated code: compiled as generated, without HAMMER's warning flags,
  # and at -O1, which halves its build time; the peer needs no speed.
  target_compile_options(hammer_ros2_fastdds_types PRIVATE -w -O1)
  set_target_properties(hammer_ros2_fastdds_types PROPERTIES CXX_STANDARD 17)

  # The peer: a Fast DDS participant on 127.0.0.1, typed writers and readers,
  # and the recording published as Azure Kinect markers.
  add_library(hammer_ros2_peer STATIC tests/fastdds_peer.cpp tests/bridge_process.cpp tests/robot_peer.cpp)
  target_include_directories(hammer_ros2_peer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_link_libraries(hammer_ros2_peer
    PUBLIC hammer_ros2_fastdds_types hammer_tools hammer_macarena hammer_skeleton hammer
    PRIVATE hammer_build_flags)
endif()

if(HAMMER_BUILD_TESTS)
  # Imported targets are local to the directory that found them.
  find_package(GTest REQUIRED)
  hammer_add_test(test_ros2_idl SOURCES tests/test_ros2_idl.cpp LIBS hammer LABELS ros2)
  target_compile_definitions(test_ros2_idl PRIVATE
    HAMMER_ROS2_IDL_DIR="${hammer_ros2_idl_dir}"
    HAMMER_ROS2_MSG_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  hammer_add_test(test_ros2_ros_args SOURCES tests/test_ros2_ros_args.cpp LIBS hammer_ros2 LABELS ros2)
  hammer_add_test(test_ros2_params SOURCES tests/test_ros2_params.cpp LIBS hammer_ros2 LABELS ros2)
  target_compile_definitions(test_ros2_params PRIVATE HAMMER_ROS2_PACKAGE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/hammer_ros2")
  hammer_add_test(test_ros2_tf_bodies SOURCES tests/test_ros2_tf_bodies.cpp LIBS hammer_ros2 hammer_ros2_types
    LABELS ros2)
  hammer_add_test(test_ros2_markers SOURCES tests/test_ros2_markers.cpp LIBS hammer_ros2 hammer_ros2_types LABELS ros2)
  # Both DDS implementations in one process, on 127.0.0.1.
  hammer_add_test(test_ros2_wire SOURCES tests/test_ros2_wire.cpp LIBS hammer_ros2 hammer_ros2_peer LABELS ros2)
  set_tests_properties(test_ros2_wire PROPERTIES TIMEOUT 60 ENVIRONMENT HAMMER_ROS2_DOMAIN=110)
  hammer_add_test(test_ros2_bridge SOURCES tests/test_ros2_bridge.cpp LIBS hammer_ros2_peer hammer_tools
    LABELS ros2)
  target_compile_definitions(test_ros2_bridge PRIVATE HAMMER_ROS2_BRIDGE="$<TARGET_FILE:hammer-ros2>"
    HAMMER_TRAIN="$<TARGET_FILE:hammer-train>")
  add_dependencies(test_ros2_bridge hammer-ros2 hammer-train)
  set_tests_properties(test_ros2_bridge PROPERTIES TIMEOUT 120 ENVIRONMENT HAMMER_ROS2_DOMAIN=150)
  # The closed loop through a robot the peer plays (--execute icub).
  hammer_add_test(test_ros2_execution SOURCES tests/test_ros2_execution.cpp LIBS hammer_ros2_peer hammer_tools
    LABELS ros2)
  target_compile_definitions(test_ros2_execution PRIVATE HAMMER_ROS2_BRIDGE="$<TARGET_FILE:hammer-ros2>")
  add_dependencies(test_ros2_execution hammer-ros2)
  set_tests_properties(test_ros2_execution PROPERTIES TIMEOUT 180 ENVIRONMENT HAMMER_ROS2_DOMAIN=160)
  hammer_add_test(test_ros2_ros4hri SOURCES tests/test_ros2_ros4hri.cpp LIBS hammer_ros2_peer hammer_tools
    LABELS ros2)
  target_compile_definitions(test_ros2_ros4hri PRIVATE HAMMER_ROS2_BRIDGE="$<TARGET_FILE:hammer-ros2>")
  add_dependencies(test_ros2_ros4hri hammer-ros2)
  set_tests_properties(test_ros2_ros4hri PROPERTIES TIMEOUT 120 ENVIRONMENT HAMMER_ROS2_DOMAIN=130)
  hammer_add_test(test_ros2_group SOURCES tests/test_ros2_group.cpp LIBS hammer_ros2 hammer_ros2_peer hammer_tools
    LABELS ros2)
  target_compile_definitions(test_ros2_group PRIVATE HAMMER_ROS2_BRIDGE="$<TARGET_FILE:hammer-ros2>")
  add_dependencies(test_ros2_group hammer-ros2)
  set_tests_properties(test_ros2_group PROPERTIES TIMEOUT 180 ENVIRONMENT HAMMER_ROS2_DOMAIN=140)
  # The node from the package's installed layout (component hammer_ros2), as ros2 launch starts it.
  set(hammer_ros2_prefix ${CMAKE_CURRENT_BINARY_DIR}/ros2_package_prefix)
  add_test(NAME hammer_ros2_package_install
    COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --component hammer_ros2 --prefix ${hammer_ros2_prefix})
  set_tests_properties(hammer_ros2_package_install PROPERTIES LABELS ros2 FIXTURES_SETUP hammer_ros2_package)
  hammer_add_test(test_ros2_node SOURCES tests/test_ros2_node.cpp LIBS hammer_ros2_peer LABELS ros2)
  target_compile_definitions(test_ros2_node PRIVATE HAMMER_ROS2_PREFIX="${hammer_ros2_prefix}")
  add_dependencies(test_ros2_node hammer-ros2)
  set_tests_properties(test_ros2_node PROPERTIES TIMEOUT 120 ENVIRONMENT HAMMER_ROS2_DOMAIN=120
    FIXTURES_REQUIRED hammer_ros2_package)
  # The packages as colcon sees them (docs/ros2.md, "What was verified without ROS 2"):
  # catkin_pkg (colcon-ros's parser) validates both package.xml files, and
  # hammer_ros2 configures with plain cmake and the system's ament_cmake
  # (Debian 12: ament-cmake, python3-catkin-pkg; the system interpreter,
  # where ament_package and catkin_pkg live). About 12 s, configuring only.
  find_program(HAMMER_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  # Looked for, not loaded: loading ament_cmake runs Python at configure time.
  find_file(HAMMER_AMENT_CMAKE_CONFIG ament_cmakeConfig.cmake PATHS /usr/share/ament_cmake/cmake NO_DEFAULT_PATH)
  if(HAMMER_SYSTEM_PYTHON3)
    add_test(NAME hammer_ros2_package_xml
      COMMAND ${HAMMER_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_ros2_packages.py
        ${CMAKE_CURRENT_SOURCE_DIR}/hammer_msgs ${CMAKE_CURRENT_SOURCE_DIR}/hammer_ros2)
    set_tests_properties(hammer_ros2_package_xml PROPERTIES LABELS ros2)
  endif()
  if(HAMMER_SYSTEM_PYTHON3 AND HAMMER_AMENT_CMAKE_CONFIG)
    add_test(NAME hammer_ros2_package_configure
      COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/hammer_ros2
        -DBINARY=${CMAKE_CURRENT_BINARY_DIR}/colcon_configure -DPYTHON=${HAMMER_SYSTEM_PYTHON3}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/configure_hammer_ros2.cmake)
    set_tests_properties(hammer_ros2_package_configure PROPERTIES LABELS ros2 TIMEOUT 300)
  endif()
  # What --loopback leaves reachable, read from the running bridge's sockets.
  hammer_add_test(test_ros2_sockets SOURCES tests/test_ros2_sockets.cpp LABELS ros2)
  target_compile_definitions(test_ros2_sockets PRIVATE HAMMER_ROS2_BRIDGE="$<TARGET_FILE:hammer-ros2>")
  add_dependencies(test_ros2_sockets hammer-ros2)
  set_tests_properties(test_ros2_sockets PROPERTIES TIMEOUT 60 ENVIRONMENT HAMMER_ROS2_DOMAIN=160)
  add_test(NAME hammer_ros2_help COMMAND hammer-ros2 --help)
  set_tests_properties(hammer_ros2_help PROPERTIES LABELS ros2
    PASS_REGULAR_EXPRESSION "hammer_msgs/msg/Event.*QoS: reliable")
endif()

if(HAMMER_BUILD_BENCHMARKS)
  # Latency from a MarkerArray to its events, against hammer-live's path (scripts/bench.sh).
  find_package(benchmark REQUIRED)
  add_executable(bench_ros2 benchmarks/bench_ros2.cpp)
  target_link_libraries(bench_ros2 PRIVATE hammer_ros2 hammer_ros2_peer benchmark::benchmark hammer_build_flags)
  # Groups of bridges as processes: failover at the default lease, latency with three bridges
  # against one, bodies per bridge (docs/ros2.md, "Several computers: measured").
  add_executable(bench_ros2_group benchmarks/bench_ros2_group.cpp)
  target_link_libraries(bench_ros2_group PRIVATE hammer_ros2 hammer_ros2_peer benchmark::benchmark hammer_build_flags)
  target_compile_definitions(bench_ros2_group PRIVATE HAMMER_ROS2_BRIDGE="$<TARGET_FILE:hammer-ros2>")
  add_dependencies(bench_ros2_group hammer-ros2)
  # The closed loop's command -> robot state -> next command, over ROS 2 and in-process.
  add_executable(bench_ros2_execution benchmarks/bench_ros2_execution.cpp)
  target_link_libraries(bench_ros2_execution PRIVATE hammer_ros2 hammer_ros2_peer benchmark::benchmark
    hammer_build_flags)
endif()

