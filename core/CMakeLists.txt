add_library(forage_core STATIC
  input_error.cpp
  yaml_reader.cpp
  atomic_file.cpp
  progress_bar.cpp
)
target_include_directories(forage_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(forage_core PUBLIC yaml-cpp fmt::fmt)
