// A warmed-up world step allocates no heap memory (Box2D's rule): every
// buffer is sized when the world is built, and within the bound
// sim::trial_memory_bytes states beforehand. This test binary counts calls to
// the global operator new and the bytes they ask for.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "sim/world.hpp"

namespace {
std::atomic<long> allocations{0};
std::atomic<long> allocated_bytes{0};  // every request, none given back: a bound on the peak
}

void* operator new(std::size_t size) {
  ++allocations;
  allocated_bytes += static_cast<long>(size);
  if (void* memory = std::malloc(size ? size : 1)) return memory;
  throw std::bad_alloc();
}
void operator delete(void* memory) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t) noexcept { std::free(memory); }

namespace forage::sim {
namespace {

long allocations_during_steps(const char* strategy, Distribution distribution, int robots, bool chipmunk = false) {
  Scenario scenario = default_scenario();
  scenario.robots = robots;
  if (chipmunk) scenario.contact_sub_steps = 10, scenario.chipmunk_contacts = 1;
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
  // chipmunk's contacts carry their impulses in room reserved with the solver's.
  EXPECT_EQ(allocations_during_steps("CPFA_u", Distribution::uniform, 48, /*chipmunk=*/true), 0);
  EXPECT_EQ(allocations_during_steps("ddsa", Distribution::uniform, 48, /*chipmunk=*/true), 0);
}

// Everything a world allocates, built and run for two simulated minutes (the crowd at the nest and its
// contacts included), against the estimate the parallel back-ends check the machine's memory with.
long bytes_for_world(const Scenario& scenario) {
  const auto file = load_strategy(std::string(FORAGE_SOURCE_DIR "/params/CPFA_u.yaml"));
  const long before = allocated_bytes.load();
  {
    World world(scenario, file.strategy, Distribution::uniform, 5);
    world.run_until(16 * 120);
  }
  return allocated_bytes.load() - before;
}

TEST(Allocation, AWorldStaysWithinItsMemoryEstimate) {
  Scenario small = default_scenario();
  Scenario swarm = default_scenario();
  swarm.robots = 1000, swarm.start_columns = 40, swarm.start_rows = 25;
  swarm.resources = 100000, swarm.arena_size = 300;
  Scenario crowd = default_scenario();  // 240 robots, crowding at the nest from the start
  crowd.robots = 240, crowd.start_columns = 20, crowd.start_rows = 12;
  std::vector<long> used;
  for (const Scenario& scenario : {small, swarm, crowd}) {
    used.push_back(bytes_for_world(scenario));
    EXPECT_LE(used.back(), trial_memory_bytes(scenario)) << scenario.robots << " robots";
  }
  // The per-robot part alone (the estimate's fixed megabyte would hide it in a small swarm): 216 more
  // robots on the same arena and resources.
  EXPECT_LE(used[2] - used[0], trial_memory_bytes(crowd) - trial_memory_bytes(small));
  // dynamics2d's sub-steps move the crowd ten times a tick with the same solver and room.
  Scenario sub_stepped = crowd;
  sub_stepped.contact_sub_steps = 10;
  const long sub_stepped_bytes = bytes_for_world(sub_stepped);
  EXPECT_LE(sub_stepped_bytes - used[0], trial_memory_bytes(sub_stepped) - trial_memory_bytes(small));
  // chipmunk's contacts keep what one solve leaves the next.
  Scenario chipmunk = sub_stepped;
  chipmunk.chipmunk_contacts = 1;
  EXPECT_LE(bytes_for_world(chipmunk) - used[0], trial_memory_bytes(chipmunk) - trial_memory_bytes(small));
}

TEST(Allocation, TheCounterSeesAllocations) {
  const long before = allocations.load();
  auto* vector = new std::vector<int>(100);
  delete vector;
  EXPECT_GE(allocations.load() - before, 2);
}

}  // namespace
}  // namespace forage::sim
