# Experiments: studies built from the rooms below (ADMA calibration, the
# fidelity table against ARGoS, the whole reproduction). Nothing below (core,
# sim, ga, analysis, evaluators, optimisers, comparison) includes them.
#
# The readers of the study's own records on their own (core only), for the
# fuzz build too.
add_library(forage_study_records STATIC study_records.cpp)
target_link_libraries(forage_study_records PUBLIC forage_core)
if(FORAGE_FUZZ)
  return()
endif()

add_library(forage_experiments STATIC
  adma_calibration.cpp
  adma_study.cpp
  shared_specialist_runs.cpp
  fidelity.cpp
  reproduction.cpp
)
target_link_libraries(forage_experiments PUBLIC forage_study_records forage_comparison forage_optimisers
  forage_evaluators forage_analysis forage_sim forage_ga forage_core PRIVATE nlohmann_json::nlohmann_json)
