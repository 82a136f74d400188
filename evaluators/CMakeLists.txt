# Evaluators: genome -> strategy -> trials -> fitness. The trial runners and
# the parallel back-ends (OpenMP threads, MPI ranks and their wire format), a
# strategy's trials (evaluate), the CPFA as a GA problem, and the records of
# trials every output shares (per-run columns and provenance).
add_library(forage_evaluators STATIC
  trial_runner.cpp
  backend.cpp
  mpi_wire.cpp
  mpi_backend.cpp
  strategy_evaluation.cpp
  output_schema.cpp
  cpfa_problem.cpp
)
target_link_libraries(forage_evaluators PUBLIC forage_sim forage_ga forage_core OpenMP::OpenMP_CXX)
target_link_libraries(forage_evaluators PRIVATE nlohmann_json::nlohmann_json)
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
