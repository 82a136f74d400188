cmake_minimum_required(VERSION 3.20)
project(forage VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries are also linked into the Python module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(FORAGE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FORAGE_BUILD_TESTS "Build the GoogleTest suite" ON)

add_compile_options(-Wall -Wextra)
# Determinism across builds: no fused multiply-add contraction, so Release and
# sanitizer builds compute the same floating-point results.
add_compile_options(-ffp-contract=off)
if(FORAGE_SANITIZE)
  # -O1 and line tables only: the sanitizer build is CI's longest step, and
  # this builds it about a third faster while ASan's reports keep their lines.
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG")
  set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen treats malloc as unaligned under ASan and frees with its own offset,
  # but Debian's uninstrumented libpagmo allocates Eigen matrices with plain
  # malloc; one convention for both (glibc and ASan both align to 16 bytes).
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

option(FORAGE_FUZZ "Build only the libFuzzer targets (clang; see tools/fuzz.sh)" OFF)
if(FORAGE_FUZZ)
  # Only what the readers need: the fuzz targets reach core, sim (and its replay reader), ga, and the
  # readers of the comparison's finished trials and the study's records (comparison/ and experiments/
  # build only those in the fuzz build).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(yaml-cpp REQUIRED)
  find_package(fmt REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
  pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
  find_package(nlohmann_json 3 REQUIRED)
  add_subdirectory(core)
  add_subdirectory(sim)
  add_subdirectory(ga)
  add_subdirectory(comparison)
  add_subdirectory(experiments)
  add_subdirectory(fuzz)
  return()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(NLopt REQUIRED)
find_package(pagmo 2.18 REQUIRED)  # Debian's libpagmo-dev: pagmo2's algorithms as optimisers
find_package(OpenMP REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)  # checkpoint checksums
find_package(pugixml REQUIRED)  # ARGoS experiment files (interop/)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)  # render --video

# The directories are the architecture (docs/architecture.md): core (random
# numbers, input errors, files) <- sim (robots) and ga (genomes) <- evaluators
# (joins them) <- optimisers, comparison, benchmarks <- experiments <- tools.
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(ga)
add_subdirectory(analysis)
add_subdirectory(evaluators)
add_subdirectory(optimisers)
add_subdirectory(comparison)
add_subdirectory(benchmarks)
add_subdirectory(experiments)
add_subdirectory(interop)
add_subdirectory(tools)

if(FORAGE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# The Python module, built when Debian's pybind11-dev and python3-dev are there
# (after enable_testing(), so its pytest suite is a ctest test).
# Not in sanitizer builds: an ASan-instrumented module cannot be loaded by an
# uninstrumented interpreter. The Debian interpreter is preferred over another
# python3 on PATH, because the module's tests use Debian's numpy, DEAP, pytest.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 2.6 CONFIG QUIET)
include(CMakeDependentOption)
cmake_dependent_option(FORAGE_WITH_PYTHON "Build the forage Python module (pybind11)" ON
  "Python3_FOUND;pybind11_FOUND;NOT FORAGE_SANITIZE" OFF)
message(STATUS "forage: Python module ${FORAGE_WITH_PYTHON}")
if(FORAGE_WITH_PYTHON)
  add_subdirectory(python)
endif()
