# The comparison protocol (forage compare): every strategy on every
# distribution run by run on the same placements, its report (statistics,
# pictures, summary.json) and its resumable state.
add_library(forage_comparison STATIC
  comparison.cpp
  comparison_report.cpp
  comparison_state.cpp
)
target_link_libraries(forage_comparison PUBLIC forage_evaluators forage_analysis forage_sim forage_core
  PRIVATE nlohmann_json::nlohmann_json)
