add_library(forage_evaluators STATIC
  trial_runner.cpp
  backend.cpp
  mpi_wire.cpp
  mpi_backend.cpp
  mpi_benchmark.cpp
  strategy_evaluation.cpp
  simulation_benchmark.cpp
  test_problems.cpp
  comparison.cpp
  comparison_report.cpp
  output_schema.cpp
  comparison_state.cpp
  cpfa_problem.cpp
  evolution_run.cpp
  nlopt_baseline.cpp
  pagmo_optimizer.cpp
  local_refinement.cpp
  ga_benchmark.cpp
  fidelity.cpp
  optimizer_benchmark.cpp
)
target_link_libraries(forage_evaluators PUBLIC forage_sim forage_ga forage_core OpenMP::OpenMP_CXX)
# The comparison protocol and its report (statistics, pictures, summary.json).
target_link_libraries(forage_evaluators PUBLIC forage_analysis PRIVATE nlohmann_json::nlohmann_json)
# Evolution runs, NLopt baselines and local refinement (evolve/resume/export/refine).
target_link_libraries(forage_evaluators PRIVATE NLopt::nlopt)
# pagmo2's algorithms (--optimizer pagmo:NAME); their state is saved with Boost.Serialization.
target_link_libraries(forage_evaluators PRIVATE Pagmo::pagmo)
# MPI back-end (mpi_backend.cpp): on by default when an MPI is found; without
# it mpi_backend.cpp compiles to stubs and every command uses OpenMP.
find_package(MPI COMPONENTS CXX QUIET)
include(CMakeDependentOption)
cmake_dependent_option(FORAGE_WITH_MPI "Build the MPI back-end (mpirun -np R forage ...)" ON "MPI_CXX_FOUND" OFF)
if(FORAGE_WITH_MPI)
  target_link_libraries(forage_evaluators PUBLIC MPI::MPI_CXX)
  target_compile_definitions(forage_evaluators PUBLIC FORAGE_HAVE_MPI)
endif()
message(STATUS "forage: MPI back-end ${FORAGE_WITH_MPI}")
# Scaling and per-task overhead of the back-ends (docs/cluster.md).
add_executable(forage_mpi_benchmark mpi_benchmark_main.cpp)
target_link_libraries(forage_mpi_benchmark PRIVATE forage_evaluators)
