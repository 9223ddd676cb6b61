# ---------------------------------------------------------------- core library
add_library(hammer
  aspect_key.cpp
  child_reset.cpp
  core.cpp
  dictionary.cpp
  errors.cpp
  fork_join_pool.cpp
  models.cpp
  state.cpp
  schedule.cpp
  step_runner.cpp
  typed_pair.cpp
  version.cpp)
add_library(hammer::hammer ALIAS hammer)
set_target_properties(hammer PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME hammer POSITION_INDEPENDENT_CODE ON)
target_include_directories(hammer PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(hammer PUBLIC cxx_std_17)
target_link_libraries(hammer PUBLIC Boost::boost Threads::Threads PRIVATE Boost::thread $<BUILD_INTERFACE:hammer_build_flags>)

# ------------------------------------------------------------ skeleton library
# Kinect skeleton recordings and the arm-angle State; the core never depends on it.
set(HAMMER_SKELETON_SOURCES
  skeleton/angles.cpp
  skeleton/features.cpp
  skeleton/readers.cpp
  skeleton/skeleton.cpp
  skeleton/writer.cpp)
add_library(hammer_skeleton ${HAMMER_SKELETON_SOURCES})
add_library(hammer::skeleton ALIAS hammer_skeleton)
set_target_properties(hammer_skeleton PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME skeleton POSITION_INDEPENDENT_CODE ON)
target_include_directories(hammer_skeleton PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hammer_skeleton PUBLIC hammer PRIVATE $<BUILD_INTERFACE:hammer_build_flags>)


# Learned gesture pairs (hammer::learned), on top of the skeleton library.
add_subdirectory(learned)
# Text formatting shared by the tools' reports and the examples' plots (internal).
add_subdirectory(util)
