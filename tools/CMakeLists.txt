# The `forage` command line: one file per subcommand, each declaring its options
# and calling one library function. Every tools/*_command.cpp is picked up.

# Options and input loading shared by the subcommands (scenario files with
# overrides, seeds, threads); strategy lookup itself is sim/strategy_library.hpp,
# which the Python module shares.
add_library(forage_cli_options STATIC common_options.cpp)
target_link_libraries(forage_cli_options PUBLIC forage_sim forage_core CLI11::CLI11)

file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cpp)
# The browser viewer's page (tools/viewer/viewer.html), compiled in.
set(viewer_page ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html)
set(viewer_page_source ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.cpp)
add_custom_command(OUTPUT ${viewer_page_source}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${viewer_page} -DOUTPUT=${viewer_page_source} -DNAME=kViewerPage
          -P ${CMAKE_CURRENT_SOURCE_DIR}/viewer/embed_text.cmake
  DEPENDS ${viewer_page} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/embed_text.cmake)
add_executable(forage main.cpp ${command_sources} ${viewer_page_source})
target_link_libraries(forage PRIVATE forage_cli_options forage_experiments forage_benchmarks forage_comparison forage_optimisers forage_sim_video forage_sim_picture forage_replay forage_interop forage_evaluators
  forage_analysis forage_sim forage_ga forage_core CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
