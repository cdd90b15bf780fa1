cmake_minimum_required(VERSION 3.18)
project(swarmc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(DEFINED SKBUILD)
  set(_swarmc_python_default ON)
else()
  set(_swarmc_python_default OFF)
endif()
option(SWARMC_BUILD_PYTHON "Build the pybind11 module" ${_swarmc_python_default})
option(SWARMC_BUILD_TESTS "Build the C++ unit tests" ON)
option(SWARMC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# This machine's vector instructions (AVX2, AVX-512: the exponentials run on 4 or 8
# lanes instead of 2). The package is built from source where it runs; turn it off for a
# binary to be copied to other machines. Every target gets it, so Eigen's
# alignment is the same on both sides of every interface.
option(SWARMC_NATIVE "Compile for this machine's instruction set (-march=native)" ON)

if(SWARMC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(SWARMC_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native SWARMC_HAVE_MARCH_NATIVE)
  if(SWARMC_HAVE_MARCH_NATIVE)
    add_compile_options(-march=native)
    # GCC 12 warns falsely inside its own AVX-512 intrinsics as Eigen inlines them.
    add_compile_options($<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  endif()
endif()

# Debian: libeigen3-dev libsundials-dev libtomlplusplus-dev nlohmann-json3-dev libcli11-dev catch2
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(NLopt 2.7 REQUIRED)  # SLSQP, the local phase of method "hybrid"

# The engine: one static library per layer, built by cpp/src/CMakeLists.txt,
# and `swarmc`, all of them, for the CLI, the Python module and the tests.
add_subdirectory(cpp/src)

add_executable(swarmc_cli cpp/cli/main.cpp cpp/cli/common.cpp cpp/cli/simulate_command.cpp
  cpp/cli/optimize_command.cpp cpp/cli/handover.cpp cpp/cli/ensemble_command.cpp cpp/cli/expand_command.cpp
  cpp/cli/gradient_command.cpp)
target_link_libraries(swarmc_cli PRIVATE swarmc CLI11::CLI11)

if(SWARMC_BUILD_PYTHON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_core cpp/python/bindings.cpp cpp/python/convert.cpp cpp/python/bind_output.cpp
    cpp/python/bind_ensemble.cpp cpp/python/bind_fields.cpp
    cpp/python/bind_sensitivity.cpp cpp/python/bind_checkpoint.cpp
    cpp/python/bind_robust.cpp cpp/python/bind_hybrid.cpp cpp/python/bind_command_text.cpp
    cpp/python/bind_interrupt.cpp cpp/python/bind_driver.cpp cpp/python/bind_reference.cpp)
  target_link_libraries(_core PRIVATE swarmc)
  install(TARGETS _core LIBRARY DESTINATION swarmc)
  # A flag that needs Python hands its command to the package (cpp/cli/handover.hpp), run by the
  # interpreter it was built for.
  target_compile_definitions(swarmc_cli PRIVATE SWARMC_PYTHON="${Python_EXECUTABLE}")
  install(TARGETS swarmc_cli RUNTIME DESTINATION ${SKBUILD_SCRIPTS_DIR})
else()
  install(TARGETS swarmc_cli RUNTIME DESTINATION bin)
endif()

if(SWARMC_BUILD_TESTS AND NOT DEFINED SKBUILD)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  add_executable(swarmc_tests
    tests/cpp/main.cpp
    tests/cpp/test_model.cpp
    tests/cpp/test_sundials_kernels.cpp
    tests/cpp/test_scenario.cpp
    tests/cpp/test_bad_inputs.cpp
    tests/cpp/test_limits.cpp
    tests/cpp/test_scenario_keys.cpp
    tests/cpp/test_scenario_parameters.cpp
    tests/cpp/test_parameter_list.cpp
    tests/cpp/test_simulate.cpp
    tests/cpp/test_encounters.cpp
    tests/cpp/test_craft_loss.cpp
    tests/cpp/test_obstacle_fields.cpp
    tests/cpp/test_optimize.cpp
    tests/cpp/test_hybrid.cpp
    tests/cpp/test_hybrid_optimum.cpp
    tests/cpp/test_driver.cpp
    tests/cpp/test_active_set.cpp
    tests/cpp/test_checkpoint.cpp
    tests/cpp/test_checkpoint_damage.cpp
    tests/cpp/test_batch_stop.cpp
    tests/cpp/test_sensitivity.cpp
    tests/cpp/test_formation_derivatives.cpp
    tests/cpp/test_uncertainty.cpp
    tests/cpp/test_robust.cpp
    tests/cpp/test_ensemble_losses.cpp
    tests/cpp/test_observables.cpp)
  # The internal headers too: test_formation_derivatives.cpp holds a private piece to dual numbers.
  target_include_directories(swarmc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp/src)
  target_link_libraries(swarmc_tests PRIVATE swarmc Catch2::Catch2 SUNDIALS::nvecserial_shared
                        SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
  target_compile_definitions(swarmc_tests PRIVATE
    SWARMC_PAPER_TOML="${CMAKE_CURRENT_SOURCE_DIR}/python/swarmc/scenarios/paper.toml"
    SWARMC_BAD_INPUTS_JSON="${CMAKE_CURRENT_SOURCE_DIR}/tests/data/bad_inputs.json"
    SWARMC_CLI="$<TARGET_FILE:swarmc_cli>"
    SWARMC_PEAK_RSS="$<TARGET_FILE:swarmc_peak_rss>")
  add_executable(swarmc_peak_rss tests/cpp/peak_rss.cpp)
  add_dependencies(swarmc_tests swarmc_cli swarmc_peak_rss)
  if(SWARMC_SANITIZE)
    # The sanitizers' shadow memory and quarantine are not what a run allocates:
    # the memory-estimate test measures the plain build only.
    target_compile_definitions(swarmc_tests PRIVATE SWARMC_SANITIZED)
  endif()
  if(SWARMC_SANITIZE)
    # The sanitizers look for memory and undefined-behaviour errors: the long
    # numerical checks ([slow]) run the same code paths as the short ones for
    # more steps, so they are left to the Release run.
    catch_discover_tests(swarmc_tests TEST_SPEC "~[slow]")
  else()
    catch_discover_tests(swarmc_tests)
  endif()
  # The layers hold: a file of the scenario layer that includes a header of
  # the optimize layer does not build (swarmc_layer_view in cpp/src), while
  # the same file against the optimize layer's view does.
  foreach(view scenario optimize)
    add_library(swarmc_layer_probe_${view} OBJECT EXCLUDE_FROM_ALL tests/cpp/layer_probe.cpp)
    target_include_directories(swarmc_layer_probe_${view} PRIVATE ${PROJECT_BINARY_DIR}/layer_views/${view})
    target_link_libraries(swarmc_layer_probe_${view} PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json
                          tomlplusplus::tomlplusplus)
    add_test(NAME layers_${view}_view
             COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target swarmc_layer_probe_${view})
  endforeach()
  set_tests_properties(layers_scenario_view PROPERTIES
    PASS_REGULAR_EXPRESSION "swarmc/optimize/registry.hpp: No such file or directory")
  # A caller built for the baseline instruction set (the last -march wins).
  add_executable(swarmc_portable_caller tests/cpp/portable_caller.cpp)
  target_link_libraries(swarmc_portable_caller PRIVATE swarmc)
  target_compile_options(swarmc_portable_caller PRIVATE -march=x86-64)
  add_test(NAME portable_caller COMMAND swarmc_portable_caller)
  # A swarmc_cli built without Python refuses a flag that hands its command
  # over (cpp/cli/handover.hpp) in one line, exit 2, before any work.
  if(NOT SWARMC_BUILD_PYTHON)
    add_test(NAME cli_handover_without_python COMMAND sh -c
             "$<TARGET_FILE:swarmc_cli> optimize ${CMAKE_CURRENT_SOURCE_DIR}/python/swarmc/scenarios/paper.toml --scheduler tcp://nowhere:1 2>&1 >/dev/null; echo exit $?")
    set_tests_properties(cli_handover_without_python PROPERTIES PASS_REGULAR_EXPRESSION
      "^swarmc_cli: error: --scheduler = tcp://nowhere:1: this swarmc_cli was built without Python[^\n]*\nexit 2\n$")
  endif()
endif()
