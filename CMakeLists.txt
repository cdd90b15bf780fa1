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

# What every part of the engine is compiled with: the public headers, Eigen
# and OpenMP, position-independent code (the Python module links the engine)
# and the warnings. Parallelism is ours (over candidates); Eigen's own would
# make results depend on threads.
function(swarmc_engine_part target)
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp/include)
  target_link_libraries(${target} PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
  target_compile_definitions(${target} PUBLIC EIGEN_DONT_PARALLELIZE)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endfunction()

# The field kernel: its loops vectorise only if sqrt need not set errno
# (nothing reads it). model.cpp does not compile without the flag.
add_library(swarmc_field_kernel OBJECT
  cpp/src/model.cpp cpp/src/kernel_jacobian.cpp cpp/src/obstacle_terms.cpp)
swarmc_engine_part(swarmc_field_kernel)
target_compile_options(swarmc_field_kernel PRIVATE -fno-math-errno)
# Its exponentials use glibc's vector math library where there is one.
find_library(SWARMC_LIBMVEC mvec)
if(SWARMC_LIBMVEC)
  target_compile_definitions(swarmc_field_kernel PRIVATE SWARMC_HAVE_LIBMVEC)
  target_link_libraries(swarmc_field_kernel PUBLIC ${SWARMC_LIBMVEC})
endif()

# SUNDIALS's vector and matrix arithmetic, and the LU solver that works with
# it, bit for bit: no fused multiply-adds. The bit-for-bit tests in
# tests/cpp/test_sundials_kernels.cpp fail without the flag.
add_library(swarmc_sundials_kernels OBJECT
  cpp/src/sundials_serial_vector.cpp
  cpp/src/sundials_dense_matrix.cpp
  cpp/src/sundials_dense_lu.cpp)
swarmc_engine_part(swarmc_sundials_kernels)
target_compile_options(swarmc_sundials_kernels PRIVATE -ffp-contract=off)
target_link_libraries(swarmc_sundials_kernels PUBLIC SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared)

# The engine, linked into the CLI, the Python module and the tests.
add_library(swarmc STATIC
  cpp/src/toml_reader.cpp
  cpp/src/parameters.cpp
  cpp/src/fuel_metric.cpp
  cpp/src/collision_model.cpp
  cpp/src/scenario_keys.cpp
  cpp/src/obstacle_field.cpp
  cpp/src/obstacle_index.cpp
  cpp/src/shaped_keys.cpp
  cpp/src/uncertainty_keys.cpp
  cpp/src/robust_keys.cpp
  cpp/src/launch_positions.cpp
  cpp/src/output_times.cpp
  cpp/src/scenario.cpp
  cpp/src/scenario_file.cpp
  cpp/src/run_budget.cpp
  cpp/src/solver_options.cpp
  cpp/src/observables.cpp
  cpp/src/cvodes_system.cpp
  cpp/src/step_polynomial.cpp
  cpp/src/approach_tracker.cpp
  cpp/src/encounter_guard.cpp
  cpp/src/contact_watch.cpp
  cpp/src/craft_loss.cpp
  cpp/src/simulate.cpp
  cpp/src/field_sensitivity.cpp
  cpp/src/formation_derivatives.cpp
  cpp/src/sensitivity.cpp
  cpp/src/work_gradient.cpp
  cpp/src/evaluate.cpp
  cpp/src/uncertainty.cpp
  cpp/src/statistics.cpp
  cpp/src/ensemble.cpp
  cpp/src/robust.cpp
  cpp/src/optimize/genetic_operators.cpp
  cpp/src/optimize/methods.cpp
  cpp/src/optimize/optimizer.cpp
  cpp/src/optimize/paper_ga.cpp
  cpp/src/optimize/registry.cpp
  cpp/src/optimize/ga.cpp
  cpp/src/optimize/optimizer_state.cpp
  cpp/src/optimize/checkpoint.cpp
  cpp/src/optimize/local_search.cpp
  cpp/src/optimize/hybrid.cpp
  cpp/src/gradient_evaluation.cpp
  cpp/src/output_file.cpp
  cpp/src/report.cpp)
swarmc_engine_part(swarmc)
target_link_libraries(swarmc
  PUBLIC tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  PRIVATE swarmc_field_kernel swarmc_sundials_kernels
          SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsolspgmr_shared
          SUNDIALS::sunnonlinsolfixedpoint_shared
          NLopt::nlopt)
# One version: the project's, also swarmc.__version__ (a test holds pyproject.toml to it).
target_compile_definitions(swarmc PUBLIC SWARMC_VERSION="${PROJECT_VERSION}")

add_executable(swarmc_cli cpp/cli/main.cpp cpp/cli/common.cpp cpp/cli/simulate_command.cpp
  cpp/cli/optimize_command.cpp cpp/cli/cluster.cpp cpp/cli/ensemble_command.cpp cpp/cli/expand_command.cpp
  cpp/cli/gradient_command.cpp)
target_link_libraries(swarmc_cli PRIVATE swarmc CLI11::CLI11)

if(SWARMC_BUILD_PYTHON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_core cpp/python/bindings.cpp cpp/python/convert.cpp cpp/python/bind_output.cpp
    cpp/python/bind_ensemble.cpp cpp/python/bind_fields.cpp
    cpp/python/bind_sensitivity.cpp cpp/python/bind_checkpoint.cpp
    cpp/python/bind_robust.cpp cpp/python/bind_hybrid.cpp)
  target_link_libraries(_core PRIVATE swarmc)
  install(TARGETS _core LIBRARY DESTINATION swarmc)
  # --scheduler hands a command to the package, run by the interpreter it was built for.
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
    tests/cpp/test_simulate.cpp
    tests/cpp/test_encounters.cpp
    tests/cpp/test_craft_loss.cpp
    tests/cpp/test_obstacle_fields.cpp
    tests/cpp/test_optimize.cpp
    tests/cpp/test_hybrid.cpp
    tests/cpp/test_hybrid_optimum.cpp
    tests/cpp/test_checkpoint.cpp
    tests/cpp/test_sensitivity.cpp
    tests/cpp/test_formation_derivatives.cpp
    tests/cpp/test_uncertainty.cpp
    tests/cpp/test_robust.cpp
    tests/cpp/test_ensemble_losses.cpp)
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
  # A caller built for the baseline instruction set (the last -march wins).
  add_executable(swarmc_portable_caller tests/cpp/portable_caller.cpp)
  target_link_libraries(swarmc_portable_caller PRIVATE swarmc)
  target_compile_options(swarmc_portable_caller PRIVATE -march=x86-64)
  add_test(NAME portable_caller COMMAND swarmc_portable_caller)
endif()
