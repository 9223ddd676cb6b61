# hammer-eval: gesture models (HAMMER pairs + decision layer), metrics and reports.
add_library(hammer_gestures STATIC
  gestures.cpp
  metrics.cpp
  report.cpp)
add_library(hammer::gestures ALIAS hammer_gestures)
target_include_directories(hammer_gestures PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(hammer_gestures PUBLIC hammer_skeleton hammer PRIVATE hammer_build_flags)
add_executable(hammer-eval main.cpp)
target_link_libraries(hammer-eval PRIVATE hammer_gestures hammer_build_flags)
install(TARGETS hammer-eval RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
