# Files for other simulators (the ARGoS cross-check, docs/fidelity.md).
add_library(forage_interop STATIC argos_experiment.cpp)
target_link_libraries(forage_interop PUBLIC forage_sim PRIVATE pugixml::pugixml fmt::fmt)
