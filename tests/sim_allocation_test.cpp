// A warmed-up world step allocates no heap memory (Box2D's rule): every
// buffer is sized when the world is built. This test binary counts calls to
// the global operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "sim/world.hpp"

namespace {
std::atomic<long> allocations{0};
}

void* operator new(std::size_t size) {
  ++allocations;
  if (void* memory = std::malloc(size ? size : 1)) return memory;
  throw std::bad_alloc();
}
void operator delete(void* memory) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t) noexcept { std::free(memory); }

namespace forage::sim {
namespace {

long allocations_during_steps(const char* strategy, Distribution distribution, int robots) {
  Scenario scenario = default_scenario();
  scenario.robots = robots;
  scenario.start_columns = 12;
  scenario.start_rows = (robots + 11) / 12;
  const auto file = load_strategy(std::string(FORAGE_SOURCE_DIR "/params/") + strategy + ".yaml");
  World world(scenario, file.strategy, distribution, 3);
  world.run_until(16 * 60);  // warm up: every phase and state has been visited
  const long before = allocations.load();
  world.run_until(16 * 1800);
  return allocations.load() - before;
}

TEST(Allocation, AWarmedUpStepAllocatesNothing) {
  EXPECT_EQ(allocations_during_steps("CPFA_u", Distribution::uniform, 24), 0);
  EXPECT_EQ(allocations_during_steps("CPFA_c", Distribution::clustered, 24), 0);
  EXPECT_EQ(allocations_during_steps("adma", Distribution::powerlaw, 48), 0);
  EXPECT_EQ(allocations_during_steps("ddsa", Distribution::uniform, 24), 0);
}

TEST(Allocation, TheCounterSeesAllocations) {
  const long before = allocations.load();
  auto* vector = new std::vector<int>(100);
  delete vector;
  EXPECT_GE(allocations.load() - before, 2);
}

}  // namespace
}  // namespace forage::sim
