#pragma once
// Contacts between foot-bot bodies in one tick, solved as ARGoS's dynamics2d
// solves them (docs/model.md, "Bodies"): each body is a disc of mass 1.6 kg
// whose wheels pull it towards its commanded velocity with at most 15 N; two
// bodies in contact cannot close in, and slip past each other against a
// friction of 0.7; nothing bounces. So a driving robot that runs into a
// stopped one pushes it (at half its speed: the two wheel forces cancel and
// the impact shares the momentum), two pushing together move a third, and a
// robot turning in place drags what presses on it.
//
// Sequential impulses, like chipmunk (the engine inside dynamics2d), on
// plain arrays: velocities in and out, no allocation after configure().
// Rotation is not solved: the foot-bot's wheels turn it with up to 150 N m,
// far more than any contact's friction can resist, so each body turns as
// commanded and its rim's speed enters the friction.
#include <cstdint>
#include <vector>

namespace forage::sim {

struct ContactSettings {
  double radius = 0.085;        // m, every body's
  double mass = 1.6;            // kg (dynamics2d's foot-bot)
  // dynamics2d's foot-bot also carries a gripper body (its own mass, pinned to the front rim): the wheels
  // accelerate both, so a lone robot's drive ramps up and down with their sum (World's motion table).
  double gripper_mass = 0.08;   // kg
  double wheel_force = 15.0;    // N, the most the wheels pull with (dynamics2d's foot-bot)
  double friction = 0.7;        // between two foot-bots (dynamics2d's foot-bot)
  double tick_seconds = 1.0 / 16;
  int iterations = 10;          // per tick (dynamics2d's default)
  int sub_steps = 10;           // physics steps a tick (ARGoS's default): a body moves at the velocity it
                                // had, and then its wheels pull it, in each
  // Contacts as chipmunk keeps them (docs/model.md, "Bodies"): a pair pushes only once the bodies
  // overlap, each contact's and each wheel's impulse is carried from one solve to the next (its warm
  // start), and the solve ends with the wheels, as chipmunk's iterations do. Off: a pair may close its gap
  // within the solve but not overlap, every solve starts from no impulse and ends with a pass over the
  // contacts.
  bool chipmunk = false;
};

// Two bodies that may touch during the tick: `gap` is the distance between
// their rims at its start (negative: they overlap), (normal_x, normal_y) the
// unit vector from `first` to `second`.
struct BodyContact {
  int first, second;
  double normal_x, normal_y, gap;
};

class ContactSolver {
 public:
  void configure(const ContactSettings& settings, int robots);
  const ContactSettings& settings() const { return settings_; }

  // Solves the tick's velocities of the bodies in `contacts` (m/s, world
  // frame, indexed by robot): velocity_x/y hold each body's velocity at the
  // end of the last tick and receive this tick's. target_x/y is the velocity
  // its wheels command, spin its commanded turning rate (rad/s).
  void solve(const std::vector<BodyContact>& contacts, const double* target_x, const double* target_y,
             const double* spin, double* velocity_x, double* velocity_y);
  // With settings().chipmunk: the next solve is physics step `step` (counted by the caller, one a
  // sub-step, solved or not); it starts from the impulses of step - 1's solve, if there was one.
  void begin_step(std::int64_t step) { step_ = step; }
  // Moves the bodies of `contacts` at the end-of-tick positions x, y (by
  // robot) apart where they overlap, half the overlap each (a few passes).
  // A sequential solve does not converge in one tick where many bodies press
  // together; chipmunk's ten sub-steps of ten iterations keep ARGoS's bodies
  // within 1.8 mm of touching (its traces, docs/fidelity.md), and without
  // this forage's would sink centimetres into each other.
  void separate(const std::vector<BodyContact>& contacts, double* x, double* y) const;

  // Where the machine has AVX-512 (on by default there), a tick's contacts are solved eight at once:
  // each pass runs the contacts in waves, a contact in the wave after the last earlier contact of either
  // of its bodies, so a wave's contacts share no body and every body still takes its contacts' impulses
  // in the contacts' order, with the same operations: the same velocities to the bit as one contact
  // after another (tests compare the two); the wheels pull four bodies at once. Off: one after another.
  void use_vectors(bool on) { use_vectors_ = on && vectors_available(); }
  static bool vectors_available();
  // The iterations stop early once one changes nothing (on by default: the same velocities to the bit,
  // which tests check with it off).
  void stop_when_settled(bool on) { stop_when_settled_ = on; }
  // The iterations the last solve ran (settings().iterations unless it settled earlier).
  int iterations_run() const { return iterations_run_; }

 private:
  void arrange(const std::vector<BodyContact>& contacts, const double* spin, bool waves);
  void apply_contact(std::size_t slot);
  void apply_contacts_in_waves();
  void apply_wheels(std::size_t body);
  void apply_wheels_in_vectors();
  void limit_wheel_impulse(double& impulse_x, double& impulse_y) const;
  void apply_carried_impulses(const std::vector<BodyContact>& contacts);
  void carry_impulses(const std::vector<BodyContact>& contacts);

  ContactSettings settings_;
  std::vector<int> bodies_;           // the robots in some contact, once each, in order of first contact
  std::vector<int> place_;            // by robot: its place in bodies_ (valid while listed_)
  std::vector<std::uint8_t> listed_;  // by robot: in bodies_
  // By place in bodies_, x then y: the copies of the velocities the solve works on, the wheels'
  // impulses accumulated this tick, and the velocities the wheels command.
  std::vector<double> velocity_, wheel_impulse_, target_;
  // The contacts as the passes read them, side by side, slot by slot: in contact order, or wave by wave
  // (use_vectors); their bodies as indices of velocity_ (x; y is the next), what stays the same through
  // the tick's iterations computed once with the expressions each iteration used to evaluate (the
  // allowed approach max(gap, 0) / tick, the rims' speed from the turns (spin_a + spin_b) x radius), and
  // the impulses accumulated this tick. In waves each wave fills whole vectors of eight slots: the
  // padding's slots act on a spare body past the others (velocity_'s last pair), with no impulse.
  std::vector<std::int32_t> first_, second_;
  std::vector<double> normal_x_, normal_y_, allowed_approach_, rim_spin_, normal_impulse_, friction_impulse_;
  // Wave w is slots wave_begin_[w] .. wave_begin_[w + 1]; each contact's wave, each body's latest.
  std::vector<int> wave_begin_, wave_of_, last_wave_;
  std::vector<std::size_t> slot_of_contact_;
  // With settings_.chipmunk, what the last solve (step carried_step_) leaves the next: its overlapping
  // contacts' impulses, sorted by pair, and by robot its wheels' impulse and the step it was solved in.
  struct CarriedContact {
    int first, second;
    double normal_impulse, friction_impulse;
  };
  std::vector<CarriedContact> carried_;
  std::int64_t carried_step_ = -2, step_ = 0;
  std::vector<double> carried_wheel_;          // by robot, x then y
  std::vector<std::int64_t> wheel_carried_at_;  // by robot: the step of its last solve
  bool use_vectors_ = vectors_available();
  bool stop_when_settled_ = true;
  int iterations_run_ = 0;
  std::uint64_t changed_ = 0;  // non-zero once this iteration changed a velocity's or an impulse's bits
  // The settings' constants, once.
  double inverse_mass_ = 0, pair_mass_ = 0, wheel_limit_ = 0;
};

}  // namespace forage::sim
