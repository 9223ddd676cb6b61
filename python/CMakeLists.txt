# The Python module `hammer` (pybind11 bindings over the same Core).
#
# Configured from the root CMakeLists.txt when HAMMER_WITH_PYTHON is on. The
# interpreter is the one given as Python3_EXECUTABLE (scripts/test.sh passes
# /usr/bin/python3: the Debian interpreter whose python3-numpy and
# python3-pytest the tests use).

find_package(Python3 3.7 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(hammer_python_sources
  src/module.cpp
  src/py_attention.cpp
  src/py_core.cpp
  src/py_errors.cpp
  src/py_execution.cpp
  src/py_gil.cpp
  src/py_learned.cpp
  src/py_live.cpp
  src/py_macarena.cpp
  src/py_models.cpp
  src/py_recording.cpp
  src/py_skeleton.cpp
  src/py_state.cpp
  # The banks hammer-live runs per body (program code of tools/common,
  # compiled in here so that the module builds without the programs).
  ${PROJECT_SOURCE_DIR}/tools/common/macarena_bank.cpp)
if(NOT TARGET hammer_live)
  message(FATAL_ERROR "the Python module needs hammer::live (HAMMER_BUILD_LIVE=ON)")
endif()
if(NOT TARGET hammer_train)
  message(FATAL_ERROR "the Python module needs hammer::train, which needs XGBoost (Debian: libxgboost-dev)")
endif()

# Everything the module defines, in one static library so that the module
# and the embedded-interpreter benchmark run the very same code.
add_library(hammer_python_bindings STATIC ${hammer_python_sources})
set_target_properties(hammer_python_bindings PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(hammer_python_bindings PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src
  PRIVATE ${PROJECT_SOURCE_DIR}/tools/common)
target_link_libraries(hammer_python_bindings
  PUBLIC pybind11::headers Python3::Module hammer_macarena hammer_train hammer_learned hammer_live hammer_skeleton hammer
  PRIVATE hammer_format hammer_build_flags)
target_compile_definitions(hammer_python_bindings PRIVATE HAMMER_VERSION_STRING="${PROJECT_VERSION}")
# pybind11 gives its classes hidden visibility; so must the code that holds them.
set_target_properties(hammer_python_bindings PROPERTIES CXX_VISIBILITY_PRESET hidden)

pybind11_add_module(hammer_python MODULE src/extension.cpp)
set_target_properties(hammer_python PROPERTIES OUTPUT_NAME _hammer
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/hammer)
target_link_libraries(hammer_python PRIVATE hammer_python_bindings hammer_build_flags)

# The pure-Python part of the package and its stubs, next to the extension in
# the build tree, so that PYTHONPATH=<build>/python imports the build.
set(hammer_python_package_files
  hammer/__init__.py
  hammer/__init__.pyi
  hammer/skeleton.pyi
  hammer/macarena.pyi
  hammer/learned.pyi
  hammer/live.pyi
  hammer/py.typed)
foreach(file IN LISTS hammer_python_package_files)
  configure_file(${file} ${CMAKE_CURRENT_BINARY_DIR}/${file} COPYONLY)
endforeach()

# Where `cmake --install` puts the package: the prefix's site directory as the
# interpreter lays it out (Debian: <prefix>/lib/python3.X/dist-packages, on
# sys.path for the prefixes /usr and /usr/local).
if(NOT HAMMER_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
      "import sysconfig; p = sysconfig.get_path('platlib', vars={'platbase': '@', 'base': '@'})[2:]; print(p[6:] if p.startswith('local/') else p)"
    OUTPUT_VARIABLE hammer_python_site OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE hammer_python_site_result)
  if(NOT hammer_python_site_result EQUAL 0 OR hammer_python_site STREQUAL "")
    message(FATAL_ERROR "cannot ask ${Python3_EXECUTABLE} for its site directory")
  endif()
  set(HAMMER_PYTHON_INSTALL_DIR ${hammer_python_site} CACHE STRING
    "Where the hammer package is installed, relative to CMAKE_INSTALL_PREFIX")
endif()
install(TARGETS hammer_python LIBRARY DESTINATION ${HAMMER_PYTHON_INSTALL_DIR}/hammer COMPONENT python)
install(FILES ${hammer_python_package_files} DESTINATION ${HAMMER_PYTHON_INSTALL_DIR}/hammer COMPONENT python)

if(HAMMER_BUILD_TESTS)
  # The tests compare with hammer-train and hammer-live where they are built
  # (and skip those comparisons where they are not).
  set(hammer_python_programs "")
  if(TARGET hammer-train AND TARGET hammer-live)
    set(hammer_python_programs "$<TARGET_FILE_DIR:hammer-train>")
  endif()
  # pytest with the interpreter the module was built for, on the build tree.
  set(hammer_python_test_environment "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};HAMMER_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;HAMMER_DATA_DIR=${HAMMER_DATA_DIR};HAMMER_PROGRAMS_DIR=${hammer_python_programs}")
  add_test(NAME python_tests
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
      --ignore=${CMAKE_CURRENT_SOURCE_DIR}/tests/test_train.py ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  # The decimal-comma locale of tests/CMakeLists.txt, where it is made.
  get_property(hammer_locales GLOBAL PROPERTY HAMMER_TEST_LOCPATH)
  if(hammer_locales)
    set_tests_properties(python_tests PROPERTIES ENVIRONMENT "${hammer_python_test_environment};LOCPATH=${hammer_locales}"
      FIXTURES_REQUIRED hammer_decimal_comma LABELS python TIMEOUT 300)
  else()
    set_tests_properties(python_tests PROPERTIES ENVIRONMENT "${hammer_python_test_environment}"
      LABELS python TIMEOUT 300)
  endif()
  # Learning from Python against hammer-train on real MSRC-12 recordings
  # (skipped without them): the model files, byte for byte.
  add_test(NAME python_train
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_train.py)
  set_tests_properties(python_train PROPERTIES ENVIRONMENT "${hammer_python_test_environment}"
    LABELS "python;data" TIMEOUT 600)
  # The Python twins of tutorials 1, 3, 4 (UDP datagrams from Python's socket
  # module to a live.UdpSource on 127.0.0.1) and 5 (the shipped model file)
  # print what their files (and the C++ ones) expect.
  foreach(tutorial IN ITEMS t01_pairs t03_hierarchy t04_live_udp t05_learned_gestures)
    add_test(NAME example_${tutorial}_python
      COMMAND sh ${PROJECT_SOURCE_DIR}/tests/examples/check_output.sh ${CMAKE_CURRENT_SOURCE_DIR}/examples/${tutorial}.py
        ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/${tutorial}.py)
    set_tests_properties(example_${tutorial}_python PROPERTIES
      ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1" LABELS "python;examples")
  endforeach()
  # The teach example learns a gesture, detector included, from the MSRC-12
  # development recordings and prints what it expects (skipped without them).
  add_test(NAME example_teach_python
    COMMAND sh ${PROJECT_SOURCE_DIR}/tests/examples/check_output.sh ${CMAKE_CURRENT_SOURCE_DIR}/examples/teach.py
      ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/teach.py ${HAMMER_DATA_DIR}/msrc12)
  set_tests_properties(example_teach_python PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1"
    SKIP_REGULAR_EXPRESSION "teach.py: no recordings of gesture" LABELS "python;examples;data")
  # The installed package imports from a fresh prefix (the README's promise).
  set(hammer_python_stage ${PROJECT_BINARY_DIR}/python-stage)
  add_test(NAME python_install
    COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${hammer_python_stage} --component python)
  add_test(NAME python_import_installed
    COMMAND ${Python3_EXECUTABLE} -P -c
      "import hammer; assert hammer.__file__.startswith('${hammer_python_stage}/'), hammer.__file__; assert hammer.__version__ == '${PROJECT_VERSION}'; print(hammer.__version__)"
    WORKING_DIRECTORY ${hammer_python_stage})
  set_tests_properties(python_import_installed PROPERTIES
    ENVIRONMENT "PYTHONPATH=${hammer_python_stage}/${HAMMER_PYTHON_INSTALL_DIR}"
    FIXTURES_REQUIRED hammer_python_package LABELS "python;package")
  set_tests_properties(python_install PROPERTIES FIXTURES_SETUP hammer_python_package LABELS "python;package")
  # pip install . in a fresh venv (offline), then the teach example (docs/python.md).
  add_test(NAME python_pip_install
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/pip_install.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
      ${HAMMER_DATA_DIR})
  # RUN_SERIAL: it shares the build directory with the build the other tests run.
  set_tests_properties(python_pip_install PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 900
    LABELS "python;package")
endif()

if(HAMMER_BUILD_BENCHMARKS)
  find_package(Python3 REQUIRED COMPONENTS Development.Embed)
  find_package(benchmark REQUIRED)
  # Google Benchmark with an embedded interpreter: Python and C++ callers of
  # the same Core, compared in one run (docs/python.md).
  add_executable(bench_python benchmarks/bench_python.cpp)
  target_link_libraries(bench_python PRIVATE hammer_python_bindings pybind11::embed Python3::Python benchmark::benchmark
    hammer_build_flags)
  target_compile_options(bench_python PRIVATE -O2)
  set_target_properties(bench_python PROPERTIES CXX_VISIBILITY_PRESET hidden)
  target_compile_definitions(bench_python PRIVATE
    HAMMER_PYTHON_PACKAGE_DIR="${CMAKE_CURRENT_BINARY_DIR}"
    HAMMER_MACARENA_RECORDING="${PROJECT_SOURCE_DIR}/examples/data/macarena_synthetic.csv")
endif()
