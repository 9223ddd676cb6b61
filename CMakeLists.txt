cmake_minimum_required(VERSION 3.16)

# The one version number lives in include/hammer/version.hpp.
file(STRINGS include/hammer/version.hpp hammer_version_lines REGEX "#define HAMMER_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(line IN LISTS hammer_version_lines)
  if(line MATCHES "#define HAMMER_VERSION_(MAJOR|MINOR|PATCH) ([0-9]+)")
    set(HAMMER_VERSION_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
  endif()
endforeach()

project(hammer
  VERSION ${HAMMER_VERSION_MAJOR}.${HAMMER_VERSION_MINOR}.${HAMMER_VERSION_PATCH}
  DESCRIPTION "Hierarchical Attentive Multiple Models for Execution and Recognition"
  LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(HAMMER_TOP_LEVEL ON)
else()
  set(HAMMER_TOP_LEVEL OFF)
endif()

option(HAMMER_BUILD_TESTS "Build the unit tests" ${HAMMER_TOP_LEVEL})
option(HAMMER_BUILD_EXAMPLES "Build the examples (Macarena, Nao, iCub)" ${HAMMER_TOP_LEVEL})
option(HAMMER_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${HAMMER_TOP_LEVEL})
option(HAMMER_BUILD_TOOLS "Build the evaluation tool (hammer-eval)" ${HAMMER_TOP_LEVEL})
option(HAMMER_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(HAMMER_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
set(HAMMER_SANITIZE "" CACHE STRING "Sanitizers to build with: empty, 'address;undefined' or 'thread'")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
find_package(Threads REQUIRED)
find_package(Boost 1.66 REQUIRED COMPONENTS thread)

# Flags every HAMMER target gets; kept on an interface target, never global.
add_library(hammer_build_flags INTERFACE)
target_compile_features(hammer_build_flags INTERFACE cxx_std_17)
target_compile_options(hammer_build_flags INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>
  $<$<AND:$<BOOL:${HAMMER_WARNINGS_AS_ERRORS}>,$<CXX_COMPILER_ID:GNU,Clang>>:-Werror>)
if(HAMMER_SANITIZE)
  list(JOIN HAMMER_SANITIZE "," hammer_sanitizers)
  target_compile_options(hammer_build_flags INTERFACE -fsanitize=${hammer_sanitizers} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(hammer_build_flags INTERFACE -fsanitize=${hammer_sanitizers})
endif()

# ---------------------------------------------------------------- core library
add_library(hammer
  src/aspect_key.cpp
  src/core.cpp
  src/dictionary.cpp
  src/errors.cpp
  src/fork_join_pool.cpp
  src/models.cpp
  src/version.cpp)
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
  src/skeleton/angles.cpp
  src/skeleton/features.cpp
  src/skeleton/readers.cpp
  src/skeleton/skeleton.cpp
  src/skeleton/writer.cpp)
add_library(hammer_skeleton ${HAMMER_SKELETON_SOURCES})
add_library(hammer::skeleton ALIAS hammer_skeleton)
set_target_properties(hammer_skeleton PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME skeleton POSITION_INDEPENDENT_CODE ON)
target_include_directories(hammer_skeleton PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hammer_skeleton PUBLIC hammer PRIVATE $<BUILD_INTERFACE:hammer_build_flags>)

# -------------------------------------------------------------------- install
include(CMakePackageConfigHelpers)
# The libraries, headers and package files form the "hammer" component;
# programs (examples, tools) install with the default component.
install(TARGETS hammer hammer_skeleton EXPORT hammerTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT hammer
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT hammer
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT hammer)
install(DIRECTORY include/hammer DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT hammer)
install(EXPORT hammerTargets NAMESPACE hammer:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hammer
  COMPONENT hammer)
configure_package_config_file(cmake/hammerConfig.cmake.in
  ${PROJECT_BINARY_DIR}/hammerConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hammer)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hammerConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/hammerConfig.cmake ${PROJECT_BINARY_DIR}/hammerConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hammer COMPONENT hammer)

# ------------------------------------------------------------------- examples
if(HAMMER_BUILD_EXAMPLES)
  add_executable(hammer_hello examples/hello_pairs.cpp)
  target_link_libraries(hammer_hello PRIVATE hammer hammer_build_flags)
  # MACARENA-EXAMPLES (targets of examples/macarena go here)
  # Code shared by the Nao and iCub Macarena examples.
  add_library(hammer_macarena STATIC
    examples/macarena/confidence.cpp
    examples/macarena/dance.cpp
    examples/macarena/macarena.cpp
    examples/macarena/runner.cpp
    examples/macarena/svg_plot.cpp)
  target_include_directories(hammer_macarena PUBLIC ${PROJECT_SOURCE_DIR}/examples)
  target_link_libraries(hammer_macarena PUBLIC hammer_skeleton PRIVATE hammer_build_flags)
  target_compile_definitions(hammer_macarena PRIVATE
    HAMMER_MACARENA_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data")
  add_library(hammer_macarena_nao STATIC
    examples/macarena/nao/nao_kinematics.cpp
    examples/macarena/nao/nao_models.cpp)
  target_link_libraries(hammer_macarena_nao PUBLIC hammer_macarena PRIVATE hammer_build_flags)
  add_executable(hammer_nao_macarena examples/nao_macarena.cpp)
  target_link_libraries(hammer_nao_macarena PRIVATE hammer_macarena_nao hammer_build_flags)
  install(TARGETS hammer_nao_macarena RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # The synthetic recordings (examples/data) and their generator.
  add_library(hammer_macarena_human STATIC examples/macarena/human_model.cpp)
  target_link_libraries(hammer_macarena_human PUBLIC hammer_macarena PRIVATE hammer_build_flags)
  add_executable(hammer_generate_recording examples/macarena/generate_recording.cpp)
  target_link_libraries(hammer_generate_recording PRIVATE hammer_macarena_human hammer_build_flags)
  # The iCub: instructions, Interpreter with a simulated arm backend, the shared forward model.
  add_library(hammer_macarena_icub STATIC
    examples/macarena/icub/icub_kinematics.cpp
    examples/macarena/icub/icub_models.cpp
    examples/macarena/icub/interpreter.cpp)
  target_link_libraries(hammer_macarena_icub PUBLIC hammer_macarena PRIVATE hammer_build_flags)
  add_executable(hammer_icub_macarena examples/icub_macarena.cpp)
  target_link_libraries(hammer_icub_macarena PRIVATE hammer_macarena_icub hammer_build_flags)
  install(TARGETS hammer_icub_macarena RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# ---------------------------------------------------------------------- tools
if(HAMMER_BUILD_TOOLS)
  # EVAL-TOOL (hammer-eval goes here)
  # Gesture models (HAMMER pairs + decision layer), metrics and reports.
  add_library(hammer_gestures STATIC
    tools/eval/gestures.cpp
    tools/eval/metrics.cpp
    tools/eval/report.cpp)
  add_library(hammer::gestures ALIAS hammer_gestures)
  target_include_directories(hammer_gestures PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/tools/eval>)
  target_link_libraries(hammer_gestures PUBLIC hammer_skeleton hammer PRIVATE hammer_build_flags)
  add_executable(hammer-eval tools/eval/main.cpp)
  target_link_libraries(hammer-eval PRIVATE hammer_gestures hammer_build_flags)
  install(TARGETS hammer-eval RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# ---------------------------------------------------------------------- tests
if(HAMMER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)

  # hammer_add_test(<name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>])
  function(hammer_add_test name)
    cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
    add_executable(${name} ${T_SOURCES})
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main hammer_build_flags)
    target_compile_definitions(${name} PRIVATE
      HAMMER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      HAMMER_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
    add_test(NAME ${name} COMMAND ${name})
    if(T_LABELS)
      set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
    endif()
  endfunction()

  hammer_add_test(test_state SOURCES tests/test_state.cpp LIBS hammer LABELS core)
  hammer_add_test(test_aspect_key SOURCES tests/test_aspect_key.cpp LIBS hammer LABELS core)
  hammer_add_test(test_errors SOURCES tests/test_errors.cpp LIBS hammer LABELS core)
  hammer_add_test(test_models SOURCES tests/test_models.cpp LIBS hammer LABELS core)
  hammer_add_test(test_core SOURCES tests/test_core.cpp LIBS hammer LABELS "core;concurrency")
  hammer_add_test(test_core_hierarchy SOURCES tests/test_core_hierarchy.cpp LIBS hammer LABELS "core;concurrency")
  hammer_add_test(test_core_errors SOURCES tests/test_core_errors.cpp LIBS hammer LABELS "core;concurrency")
  hammer_add_test(test_core_queue SOURCES tests/test_core_queue.cpp LIBS hammer LABELS "core;concurrency")
  hammer_add_test(test_paper_figure3 SOURCES tests/test_paper_figure3.cpp LIBS hammer LABELS core)
  hammer_add_test(test_core_allocations SOURCES tests/test_core_allocations.cpp LIBS hammer LABELS core)
  hammer_add_test(test_fork_join_pool SOURCES tests/test_fork_join_pool.cpp LIBS hammer LABELS "core;concurrency")
  # SKELETON-TESTS (tests of the skeleton library go here)
  hammer_add_test(test_skeleton SOURCES tests/test_skeleton.cpp LIBS hammer_skeleton LABELS skeleton)
  hammer_add_test(test_readers SOURCES tests/test_readers.cpp LIBS hammer_skeleton LABELS skeleton)
  hammer_add_test(test_writer SOURCES tests/test_writer.cpp LIBS hammer_skeleton LABELS skeleton)
  hammer_add_test(test_angles SOURCES tests/test_angles.cpp LIBS hammer_skeleton LABELS skeleton)
  # MACARENA-TESTS (tests of the Macarena example go here)
  hammer_add_test(test_macarena_confidence SOURCES tests/test_macarena_confidence.cpp
    LIBS hammer_macarena LABELS macarena)
  hammer_add_test(test_dance_fsm SOURCES tests/test_dance_fsm.cpp
    LIBS hammer_macarena LABELS "macarena;concurrency")
  hammer_add_test(test_nao_kinematics SOURCES tests/test_nao_kinematics.cpp
    LIBS hammer_macarena_nao LABELS macarena)
  hammer_add_test(test_macarena_recognition SOURCES tests/test_macarena_recognition.cpp
    LIBS hammer_macarena_nao LABELS "macarena;concurrency")
  hammer_add_test(test_human_model SOURCES tests/test_human_model.cpp
    LIBS hammer_macarena_human LABELS macarena)
  hammer_add_test(test_recording_generator SOURCES tests/test_recording_generator.cpp
    LIBS hammer_macarena_human LABELS macarena)
  target_compile_definitions(test_recording_generator PRIVATE
    HAMMER_GENERATOR="$<TARGET_FILE:hammer_generate_recording>")
  add_dependencies(test_recording_generator hammer_generate_recording)
  hammer_add_test(test_icub SOURCES tests/test_icub.cpp
    LIBS hammer_macarena_icub LABELS "macarena;concurrency")
  hammer_add_test(test_icub_macarena SOURCES tests/test_icub_macarena.cpp
    LIBS hammer_macarena_icub LABELS "macarena;concurrency")
  add_test(NAME icub_macarena_example COMMAND hammer_icub_macarena --quiet)
  set_tests_properties(icub_macarena_example PROPERTIES LABELS macarena
    PASS_REGULAR_EXPRESSION "Macarena performances detected: 3 \\(the recording contains 3\\)")
  # EVAL-TESTS (tests of hammer-eval go here)
  hammer_add_test(test_features SOURCES tests/test_features.cpp LIBS hammer_skeleton LABELS skeleton)
  if(TARGET hammer_gestures)
    hammer_add_test(test_eval_metrics SOURCES tests/test_eval_metrics.cpp LIBS hammer_gestures LABELS eval)
    hammer_add_test(test_eval_gestures SOURCES tests/test_eval_gestures.cpp LIBS hammer_gestures LABELS eval)
    hammer_add_test(test_eval_development SOURCES tests/test_eval_development.cpp LIBS hammer_gestures
      LABELS "eval;data")
  endif()
  # RELIABILITY-TESTS (fault injection, overload, bad inputs go here)
  # Fault injection and overload run the Core on 1, 2 and 4 threads; TSan runs them too.
  hammer_add_test(test_core_faults SOURCES tests/test_core_faults.cpp LIBS hammer LABELS "reliability;concurrency")
  hammer_add_test(test_core_overload SOURCES tests/test_core_overload.cpp LIBS hammer LABELS "reliability;concurrency")
  set_tests_properties(test_core_faults test_core_overload PROPERTIES TIMEOUT 900)
  hammer_add_test(test_fuzz_regressions SOURCES tests/test_fuzz_regressions.cpp LIBS hammer_skeleton hammer LABELS reliability)
  target_include_directories(test_fuzz_regressions PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
  # The soak program (not a test): hammer_soak --steps 1000000 --pairs 100 (docs/reliability.md).
  add_executable(hammer_soak tools/soak/soak.cpp)
  target_link_libraries(hammer_soak PRIVATE hammer hammer_build_flags)

  # A consumer project that finds the installed package and links hammer::hammer.
  set(hammer_stage ${PROJECT_BINARY_DIR}/consumer-stage)
  add_test(NAME package_install
    COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${hammer_stage} --component hammer)
  add_test(NAME package_consumer
    COMMAND ${CMAKE_CTEST_COMMAND}
      --build-and-test ${PROJECT_SOURCE_DIR}/tests/find_package ${PROJECT_BINARY_DIR}/consumer-build
      --build-generator ${CMAKE_GENERATOR}
      --build-options -DCMAKE_PREFIX_PATH=${hammer_stage} -DCMAKE_BUILD_TYPE=Release
      --test-command consumer)
  set_tests_properties(package_install PROPERTIES FIXTURES_SETUP hammer_package LABELS package)
  set_tests_properties(package_consumer PROPERTIES FIXTURES_REQUIRED hammer_package LABELS package)
endif()

# ----------------------------------------------------------------- benchmarks
if(HAMMER_BUILD_BENCHMARKS)
  # BENCHMARKS (Google Benchmark programs go here)
  find_package(benchmark REQUIRED)
  # Optional reference peer for the fork-join (Debian: libtbb-dev); never a library dependency.
  find_package(TBB CONFIG QUIET)
  # -O2 whatever the build type; no fused multiply-add and no errno checks, so
  # that the Core's models and the hand-written floors run identical
  # floating-point operations (their results are compared bit for bit).
  set(hammer_bench_options -O2 -ffp-contract=off -fno-math-errno)
  add_executable(bench_core benchmarks/bench_core.cpp benchmarks/alloc_counter.cpp)
  target_link_libraries(bench_core PRIVATE hammer benchmark::benchmark hammer_build_flags)
  if(TBB_FOUND)
    target_link_libraries(bench_core PRIVATE TBB::tbb)
    target_compile_definitions(bench_core PRIVATE HAMMER_BENCH_HAVE_TBB)
  endif()
  add_executable(bench_latency benchmarks/bench_latency.cpp)
  target_link_libraries(bench_latency PRIVATE hammer benchmark::benchmark hammer_build_flags)
  add_executable(bench_readers benchmarks/bench_readers.cpp)
  target_link_libraries(bench_readers PRIVATE hammer_skeleton hammer benchmark::benchmark hammer_build_flags)
  target_compile_definitions(bench_readers PRIVATE HAMMER_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  foreach(bench IN ITEMS bench_core bench_latency bench_readers)
    target_compile_options(${bench} PRIVATE ${hammer_bench_options})
  endforeach()
endif()

# -------------------------------------------------------------------- fuzzers
if(HAMMER_BUILD_FUZZERS)
  # FUZZERS (libFuzzer targets go here)
  # One libFuzzer target per reader plus one for State; scripts/fuzz.sh builds
  # them with -DHAMMER_SANITIZE="address;undefined" and runs each for a bounded time.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HAMMER_BUILD_FUZZERS needs clang++ (libFuzzer)")
  endif()
  # Coverage instrumentation for the libraries under test; the targets add the driver.
  target_compile_options(hammer_build_flags INTERFACE -fsanitize=fuzzer-no-link)
  foreach(hammer_fuzz_target csv_reader msrc12_reader precog_reader tagstream state)
    add_executable(fuzz_${hammer_fuzz_target} fuzz/fuzz_${hammer_fuzz_target}.cpp)
    target_link_libraries(fuzz_${hammer_fuzz_target} PRIVATE hammer_skeleton hammer hammer_build_flags)
    target_link_options(fuzz_${hammer_fuzz_target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

# ------------------------------------------------------------ ROS 2 bridge
# hammer_ros2 and hammer-ros2 on Cyclone DDS (ros2/CMakeLists.txt, docs/ros2.md).
find_package(CycloneDDS 0.10 QUIET)
option(HAMMER_WITH_ROS2 "Build the ROS 2 bridge (needs Cyclone DDS; its tests need Fast DDS)" ${CycloneDDS_FOUND})
if(HAMMER_WITH_ROS2)
  add_subdirectory(ros2)
endif()
