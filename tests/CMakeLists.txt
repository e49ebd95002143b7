# The test suite: unit tests of the model code, LAMMPS-level tests through build/lmp (also
# with 2 MPI ranks) and tests of the Python tools, all run by ctest.

find_package(GTest REQUIRED)
include(GoogleTest)

# every tests/unit/*.cpp is part of the one unit-test executable
file(GLOB CDEM_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(test_concrete_law ${CDEM_UNIT_TESTS})
target_include_directories(test_concrete_law PRIVATE ${CDEM_SRC})
target_link_libraries(test_concrete_law PRIVATE GTest::gtest_main)
gtest_discover_tests(test_concrete_law TEST_PREFIX "unit." DISCOVERY_MODE PRE_TEST)

# LAMMPS's own force-style test harness (unittest/force-styles of the LAMMPS tree, built here
# from its sources, not through LAMMPS's CMake, which would download googletest) run on
# pair_style concrete: one ctest entry forcestyle.NAME per tests/force-styles/NAME.yaml.
# The harness reads YAML with libyaml (Debian libyaml-dev) and uses GoogleMock
# (libgmock-dev). tests/force-styles/README.md says what it checks and how to regenerate.
set(CDEM_FS_HARNESS ${LAMMPS_SOURCE_DIR}/unittest/force-styles)
set(CDEM_FS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/force-styles)
if(NOT EXISTS ${CDEM_FS_HARNESS}/test_pair_style.cpp)
  message(WARNING "${CDEM_FS_HARNESS}/test_pair_style.cpp not found (a LAMMPS tree without "
                  "unittest/): the forcestyle.* tests are left out")
else()
  find_path(CDEM_YAML_INCLUDE_DIR yaml.h)
  find_library(CDEM_YAML_LIBRARY NAMES yaml)
  if(NOT CDEM_YAML_INCLUDE_DIR OR NOT CDEM_YAML_LIBRARY)
    message(FATAL_ERROR "libyaml not found (LAMMPS's force-style harness reads its YAML files "
                        "with it): apt-get install libyaml-dev")
  endif()
  if(NOT TARGET GTest::gmock)
    message(FATAL_ERROR "GoogleMock not found (LAMMPS's force-style harness uses it): "
                        "apt-get install libgmock-dev")
  endif()
  add_executable(
    test_pair_style
    ${CDEM_FS_HARNESS}/test_pair_style.cpp ${CDEM_FS_HARNESS}/test_main.cpp
    ${CDEM_FS_HARNESS}/test_config_reader.cpp ${CDEM_FS_HARNESS}/yaml_writer.cpp
    ${CDEM_FS_HARNESS}/error_stats.cpp)
  # where the harness finds the input_file of a YAML (its -d option overrides it)
  target_compile_definitions(test_pair_style PRIVATE TEST_INPUT_FOLDER=${CDEM_FS_DIR})
  target_include_directories(test_pair_style PRIVATE ${CDEM_FS_HARNESS} ${LAMMPS_SOURCE_DIR}/src
                                                     ${CDEM_YAML_INCLUDE_DIR})
  target_link_libraries(test_pair_style PRIVATE lammps GTest::gmock GTest::gtest
                                                ${CDEM_YAML_LIBRARY})
  # the harness writes NAME.restart, NAME.data and NAME-coeffs.in into its working folder
  set(CDEM_FS_WORK ${CMAKE_CURRENT_BINARY_DIR}/force-styles)
  file(MAKE_DIRECTORY ${CDEM_FS_WORK})
  file(GLOB CDEM_FS_YAMLS CONFIGURE_DEPENDS ${CDEM_FS_DIR}/*.yaml)
  foreach(yaml ${CDEM_FS_YAMLS})
    get_filename_component(name ${yaml} NAME_WE)
    add_test(NAME forcestyle.${name} COMMAND test_pair_style ${yaml}
             WORKING_DIRECTORY ${CDEM_FS_WORK})
    set_tests_properties(forcestyle.${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1"
                                                       TIMEOUT 300)
  endforeach()
endif()

# The Python tests need Debian's numpy, pytest, matplotlib, scipy and vtk: prefer the system interpreter, which has
# them, over another python3 earlier in PATH.
find_package(Python3 COMPONENTS Interpreter)
set(CDEM_PYTHON "")
foreach(candidate /usr/bin/python3 ${Python3_EXECUTABLE})
  if(NOT CDEM_PYTHON AND EXISTS ${candidate})
    execute_process(COMMAND ${candidate} -c "import numpy, pytest, matplotlib, scipy, vtk"
                    RESULT_VARIABLE _cdem_py_rc OUTPUT_QUIET ERROR_QUIET)
    if(_cdem_py_rc EQUAL 0)
      set(CDEM_PYTHON ${candidate})
    endif()
  endif()
endforeach()
if(NOT CDEM_PYTHON)
  message(FATAL_ERROR "no python3 with numpy, pytest, matplotlib, scipy and vtk: apt-get install "
                      "python3-numpy python3-pytest python3-matplotlib python3-scipy python3-vtk9")
endif()
message(STATUS "concrete-dem: Python for the tests: ${CDEM_PYTHON}")
find_program(MPIEXEC_PROGRAM NAMES mpirun mpiexec)

set(CDEM_TEST_ENV
    "CDEM_LMP=$<TARGET_FILE:lmp>"
    "CDEM_PLUGIN=$<TARGET_FILE:concreteplugin>"
    "CDEM_MPIRUN=${MPIEXEC_PROGRAM}"
    "CDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "CDEM_PYTHON_LAMMPS=${CDEM_PYTHON_DIR}"
    "PYTHONPATH=${PROJECT_SOURCE_DIR}/tools:${CMAKE_CURRENT_SOURCE_DIR}/lammps"
    "PYTHONDONTWRITEBYTECODE=1"
    "OMP_NUM_THREADS=1"
    "OMPI_ALLOW_RUN_AS_ROOT=1"
    "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# one ctest entry per pytest file
file(GLOB CDEM_PYTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lammps/test_*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_*.py)
foreach(test_file ${CDEM_PYTESTS})
  get_filename_component(kind ${test_file} DIRECTORY)
  get_filename_component(kind ${kind} NAME)
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME ${kind}.${name}
           COMMAND ${CDEM_PYTHON} -m pytest -q -p no:cacheprovider ${test_file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${kind}.${name} PROPERTIES ENVIRONMENT "${CDEM_TEST_ENV}" TIMEOUT 900)
endforeach()

# the package's C++ follows LAMMPS's clang-format settings (.clang-format, copied from LAMMPS)
find_program(CLANG_FORMAT NAMES clang-format clang-format-14)
if(CLANG_FORMAT)
  file(GLOB CDEM_CXX_FILES ${CDEM_SRC}/*.h ${CDEM_SRC}/*.cpp ${PROJECT_SOURCE_DIR}/plugin/*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
  add_test(NAME style.clang_format
           COMMAND ${CLANG_FORMAT} --dry-run --Werror --style=file ${CDEM_CXX_FILES}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
