# The comparison protocol (forage compare): every strategy on every
# distribution run by run on the same placements, its report (statistics,
# pictures, summary.json) and its resumable state.
#
# The finished-trials reader on its own (core and sim only), for the fuzz
# build too.
add_library(forage_finished_trials STATIC finished_trials.cpp)
target_link_libraries(forage_finished_trials PUBLIC forage_sim forage_core)
if(FORAGE_FUZZ)
  return()
endif()

add_library(forage_comparison STATIC
  comparison.cpp
  comparison_report.cpp
  comparison_state.cpp
)
target_link_libraries(forage_comparison PUBLIC forage_finished_trials forage_evaluators forage_analysis forage_sim
  forage_core PRIVATE nlohmann_json::nlohmann_json)
