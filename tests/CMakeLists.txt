# One GoogleTest executable per *_test.cpp file; each links every library, so a
# new test file needs no edit here.
include(GoogleTest)
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE forage_sim_video forage_replay forage_interop forage_experiments forage_benchmarks forage_comparison forage_optimisers forage_evaluators forage_analysis forage_sim forage_ga
    forage_core pugixml::pugixml PkgConfig::LIBAV GTest::gtest GTest::gtest_main)  # LIBAV: the video test decodes what render writes
  target_compile_definitions(${name} PRIVATE
    FORAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FORAGE_BINARY="$<TARGET_FILE:forage>")
  add_dependencies(${name} forage)
  set(properties "")
  if(name STREQUAL "slurm_cluster_test")
    # The cluster's node is shared by these jobs: one test at a time, and
    # they wait for time limits (minutes).
    set(properties PROPERTIES RESOURCE_LOCK slurm_cluster TIMEOUT 1800)
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60 ${properties})
endforeach()
