#include "sim/body_contacts.hpp"

#include <algorithm>
#include <cmath>

#include "sim/length_bounds.hpp"

namespace forage::sim {

void ContactSolver::configure(const ContactSettings& settings, int robots) {
  settings_ = settings;
  const auto count = static_cast<std::size_t>(robots);
  bodies_.reserve(count);
  place_.assign(count, 0);
  listed_.assign(count, 0);
  velocity_.reserve(count);
  wheel_impulse_.reserve(count);
  // A body touches at most six others of its size without overlapping; a
  // crowd pressed together may hold a few more.
  prepared_.reserve(8 * count);
  normal_impulse_.reserve(8 * count);
  friction_impulse_.reserve(8 * count);
  inverse_mass_ = 1.0 / settings_.mass;
  pair_mass_ = settings_.mass / 2;  // the pair's effective mass along any line
  wheel_limit_ = settings_.wheel_force * settings_.tick_seconds;
}

// The iterations run on copies of the bodies' velocities side by side (by place in bodies_) and on the
// contacts with their per-tick constants computed once: the same operations on the same values in the
// same order as on the robots' arrays, so the same results to the bit.
void ContactSolver::solve(const std::vector<BodyContact>& contacts, const double* target_x, const double* target_y,
                          const double* spin, double* velocity_x, double* velocity_y) {
  bodies_.clear();
  velocity_.clear();
  prepared_.clear();
  const auto place_of = [&](int robot) {
    const auto i = static_cast<std::size_t>(robot);
    if (!listed_[i]) {
      listed_[i] = 1;
      place_[i] = static_cast<int>(bodies_.size());
      bodies_.push_back(robot);
      velocity_.push_back({velocity_x[i], velocity_y[i]});
    }
    return place_[i];
  };
  for (const auto& contact : contacts) {
    const int first = place_of(contact.first), second = place_of(contact.second);
    const auto a = static_cast<std::size_t>(contact.first), b = static_cast<std::size_t>(contact.second);
    prepared_.push_back({first, second, contact.normal_x, contact.normal_y,
                         std::max(contact.gap, 0.0) / settings_.tick_seconds, (spin[a] + spin[b]) * settings_.radius});
  }
  wheel_impulse_.assign(bodies_.size(), Velocity{0.0, 0.0});
  normal_impulse_.assign(contacts.size(), 0.0);
  friction_impulse_.assign(contacts.size(), 0.0);
  // chipmunk's order: every contact, then every wheel constraint, per iteration.
  const std::size_t contact_count = prepared_.size(), body_count = bodies_.size();
  for (int iteration = 0; iteration < settings_.iterations; ++iteration) {
    for (std::size_t c = 0; c < contact_count; ++c) apply_contact(prepared_[c], normal_impulse_[c], friction_impulse_[c]);
    for (std::size_t k = 0; k < body_count; ++k) {
      const auto i = static_cast<std::size_t>(bodies_[k]);
      apply_wheels(k, target_x[i], target_y[i]);
    }
  }
  // One more pass over the contacts, so that the velocities the wheels left
  // do not carry bodies into each other: chipmunk would let them overlap by
  // a fraction of a millimetre per sub-step and never push them apart.
  for (std::size_t c = 0; c < contact_count; ++c) apply_contact(prepared_[c], normal_impulse_[c], friction_impulse_[c]);
  for (std::size_t k = 0; k < body_count; ++k) {
    const auto i = static_cast<std::size_t>(bodies_[k]);
    velocity_x[i] = velocity_[k].x, velocity_y[i] = velocity_[k].y;
    listed_[i] = 0;
  }
}

void ContactSolver::separate(const std::vector<BodyContact>& contacts, double* x, double* y) const {
  constexpr int kPasses = 4;
  const double touching = 2 * settings_.radius;
  const double clearly_apart = touching * touching * kClearlyOutside;
  for (int pass = 0; pass < kPasses; ++pass) {
    for (const auto& contact : contacts) {
      const auto a = static_cast<std::size_t>(contact.first), b = static_cast<std::size_t>(contact.second);
      const double dx = x[b] - x[a], dy = y[b] - y[a];
      // Most pairs are clearly apart: their squared distance, rounded, decides that without hypot.
      if (dx * dx + dy * dy >= clearly_apart) continue;
      const double distance = std::hypot(dx, dy);
      if (distance >= touching || distance == 0) continue;
      const double push = (touching - distance) / (2 * distance);
      x[a] -= dx * push, y[a] -= dy * push;
      x[b] += dx * push, y[b] += dy * push;
    }
  }
}

// The bodies may close the gap between their rims within the tick but not
// overlap further; an overlap is not pushed apart (chipmunk corrects overlaps
// only beyond its 10 cm slop, which foot-bots never reach).
void ContactSolver::apply_contact(const Prepared& contact, double& normal_impulse, double& friction_impulse) {
  Velocity& first = velocity_[static_cast<std::size_t>(contact.first)];
  Velocity& second = velocity_[static_cast<std::size_t>(contact.second)];
  const double nx = contact.normal_x, ny = contact.normal_y;
  const double separating = (second.x - first.x) * nx + (second.y - first.y) * ny;
  const double old_normal = normal_impulse;
  normal_impulse = std::max(old_normal - (separating + contact.allowed_approach) * pair_mass_, 0.0);
  const double normal = normal_impulse - old_normal;
  first.x -= normal * nx * inverse_mass_, first.y -= normal * ny * inverse_mass_;
  second.x += normal * nx * inverse_mass_, second.y += normal * ny * inverse_mass_;
  // Friction along the tangent (-ny, nx): the rims' relative speed there,
  // each rim moving with its body and its turn.
  const double tx = -ny, ty = nx;
  const double sliding = (second.x - first.x) * tx + (second.y - first.y) * ty - contact.rim_spin;
  const double limit = settings_.friction * normal_impulse;
  const double old_friction = friction_impulse;
  friction_impulse = std::clamp(old_friction - sliding * pair_mass_, -limit, limit);
  const double friction = friction_impulse - old_friction;
  first.x -= friction * tx * inverse_mass_, first.y -= friction * ty * inverse_mass_;
  second.x += friction * tx * inverse_mass_, second.y += friction * ty * inverse_mass_;
}

// The wheels pull the body towards its commanded velocity with a bounded
// force (dynamics2d's pivot joint to a control body, its impulse clamped).
void ContactSolver::apply_wheels(std::size_t body, double target_x, double target_y) {
  Velocity& velocity = velocity_[body];
  Velocity& accumulated = wheel_impulse_[body];
  const double limit = wheel_limit_;
  double impulse_x = accumulated.x + (target_x - velocity.x) * settings_.mass;
  double impulse_y = accumulated.y + (target_y - velocity.y) * settings_.mass;
  if (impulse_x * impulse_x + impulse_y * impulse_y > limit * limit * kClearlyInside) {
    const double length = std::hypot(impulse_x, impulse_y);
    if (length > limit) impulse_x *= limit / length, impulse_y *= limit / length;
  }
  velocity.x += (impulse_x - accumulated.x) / settings_.mass;
  velocity.y += (impulse_y - accumulated.y) / settings_.mass;
  accumulated.x = impulse_x;
  accumulated.y = impulse_y;
}

}  // namespace forage::sim
