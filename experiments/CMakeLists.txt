# Experiments: studies built from the evaluators (ADMA calibration, the whole
# reproduction). Nothing below (core, sim, ga, analysis, evaluators) includes them.
add_library(forage_experiments STATIC
  adma_calibration.cpp
  reproduction.cpp
)
target_link_libraries(forage_experiments PUBLIC forage_evaluators forage_analysis forage_sim forage_ga forage_core
  PRIVATE nlohmann_json::nlohmann_json)
