# The programs beside the library: the evaluation tool (hammer-eval), the
# learning tool (hammer-train) and the soak program.
add_subdirectory(eval)
add_subdirectory(train)
add_subdirectory(soak)
# hammer-live needs the Macarena example's recogniser; common/ is what it
# shares with hammer-ros2.
if(HAMMER_BUILD_LIVE AND HAMMER_BUILD_EXAMPLES)
  add_subdirectory(live)
  add_subdirectory(common)
endif()
