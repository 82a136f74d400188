#pragma once
// A spatial hash of robot positions, kept current as robots move, so a
// robot's neighbour query looks at a handful of robots whatever the swarm
// size. The table has a power-of-two size >= 16 x robots, so a large arena
// costs nothing extra; a robot changes bucket only when it crosses a cell
// edge, which is what makes keeping it current cheap.
//
// Optionally it also keeps a cell list of the same buckets: the robots of
// each bucket side by side in one array, their positions beside them, so
// that a scan of a crowd reads three or four contiguous runs instead of
// following a linked list robot by robot. Its buckets are the hash's, so a
// scan of it visits the same robots as visit_near, false positives included
// (in another order, which callers must not depend on). Two of a position's
// nine cells may share a bucket, and then both walks visit its robots twice:
// callers take minima and unions, and a contact is a pair however often found.
//
// For a crowd it also finds every pair of robots within a distance below
// the cell size at once (pairs_within): the robots sorted by cell, each pair
// tested once from one side, so a tick's neighbours cost half the distance
// tests of one scan a robot and no walk through buckets.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace forage::sim {

class RobotIndex {
 public:
  // `cell_size` >= the largest interaction distance.
  // `with_cells`: keep the cell list too (its positions follow every update), and room for pairs_within
  // (which needs it).
  void configure(int robots, double cell_size, bool with_cells = false);
  // The pairs of robots whose squared distance, (x_j - x_i)^2 + (y_j - y_i)^2 rounded as written (the same
  // from either side), is below `reach_squared`, each pair once as {i, j} in no particular order;
  // reach_squared below the cell size squared. x, y: every robot's position, as last given to update().
  const std::vector<std::array<int, 2>>& pairs_within(const double* x, const double* y, double reach_squared);
  void insert_all(const double* x, const double* y, int robots);
  void update(int robot, double x, double y) {
    const auto i = static_cast<std::size_t>(robot);
    if (!cell_slot_.empty()) {
      const auto slot = static_cast<std::size_t>(cell_slot_[i]);
      cell_x_[slot] = x, cell_y_[slot] = y;
    }
    const std::int64_t column = cell(x), row = cell(y);
    if (column == column_of_[i] && row == row_of_[i]) return;  // most moves stay in the cell
    column_of_[i] = column;
    row_of_[i] = row;
    const std::uint32_t bucket = hash(column, row);
    if (bucket != bucket_of_[i]) move(robot, bucket);
  }

  // Calls visit(j) for every robot in the cells at Chebyshev distance exactly
  // `ring` from (x, y)'s cell (ring 0: its own cell). Hash sharing adds false
  // positives, which callers filter by distance.
  template <typename Visit>
  void visit_ring(double x, double y, int ring, Visit&& visit) const {
    const std::int64_t column = cell(x);
    const std::int64_t row = cell(y);
    for (std::int64_t r = row - ring; r <= row + ring; ++r) {
      const bool edge_row = r == row - ring || r == row + ring;
      const std::int64_t step = edge_row || ring == 0 ? 1 : 2 * ring;
      for (std::int64_t c = column - ring; c <= column + ring; c += step)
        for (int k = head_[hash(c, r)]; k >= 0; k = next_[static_cast<std::size_t>(k)]) visit(k);
    }
  }
  // Every robot in the 3 x 3 cells around (x, y).
  template <typename Visit>
  void visit_near(double x, double y, Visit&& visit) const {
    visit_ring(x, y, 0, visit);
    visit_ring(x, y, 1, visit);
  }
  double cell_size() const { return cell_size_; }

  // The cell list: sort_cells(x, y) makes it current if a robot changed bucket since it was last sorted
  // (x, y: every robot's position; update() keeps the positions current between sorts); visit_cells_near(x, y, visit) then calls
  // visit(j, x_j, y_j) for the robots visit_near(x, y, ...) visits, in bucket-run order.
  void sort_cells(const double* x, const double* y) {
    if (cells_unsorted_) sort_cells_now(x, y);
  }
  template <typename Visit>
  void visit_cells_near(double x, double y, Visit&& visit) const {
    const std::int64_t column = cell(x);
    const std::int64_t row = cell(y);
    for (std::int64_t r = row - 1; r <= row + 1; ++r) {
      for (std::int64_t c = column - 1; c <= column + 1; ++c) {
        const CellRun run = cell_runs_[hash(c, r)];
        for (int k = run.begin; k < run.begin + run.count; ++k) {
          const auto slot = static_cast<std::size_t>(k);
          visit(cell_robot_[slot], cell_x_[slot], cell_y_[slot]);
        }
      }
    }
  }

 private:
  // floor() without a libm call: shift into positive range, truncate, shift back.
  std::int64_t cell(double coordinate) const {
    return static_cast<std::int64_t>(coordinate * inverse_cell_size_ + kCellOffset) -
           static_cast<std::int64_t>(kCellOffset);
  }
  static constexpr double kCellOffset = 1 << 30;
  std::uint32_t hash(std::int64_t column, std::int64_t row) const {
    const auto mixed = static_cast<std::uint64_t>(column) * 0x9e3779b97f4a7c15ULL ^
                       static_cast<std::uint64_t>(row) * 0xc2b2ae3d27d4eb4fULL;
    return static_cast<std::uint32_t>((mixed ^ (mixed >> 29)) & mask_);
  }
  void move(int robot, std::uint32_t bucket);
  void sort_cells_now(const double* x, const double* y);
  std::uint64_t cell_key(std::size_t robot) const { return key_of(column_of_[robot], row_of_[robot]); }
  static std::uint64_t key_of(std::int64_t column, std::int64_t row) {
    // Row-major with the column in the low half: the cell one column on is the key plus one, the cell one
    // row on the key plus 2^32.
    return static_cast<std::uint64_t>(row + kKeyOffset) << 32 | static_cast<std::uint64_t>(column + kKeyOffset);
  }
  static constexpr std::int64_t kKeyOffset = std::int64_t{1} << 31;
  void sort_by_cell();

  double cell_size_ = 1.0;
  double inverse_cell_size_ = 1.0;
  std::uint32_t mask_ = 0;
  std::vector<int> head_;  // first robot per bucket, -1 if none
  std::vector<int> next_, previous_;
  std::vector<std::uint32_t> bucket_of_;
  std::vector<std::int64_t> column_of_, row_of_;

  // The cell list (empty unless configured with cells): bucket b's robots are cell_robot_[begin ..
  // begin + count) of cell_runs_[b], their positions beside them; cell_slot_ is each robot's place and
  // cell_bucket_of_ its bucket when last sorted.
  struct CellRun {
    int begin = 0, count = 0;
  };
  std::vector<CellRun> cell_runs_;
  std::vector<int> cell_robot_, cell_slot_;
  std::vector<std::uint32_t> cell_bucket_of_;
  std::vector<double> cell_x_, cell_y_;
  bool cells_unsorted_ = false;

  // The pair search: every robot by cell key (kept from one search to the next, which changes it little),
  // the keys and positions in that order, and the pairs found.
  std::vector<int> by_cell_;
  std::vector<std::uint64_t> sorted_key_;
  std::vector<double> sorted_x_, sorted_y_;
  std::vector<std::array<int, 2>> pairs_;
};

}  // namespace forage::sim
