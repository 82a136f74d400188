add_library(forage_evaluators STATIC
  trial_runner.cpp
  backend.cpp
  strategy_evaluation.cpp
  simulation_benchmark.cpp
  test_problems.cpp
)
target_link_libraries(forage_evaluators PUBLIC forage_sim forage_ga forage_core OpenMP::OpenMP_CXX)
