# Optimisers: what searches a GA problem's genomes. The evolution run (forage's
# GA in a resumable run directory, evolve/resume/export), NLopt's global
# baselines, pagmo2's algorithms, NLopt local refinement (refine), and the
# analytic test problems they are checked on.
add_library(forage_optimisers STATIC
  evolution_run.cpp
  nlopt_baseline.cpp
  pagmo_optimizer.cpp
  local_refinement.cpp
  test_problems.cpp
)
target_link_libraries(forage_optimisers PUBLIC forage_evaluators forage_analysis forage_sim forage_ga forage_core
  PRIVATE nlohmann_json::nlohmann_json NLopt::nlopt)
# pagmo2's algorithms (--optimizer pagmo:NAME); their state is saved with Boost.Serialization.
target_link_libraries(forage_optimisers PRIVATE Pagmo::pagmo)
