# Gesture pairs learned from demonstrations: model file, Core pairs, the
# probabilistic confidence mode, learning (docs/learning.md). Boost + std only.
add_library(hammer_learned
  detector.cpp
  model_file.cpp
  pairs.cpp
  posterior.cpp
  recogniser.cpp
  training.cpp)
add_library(hammer::learned ALIAS hammer_learned)
set_target_properties(hammer_learned PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME learned POSITION_INDEPENDENT_CODE ON)
target_include_directories(hammer_learned PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hammer_learned PUBLIC hammer_skeleton hammer PRIVATE $<BUILD_INTERFACE:hammer_build_flags>)
install(TARGETS hammer_learned EXPORT hammerTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT hammer
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT hammer
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT hammer)
