#pragma once
// The byte format of the MPI back-end's messages: a batch (scenario, distinct
// strategies, task table) and trial results keyed by task index.
//
// Plain C++ with no MPI in it, so the round trips are tested in every build.
// Numbers are copied as their in-memory bytes: every rank of a job runs the
// same forage binary on the same kind of machine (bit-identical results need
// that anyway), and the hello message checks it (see `WireFingerprint`).
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "evaluators/trial_runner.hpp"

namespace forage::evaluators::wire {

using Bytes = std::vector<unsigned char>;

class Writer {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t at = bytes_.size();
    bytes_.resize(at + sizeof(T));
    std::memcpy(bytes_.data() + at, &value, sizeof(T));
  }
  void put_string(const std::string& text);
  Bytes& bytes() { return bytes_; }

 private:
  Bytes bytes_;
};

// Reads what a Writer wrote; a short or malformed message throws
// std::runtime_error (a corrupted message must never be read past its end).
class Reader {
 public:
  Reader(const unsigned char* data, std::size_t size) : data_(data), size_(size) {}
  explicit Reader(const Bytes& bytes) : Reader(bytes.data(), bytes.size()) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T value;
    std::memcpy(&value, data_ + offset_, sizeof(T));
    offset_ += sizeof(T);
    return value;
  }
  std::string get_string();
  bool at_end() const { return offset_ == size_; }

 private:
  void need(std::size_t count) const;
  const unsigned char* data_;
  std::size_t size_;
  std::size_t offset_ = 0;
};

// What the ranks of one job must agree on; rank 0 refuses a job whose ranks
// run a different build (layouts differ, results would not be comparable).
struct WireFingerprint {
  std::uint32_t format = 2;  // 2: a scenario's resources_file layout follows its numbers
  std::uint32_t scenario_size = sizeof(sim::ScenarioNumbers);
  std::uint32_t result_size = sizeof(sim::RunResult);
  std::uint32_t endian_probe = 0x01020304;
  bool operator==(const WireFingerprint&) const = default;
};

// A batch as workers see it: the strategies are owned copies and each task
// refers to one by index.
struct Batch {
  std::uint64_t id = 0;
  int threads = 0;  // the --threads value (<= 0: share this machine's cores)
  sim::Scenario scenario;
  std::vector<sim::Strategy> strategies;
  struct Task {
    std::uint32_t strategy;
    sim::Distribution distribution;
    std::uint64_t seed;
  };
  std::vector<Task> tasks;
};

// Rank 0 side: the tasks' strategies are de-duplicated by address.
Bytes encode_batch(std::uint64_t id, int threads, const sim::Scenario& scenario, const std::vector<TrialTask>& tasks);
Batch decode_batch(const unsigned char* data, std::size_t size);

// The scenario's numbers as their bytes, then its resources_file layout (the
// resources themselves: a worker never reads the file, so every rank runs the
// layout rank 0 read).
void put_scenario(Writer& writer, const sim::Scenario& scenario);
sim::Scenario get_scenario(Reader& reader);
void put_strategy(Writer& writer, const sim::Strategy& strategy);
sim::Strategy get_strategy(Reader& reader);
void put_result(Writer& writer, const sim::RunResult& result);
sim::RunResult get_result(Reader& reader);  // placed_distribution points at a static name again

}  // namespace forage::evaluators::wire
