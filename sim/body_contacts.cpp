#include "sim/body_contacts.hpp"

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

#include "sim/length_bounds.hpp"

namespace forage::sim {

namespace {

// Non-zero when a and b differ in any bit (the sign of a zero included).
[[gnu::always_inline]] inline std::uint64_t bits_differ(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) ^ std::bit_cast<std::uint64_t>(b);
}

constexpr double kNoLimit = std::numeric_limits<double>::infinity();

// Contacts (or what is carried of them) in the order of their pairs.
constexpr auto pair_before = [](const auto& a, const auto& b) {
  return a.first != b.first ? a.first < b.first : a.second < b.second;
};

}  // namespace

void ContactSolver::configure(const ContactSettings& settings, int robots) {
  settings_ = settings;
  const auto count = static_cast<std::size_t>(robots);
  bodies_.reserve(count);
  place_.assign(count, 0);
  listed_.assign(count, 0);
  velocity_.reserve(2 * count + 2);  // and the waves' spare body
  wheel_impulse_.reserve(2 * count + 2);
  target_.reserve(2 * count);
  last_wave_.reserve(count);
  // A body touches at most six others of its size without overlapping; a
  // crowd pressed together may hold a few more.
  const std::size_t slots = 8 * count + 7;
  for (auto* array : {&first_, &second_}) array->reserve(slots);
  for (auto* array : {&normal_x_, &normal_y_, &allowed_approach_, &rim_spin_, &normal_impulse_, &friction_impulse_})
    array->reserve(slots);
  wave_of_.reserve(8 * count);
  carried_.clear();
  carried_step_ = -2;
  if (settings_.chipmunk) {
    slot_of_contact_.reserve(slots);
    carried_.reserve(slots);
    carried_wheel_.assign(2 * count, 0.0);
    wheel_carried_at_.assign(count, -2);
  }
  wave_begin_.reserve(8 * count + 1);
  inverse_mass_ = 1.0 / settings_.mass;
  pair_mass_ = settings_.mass / 2;  // the pair's effective mass along any line
  wheel_limit_ = settings_.wheel_force * settings_.tick_seconds;
}

bool ContactSolver::vectors_available() {
  static const bool available = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
  return available;
}

// The iterations run on copies of the bodies' velocities side by side (by place in bodies_) and on the
// contacts with their per-tick constants computed once: the same operations on the same values in the
// same order as on the robots' arrays, so the same results to the bit.
void ContactSolver::solve(const std::vector<BodyContact>& contacts, const double* target_x, const double* target_y,
                          const double* spin, double* velocity_x, double* velocity_y) {
  bodies_.clear();
  velocity_.clear();
  target_.clear();
  for (const auto& contact : contacts) {
    for (const int robot : {contact.first, contact.second}) {
      const auto i = static_cast<std::size_t>(robot);
      if (listed_[i]) continue;
      listed_[i] = 1;
      place_[i] = static_cast<int>(bodies_.size());
      bodies_.push_back(robot);
      velocity_.push_back(velocity_x[i]), velocity_.push_back(velocity_y[i]);
      target_.push_back(target_x[i]), target_.push_back(target_y[i]);
    }
  }
  // Waves pay where there are enough contacts to fill the vectors.
  const bool waves = use_vectors_ && contacts.size() >= 16;
  // The waves' padding contacts act on a body of their own past the others, never read.
  if (waves) velocity_.push_back(0.0), velocity_.push_back(0.0);
  wheel_impulse_.assign(velocity_.size(), 0.0);
  arrange(contacts, spin, waves);
  if (settings_.chipmunk) apply_carried_impulses(contacts);
  const auto contact_pass = [&] {
    if (waves) {
      apply_contacts_in_waves();
      return;
    }
    for (std::size_t c = 0; c < contacts.size(); ++c) apply_contact(c);
  };
  // chipmunk's order: every contact, then every wheel constraint, per iteration.
  const std::size_t body_count = bodies_.size();
  iterations_run_ = 0;
  for (int iteration = 0; iteration < settings_.iterations; ++iteration) {
    ++iterations_run_;
    changed_ = 0;
    contact_pass();
    if (use_vectors_) {
      apply_wheels_in_vectors();
    } else {
      for (std::size_t k = 0; k < body_count; ++k) apply_wheels(k);
    }
    // An iteration is a function of the velocities and the impulses alone: one that left every bit of
    // them as it found them would be repeated, to the bit, by each iteration after it.
    if (changed_ == 0 && stop_when_settled_) break;
  }
  // forage's own contacts: one more pass over the contacts, so that the velocities the wheels left do not
  // carry bodies into each other. chipmunk's end with the wheels (its bodies overlap by a fraction of a
  // millimetre a step and are never pushed apart) and carry their impulses to the next step.
  if (settings_.chipmunk)
    carry_impulses(contacts);
  else
    contact_pass();
  for (std::size_t k = 0; k < body_count; ++k) {
    const auto i = static_cast<std::size_t>(bodies_[k]);
    velocity_x[i] = velocity_[2 * k], velocity_y[i] = velocity_[2 * k + 1];
    listed_[i] = 0;
  }
}

// chipmunk's warm start: a contact that overlapped in the last step and still does starts from the
// impulses it ended that step with (along its normal and tangent of now), a body's wheels from theirs.
void ContactSolver::apply_carried_impulses(const std::vector<BodyContact>& contacts) {
  const bool carried = carried_step_ == step_ - 1;
  for (std::size_t c = 0; carried && c < contacts.size(); ++c) {
    const BodyContact& contact = contacts[c];
    if (contact.gap >= 0) continue;
    const auto found = std::lower_bound(carried_.begin(), carried_.end(), contact, pair_before);
    if (found == carried_.end() || found->first != contact.first || found->second != contact.second) continue;
    const std::size_t slot = slot_of_contact_[c];
    normal_impulse_[slot] = found->normal_impulse, friction_impulse_[slot] = found->friction_impulse;
    const double nx = normal_x_[slot], ny = normal_y_[slot];
    const double impulse_x = found->normal_impulse * nx - found->friction_impulse * ny;
    const double impulse_y = found->normal_impulse * ny + found->friction_impulse * nx;
    double* first = velocity_.data() + first_[slot];
    double* second = velocity_.data() + second_[slot];
    first[0] -= impulse_x * inverse_mass_, first[1] -= impulse_y * inverse_mass_;
    second[0] += impulse_x * inverse_mass_, second[1] += impulse_y * inverse_mass_;
  }
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    const auto i = static_cast<std::size_t>(bodies_[k]);
    if (wheel_carried_at_[i] != step_ - 1) continue;
    for (std::size_t axis = 0; axis < 2; ++axis) {
      wheel_impulse_[2 * k + axis] = carried_wheel_[2 * i + axis];
      velocity_[2 * k + axis] += carried_wheel_[2 * i + axis] * inverse_mass_;
    }
  }
}

void ContactSolver::carry_impulses(const std::vector<BodyContact>& contacts) {
  carried_.clear();
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const std::size_t slot = slot_of_contact_[c];
    if (contacts[c].gap < 0)
      carried_.push_back({contacts[c].first, contacts[c].second, normal_impulse_[slot], friction_impulse_[slot]});
  }
  std::sort(carried_.begin(), carried_.end(), pair_before);
  carried_step_ = step_;
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    const auto i = static_cast<std::size_t>(bodies_[k]);
    carried_wheel_[2 * i] = wheel_impulse_[2 * k], carried_wheel_[2 * i + 1] = wheel_impulse_[2 * k + 1];
    wheel_carried_at_[i] = step_;
  }
}

// The contacts into their slots: in contact order, or wave by wave, a contact's wave one past the latest
// wave of either body's earlier contacts (a counting sort, contact order within a wave).
void ContactSolver::arrange(const std::vector<BodyContact>& contacts, const double* spin, bool waves) {
  const std::size_t count = contacts.size();
  const auto place = [&](std::size_t c) {
    const BodyContact& contact = contacts[c];
    const std::array<int, 2> places = {place_[static_cast<std::size_t>(contact.first)],
                                       place_[static_cast<std::size_t>(contact.second)]};
    return places;
  };
  wave_begin_.assign(2, 0);
  wave_begin_[1] = static_cast<int>(count);
  wave_of_.assign(count, 0);
  if (settings_.chipmunk) slot_of_contact_.assign(count, 0);
  if (waves) {
    last_wave_.assign(bodies_.size(), -1);
    int wave_count = 0;
    for (std::size_t c = 0; c < count; ++c) {
      const auto [a, b] = place(c);
      const auto first = static_cast<std::size_t>(a), second = static_cast<std::size_t>(b);
      const int wave = std::max(last_wave_[first], last_wave_[second]) + 1;
      wave_of_[c] = last_wave_[first] = last_wave_[second] = wave;
      wave_count = std::max(wave_count, wave + 1);
    }
    // Each wave padded to whole vectors of eight.
    wave_begin_.assign(static_cast<std::size_t>(wave_count) + 1, 0);
    for (const int wave : wave_of_) ++wave_begin_[static_cast<std::size_t>(wave) + 1];
    for (std::size_t w = 0; w < static_cast<std::size_t>(wave_count); ++w)
      wave_begin_[w + 1] = wave_begin_[w] + (wave_begin_[w + 1] + 7) / 8 * 8;
    last_wave_.assign(wave_begin_.begin(), wave_begin_.end() - 1);  // reused: each wave's next slot
  } else {
    last_wave_.assign(1, 0);
  }
  // Slots no contact takes (a wave's padding) act on the spare body past the others, with no impulse.
  const auto room = static_cast<std::size_t>(wave_begin_.back());
  const int spare = 2 * static_cast<int>(bodies_.size());
  for (auto* array : {&first_, &second_}) array->assign(room, spare);
  for (auto* array : {&normal_x_, &normal_y_, &allowed_approach_, &rim_spin_, &normal_impulse_, &friction_impulse_})
    array->assign(room, 0.0);
  for (std::size_t c = 0; c < count; ++c) {
    const auto slot = static_cast<std::size_t>(last_wave_[static_cast<std::size_t>(wave_of_[c])]++);
    if (settings_.chipmunk) slot_of_contact_[c] = slot;
    const BodyContact& contact = contacts[c];
    const auto [a, b] = place(c);
    first_[slot] = 2 * a, second_[slot] = 2 * b;
    normal_x_[slot] = contact.normal_x, normal_y_[slot] = contact.normal_y;
    // chipmunk finds a contact only where two shapes overlap: bodies apart at the step's start may close in.
    allowed_approach_[slot] = settings_.chipmunk ? (contact.gap < 0 ? 0.0 : kNoLimit)
                                                 : std::max(contact.gap, 0.0) / settings_.tick_seconds;
    rim_spin_[slot] = (spin[static_cast<std::size_t>(contact.first)] + spin[static_cast<std::size_t>(contact.second)]) *
                      settings_.radius;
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
void ContactSolver::apply_contact(std::size_t slot) {
  double* first = velocity_.data() + first_[slot];
  double* second = velocity_.data() + second_[slot];
  const double first_x = first[0], first_y = first[1], second_x = second[0], second_y = second[1];
  const double nx = normal_x_[slot], ny = normal_y_[slot];
  const double separating = (second[0] - first[0]) * nx + (second[1] - first[1]) * ny;
  const double old_normal = normal_impulse_[slot];
  normal_impulse_[slot] = std::max(old_normal - (separating + allowed_approach_[slot]) * pair_mass_, 0.0);
  const double normal = normal_impulse_[slot] - old_normal;
  first[0] -= normal * nx * inverse_mass_, first[1] -= normal * ny * inverse_mass_;
  second[0] += normal * nx * inverse_mass_, second[1] += normal * ny * inverse_mass_;
  // Friction along the tangent (-ny, nx): the rims' relative speed there,
  // each rim moving with its body and its turn.
  const double tx = -ny, ty = nx;
  const double sliding = (second[0] - first[0]) * tx + (second[1] - first[1]) * ty - rim_spin_[slot];
  const double limit = settings_.friction * normal_impulse_[slot];
  const double old_friction = friction_impulse_[slot];
  friction_impulse_[slot] = std::clamp(old_friction - sliding * pair_mass_, -limit, limit);
  const double friction = friction_impulse_[slot] - old_friction;
  first[0] -= friction * tx * inverse_mass_, first[1] -= friction * ty * inverse_mass_;
  second[0] += friction * tx * inverse_mass_, second[1] += friction * ty * inverse_mass_;
  changed_ |= bits_differ(first[0], first_x) | bits_differ(first[1], first_y) | bits_differ(second[0], second_x) |
              bits_differ(second[1], second_y) | bits_differ(normal_impulse_[slot], old_normal) |
              bits_differ(friction_impulse_[slot], old_friction);
}

// The wheels pull the body towards its commanded velocity with a bounded
// force (dynamics2d's pivot joint to a control body, its impulse clamped).
void ContactSolver::apply_wheels(std::size_t body) {
  double* velocity = velocity_.data() + 2 * body;
  double* accumulated = wheel_impulse_.data() + 2 * body;
  const double* target = target_.data() + 2 * body;
  double impulse_x = accumulated[0] + (target[0] - velocity[0]) * settings_.mass;
  double impulse_y = accumulated[1] + (target[1] - velocity[1]) * settings_.mass;
  if (impulse_x * impulse_x + impulse_y * impulse_y > wheel_limit_ * wheel_limit_ * kClearlyInside)
    limit_wheel_impulse(impulse_x, impulse_y);
  const double velocity_x = velocity[0], velocity_y = velocity[1];
  velocity[0] += (impulse_x - accumulated[0]) / settings_.mass;
  velocity[1] += (impulse_y - accumulated[1]) / settings_.mass;
  changed_ |= bits_differ(velocity[0], velocity_x) | bits_differ(velocity[1], velocity_y) |
              bits_differ(impulse_x, accumulated[0]) | bits_differ(impulse_y, accumulated[1]);
  accumulated[0] = impulse_x;
  accumulated[1] = impulse_y;
}

namespace {

// Eight bodies' velocities, each an (x, y) pair at velocity + body[k], as their x and y: four pairs in each
// of two vectors, then the x's and the y's picked out; and back.
__attribute__((target("avx512f,avx512dq"), always_inline)) inline void load_velocities(
    const double* velocity, const std::int32_t* body, __m512d& x, __m512d& y) {
  __m512d first_four = _mm512_zextpd128_pd512(_mm_loadu_pd(velocity + body[0]));
  first_four = _mm512_insertf64x2(first_four, _mm_loadu_pd(velocity + body[1]), 1);
  first_four = _mm512_insertf64x2(first_four, _mm_loadu_pd(velocity + body[2]), 2);
  first_four = _mm512_insertf64x2(first_four, _mm_loadu_pd(velocity + body[3]), 3);
  __m512d last_four = _mm512_zextpd128_pd512(_mm_loadu_pd(velocity + body[4]));
  last_four = _mm512_insertf64x2(last_four, _mm_loadu_pd(velocity + body[5]), 1);
  last_four = _mm512_insertf64x2(last_four, _mm_loadu_pd(velocity + body[6]), 2);
  last_four = _mm512_insertf64x2(last_four, _mm_loadu_pd(velocity + body[7]), 3);
  x = _mm512_permutex2var_pd(first_four, _mm512_setr_epi64(0, 2, 4, 6, 8, 10, 12, 14), last_four);
  y = _mm512_permutex2var_pd(first_four, _mm512_setr_epi64(1, 3, 5, 7, 9, 11, 13, 15), last_four);
}

__attribute__((target("avx512f,avx512dq"), always_inline)) inline void store_velocities(
    double* velocity, const std::int32_t* body, __m512d x, __m512d y) {
  const __m512d first_four = _mm512_permutex2var_pd(x, _mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11), y);
  const __m512d last_four = _mm512_permutex2var_pd(x, _mm512_setr_epi64(4, 12, 5, 13, 6, 14, 7, 15), y);
  _mm_storeu_pd(velocity + body[0], _mm512_extractf64x2_pd(first_four, 0));
  _mm_storeu_pd(velocity + body[1], _mm512_extractf64x2_pd(first_four, 1));
  _mm_storeu_pd(velocity + body[2], _mm512_extractf64x2_pd(first_four, 2));
  _mm_storeu_pd(velocity + body[3], _mm512_extractf64x2_pd(first_four, 3));
  _mm_storeu_pd(velocity + body[4], _mm512_extractf64x2_pd(last_four, 0));
  _mm_storeu_pd(velocity + body[5], _mm512_extractf64x2_pd(last_four, 1));
  _mm_storeu_pd(velocity + body[6], _mm512_extractf64x2_pd(last_four, 2));
  _mm_storeu_pd(velocity + body[7], _mm512_extractf64x2_pd(last_four, 3));
}

// bits_differ lane by lane.
__attribute__((target("avx512f,avx512dq"), always_inline)) inline __m512i bits_differ(__m512d a, __m512d b) {
  return _mm512_xor_si512(_mm512_castpd_si512(a), _mm512_castpd_si512(b));
}

}  // namespace

void ContactSolver::limit_wheel_impulse(double& impulse_x, double& impulse_y) const {
  const double limit = wheel_limit_;
  const double length = std::hypot(impulse_x, impulse_y);
  if (length > limit) impulse_x *= limit / length, impulse_y *= limit / length;
}

// apply_wheels on four bodies at once, their (x, y) pairs side by side: the same operations in the same
// order (x * x + y * y is y * y + x * x to the bit), the bodies whose impulse may exceed the limit limited
// one by one.
__attribute__((target("avx512f,avx512dq"))) void ContactSolver::apply_wheels_in_vectors() {
  const __m512d mass = _mm512_set1_pd(settings_.mass);
  const __m512d limit_squared = _mm512_set1_pd(wheel_limit_ * wheel_limit_ * kClearlyInside);
  const std::size_t count = 2 * bodies_.size();
  __m512i changed = _mm512_setzero_si512();
  for (std::size_t k = 0; k < count; k += 8) {
    const auto lanes = static_cast<__mmask8>(count - k >= 8 ? 0xff : (1u << (count - k)) - 1);
    double* velocity = velocity_.data() + k;
    double* accumulated = wheel_impulse_.data() + k;
    const __m512d speed = _mm512_maskz_loadu_pd(lanes, velocity);
    const __m512d before = _mm512_maskz_loadu_pd(lanes, accumulated);
    __m512d impulse = _mm512_add_pd(
        before, _mm512_mul_pd(_mm512_sub_pd(_mm512_maskz_loadu_pd(lanes, target_.data() + k), speed), mass));
    const __m512d squares = _mm512_mul_pd(impulse, impulse);
    // Each pair's y * y beside its x * x and the other way round (all lanes kept: the masked form only
    // spares GCC 12's warning about the plain form's undefined source).
    const __m512d swapped = _mm512_maskz_permute_pd(0xff, squares, 0x55);
    const __m512d length_squared = _mm512_add_pd(squares, swapped);
    const auto over = static_cast<unsigned>(_mm512_cmp_pd_mask(length_squared, limit_squared, _CMP_GT_OQ) & lanes);
    if (over != 0) {
      alignas(64) std::array<double, 8> limited;
      _mm512_store_pd(limited.data(), impulse);
      for (unsigned pair = 0; pair < 4; ++pair)
        if (over & (1u << (2 * pair))) limit_wheel_impulse(limited[2 * pair], limited[2 * pair + 1]);
      impulse = _mm512_load_pd(limited.data());
    }
    const __m512d new_speed = _mm512_add_pd(speed, _mm512_div_pd(_mm512_sub_pd(impulse, before), mass));
    _mm512_mask_storeu_pd(velocity, lanes, new_speed);
    _mm512_mask_storeu_pd(accumulated, lanes, impulse);
    // The lanes past the bodies hold zeros on both sides (masked loads), so they never count as changed.
    changed = _mm512_or_si512(changed, bits_differ(new_speed, speed));
    changed = _mm512_or_si512(changed, bits_differ(impulse, before));
  }
  changed_ |= _mm512_test_epi64_mask(changed, changed);
}

// apply_contact's operations, in its order, on eight contacts of a wave at once (their bodies' velocities
// loaded and stored back pair by pair: no two share a body but the padding's spare). std::max(v, 0) is
// (v < 0 ? 0 : v), std::clamp(v, lo, hi) is min(max(v, lo), hi) with std::max(v, lo) = (v < lo ? lo : v)
// and std::min(m, hi) = (hi < m ? hi : m): the same blends here; -x flips the sign bit, as negation does.
__attribute__((target("avx512f,avx512dq"))) void ContactSolver::apply_contacts_in_waves() {
  double* velocity = velocity_.data();
  const __m512d inverse_mass = _mm512_set1_pd(inverse_mass_), pair_mass = _mm512_set1_pd(pair_mass_);
  const __m512d friction_coefficient = _mm512_set1_pd(settings_.friction), zero = _mm512_setzero_pd();
  const __m512d sign = _mm512_set1_pd(-0.0);
  const int end = wave_begin_.back();
  __m512i changed = _mm512_setzero_si512();
  for (int c = 0; c < end; c += 8) {
    __m512d ax, ay, bx, by;
    load_velocities(velocity, first_.data() + c, ax, ay);
    load_velocities(velocity, second_.data() + c, bx, by);
    const __m512d first_x = ax, first_y = ay, second_x = bx, second_y = by;
    const __m512d nx = _mm512_loadu_pd(normal_x_.data() + c), ny = _mm512_loadu_pd(normal_y_.data() + c);
    const __m512d old_normal = _mm512_loadu_pd(normal_impulse_.data() + c);
    const __m512d separating = _mm512_add_pd(_mm512_mul_pd(_mm512_sub_pd(bx, ax), nx),
                                             _mm512_mul_pd(_mm512_sub_pd(by, ay), ny));
    const __m512d pressed = _mm512_sub_pd(
        old_normal, _mm512_mul_pd(_mm512_add_pd(separating, _mm512_loadu_pd(allowed_approach_.data() + c)), pair_mass));
    const __m512d new_normal = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(pressed, zero, _CMP_LT_OQ), pressed, zero);
    const __m512d normal = _mm512_sub_pd(new_normal, old_normal);
    const __m512d push_x = _mm512_mul_pd(_mm512_mul_pd(normal, nx), inverse_mass);
    const __m512d push_y = _mm512_mul_pd(_mm512_mul_pd(normal, ny), inverse_mass);
    ax = _mm512_sub_pd(ax, push_x), ay = _mm512_sub_pd(ay, push_y);
    bx = _mm512_add_pd(bx, push_x), by = _mm512_add_pd(by, push_y);
    const __m512d tx = _mm512_xor_pd(ny, sign), ty = nx;
    const __m512d sliding = _mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(_mm512_sub_pd(bx, ax), tx),
                                                        _mm512_mul_pd(_mm512_sub_pd(by, ay), ty)),
                                          _mm512_loadu_pd(rim_spin_.data() + c));
    const __m512d limit = _mm512_mul_pd(friction_coefficient, new_normal);
    const __m512d lowest = _mm512_xor_pd(limit, sign);
    const __m512d old_friction = _mm512_loadu_pd(friction_impulse_.data() + c);
    const __m512d wanted = _mm512_sub_pd(old_friction, _mm512_mul_pd(sliding, pair_mass));
    const __m512d at_least = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(wanted, lowest, _CMP_LT_OQ), wanted, lowest);
    const __m512d new_friction = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(limit, at_least, _CMP_LT_OQ), at_least, limit);
    const __m512d friction = _mm512_sub_pd(new_friction, old_friction);
    const __m512d drag_x = _mm512_mul_pd(_mm512_mul_pd(friction, tx), inverse_mass);
    const __m512d drag_y = _mm512_mul_pd(_mm512_mul_pd(friction, ty), inverse_mass);
    ax = _mm512_sub_pd(ax, drag_x), ay = _mm512_sub_pd(ay, drag_y);
    bx = _mm512_add_pd(bx, drag_x), by = _mm512_add_pd(by, drag_y);
    store_velocities(velocity, first_.data() + c, ax, ay);
    store_velocities(velocity, second_.data() + c, bx, by);
    _mm512_storeu_pd(normal_impulse_.data() + c, new_normal);
    _mm512_storeu_pd(friction_impulse_.data() + c, new_friction);
    for (const auto& [now, before] : {std::pair{ax, first_x}, std::pair{ay, first_y}, std::pair{bx, second_x},
                                      std::pair{by, second_y}, std::pair{new_normal, old_normal},
                                      std::pair{new_friction, old_friction}})
      changed = _mm512_or_si512(changed, bits_differ(now, before));
  }
  changed_ |= _mm512_test_epi64_mask(changed, changed);
}

}  // namespace forage::sim
