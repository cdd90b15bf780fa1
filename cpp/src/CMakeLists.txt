# The engine's layers, bottom first (docs/architecture.md). Each is a static
# library in its own folder (sources and private headers here, public headers
# in cpp/include/swarmc/<layer>/) that links the layer below it, and compiles
# against a view of the headers that holds its own layer and the ones below:
# a file that includes a header of a higher layer does not build.
set(SWARMC_LAYERS base model scenario simulate analysis optimize io)
set(SWARMC_INCLUDE ${PROJECT_SOURCE_DIR}/cpp/include)
set(SWARMC_LAYER_VIEWS ${PROJECT_BINARY_DIR}/layer_views)

# The headers `layer` may include: a folder whose swarmc/<l> links to
# cpp/include/swarmc/<l> for that layer and each one below it.
function(swarmc_layer_view layer out)
  set(view ${SWARMC_LAYER_VIEWS}/${layer})
  file(REMOVE_RECURSE ${view})
  file(MAKE_DIRECTORY ${view}/swarmc)
  foreach(l IN LISTS SWARMC_LAYERS)
    file(CREATE_LINK ${SWARMC_INCLUDE}/swarmc/${l} ${view}/swarmc/${l} SYMBOLIC)
    if(l STREQUAL layer)
      break()
    endif()
  endforeach()
  set(${out} ${view} PARENT_SCOPE)
endfunction()

# What every part of the engine is compiled with: Eigen and OpenMP,
# position-independent code (the Python module links the engine) and the
# warnings. Parallelism is ours (over candidates); Eigen's own would make
# results depend on threads.
function(swarmc_engine_part target layer)
  swarmc_layer_view(${layer} view)
  target_include_directories(${target} PRIVATE ${view})
  target_link_libraries(${target} PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
  target_compile_definitions(${target} PUBLIC EIGEN_DONT_PARALLELIZE)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endfunction()

# One layer: swarmc_<layer> from its sources, linking the layer below it.
# Every public header of the layer is compiled once with the layer's view, so
# a header that reaches upward fails here even if no source includes it.
function(swarmc_layer layer below)
  set(sources ${ARGN})
  file(GLOB headers CONFIGURE_DEPENDS ${SWARMC_INCLUDE}/swarmc/${layer}/*.hpp)
  set(check ${PROJECT_BINARY_DIR}/layer_checks/${layer}_headers.cpp)
  set(text "// Generated: every public header of the ${layer} layer, against its own view.\n")
  foreach(h IN LISTS headers)
    file(RELATIVE_PATH rel ${SWARMC_INCLUDE} ${h})
    string(APPEND text "#include \"${rel}\"\n")
  endforeach()
  file(CONFIGURE OUTPUT ${check} CONTENT "${text}")
  add_library(swarmc_${layer} STATIC ${sources} ${check})
  swarmc_engine_part(swarmc_${layer} ${layer})
  if(below)
    target_link_libraries(swarmc_${layer} PUBLIC swarmc_${below})
  endif()
endfunction()

# base: plain utilities every layer may use (dual numbers, aligned buffers,
# random streams, statistics, atomic files, a stopwatch).
swarmc_layer(base "" base/output_file.cpp base/statistics.cpp)
# One version: the project's, also swarmc.__version__ (a test holds pyproject.toml to it).
target_compile_definitions(swarmc_base PUBLIC SWARMC_VERSION="${PROJECT_VERSION}")

# model: the velocity field and its exact derivatives.
# The field kernel's loops vectorise only if sqrt need not set errno
# (nothing reads it). model.cpp does not compile without the flag.
add_library(swarmc_field_kernel OBJECT model/model.cpp model/kernel_jacobian.cpp model/obstacle_terms.cpp)
swarmc_engine_part(swarmc_field_kernel model)
target_compile_options(swarmc_field_kernel PRIVATE -fno-math-errno)
# Its exponentials use glibc's vector math library where there is one.
find_library(SWARMC_LIBMVEC mvec)
if(SWARMC_LIBMVEC)
  target_compile_definitions(swarmc_field_kernel PRIVATE SWARMC_HAVE_LIBMVEC)
  target_link_libraries(swarmc_field_kernel PUBLIC ${SWARMC_LIBMVEC})
endif()
# (Linking the object library puts its objects in the layer's library.)
swarmc_layer(model base model/obstacle_index.cpp model/formation_derivatives.cpp)
target_link_libraries(swarmc_model PRIVATE swarmc_field_kernel)

# scenario: the scenario, its file and keys, validated into the model's types.
swarmc_layer(scenario model
  scenario/toml_reader.cpp scenario/parameters.cpp scenario/fuel_metric.cpp scenario/collision_model.cpp
  scenario/optimizer_methods.cpp scenario/scenario_keys.cpp scenario/obstacle_keys.cpp scenario/obstacle_field.cpp
  scenario/shaped_keys.cpp scenario/uncertainty_keys.cpp scenario/robust_keys.cpp scenario/launch_positions.cpp
  scenario/output_times.cpp scenario/scenario.cpp scenario/scenario_toml.cpp scenario/scenario_validation.cpp
  scenario/scenario_file.cpp scenario/run_budget.cpp
  scenario/search_cutoffs.cpp scenario/solver_options.cpp scenario/uncertainty.cpp)
target_link_libraries(swarmc_scenario PUBLIC tomlplusplus::tomlplusplus)

# simulate: one run (CVODES, the observables, contacts) and batches of runs.
# SUNDIALS's vector and matrix arithmetic, and the LU solver that works with
# it, bit for bit: no fused multiply-adds. The bit-for-bit tests in
# tests/cpp/test_sundials_kernels.cpp fail without the flag.
add_library(swarmc_sundials_kernels OBJECT
  simulate/sundials_serial_vector.cpp simulate/sundials_dense_matrix.cpp simulate/sundials_dense_lu.cpp)
swarmc_engine_part(swarmc_sundials_kernels simulate)
target_compile_options(swarmc_sundials_kernels PRIVATE -ffp-contract=off)
target_link_libraries(swarmc_sundials_kernels PUBLIC SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared)
swarmc_layer(simulate scenario
  simulate/observables.cpp simulate/cvodes_system.cpp simulate/step_polynomial.cpp simulate/approach_tracker.cpp
  simulate/encounter_guard.cpp simulate/contact_watch.cpp simulate/craft_loss.cpp simulate/simulate.cpp
  simulate/parallel_jobs.cpp simulate/batch.cpp)
target_link_libraries(swarmc_simulate
  PRIVATE swarmc_sundials_kernels
  PUBLIC SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
         SUNDIALS::sunlinsolspgmr_shared SUNDIALS::sunnonlinsolfixedpoint_shared)

# analysis: what is built on many runs or on a run's derivatives: candidates
# and their robust statistics, ensembles, sensitivities.
swarmc_layer(analysis simulate
  analysis/field_sensitivity.cpp analysis/sensitivity.cpp analysis/work_gradient.cpp analysis/evaluate.cpp
  analysis/robust.cpp analysis/ensemble.cpp analysis/gradient_evaluation.cpp)

# optimize: the optimisers, their registry and checkpoints.
swarmc_layer(optimize analysis
  optimize/genetic_operators.cpp optimize/optimizer.cpp optimize/paper_ga.cpp optimize/registry.cpp
  optimize/ga.cpp optimize/optimizer_state.cpp optimize/checkpoint.cpp optimize/local_search.cpp
  optimize/hybrid.cpp optimize/driver.cpp optimize/active_set.cpp)
target_link_libraries(swarmc_optimize PUBLIC nlohmann_json::nlohmann_json PRIVATE NLopt::nlopt)

# io: reports (summaries, JSON, CSV) of every kind of result.
swarmc_layer(io optimize io/report.cpp io/command_text.cpp)

# The whole engine, for the faces (cpp/cli, cpp/python) and the tests.
add_library(swarmc INTERFACE)
target_include_directories(swarmc INTERFACE ${SWARMC_INCLUDE})
target_link_libraries(swarmc INTERFACE swarmc_io)
