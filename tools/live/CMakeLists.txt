# hammer-live (installed), the Macarena model bank it runs per body, and
# their tests, soak and benchmarks.
add_library(hammer_live_macarena STATIC macarena_bank.cpp soak.cpp)
target_include_directories(hammer_live_macarena PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${PROJECT_SOURCE_DIR}/tools/common)
target_link_libraries(hammer_live_macarena PUBLIC hammer_live hammer_macarena_nao PRIVATE hammer_build_flags)

add_executable(hammer-live main.cpp)
target_link_libraries(hammer-live PRIVATE hammer_live_common hammer_build_flags)
install(TARGETS hammer-live RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The soak program: hammer_live_soak --minutes 60 --bodies 4 (docs/live.md);
# ctest runs a short one.
add_executable(hammer_live_soak soak_live.cpp)
target_link_libraries(hammer_live_soak PRIVATE hammer_live_common hammer_build_flags)
