# Configures ros2/hammer_ros2 with plain cmake, as colcon's cmake step runs
# it (the package directory as the source, a build directory of its own,
# ament_cmake from the system), and checks what ament_package() and the
# HAMMER tree generate: the ament index entry that `ros2 run` and `ros2
# launch` look up, and the install rules of the node and its files.
#
#   cmake -DSOURCE=ros2/hammer_ros2 -DBINARY=DIR -DPYTHON=/usr/bin/python3 -P configure_hammer_ros2.cmake

file(REMOVE_RECURSE ${BINARY})
execute_process(
  COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${BINARY} -G Ninja -DPython3_EXECUTABLE=${PYTHON}
    -DCMAKE_INSTALL_PREFIX=${BINARY}/install
  RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "hammer_ros2 does not configure:\n${output}")
endif()
set(index ${BINARY}/ament_cmake_index/share/ament_index/resource_index)
foreach(entry packages/hammer_ros2 package_run_dependencies/hammer_ros2)
  if(NOT EXISTS ${index}/${entry})
    message(FATAL_ERROR "ament_package() wrote no ${entry} in the ament index")
  endif()
endforeach()
file(READ ${index}/package_run_dependencies/hammer_ros2 run)
if(NOT run MATCHES "hammer_msgs")
  message(FATAL_ERROR "the run dependencies in the ament index lack hammer_msgs: ${run}")
endif()
file(READ ${BINARY}/hammer/ros2/cmake_install.cmake rules)
foreach(destination lib/hammer_ros2 share/hammer_ros2/launch share/hammer_ros2/config)
  string(FIND "${rules}" "${destination}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "no install rule into ${destination}")
  endif()
endforeach()
# ament_package() installs package.xml and the index entry; the tree must not install them a second time.
string(FIND "${rules}" "share/ament_index/resource_index/packages" twice)
if(NOT twice EQUAL -1)
  message(FATAL_ERROR "the tree installs the ament index entry that ament_package() installs")
endif()
file(READ ${BINARY}/cmake_install.cmake own)
foreach(file package.xml share/ament_index/resource_index/packages)
  string(FIND "${own}" "${file}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "ament_package() installs no ${file}")
  endif()
endforeach()
message(STATUS "hammer_ros2 configures as colcon runs it; the index and the install rules are there")
