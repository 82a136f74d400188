# Benchmarks (forage bench, forage_mpi_benchmark): the simulator, the GA, the
# optimisers against each other at one budget, and the back-ends' scaling.
add_library(forage_benchmarks STATIC
  simulation_benchmark.cpp
  ga_benchmark.cpp
  optimizer_benchmark.cpp
  mpi_benchmark.cpp
)
target_link_libraries(forage_benchmarks PUBLIC forage_optimisers forage_evaluators forage_analysis forage_sim forage_ga
  forage_core PRIVATE nlohmann_json::nlohmann_json)
# Scaling and per-task overhead of the back-ends (docs/cluster.md).
add_executable(forage_mpi_benchmark mpi_benchmark_main.cpp)
target_link_libraries(forage_mpi_benchmark PRIVATE forage_benchmarks)
