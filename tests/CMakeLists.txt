# GoogleTest programs, one per unit, registered with ctest. Labels pick
# subsets: core, concurrency (TSan runs these), skeleton, macarena, eval,
# data, reliability, package.
find_package(GTest REQUIRED)
# Every JSON output is parsed in the tests by an independent reader.
# hammer_add_test() is also called from ros2/ and python/: the target must be
# seen there (tools/common may have found it first, for the live view).
if(NOT TARGET nlohmann_json::nlohmann_json)
  find_package(nlohmann_json REQUIRED)
  set_target_properties(nlohmann_json::nlohmann_json PROPERTIES IMPORTED_GLOBAL TRUE)
endif()

# hammer_add_test(<name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>])
# SOURCES are relative to this folder.
function(hammer_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json
    hammer_build_flags)
  target_compile_definitions(${name} PRIVATE
    HAMMER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HAMMER_SHARED_DATA_DIR="${HAMMER_DATA_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  if(T_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()

# ------------------------------------------------------------------ core
hammer_add_test(test_state SOURCES test_state.cpp LIBS hammer LABELS core concurrency)
hammer_add_test(test_aspect_key SOURCES test_aspect_key.cpp LIBS hammer LABELS core)
hammer_add_test(test_errors SOURCES test_errors.cpp LIBS hammer LABELS core)
hammer_add_test(test_format SOURCES test_format.cpp LIBS hammer_format LABELS core)
# A decimal-comma locale (de_DE.UTF-8) compiled into the build tree, so that
# the tests of locale independence run on a machine that has no such locale
# installed (a fresh Debian has none; localedef reads the definitions of
# Debian's locales package). The tests that set LOCPATH to it find it.
find_program(HAMMER_LOCALEDEF localedef)
if(HAMMER_LOCALEDEF AND EXISTS /usr/share/i18n/locales/de_DE)
  set(hammer_locales ${CMAKE_BINARY_DIR}/locales)
  file(MAKE_DIRECTORY ${hammer_locales})
  add_test(NAME locale_decimal_comma COMMAND ${HAMMER_LOCALEDEF} -i de_DE -f UTF-8 ${hammer_locales}/de_DE.UTF-8)
  set_tests_properties(locale_decimal_comma PROPERTIES FIXTURES_SETUP hammer_decimal_comma LABELS core)
  set_property(GLOBAL PROPERTY HAMMER_TEST_LOCPATH ${hammer_locales})
endif()
# hammer_add_test_locale(<test>): <test> runs with that locale on LOCPATH, where it is made.
function(hammer_add_test_locale name)
  get_property(locales GLOBAL PROPERTY HAMMER_TEST_LOCPATH)
  if(locales)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT LOCPATH=${locales} FIXTURES_REQUIRED hammer_decimal_comma)
  endif()
endfunction()
hammer_add_test_locale(test_format)
hammer_add_test(test_models SOURCES test_models.cpp LIBS hammer LABELS core)
hammer_add_test(test_core SOURCES test_core.cpp LIBS hammer LABELS "core;concurrency")
hammer_add_test(test_core_hierarchy SOURCES test_core_hierarchy.cpp LIBS hammer LABELS "core;concurrency")
hammer_add_test(test_core_errors SOURCES test_core_errors.cpp LIBS hammer LABELS "core;concurrency")
hammer_add_test(test_core_queue SOURCES test_core_queue.cpp LIBS hammer LABELS "core;concurrency")
hammer_add_test(test_core_update_rules SOURCES test_core_update_rules.cpp LIBS hammer LABELS "core;concurrency")
hammer_add_test(test_paper_figure3 SOURCES test_paper_figure3.cpp LIBS hammer LABELS core)
hammer_add_test(test_paper_figure3_listing SOURCES test_paper_figure3_listing.cpp LIBS hammer LABELS core)
hammer_add_test(test_core_allocations SOURCES test_core_allocations.cpp LIBS hammer LABELS core)
hammer_add_test(test_typed_pair SOURCES test_typed_pair.cpp LIBS hammer LABELS "core;concurrency")
hammer_add_test(test_typed_pair_family SOURCES test_typed_pair_family.cpp LIBS hammer LABELS "core;concurrency")
hammer_add_test(test_fork_join_pool SOURCES test_fork_join_pool.cpp LIBS hammer LABELS "core;concurrency")
hammer_add_test(test_core_attention SOURCES test_core_attention.cpp LIBS hammer LABELS "core;concurrency")
hammer_add_test(test_core_execution SOURCES test_core_execution.cpp LIBS hammer LABELS "core;concurrency")

# -------------------------------------------------------------- skeleton
hammer_add_test(test_skeleton SOURCES test_skeleton.cpp LIBS hammer_skeleton LABELS skeleton)
hammer_add_test(test_readers SOURCES test_readers.cpp LIBS hammer_skeleton LABELS skeleton)
hammer_add_test(test_writer SOURCES test_writer.cpp LIBS hammer_skeleton LABELS skeleton)
hammer_add_test(test_angles SOURCES test_angles.cpp LIBS hammer_skeleton LABELS skeleton)
hammer_add_test(test_features SOURCES test_features.cpp LIBS hammer_skeleton LABELS skeleton)
hammer_add_test(test_learned SOURCES test_learned.cpp LIBS hammer_learned LABELS "learned;concurrency")
hammer_add_test_locale(test_learned)

# ---------------------------------------- the Macarena library, Nao, iCub
hammer_add_test(test_macarena_confidence SOURCES test_macarena_confidence.cpp
  LIBS hammer_macarena LABELS macarena)
hammer_add_test(test_dance_fsm SOURCES test_dance_fsm.cpp
  LIBS hammer_macarena LABELS "macarena;concurrency")
hammer_add_test(test_nao_kinematics SOURCES test_nao_kinematics.cpp
  LIBS hammer_macarena LABELS macarena)
hammer_add_test(test_macarena_recognition SOURCES test_macarena_recognition.cpp
  LIBS hammer_macarena LABELS "macarena;concurrency")
hammer_add_test(test_human_model SOURCES test_human_model.cpp
  LIBS hammer_macarena LABELS macarena)
hammer_add_test(test_icub SOURCES test_icub.cpp
  LIBS hammer_macarena LABELS "macarena;concurrency")
hammer_add_test(test_icub_library SOURCES test_icub_library.cpp
  LIBS hammer_icub LABELS macarena)
hammer_add_test(test_dynamic_arm SOURCES test_dynamic_arm.cpp
  LIBS hammer_icub LABELS macarena)
hammer_add_test(test_closed_loop SOURCES test_closed_loop.cpp
  LIBS hammer_macarena hammer_macarena_main LABELS "macarena;concurrency")
hammer_add_test(test_icub_imitation SOURCES test_icub_imitation.cpp
  LIBS hammer_macarena LABELS "macarena;concurrency")
hammer_add_test(test_icub_macarena SOURCES test_icub_macarena.cpp
  LIBS hammer_macarena LABELS "macarena;concurrency")
# The plots are looked at as images: rendered by rsvg-convert (librsvg2-bin),
# the PNG read back with zlib (tests/support/rendered_svg.hpp).
find_package(ZLIB REQUIRED)
hammer_add_test(test_svg_plot SOURCES test_svg_plot.cpp LIBS hammer_macarena ZLIB::ZLIB LABELS "macarena;plots")
# ------------------------------------------------- the example programs
if(HAMMER_BUILD_EXAMPLES)
  hammer_add_test(test_recording_generator SOURCES test_recording_generator.cpp
    LIBS hammer_macarena LABELS macarena)
  target_compile_definitions(test_recording_generator PRIVATE
    HAMMER_GENERATOR="$<TARGET_FILE:hammer_generate_recording>")
  add_dependencies(test_recording_generator hammer_generate_recording)
  foreach(program IN ITEMS hammer_nao_macarena hammer_icub_macarena)
    add_test(NAME ${program}_help COMMAND ${program} --help)
    set_tests_properties(${program}_help PROPERTIES LABELS macarena PASS_REGULAR_EXPRESSION "^usage: .*--help")
  endforeach()
  # Each tutorial prints exactly the output its source file ends with.
  foreach(tutorial IN LISTS HAMMER_TUTORIALS)
    add_test(NAME example_${tutorial}
      COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/examples/check_output.sh ${PROJECT_SOURCE_DIR}/examples/${tutorial}.cpp
        $<TARGET_FILE:hammer_${tutorial}>)
    set_tests_properties(example_${tutorial} PROPERTIES LABELS examples)
  endforeach()
  add_test(NAME icub_macarena_example COMMAND hammer_icub_macarena --quiet)
  set_tests_properties(icub_macarena_example PROPERTIES LABELS macarena
    PASS_REGULAR_EXPRESSION "Macarena performances detected: 3 \\(the recording contains 3\\)")
endif()

# ------------------------------------------------------------ hammer-eval
if(TARGET hammer_gestures)
  hammer_add_test(test_eval_metrics SOURCES test_eval_metrics.cpp LIBS hammer_gestures LABELS eval)
  hammer_add_test(test_boosting SOURCES test_boosting.cpp LIBS hammer_train LABELS eval)
  hammer_add_test(test_eval_gestures SOURCES test_eval_gestures.cpp LIBS hammer_gestures LABELS eval)
  hammer_add_test(test_report_svg SOURCES test_report_svg.cpp LIBS hammer_gestures ZLIB::ZLIB LABELS "eval;plots")
  hammer_add_test(test_eval_development SOURCES test_eval_development.cpp LIBS hammer_gestures
    LABELS "eval;data")
  # Cross-validation on the development data: about a minute of CPU.
  set_tests_properties(test_eval_development PROPERTIES TIMEOUT 600)
  add_test(NAME hammer_train_help COMMAND hammer-train --help)
  set_tests_properties(hammer_train_help PROPERTIES LABELS eval PASS_REGULAR_EXPRESSION "usage: hammer-train")
endif()

# ----------------------------------------------------------- reliability
# Fault injection and overload run the Core on 1, 2 and 4 threads; TSan runs them too.
hammer_add_test(test_core_faults SOURCES test_core_faults.cpp LIBS hammer LABELS "reliability;concurrency")
hammer_add_test(test_core_overload SOURCES test_core_overload.cpp LIBS hammer LABELS "reliability;concurrency")
set_tests_properties(test_core_faults test_core_overload PROPERTIES TIMEOUT 900)
hammer_add_test(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp
  LIBS hammer_live hammer_learned hammer_skeleton hammer LABELS reliability)
target_include_directories(test_fuzz_regressions PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)

# --------------------------------------------------------------- package
# The installed package (cmake/hammer_install.cmake): every component is
# installed into a stage prefix, a consumer project finds it with
# find_package(hammer COMPONENTS ...) and links every exported target, the
# same consumer is built with pkg-config's flags, the installed programs
# play the installed data, and a prefix holding only the core makes
# find_package fail clearly for a missing or unknown component.
set(hammer_stage ${PROJECT_BINARY_DIR}/consumer-stage)
get_property(hammer_stage_components GLOBAL PROPERTY HAMMER_INSTALLED_COMPONENTS)
list(REMOVE_DUPLICATES hammer_stage_components)
add_test(NAME package_install
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DPREFIX=${hammer_stage}
    "-DCOMPONENTS=${hammer_stage_components};programs"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/find_package/install_components.cmake)
add_test(NAME package_consumer
  COMMAND ${CMAKE_CTEST_COMMAND}
    --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/find_package ${PROJECT_BINARY_DIR}/consumer-build
    --build-generator ${CMAKE_GENERATOR}
    --build-options -DCMAKE_PREFIX_PATH=${hammer_stage} -DCMAKE_BUILD_TYPE=Release
      "-DHAMMER_CONSUMER_COMPONENTS=${hammer_stage_components}"
    --test-command consumer)
# The README's example, extracted from README.md and built as written.
add_test(NAME readme_example
  COMMAND ${CMAKE_CTEST_COMMAND}
    --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/readme_example ${PROJECT_BINARY_DIR}/readme-example-build
    --build-generator ${CMAKE_GENERATOR}
    --build-options -DCMAKE_PREFIX_PATH=${hammer_stage} -DCMAKE_BUILD_TYPE=Release
      -DHAMMER_README=${PROJECT_SOURCE_DIR}/README.md
    --test-command readme_example)
set_tests_properties(package_install PROPERTIES FIXTURES_SETUP hammer_package LABELS package)
set_tests_properties(package_consumer readme_example PROPERTIES FIXTURES_REQUIRED hammer_package LABELS package)
find_program(HAMMER_PKG_CONFIG pkg-config)
if(HAMMER_PKG_CONFIG AND TARGET hammer_live)
  if(BUILD_SHARED_LIBS)
    set(hammer_library_kind shared)
  else()
    set(hammer_library_kind static)
  endif()
  set(hammer_pkg_config_train "")
  if(TARGET hammer_train)
    set(hammer_pkg_config_train hammer-train)
  endif()
  add_test(NAME package_pkg_config
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/find_package/pkg_config.sh ${hammer_stage} ${CMAKE_CXX_COMPILER}
      ${hammer_library_kind} ${PROJECT_BINARY_DIR}/pkg-config-build ${CMAKE_CURRENT_SOURCE_DIR}/find_package/main.cpp
      hammer hammer-skeleton hammer-learned ${hammer_pkg_config_train} hammer-live hammer-icub hammer-macarena)
  set_tests_properties(package_pkg_config PROPERTIES FIXTURES_REQUIRED hammer_package LABELS package)
endif()
if(TARGET hammer_icub_macarena)
  # Run from the prefix, the program plays the recording installed beside
  # it, not the source tree's.
  add_test(NAME package_installed_data
    COMMAND ${hammer_stage}/${CMAKE_INSTALL_BINDIR}/hammer_icub_macarena --quiet)
  set_tests_properties(package_installed_data PROPERTIES FIXTURES_REQUIRED hammer_package LABELS package
    PASS_REGULAR_EXPRESSION "on ${hammer_stage}/${CMAKE_INSTALL_DATADIR}/hammer/macarena_synthetic.csv\n.*Macarena performances detected: 3")
endif()
set(hammer_core_stage ${PROJECT_BINARY_DIR}/core-stage)
add_test(NAME package_install_core_only
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DPREFIX=${hammer_core_stage} -DCOMPONENTS=core
    -P ${CMAKE_CURRENT_SOURCE_DIR}/find_package/install_components.cmake)
set_tests_properties(package_install_core_only PROPERTIES FIXTURES_SETUP hammer_core_package LABELS package)
foreach(ask IN ITEMS core macarena tracker)
  add_test(NAME package_ask_${ask}
    COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/find_package/ask -B ${PROJECT_BINARY_DIR}/ask-${ask}
      -G ${CMAKE_GENERATOR} -DCMAKE_PREFIX_PATH=${hammer_core_stage} -DHAMMER_ASK=${ask})
  set_tests_properties(package_ask_${ask} PROPERTIES FIXTURES_REQUIRED hammer_core_package LABELS package)
endforeach()
# The core alone is found; a layer not installed, and a name that is no
# component, fail find_package with a message that says so.
set_tests_properties(package_ask_core PROPERTIES PASS_REGULAR_EXPRESSION "hammer components found: core")
set_tests_properties(package_ask_macarena PROPERTIES PASS_REGULAR_EXPRESSION
  "component 'skeleton' is not installed in this prefix.*component 'icub' is not installed.*component 'macarena' is not installed.*--component macarena")
set_tests_properties(package_ask_tracker PROPERTIES PASS_REGULAR_EXPRESSION
  "'tracker' is not a component of hammer \\(the components: core.skeleton.learned.train.live.icub.macarena\\)")

# ------------------------------------------------------------------ lint
# The include boundaries hold in this tree, and the check fails each kind
# of crossing in a small tree made to break them.
add_test(NAME lint_boundaries COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_boundaries.sh ${PROJECT_SOURCE_DIR})
add_test(NAME lint_boundaries_check
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/lint/check_boundaries_test.sh ${PROJECT_SOURCE_DIR}/scripts/check_boundaries.sh)
set_tests_properties(lint_boundaries lint_boundaries_check PROPERTIES LABELS lint)

# ------------------------------------------------------------------ live
if(TARGET hammer_live)
  hammer_add_test(test_live SOURCES test_live.cpp LIBS hammer_live LABELS "live;concurrency")
  hammer_add_test(test_teacher SOURCES test_teacher.cpp LIBS hammer_live LABELS "live;concurrency")
  hammer_add_test(test_control SOURCES test_control.cpp LIBS hammer_live LABELS "live;concurrency")
endif()
if(TARGET hammer_tools)
  # The soak's counts: a simulated minute, twice (about a second).
  hammer_add_test(test_soak SOURCES test_soak.cpp LIBS hammer_tools LABELS "live;reliability")
endif()
if(TARGET hammer_watch)
  # The live view's Foxglove server over real sockets on 127.0.0.1 (its own thread: TSan runs it).
  hammer_add_test(test_foxglove_server SOURCES test_foxglove_server.cpp LIBS hammer_watch LABELS "live;concurrency")
endif()
if(TARGET hammer-live)
  hammer_add_test(test_live_macarena SOURCES test_live_macarena.cpp LIBS hammer_tools LABELS "live;macarena")
  target_compile_definitions(test_live_macarena PRIVATE HAMMER_LIVE="$<TARGET_FILE:hammer-live>")
  add_dependencies(test_live_macarena hammer-live)
  hammer_add_test(test_executing_bank SOURCES test_executing_bank.cpp LIBS hammer_tools LABELS "live;macarena")
  target_compile_definitions(test_executing_bank PRIVATE HAMMER_LIVE="$<TARGET_FILE:hammer-live>")
  add_dependencies(test_executing_bank hammer-live)
  hammer_add_test(test_program_edges SOURCES test_program_edges.cpp LIBS hammer_learned LABELS "live;programs")
  target_compile_definitions(test_program_edges PRIVATE HAMMER_LIVE="$<TARGET_FILE:hammer-live>"
    HAMMER_EVAL="$<TARGET_FILE:hammer-eval>" HAMMER_TRAIN="$<TARGET_FILE:hammer-train>")
  add_dependencies(test_program_edges hammer-live hammer-eval hammer-train)
  # A short soak (6 simulated minutes, 4 people coming and going, under a
  # second); the full hour is in docs/live.md.
  if(HAMMER_SANITIZE)
    # Sanitizers keep freed memory in quarantine, so resident memory says
    # nothing there: the run checks the lifecycle (and the sanitizer the rest).
    add_test(NAME live_soak COMMAND hammer_live_soak --minutes 2 --warmup-minutes 1 --max-growth-kib 1000000)
  else()
    add_test(NAME live_soak COMMAND hammer_live_soak --minutes 6 --warmup-minutes 2)
  endif()
  set_tests_properties(live_soak PROPERTIES LABELS "live;reliability")
  add_test(NAME live_python_sender
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/live_python_sender.sh $<TARGET_FILE:hammer-live>
      ${PROJECT_SOURCE_DIR}/tools/live/udp_sender.py ${PROJECT_SOURCE_DIR}/examples/data/macarena_synthetic.csv)
  set_tests_properties(live_python_sender PROPERTIES LABELS live SKIP_RETURN_CODE 77)
  # hammer-live --models against hammer-eval's code on a held-out MSRC-12 subject.
  if(TARGET hammer_gestures)
    hammer_add_test(test_live_gestures SOURCES test_live_gestures.cpp LIBS hammer_train LABELS "live;data")
    target_compile_definitions(test_live_gestures PRIVATE HAMMER_LIVE="$<TARGET_FILE:hammer-live>"
      HAMMER_TRAIN="$<TARGET_FILE:hammer-train>")
    add_dependencies(test_live_gestures hammer-live hammer-train)
    # Teaching hammer-live a throw on one MSRC-12 subject, tried on another.
    hammer_add_test(test_live_teaching SOURCES test_live_teaching.cpp LIBS hammer_gestures hammer_skeleton
      LABELS "live;data")
    target_compile_definitions(test_live_teaching PRIVATE HAMMER_LIVE="$<TARGET_FILE:hammer-live>"
      HAMMER_EVAL="$<TARGET_FILE:hammer-eval>" HAMMER_TRAIN="$<TARGET_FILE:hammer-train>")
    add_dependencies(test_live_teaching hammer-live hammer-eval hammer-train)
  endif()
endif()

# ----------------------------------------------- the live view (--foxglove)
# hammer-live watched by real clients: two Foxglove clients written with
# the npm package @foxglove/ws-protocol (tests/watch/package.json, pinned;
# installed from the npm registry into the build folder by the fixture
# watch_npm_install: test clients only, never the product), and the page
# in headless Chromium (Debian's chromium), whose screenshot is kept as
# watch/watch_page.png in the build folder. Label 'watch': the sanitizer
# builds leave them out (they need node and Chromium; the server's own
# test, test_foxglove_server, runs there).
if(TARGET hammer-live)
  find_program(HAMMER_NODE node)
  find_program(HAMMER_NPM npm)
  find_program(HAMMER_CHROMIUM chromium)
  if(HAMMER_NODE AND HAMMER_NPM)
    set(hammer_watch_node ${PROJECT_BINARY_DIR}/watch-node)
    add_test(NAME watch_npm_install
      COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/watch/npm_install.sh ${HAMMER_NPM} ${hammer_watch_node})
    set_tests_properties(watch_npm_install PROPERTIES FIXTURES_SETUP hammer_watch_node LABELS "live;watch"
      TIMEOUT 300)
    add_test(NAME watch_foxglove_client
      COMMAND ${HAMMER_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/watch/foxglove_client.js $<TARGET_FILE:hammer-live>
        ${PROJECT_SOURCE_DIR}/examples/data/macarena_synthetic.csv ${PROJECT_BINARY_DIR}/watch)
    set(hammer_watch_tests watch_foxglove_client)
    if(HAMMER_CHROMIUM)
      add_test(NAME watch_page_browser
        COMMAND ${HAMMER_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/watch/page_in_browser.js $<TARGET_FILE:hammer-live>
          ${PROJECT_SOURCE_DIR}/examples/data/macarena_synthetic.csv ${PROJECT_BINARY_DIR}/watch
          ${HAMMER_CHROMIUM})
      list(APPEND hammer_watch_tests watch_page_browser)
    endif()
    set_tests_properties(${hammer_watch_tests} PROPERTIES FIXTURES_REQUIRED hammer_watch_node
      LABELS "live;watch" TIMEOUT 300 ENVIRONMENT "NODE_PATH=${hammer_watch_node}/node_modules")
  endif()
endif()

# ------------------------------------------------------- the command line
hammer_add_test(test_progress SOURCES test_progress.cpp LIBS hammer_command_line LABELS cli)
if(TARGET hammer_macarena_main)
  hammer_add_test(test_command_line SOURCES test_command_line.cpp LIBS hammer_macarena_main LABELS cli)
  if(TARGET hammer-live AND TARGET hammer-eval AND TARGET hammer-train)
    target_compile_definitions(test_command_line PRIVATE HAMMER_LIVE="$<TARGET_FILE:hammer-live>"
      HAMMER_EVAL="$<TARGET_FILE:hammer-eval>" HAMMER_TRAIN="$<TARGET_FILE:hammer-train>")
    add_dependencies(test_command_line hammer-live hammer-eval hammer-train)
  endif()
endif()

# ------------------------------------------------------------ --help
# Every program prints its usage and exits 0.
foreach(program IN ITEMS hammer_t01_pairs hammer_t02_typed_pair hammer_t03_hierarchy hammer_t04_live_udp
                         hammer_t05_learned_gestures hammer_nao_macarena
                         hammer_icub_macarena hammer_generate_recording hammer-eval hammer-train hammer_soak
                         hammer-live hammer_live_soak)
  if(TARGET ${program})
    # Both the exit status (0) and the text: the shell fails if either does.
    add_test(NAME help_${program}
      COMMAND sh -c "out=$(\"$0\" --help) && printf '%s' \"$out\" | grep -q 'usage: '" $<TARGET_FILE:${program}>)
    set_tests_properties(help_${program} PROPERTIES LABELS cli)
    # --version says the project's version, after the program's name.
    add_test(NAME version_${program} COMMAND ${program} --version)
    set_tests_properties(version_${program} PROPERTIES LABELS cli
      PASS_REGULAR_EXPRESSION "^[a-z0-9_-]+ ${PROJECT_VERSION}\n$")
  endif()
endforeach()
