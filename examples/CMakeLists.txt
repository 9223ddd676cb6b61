# The examples: a first pair, the Macarena recogniser and the Nao and iCub
# robots that perform what it recognises.
add_executable(hammer_hello hello_pairs.cpp)
target_link_libraries(hammer_hello PRIVATE hammer hammer_build_flags)

# Code shared by the Nao and iCub Macarena examples.
add_library(hammer_macarena STATIC
  macarena/confidence.cpp
  macarena/dance.cpp
  macarena/imitation.cpp
  macarena/macarena.cpp
  macarena/recogniser.cpp
  macarena/robot_arm.cpp
  macarena/runner.cpp
  macarena/svg_plot.cpp)
target_include_directories(hammer_macarena PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hammer_macarena PUBLIC hammer_skeleton PRIVATE hammer_format hammer_build_flags)
target_compile_definitions(hammer_macarena PRIVATE
  HAMMER_MACARENA_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

add_library(hammer_macarena_nao STATIC
  macarena/nao/nao_kinematics.cpp
  macarena/nao/nao_models.cpp
  macarena/nao/nao_trajectory.cpp)
target_link_libraries(hammer_macarena_nao PUBLIC hammer_macarena PRIVATE hammer_build_flags)
add_executable(hammer_nao_macarena nao_macarena.cpp)
target_link_libraries(hammer_nao_macarena PRIVATE hammer_macarena_nao hammer_build_flags)
install(TARGETS hammer_nao_macarena RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The synthetic recordings (examples/data) and their generator.
add_library(hammer_macarena_human STATIC macarena/human_model.cpp)
target_link_libraries(hammer_macarena_human PUBLIC hammer_macarena PRIVATE hammer_build_flags)
add_executable(hammer_generate_recording macarena/generate_recording.cpp)
target_link_libraries(hammer_generate_recording PRIVATE hammer_macarena_human hammer_build_flags)

# The iCub: pose instructions and the forward model the ten pairs share, over hammer::icub.
add_library(hammer_macarena_icub STATIC
  macarena/icub/icub_imitation.cpp
  macarena/icub/icub_kinematics.cpp
  macarena/icub/icub_models.cpp)
target_link_libraries(hammer_macarena_icub PUBLIC hammer_macarena hammer_icub PRIVATE hammer_build_flags)
add_executable(hammer_icub_macarena icub_macarena.cpp)
target_link_libraries(hammer_icub_macarena PRIVATE hammer_macarena_icub hammer_build_flags)
install(TARGETS hammer_icub_macarena RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
