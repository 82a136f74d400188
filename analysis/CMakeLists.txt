# Statistics and pictures. Knows nothing of robots or genomes: it takes labelled
# samples (vectors of doubles) and produces numbers and images.
add_library(forage_analysis STATIC
  statistics.cpp
  plots.cpp
)
target_include_directories(forage_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(forage_analysis
  PUBLIC forage_core
  PRIVATE Eigen3::Eigen Boost::headers PkgConfig::CAIRO fmt::fmt)
