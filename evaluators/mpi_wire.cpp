#include "evaluators/mpi_wire.hpp"

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "sim/placement.hpp"

namespace forage::evaluators::wire {

// A new field in one of these structs must be added to the wire format too.
// The structured bindings in put_* stop compiling when the field count changes.
static_assert(std::is_trivially_copyable_v<sim::ScenarioNumbers>, "the scenario's numbers are sent as their bytes");
static_assert(sizeof(sim::Scenario) == sizeof(sim::ScenarioNumbers) + sizeof(std::shared_ptr<const sim::ResourceLayout>),
              "update put_scenario/get_scenario");
static_assert(std::variant_size_v<sim::Strategy> == 3, "update put_strategy/get_strategy");

void Writer::put_string(const std::string& text) {
  put(static_cast<std::uint64_t>(text.size()));
  const std::size_t at = bytes_.size();
  bytes_.resize(at + text.size());
  if (!text.empty()) std::memcpy(bytes_.data() + at, text.data(), text.size());
}

void Reader::need(std::size_t count) const {
  if (count > size_ - offset_)
    throw std::runtime_error(fmt::format("MPI message too short: {} bytes needed at offset {} of {}", count, offset_, size_));
}

std::string Reader::get_string() {
  const auto length = get<std::uint64_t>();
  need(length);
  std::string text(reinterpret_cast<const char*>(data_ + offset_), length);
  offset_ += length;
  return text;
}

namespace {

void put_cpfa(Writer& writer, const sim::CpfaParameters& p) {
  [[maybe_unused]] const auto& [a, b, c, d, e, f, g] = p;  // 7 fields, as sent
  writer.put(p.probability_of_switching_to_search);
  writer.put(p.probability_of_returning_to_nest);
  writer.put(p.uninformed_search_variation);
  writer.put(p.rate_of_informed_search_decay);
  writer.put(p.rate_of_site_fidelity);
  writer.put(p.rate_of_laying_pheromone);
  writer.put(p.rate_of_pheromone_decay);
}

sim::CpfaParameters get_cpfa(Reader& reader) {
  sim::CpfaParameters p;
  p.probability_of_switching_to_search = reader.get<double>();
  p.probability_of_returning_to_nest = reader.get<double>();
  p.uninformed_search_variation = reader.get<double>();
  p.rate_of_informed_search_decay = reader.get<double>();
  p.rate_of_site_fidelity = reader.get<double>();
  p.rate_of_laying_pheromone = reader.get<double>();
  p.rate_of_pheromone_decay = reader.get<double>();
  return p;
}

// The placed distribution travels as a code and comes back as the simulator's
// own static name, so the pointer stays valid and compares equal as text.
constexpr std::uint8_t kPlacedNone = 0;
constexpr std::uint8_t kPlacedOther = 255;
const sim::BasicDistribution kBasic[] = {sim::BasicDistribution::uniform, sim::BasicDistribution::clustered,
                                         sim::BasicDistribution::powerlaw};

std::uint8_t placed_code(const char* name) {
  if (name == nullptr || *name == '\0') return kPlacedNone;
  for (std::uint8_t i = 0; i < 3; ++i)
    if (std::strcmp(name, sim::basic_distribution_name(kBasic[i])) == 0) return static_cast<std::uint8_t>(i + 1);
  return kPlacedOther;
}

const char* placed_name(std::uint8_t code) {
  if (code == kPlacedNone) return "";
  if (code >= 1 && code <= 3) return sim::basic_distribution_name(kBasic[code - 1]);
  if (code == kPlacedOther) return "?";
  throw std::runtime_error(fmt::format("MPI message: bad placed-distribution code {}", code));
}

}  // namespace

void put_strategy(Writer& writer, const sim::Strategy& strategy) {
  writer.put(static_cast<std::uint8_t>(strategy.index()));
  if (const auto* cpfa = std::get_if<sim::CpfaParameters>(&strategy)) {
    put_cpfa(writer, *cpfa);
  } else if (const auto* adma = std::get_if<sim::AdmaSettings>(&strategy)) {
    [[maybe_unused]] const auto& [a, b, c, d, e, f, g, h, i, j, k, l, m] = *adma;  // 13 fields, as sent
    put_cpfa(writer, adma->uniform_strategy);
    put_cpfa(writer, adma->clustered_strategy);
    writer.put_string(adma->uniform_strategy_file);
    writer.put_string(adma->clustered_strategy_file);
    writer.put(adma->pickup_threshold);
    writer.put(adma->nest_threshold);
    writer.put(static_cast<std::uint8_t>(adma->response));
    writer.put(adma->response_exponent);
    writer.put(adma->pickup_count);
    writer.put(adma->nest_count);
    writer.put(adma->pickup_radius);
    writer.put(adma->nest_window);
    writer.put(static_cast<std::uint8_t>(adma->nest_returns_to_uniform));
  }
  // DdsaSettings has no fields.
}

sim::Strategy get_strategy(Reader& reader) {
  switch (reader.get<std::uint8_t>()) {
    case 0: return get_cpfa(reader);
    case 1: {
      sim::AdmaSettings adma;
      adma.uniform_strategy = get_cpfa(reader);
      adma.clustered_strategy = get_cpfa(reader);
      adma.uniform_strategy_file = reader.get_string();
      adma.clustered_strategy_file = reader.get_string();
      adma.pickup_threshold = reader.get<double>();
      adma.nest_threshold = reader.get<double>();
      const auto response = reader.get<std::uint8_t>();
      if (response > static_cast<std::uint8_t>(sim::AdmaResponse::gate))
        throw std::runtime_error("MPI message: unknown ADMA response function");
      adma.response = static_cast<sim::AdmaResponse>(response);
      adma.response_exponent = reader.get<double>();
      adma.pickup_count = reader.get<double>();
      adma.nest_count = reader.get<double>();
      adma.pickup_radius = reader.get<double>();
      adma.nest_window = reader.get<double>();
      adma.nest_returns_to_uniform = reader.get<std::uint8_t>() != 0;
      return adma;
    }
    case 2: return sim::DdsaSettings{};
    default: throw std::runtime_error("MPI message: unknown strategy kind");
  }
}

void put_result(Writer& writer, const sim::RunResult& r) {
  [[maybe_unused]] const auto& [a, b, c, d, e, f, g, h, i, j, k, l, m] = r;  // 13 fields, as sent
  writer.put(r.resources_delivered);
  writer.put(r.deliveries_per_minute);
  writer.put(r.collisions);
  writer.put(r.pheromones_laid);
  writer.put(r.site_fidelity_returns);
  writer.put(r.distance_driven);
  writer.put(r.uniform_strategy_choices);
  writer.put(r.clustered_strategy_choices);
  writer.put(r.initially_isolated_resources);
  writer.put(r.initial_resources);
  writer.put(placed_code(r.placed_distribution));
  writer.put(r.delivery_hash);
  writer.put(static_cast<std::uint32_t>(r.delivered_by_minute.size()));
  for (const int delivered : r.delivered_by_minute) writer.put(delivered);
}

sim::RunResult get_result(Reader& reader) {
  sim::RunResult r;
  r.resources_delivered = reader.get<int>();
  r.deliveries_per_minute = reader.get<double>();
  r.collisions = reader.get<int>();
  r.pheromones_laid = reader.get<int>();
  r.site_fidelity_returns = reader.get<int>();
  r.distance_driven = reader.get<double>();
  r.uniform_strategy_choices = reader.get<int>();
  r.clustered_strategy_choices = reader.get<int>();
  r.initially_isolated_resources = reader.get<int>();
  r.initial_resources = reader.get<int>();
  r.placed_distribution = placed_name(reader.get<std::uint8_t>());
  r.delivery_hash = reader.get<std::uint64_t>();
  const auto minutes = reader.get<std::uint32_t>();
  r.delivered_by_minute.reserve(std::min<std::uint32_t>(minutes, 1u << 20));  // a corrupt count fails on reading, not allocating
  for (std::uint32_t m = 0; m < minutes; ++m) r.delivered_by_minute.push_back(reader.get<int>());
  return r;
}

void put_scenario(Writer& writer, const sim::Scenario& scenario) {
  writer.put(static_cast<const sim::ScenarioNumbers&>(scenario));
  const auto& layout = scenario.resource_layout;
  writer.put(static_cast<std::uint8_t>(layout ? 1 : 0));
  if (!layout) return;
  writer.put_string(layout->file);
  writer.put_string(layout->hash);
  writer.put(static_cast<std::uint64_t>(layout->x.size()));
  for (std::size_t i = 0; i < layout->x.size(); ++i) {
    writer.put(layout->x[i]);
    writer.put(layout->y[i]);
  }
}

sim::Scenario get_scenario(Reader& reader) {
  sim::Scenario scenario;
  static_cast<sim::ScenarioNumbers&>(scenario) = reader.get<sim::ScenarioNumbers>();
  const auto has_layout = reader.get<std::uint8_t>();
  if (has_layout > 1) throw std::runtime_error("MPI message: bad resource layout flag");
  if (!has_layout) return scenario;
  auto layout = std::make_shared<sim::ResourceLayout>();
  layout->file = reader.get_string();
  layout->hash = reader.get_string();
  const auto count = reader.get<std::uint64_t>();
  if (count != static_cast<std::uint64_t>(scenario.resources))
    throw std::runtime_error("MPI message: the resource layout's count is not the scenario's");
  for (std::uint64_t i = 0; i < count; ++i) {
    layout->x.push_back(reader.get<double>());
    layout->y.push_back(reader.get<double>());
  }
  scenario.resource_layout = std::move(layout);
  return scenario;
}

Bytes encode_batch(std::uint64_t id, int threads, const sim::Scenario& scenario, const std::vector<TrialTask>& tasks) {
  std::map<const sim::Strategy*, std::uint32_t> index_of;
  std::vector<const sim::Strategy*> strategies;
  for (const TrialTask& task : tasks)
    if (index_of.emplace(task.strategy, static_cast<std::uint32_t>(strategies.size())).second)
      strategies.push_back(task.strategy);

  Writer writer;
  writer.put(id);
  writer.put(threads);
  put_scenario(writer, scenario);
  writer.put(static_cast<std::uint64_t>(strategies.size()));
  for (const sim::Strategy* strategy : strategies) put_strategy(writer, *strategy);
  writer.put(static_cast<std::uint64_t>(tasks.size()));
  for (const TrialTask& task : tasks) {
    writer.put(index_of.at(task.strategy));
    writer.put(static_cast<std::uint8_t>(task.distribution));
    writer.put(task.seed);
  }
  return std::move(writer.bytes());
}

Batch decode_batch(const unsigned char* data, std::size_t size) {
  Reader reader(data, size);
  Batch batch;
  batch.id = reader.get<std::uint64_t>();
  batch.threads = reader.get<int>();
  batch.scenario = get_scenario(reader);
  const auto strategy_count = reader.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < strategy_count; ++i) batch.strategies.push_back(get_strategy(reader));
  const auto task_count = reader.get<std::uint64_t>();
  batch.tasks.reserve(std::min<std::uint64_t>(task_count, size));  // a corrupt count must not allocate wildly
  for (std::uint64_t i = 0; i < task_count; ++i) {
    Batch::Task task;
    task.strategy = reader.get<std::uint32_t>();
    const auto distribution = reader.get<std::uint8_t>();
    if (task.strategy >= batch.strategies.size() || distribution >= sim::distribution_names().size())
      throw std::runtime_error("MPI message: bad task in batch");
    task.distribution = static_cast<sim::Distribution>(distribution);
    task.seed = reader.get<std::uint64_t>();
    batch.tasks.push_back(task);
  }
  if (!reader.at_end()) throw std::runtime_error("MPI message: trailing bytes after batch");
  return batch;
}

}  // namespace forage::evaluators::wire
