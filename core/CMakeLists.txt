# build_info.cpp is regenerated at every build so the commit is never stale.
set(FORAGE_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(forage_build_info
  BYPRODUCTS ${FORAGE_BUILD_INFO}
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUTPUT=${FORAGE_BUILD_INFO} -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  COMMENT "forage build info (version, git commit)")

add_library(forage_core STATIC
  input_error.cpp
  yaml_reader.cpp
  atomic_file.cpp
  progress_bar.cpp
  command_line.cpp
  interruption.cpp
  run_lock.cpp
  run_directory.cpp
  names.cpp
  csv.cpp
  ${FORAGE_BUILD_INFO}
)
add_dependencies(forage_core forage_build_info)
target_include_directories(forage_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(forage_core PUBLIC yaml-cpp fmt::fmt PRIVATE PkgConfig::XXHASH)
