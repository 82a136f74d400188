#include "sim/body_contacts.hpp"

#include <algorithm>
#include <cmath>

#include "sim/length_bounds.hpp"

namespace forage::sim {

void ContactSolver::configure(const ContactSettings& settings, int robots) {
  settings_ = settings;
  const auto count = static_cast<std::size_t>(robots);
  bodies_.reserve(count);
  listed_.assign(count, 0);
  wheel_impulse_x_.assign(count, 0.0);
  wheel_impulse_y_.assign(count, 0.0);
  // A body touches at most six others of its size without overlapping; a
  // crowd pressed together may hold a few more.
  normal_impulse_.reserve(8 * count);
  friction_impulse_.reserve(8 * count);
}

void ContactSolver::solve(const std::vector<BodyContact>& contacts, const double* target_x, const double* target_y,
                          const double* spin, double* velocity_x, double* velocity_y) {
  bodies_.clear();
  for (const auto& contact : contacts) {
    for (const int robot : {contact.first, contact.second}) {
      const auto i = static_cast<std::size_t>(robot);
      if (listed_[i]) continue;
      listed_[i] = 1;
      bodies_.push_back(robot);
      wheel_impulse_x_[i] = wheel_impulse_y_[i] = 0.0;
    }
  }
  normal_impulse_.assign(contacts.size(), 0.0);
  friction_impulse_.assign(contacts.size(), 0.0);
  // chipmunk's order: every contact, then every wheel constraint, per iteration.
  for (int iteration = 0; iteration < settings_.iterations; ++iteration) {
    for (std::size_t c = 0; c < contacts.size(); ++c) apply_contact(contacts[c], c, spin, velocity_x, velocity_y);
    for (const int robot : bodies_) apply_wheels(robot, target_x, target_y, velocity_x, velocity_y);
  }
  // One more pass over the contacts, so that the velocities the wheels left
  // do not carry bodies into each other: chipmunk would let them overlap by
  // a fraction of a millimetre per sub-step and never push them apart.
  for (std::size_t c = 0; c < contacts.size(); ++c) apply_contact(contacts[c], c, spin, velocity_x, velocity_y);
  for (const int robot : bodies_) listed_[static_cast<std::size_t>(robot)] = 0;
}

void ContactSolver::separate(const std::vector<BodyContact>& contacts, double* x, double* y) const {
  constexpr int kPasses = 4;
  const double touching = 2 * settings_.radius;
  for (int pass = 0; pass < kPasses; ++pass) {
    for (const auto& contact : contacts) {
      const auto a = static_cast<std::size_t>(contact.first), b = static_cast<std::size_t>(contact.second);
      const double dx = x[b] - x[a], dy = y[b] - y[a];
      // Most pairs are clearly apart: their squared distance, rounded, decides that without hypot.
      if (dx * dx + dy * dy >= touching * touching * kClearlyOutside) continue;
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
void ContactSolver::apply_contact(const BodyContact& contact, std::size_t index, const double* spin,
                                  double* velocity_x, double* velocity_y) {
  const auto a = static_cast<std::size_t>(contact.first), b = static_cast<std::size_t>(contact.second);
  const double nx = contact.normal_x, ny = contact.normal_y;
  const double inverse_mass = 1.0 / settings_.mass;
  const double pair_mass = settings_.mass / 2;  // the pair's effective mass along any line
  const double allowed_approach = std::max(contact.gap, 0.0) / settings_.tick_seconds;
  const double separating = (velocity_x[b] - velocity_x[a]) * nx + (velocity_y[b] - velocity_y[a]) * ny;
  const double old_normal = normal_impulse_[index];
  normal_impulse_[index] = std::max(old_normal - (separating + allowed_approach) * pair_mass, 0.0);
  const double normal = normal_impulse_[index] - old_normal;
  velocity_x[a] -= normal * nx * inverse_mass, velocity_y[a] -= normal * ny * inverse_mass;
  velocity_x[b] += normal * nx * inverse_mass, velocity_y[b] += normal * ny * inverse_mass;
  // Friction along the tangent (-ny, nx): the rims' relative speed there,
  // each rim moving with its body and its turn.
  const double tx = -ny, ty = nx;
  const double sliding = (velocity_x[b] - velocity_x[a]) * tx + (velocity_y[b] - velocity_y[a]) * ty -
                         (spin[a] + spin[b]) * settings_.radius;
  const double limit = settings_.friction * normal_impulse_[index];
  const double old_friction = friction_impulse_[index];
  friction_impulse_[index] = std::clamp(old_friction - sliding * pair_mass, -limit, limit);
  const double friction = friction_impulse_[index] - old_friction;
  velocity_x[a] -= friction * tx * inverse_mass, velocity_y[a] -= friction * ty * inverse_mass;
  velocity_x[b] += friction * tx * inverse_mass, velocity_y[b] += friction * ty * inverse_mass;
}

// The wheels pull the body towards its commanded velocity with a bounded
// force (dynamics2d's pivot joint to a control body, its impulse clamped).
void ContactSolver::apply_wheels(int robot, const double* target_x, const double* target_y, double* velocity_x,
                                 double* velocity_y) {
  const auto i = static_cast<std::size_t>(robot);
  const double limit = settings_.wheel_force * settings_.tick_seconds;
  double impulse_x = wheel_impulse_x_[i] + (target_x[i] - velocity_x[i]) * settings_.mass;
  double impulse_y = wheel_impulse_y_[i] + (target_y[i] - velocity_y[i]) * settings_.mass;
  if (impulse_x * impulse_x + impulse_y * impulse_y > limit * limit * kClearlyInside) {
    const double length = std::hypot(impulse_x, impulse_y);
    if (length > limit) impulse_x *= limit / length, impulse_y *= limit / length;
  }
  velocity_x[i] += (impulse_x - wheel_impulse_x_[i]) / settings_.mass;
  velocity_y[i] += (impulse_y - wheel_impulse_y_[i]) / settings_.mass;
  wheel_impulse_x_[i] = impulse_x;
  wheel_impulse_y_[i] = impulse_y;
}

}  // namespace forage::sim
