# The generic GA engine: genomes, problems, operators, settings, the algorithm,
# checkpoints and history. It knows nothing of robots (links only forage_core).

# params/ga.yaml is built in as the defaults, so the GA runs without a file.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/../params/ga.yaml)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/../params/ga.yaml FORAGE_GA_DEFAULTS_YAML)
configure_file(default_settings.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_settings.cpp @ONLY)

add_library(forage_ga STATIC
  genome.cpp
  problem.cpp
  operators.cpp
  settings.cpp
  algorithm.cpp
  uh_cmaes.cpp
  checkpoint.cpp
  history.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_settings.cpp
)
target_link_libraries(forage_ga PUBLIC forage_core Eigen3::Eigen PRIVATE PkgConfig::XXHASH)
