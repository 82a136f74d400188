// What foot-bots do in a crowd (docs/model.md, "Bodies" and "Sensing"): their
// bodies in contact, one tick at a time (sim/body_contacts.*), and what a
// proximity sensor reads of a neighbour (sim/proximity_sensor.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "sim/body_contacts.hpp"
#include "sim/proximity_sensor.hpp"

namespace forage::sim {
namespace {

constexpr double kRadius = 0.085;
constexpr double kSpeed = 0.16;  // m/s, a foot-bot driving

// Bodies on the x axis (or anywhere), their velocities, commands and turns.
struct Bodies {
  std::vector<double> x, y, velocity_x, velocity_y, target_x, target_y, spin;

  int add(double at_x, double at_y, double moving_x, double commanded_x, double commanded_y = 0.0) {
    x.push_back(at_x), y.push_back(at_y);
    velocity_x.push_back(moving_x), velocity_y.push_back(0.0);
    target_x.push_back(commanded_x), target_y.push_back(commanded_y);
    spin.push_back(0.0);
    return static_cast<int>(x.size()) - 1;
  }
  BodyContact contact(int first, int second) const {
    const auto a = static_cast<std::size_t>(first), b = static_cast<std::size_t>(second);
    const double dx = x[b] - x[a], dy = y[b] - y[a], distance = std::hypot(dx, dy);
    return {first, second, dx / distance, dy / distance, distance - 2 * kRadius};
  }
  // Every pair whose rims are closer than `gap`, in pair order.
  std::vector<BodyContact> pairs_within(double gap) const {
    std::vector<BodyContact> contacts;
    const int count = static_cast<int>(x.size());
    for (int a = 0; a < count; ++a)
      for (int b = a + 1; b < count; ++b) {
        const auto i = static_cast<std::size_t>(a), j = static_cast<std::size_t>(b);
        if (std::hypot(x[j] - x[i], y[j] - y[i]) < 2 * kRadius + gap) contacts.push_back(contact(a, b));
      }
    return contacts;
  }
  // One tick with the given contacts; the velocities become the tick's. Returns the iterations the solve ran.
  int solve(const std::vector<BodyContact>& contacts, bool vectors = ContactSolver::vectors_available(),
            bool stop_when_settled = true) {
    ContactSolver solver;
    ContactSettings settings;
    settings.radius = kRadius;
    solver.configure(settings, static_cast<int>(x.size()));
    solver.use_vectors(vectors);
    solver.stop_when_settled(stop_when_settled);
    solver.solve(contacts, target_x.data(), target_y.data(), spin.data(), velocity_x.data(), velocity_y.data());
    return solver.iterations_run();
  }
};

TEST(BodyContacts, ADrivingRobotPushesAStoppedOneAtHalfItsSpeed) {
  Bodies bodies;
  const int driver = bodies.add(0.0, 0.0, kSpeed, kSpeed);
  const int stopped = bodies.add(2 * kRadius, 0.0, 0.0, 0.0);
  bodies.solve({bodies.contact(driver, stopped)});
  // The impact shares the momentum; the two wheel forces (15 N each) then cancel.
  EXPECT_NEAR(bodies.velocity_x[0], kSpeed / 2, 1e-9);
  EXPECT_NEAR(bodies.velocity_x[1], kSpeed / 2, 1e-9);
  // And the pair keeps moving while the driver drives: the next tick starts from there.
  bodies.solve({bodies.contact(driver, stopped)});
  EXPECT_NEAR(bodies.velocity_x[1], kSpeed / 2, 1e-9);
}

TEST(BodyContacts, TwoDrivingHeadOnStopEachOther) {
  Bodies bodies;
  const int left = bodies.add(0.0, 0.0, kSpeed, kSpeed);
  const int right = bodies.add(2 * kRadius, 0.0, -kSpeed, -kSpeed);
  bodies.solve({bodies.contact(left, right)});
  EXPECT_NEAR(bodies.velocity_x[0], 0.0, 1e-9);
  EXPECT_NEAR(bodies.velocity_x[1], 0.0, 1e-9);
}

TEST(BodyContacts, OneRobotCannotPushTwoButTwoPushOne) {
  Bodies line;
  const int driver = line.add(0.0, 0.0, kSpeed, kSpeed);
  const int middle = line.add(2 * kRadius, 0.0, 0.0, 0.0);
  const int last = line.add(4 * kRadius, 0.0, 0.0, 0.0);
  line.solve({line.contact(driver, middle), line.contact(middle, last)});
  // (ten sequential iterations leave a few mm/s, as chipmunk's would)
  EXPECT_LT(line.velocity_x[2], 0.1 * kSpeed) << "15 N cannot move two bodies each held by 15 N";
  EXPECT_LT(line.velocity_x[0], 0.1 * kSpeed);

  Bodies pair;
  const int back = pair.add(0.0, 0.0, kSpeed, kSpeed);
  const int front = pair.add(2 * kRadius, 0.0, kSpeed, kSpeed);
  const int stopped = pair.add(4 * kRadius, 0.0, 0.0, 0.0);
  pair.solve({pair.contact(back, front), pair.contact(front, stopped)});
  EXPECT_GT(pair.velocity_x[2], 0.05) << "30 N against 15 N moves it";
}

TEST(BodyContacts, AGlancingDriveSlidesAlongTheOtherBody) {
  Bodies bodies;
  // The other body's centre 80 degrees off the driving direction.
  const double angle = 80.0 * std::acos(-1.0) / 180.0;
  const int driver = bodies.add(0.0, 0.0, kSpeed, kSpeed);
  const int other = bodies.add(2 * kRadius * std::cos(angle), 2 * kRadius * std::sin(angle), 0.0, 0.0);
  bodies.solve({bodies.contact(driver, other)});
  // Along the contact's tangent the driver keeps most of its speed.
  const double tangent_x = std::sin(angle), tangent_y = -std::cos(angle);
  const double along = bodies.velocity_x[0] * tangent_x + bodies.velocity_y[0] * tangent_y;
  EXPECT_GT(along, 0.9 * kSpeed * std::sin(angle));
  const double normal = bodies.velocity_x[0] * std::cos(angle) + bodies.velocity_y[0] * std::sin(angle);
  const double other_normal = bodies.velocity_x[1] * std::cos(angle) + bodies.velocity_y[1] * std::sin(angle);
  EXPECT_LE(normal, other_normal + 1e-12) << "it does not drive into the other body";
}

TEST(BodyContacts, ARobotTurningInPlaceDragsOneThatPressesOnIt) {
  Bodies bodies;
  const int turning = bodies.add(0.0, 0.0, 0.0, 0.0);
  const int pusher = bodies.add(2 * kRadius, 0.0, -kSpeed, -kSpeed);
  bodies.spin[0] = 1.143;  // rad/s, turning left: its rim at the contact moves towards +y
  bodies.solve({bodies.contact(turning, pusher)});
  EXPECT_GT(bodies.velocity_y[1], 0.0) << "friction carries the pressing body along the turning rim";
  Bodies unpressed;
  const int still = unpressed.add(0.0, 0.0, 0.0, 0.0);
  const int beside = unpressed.add(2 * kRadius, 0.0, 0.0, 0.0);
  unpressed.spin[0] = 1.143;
  unpressed.solve({unpressed.contact(still, beside)});
  EXPECT_EQ(unpressed.velocity_y[1], 0.0) << "without a normal force there is no friction";
}

TEST(BodyContacts, BodiesCloseTheGapButDoNotOverlap) {
  Bodies bodies;
  const double gap = 0.004;  // m, less than the 0.01 m a tick's drive covers
  const int driver = bodies.add(0.0, 0.0, kSpeed, kSpeed);
  const int stopped = bodies.add(2 * kRadius + gap, 0.0, 0.0, 0.0);
  bodies.solve({bodies.contact(driver, stopped)});
  const double tick = 1.0 / 16;
  const double closing = (bodies.velocity_x[0] - bodies.velocity_x[1]) * tick;
  EXPECT_NEAR(closing, gap, 1e-12) << "the rims meet within the tick, no farther";
  // A contact that will not close within the tick changes nothing.
  Bodies apart;
  const int far = apart.add(0.0, 0.0, kSpeed, kSpeed);
  const int ahead = apart.add(2 * kRadius + 0.02, 0.0, 0.0, 0.0);
  apart.solve({apart.contact(far, ahead)});
  EXPECT_EQ(apart.velocity_x[0], kSpeed);
  EXPECT_EQ(apart.velocity_x[1], 0.0);
}

// chipmunk finds a contact only once two shapes overlap: a drive that would close a gap within the solve is
// not held back, where forage's own contacts stop it at touching.
TEST(BodyContacts, ChipmunkContactsActOnlyOnceTheBodiesOverlap) {
  const auto closing_speed = [](bool chipmunk, double gap) {
    Bodies bodies;
    const int driver = bodies.add(0.0, 0.0, kSpeed, kSpeed);
    const int stopped = bodies.add(2 * kRadius + gap, 0.0, 0.0, 0.0);
    ContactSolver solver;
    ContactSettings settings;
    settings.radius = kRadius, settings.chipmunk = chipmunk;
    solver.configure(settings, 2);
    solver.solve({bodies.contact(driver, stopped)}, bodies.target_x.data(), bodies.target_y.data(), bodies.spin.data(),
                 bodies.velocity_x.data(), bodies.velocity_y.data());
    return bodies.velocity_x[0] - bodies.velocity_x[1];
  };
  const double tick = 1.0 / 16, gap = 0.004;
  EXPECT_NEAR(closing_speed(false, gap) * tick, gap, 1e-12);
  EXPECT_EQ(closing_speed(true, gap), kSpeed) << "apart at the step's start: no contact yet";
  // Overlapping, the same contact in both: the driver pushes the other at half its speed.
  EXPECT_NEAR(closing_speed(true, -0.0002), 0.0, 1e-9);
}

// chipmunk carries each contact's and each wheel's impulse into the next step (its warm start), so one
// iteration a step is enough for two robots pressed head-on to stand; started cold each step, the wheels
// drive them into each other again in every step.
TEST(BodyContacts, ChipmunkCarriesTheImpulsesFromOneStepToTheNext) {
  const auto approach_after = [](int steps, int step_apart) {
    Bodies bodies;
    const int left = bodies.add(0.0, 0.0, 0.0, kSpeed);
    const int right = bodies.add(2 * kRadius - 0.0002, 0.0, 0.0, -kSpeed);
    ContactSolver solver;
    ContactSettings settings;
    settings.radius = kRadius, settings.chipmunk = true, settings.iterations = 1, settings.tick_seconds = 1.0 / 320;
    solver.configure(settings, 2);
    for (int step = 0; step < steps; ++step) {
      solver.begin_step(step * step_apart);
      solver.solve({bodies.contact(left, right)}, bodies.target_x.data(), bodies.target_y.data(),
                   bodies.spin.data(), bodies.velocity_x.data(), bodies.velocity_y.data());
    }
    return bodies.velocity_x[0] - bodies.velocity_x[1];
  };
  const double wheels_alone = 2 * 15.0 / 320 / 1.6;  // both wheels' most in one step, from rest
  EXPECT_NEAR(approach_after(1, 1), wheels_alone, 1e-12) << "the first step has nothing to carry";
  EXPECT_NEAR(approach_after(20, 2), wheels_alone, 1e-12) << "steps that do not follow each other carry nothing";
  EXPECT_LT(std::abs(approach_after(20, 1)), 1e-9);
}

TEST(ProximitySensor, ReadsTheFootBotsResponseNotTheGenericExponential) {
  EXPECT_EQ(footbot_proximity_reading(0.0), 1.0);
  EXPECT_EQ(footbot_proximity_reading(0.009), 1.0);  // saturated within about a centimetre
  EXPECT_NEAR(footbot_proximity_reading(0.05), 0.0100527 / 0.050163144, 1e-15);
  EXPECT_NEAR(footbot_proximity_reading(0.1), 0.1003, 1e-4);  // exp(-0.1) would be 0.905
  // The nearer of two obstacles dominates a sum of readings (1 / d).
  EXPECT_GT(footbot_proximity_reading(0.02) / footbot_proximity_reading(0.08), 3.9);
}

TEST(ProximitySensor, ARayStartingInsideABodyDoesNotSeeIt) {
  // A disc of radius 0.085 at the origin; rays along +x.
  EXPECT_NEAR(ray_to_disc(-0.1, 0.0, 1.0, 0.0, 0.0, 0.0, kRadius), 0.015, 1e-15);
  EXPECT_EQ(ray_to_disc(-0.08, 0.0, 1.0, 0.0, 0.0, 0.0, kRadius), INFINITY) << "origin inside: no hit";
  EXPECT_EQ(ray_to_disc(-0.085, 0.0, 1.0, 0.0, 0.0, 0.0, kRadius), 0.0) << "origin on the rim, entering: a hit at 0";
  EXPECT_EQ(ray_to_disc(-0.1, 0.0, -1.0, 0.0, 0.0, 0.0, kRadius), INFINITY) << "pointing away";
  EXPECT_EQ(ray_to_disc(-0.1, 0.09, 1.0, 0.0, 0.0, 0.0, kRadius), INFINITY) << "passing beside";
}

// The solve in waves of eight contacts (AVX-512) against one contact after another: the same velocities to
// the bit, for crowds pressed together (several contacts a body, long chains of them), driving, stopped
// and turning in every direction.
TEST(BodyContacts, ContactsSolvedEightAtOnceGiveTheSameVelocitiesToTheBit) {
  if (!ContactSolver::vectors_available()) GTEST_SKIP() << "no AVX-512 on this machine: only one solve to check";
  std::mt19937_64 random(29);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int contacts_solved = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Bodies bodies;
    const int side = 6 + static_cast<int>(random() % 10);
    for (int row = 0; row < side; ++row)
      for (int column = 0; column < side; ++column) {
        // Nearly touching neighbours on a grid, some pressed into each other.
        const double x = column * 2 * kRadius * (0.99 + 0.03 * unit(random)), y = row * 2 * kRadius * (0.99 + 0.03 * unit(random));
        const double heading = 2 * std::numbers::pi * unit(random), speed = random() % 3 == 0 ? 0.0 : kSpeed;
        const int body = bodies.add(x, y, speed * std::cos(heading) * unit(random), speed * std::cos(heading),
                                    speed * std::sin(heading));
        bodies.velocity_y[static_cast<std::size_t>(body)] = speed * std::sin(heading) * unit(random);
        bodies.spin[static_cast<std::size_t>(body)] = random() % 2 == 0 ? 0.0 : (unit(random) - 0.5) * 4;
      }
    const std::vector<BodyContact> contacts = bodies.pairs_within(0.02);
    const int count = static_cast<int>(bodies.x.size());
    ASSERT_GE(contacts.size(), 16u);  // enough for the waves
    contacts_solved += static_cast<int>(contacts.size());
    Bodies in_waves = bodies, one_by_one = bodies;
    for (auto* solved : {&in_waves, &one_by_one}) {
      ContactSolver solver;
      ContactSettings settings;
      settings.radius = kRadius;
      solver.configure(settings, count);
      solver.use_vectors(solved == &in_waves);
      solver.solve(contacts, solved->target_x.data(), solved->target_y.data(), solved->spin.data(),
                   solved->velocity_x.data(), solved->velocity_y.data());
    }
    for (std::size_t i = 0; i < bodies.x.size(); ++i) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(in_waves.velocity_x[i]), std::bit_cast<std::uint64_t>(one_by_one.velocity_x[i]))
          << "trial " << trial << " body " << i;
      ASSERT_EQ(std::bit_cast<std::uint64_t>(in_waves.velocity_y[i]), std::bit_cast<std::uint64_t>(one_by_one.velocity_y[i]))
          << "trial " << trial << " body " << i;
    }
  }
  EXPECT_GT(contacts_solved, 5000);
}

// Bodies scattered near each other: some pressed together, some just apart, driving, stopped or turning;
// every pair closer than `reach` between rims is a contact.
Bodies scattered_crowd(std::mt19937_64& random, int count, double reach, std::vector<BodyContact>& contacts) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Bodies bodies;
  const double side = std::sqrt(static_cast<double>(count)) * (2.4 + 3 * unit(random)) * kRadius;
  for (int k = 0; k < count; ++k) {
    const double heading = 2 * std::numbers::pi * unit(random);
    const int drive = static_cast<int>(random() % 3);  // stopped, driving, driving off at full speed
    const double speed = drive == 0 ? 0.0 : kSpeed;
    const int body = bodies.add(side * unit(random), side * unit(random),
                                drive == 2 ? speed * std::cos(heading) : speed * std::cos(heading) * unit(random),
                                speed * std::cos(heading), speed * std::sin(heading));
    bodies.velocity_y[static_cast<std::size_t>(body)] = drive == 2 ? speed * std::sin(heading) : 0.0;
    bodies.spin[static_cast<std::size_t>(body)] = random() % 2 == 0 ? 0.0 : (unit(random) - 0.5) * 4;
  }
  for (int a = 0; a < count; ++a)
    for (int b = a + 1; b < count; ++b) {
      const auto i = static_cast<std::size_t>(a), j = static_cast<std::size_t>(b);
      if (std::hypot(bodies.x[j] - bodies.x[i], bodies.y[j] - bodies.y[i]) < 2 * kRadius + reach)
        contacts.push_back(bodies.contact(a, b));
    }
  return bodies;
}

// A solve stops iterating once an iteration changes no bit of the velocities and impulses (every later
// one would repeat it): the same velocities to the bit as all ten iterations, one contact after another
// and in waves, on crowds of 2 to 60 bodies; and it does stop early where nothing presses.
// With chipmunk's warm start the carried impulses find their contacts' slots in waves as one after another:
// three steps of a pressed grid, the same velocities to the bit.
TEST(BodyContacts, ChipmunkStepsSolvedEightAtOnceGiveTheSameVelocitiesToTheBit) {
  if (!ContactSolver::vectors_available()) GTEST_SKIP() << "no AVX-512 on this machine: only one solve to check";
  Bodies bodies;
  for (int row = 0; row < 7; ++row)
    for (int column = 0; column < 7; ++column) {
      const double heading = 0.7 * (row * 7 + column);
      bodies.add(column * (2 * kRadius - 0.0003), row * (2 * kRadius - 0.0002), 0.0, kSpeed * std::cos(heading),
                 kSpeed * std::sin(heading));
    }
  const std::vector<BodyContact> contacts = bodies.pairs_within(0.02);
  const int count = static_cast<int>(bodies.x.size());
  ASSERT_GE(contacts.size(), 16u);
  Bodies in_waves = bodies, one_by_one = bodies;
  for (auto* solved : {&in_waves, &one_by_one}) {
    ContactSolver solver;
    ContactSettings settings;
    settings.radius = kRadius, settings.chipmunk = true, settings.tick_seconds = 1.0 / 320;
    solver.configure(settings, count);
    solver.use_vectors(solved == &in_waves);
    for (int step = 0; step < 3; ++step) {
      solver.begin_step(step);
      solver.solve(contacts, solved->target_x.data(), solved->target_y.data(), solved->spin.data(),
                   solved->velocity_x.data(), solved->velocity_y.data());
    }
  }
  for (std::size_t i = 0; i < bodies.x.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(in_waves.velocity_x[i]), std::bit_cast<std::uint64_t>(one_by_one.velocity_x[i]));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(in_waves.velocity_y[i]), std::bit_cast<std::uint64_t>(one_by_one.velocity_y[i]));
  }
  EXPECT_NE(in_waves.velocity_x, bodies.velocity_x) << "the grid moved";
}

TEST(BodyContacts, IterationsThatChangeNothingAreSkippedWithoutChangingABit) {
  std::mt19937_64 random(31);
  int settled_early = 0, ran_all = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<BodyContact> contacts;
    const int count = 2 + static_cast<int>(random() % (trial % 2 == 0 ? 5 : 59));
    Bodies bodies = scattered_crowd(random, count, 0.02, contacts);
    if (contacts.empty()) continue;
    for (const bool vectors : {false, true}) {
      Bodies settling = bodies, iterating = bodies;
      const int iterations = settling.solve(contacts, vectors, /*stop_when_settled=*/true);
      ASSERT_EQ(iterating.solve(contacts, vectors, /*stop_when_settled=*/false), ContactSettings{}.iterations);
      (iterations < ContactSettings{}.iterations ? settled_early : ran_all) += 1;
      for (std::size_t i = 0; i < bodies.x.size(); ++i) {
        ASSERT_EQ(std::bit_cast<std::uint64_t>(settling.velocity_x[i]), std::bit_cast<std::uint64_t>(iterating.velocity_x[i]))
            << "trial " << trial << " body " << i << (vectors ? " (vectors)" : "");
        ASSERT_EQ(std::bit_cast<std::uint64_t>(settling.velocity_y[i]), std::bit_cast<std::uint64_t>(iterating.velocity_y[i]))
            << "trial " << trial << " body " << i << (vectors ? " (vectors)" : "");
      }
    }
  }
  EXPECT_GT(settled_early, 50);
  EXPECT_GT(ran_all, 50);
}

// Two bodies within contact reach that drive apart: nothing presses, so the solve settles at once.
TEST(BodyContacts, ASolveWhereNothingPressesSettlesAtOnce) {
  Bodies bodies;
  bodies.add(0.0, 0.0, -kSpeed, -kSpeed);
  bodies.add(2 * kRadius + 0.01, 0.0, kSpeed, kSpeed);
  EXPECT_EQ(bodies.solve({bodies.contact(0, 1)}), 1);
  EXPECT_EQ(bodies.velocity_x[0], -kSpeed);
  EXPECT_EQ(bodies.velocity_x[1], kSpeed);
}

}  // namespace
}  // namespace forage::sim
