# The `forage` Python module (pybind11): a thin layer over the libraries, so an
# optimiser written in Python (DEAP, pymoo, numpy) can call the simulator.
# Importable from the build tree (PYTHONPATH=build/python) and installed with
# `cmake --install build --component python` into FORAGE_PYTHON_INSTALL_DIR.
pybind11_add_module(forage_python MODULE NO_EXTRAS  # no LTO: the libraries are already optimised
  module.cpp
  inputs.cpp
  replays.cpp
  runs.cpp
  statistics.cpp
)
set_target_properties(forage_python PROPERTIES
  OUTPUT_NAME forage
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(forage_python PRIVATE forage_evaluators forage_analysis forage_replay forage_sim forage_ga
  forage_core fmt::fmt)

set(FORAGE_PYTHON_INSTALL_DIR
  "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
  CACHE STRING "Where `cmake --install` puts the forage Python module (relative to the prefix)")
install(TARGETS forage_python LIBRARY DESTINATION ${FORAGE_PYTHON_INSTALL_DIR} COMPONENT python)

if(FORAGE_BUILD_TESTS)
  # The module's tests and the examples, with the Debian interpreter's pytest.
  add_test(NAME python_module
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_module PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};FORAGE_BINARY=$<TARGET_FILE:forage>;FORAGE_BUILD_DIR=${PROJECT_BINARY_DIR};MPLBACKEND=Agg;OMP_NUM_THREADS=2"
    TIMEOUT 900)
endif()
