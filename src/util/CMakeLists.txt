# Text formatting shared by hammer-eval's reports and the examples' plots
# (internal, never installed).
add_library(hammer_format STATIC format.cpp)
target_include_directories(hammer_format PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
target_link_libraries(hammer_format PRIVATE hammer_build_flags)
set_target_properties(hammer_format PROPERTIES POSITION_INDEPENDENT_CODE ON)
