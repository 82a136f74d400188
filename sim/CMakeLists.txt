add_library(forage_sim STATIC
  body_contacts.cpp
  proximity_ring.cpp
  scenario.cpp
  strategy.cpp
  strategy_library.cpp
  resource_field.cpp
  placement.cpp
  resource_layout.cpp
  pheromone_board.cpp
  robot_index.cpp
  robots_within.cpp
  cpfa_controller.cpp
  navigation.cpp
  ddsa_controller.cpp
  world.cpp
  trial.cpp
)
target_link_libraries(forage_sim PUBLIC forage_core)
# The libraries are position-independent (the Python module links them), and GCC then keeps every call
# between the simulator's own functions a call, in case a shared library replaced one of them; none is
# replaced, so let it inline them (the step's small helpers). Floating-point results do not change:
# inlining neither reorders nor contracts arithmetic (-ffp-contract=off).
target_compile_options(forage_sim PRIVATE -fno-semantic-interposition)
# The ring's rays run in vector registers only with GCC's full vectoriser and if sqrt need not set
# errno (it never does there: its argument is clamped at zero); the results are the same either way.
set_source_files_properties(proximity_ring.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno")
# Where the strategy library is found by name (sim/strategy_library.hpp).
target_compile_definitions(forage_sim PRIVATE FORAGE_PARAMS_DIR="${PROJECT_SOURCE_DIR}/params")

# The arena picture needs cairo; the simulator itself does not.
add_library(forage_sim_picture STATIC arena_picture.cpp)
target_link_libraries(forage_sim_picture PUBLIC forage_sim PkgConfig::CAIRO)

# Replay files (recorded runs for the browser viewer and videos).
add_library(forage_replay STATIC replay.cpp)
target_link_libraries(forage_replay PUBLIC forage_sim nlohmann_json::nlohmann_json fmt::fmt)

# The fuzz build (FORAGE_FUZZ) reaches the readers only: no videos.
if(FORAGE_FUZZ)
  return()
endif()

# Videos: the picture's frames encoded with Debian's FFmpeg libraries.
add_library(forage_sim_video STATIC arena_video.cpp)
target_link_libraries(forage_sim_video PUBLIC forage_sim_picture PRIVATE PkgConfig::LIBAV)
