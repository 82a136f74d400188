#include "core/yaml_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"

namespace forage {

Overrides::Overrides(const std::vector<std::string>& assignments) {
  for (const auto& assignment : assignments) {
    const auto equals = assignment.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == assignment.size())
      throw InputError(fmt::format("--set {}: expected key=value, for example --set robots=48", assignment));
    std::string key = assignment.substr(0, equals), value = assignment.substr(equals + 1);
    // A second value for a key was once taken silently (the last won): say so instead.
    for (const auto& [given_key, given_value] : entries_)
      if (given_key == key)
        throw InputError(fmt::format("--set {}={}: '{}' is already set by --set {}={}; give each setting once", key,
                                     value, key, key, given_value));
    entries_.emplace_back(std::move(key), std::move(value));
  }
}

const std::string* Overrides::take(const std::string& key) {
  for (const auto& [name, value] : entries_)
    if (name == key) {
      used_.insert(key);
      return &value;
    }
  return nullptr;
}

void Overrides::reject_unused(const std::vector<std::string>& known_keys) const {
  for (const auto& [name, value] : entries_) {
    if (used_.count(name)) continue;
    const std::string suggestion = closest_match(name, known_keys.data(), known_keys.size());
    std::string known;
    for (const auto& key : known_keys) known += (known.empty() ? "" : ", ") + key;
    throw InputError(fmt::format("--set {}={}: unknown setting '{}'{}; known settings: {}", name, value, name,
                                 suggestion.empty() ? "" : fmt::format(" (did you mean '{}'?)", suggestion),
                                 known));
  }
}

YamlReader::YamlReader(YAML::Node root, std::string source, Overrides* overrides)
    : root_(std::move(root)), source_(std::move(source)), overrides_(overrides) {}

namespace {

// Where each YAML document of `text` starts, read with yaml-cpp's event
// parser (not YAML::LoadAll: on some damaged bytes, a ',' opening a line for
// one, yaml-cpp's parser stops advancing and reports an empty document
// forever, so LoadAll grows until the machine runs out of memory). A
// document starting where the one before it started is that stuck parser:
// malformed YAML at that line.
std::vector<YAML::Mark> document_starts(const std::string& text, const std::string& source) {
  struct Starts : YAML::EventHandler {
    std::vector<YAML::Mark> marks;
    void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
  } starts;
  std::istringstream stream(text);
  YAML::Parser parser(stream);
  while (parser.HandleNextDocument(starts)) {
    const auto& marks = starts.marks;
    if (marks.size() >= 2 && marks.back().pos <= marks[marks.size() - 2].pos)
      throw_input_error(source, marks.back().line + 1, "malformed YAML: the YAML parser cannot read past this line");
  }
  return starts.marks;
}

}  // namespace

YAML::Node parse_yaml_mapping(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    // A second document ('---') would otherwise be dropped without a word.
    const std::vector<YAML::Mark> documents = document_starts(text, source);
    if (documents.size() > 1)
      throw_input_error(source, documents[1].line + 1,
                        "a second YAML document (after '---'); a forage file holds one mapping of key: value lines");
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw_input_error(source, error.mark.line + 1, "malformed YAML: " + error.msg);
  }
  if (root.IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw_input_error(source, root.Mark().line + 1, "expected a mapping of key: value lines");
  // yaml-cpp keeps every pair of a duplicated key and finds the first, so a
  // second, different value would be silently ignored: refuse it instead.
  std::map<std::string, int> first_line;
  for (const auto& entry : root) {
    const int line = entry.first.Mark().line + 1;
    if (!entry.first.IsScalar())
      throw_input_error(source, line, "a key must be a plain word (found a list or mapping as a key)");
    const auto [found, inserted] = first_line.emplace(entry.first.Scalar(), line);
    if (!inserted)
      throw_input_error(source, line,
                        fmt::format("duplicate key '{}' (also on line {}); give each key once", entry.first.Scalar(),
                                    found->second));
  }
  return root;
}

YamlReader YamlReader::load_text(const std::string& text, const std::string& source, Overrides* overrides) {
  return YamlReader(parse_yaml_mapping(text, source), source, overrides);
}

YamlReader YamlReader::load_file(const std::string& path, Overrides* overrides) {
  return load_text(read_whole_file(path, kMaxYamlFileBytes), path, overrides);
}

bool YamlReader::has(const std::string& key) const { return static_cast<bool>(root_[key]); }

bool YamlReader::given(const std::string& key) const { return has(key) || (overrides_ && overrides_->contains(key)); }

void Overrides::take_whole_number(const std::string& key, long low, long high, int& value) {
  const std::string* text = take(key);
  if (!text) return;
  std::size_t used = 0;
  long parsed = 0;
  try {
    parsed = std::stol(*text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text->size() || parsed < low || parsed > high)
    throw InputError(fmt::format("--set {}={}: expected a whole number from {} to {}", key, *text, low, high));
  value = static_cast<int>(parsed);
}

bool Overrides::contains(const std::string& key) const {
  return std::any_of(entries_.begin(), entries_.end(), [&](const auto& entry) { return entry.first == key; });
}

bool YamlReader::lookup(const std::string& key, Value& value) {
  if (std::find(keys_read_.begin(), keys_read_.end(), key) == keys_read_.end()) keys_read_.push_back(key);
  if (overrides_) {
    if (const std::string* given = overrides_->take(key)) {
      value = {*given, fmt::format("--set {}={}", key, *given)};
      return true;
    }
  }
  const YAML::Node node = root_[key];
  if (!node) return false;
  if (!node.IsScalar())
    throw_input_error(source_, node.Mark().line + 1, fmt::format("'{}' must be a single value", key));
  value = {node.Scalar(), fmt::format("{}:{}", source_, node.Mark().line + 1)};
  return true;
}

static std::string range_text(double low, double high) {
  if (std::isinf(high)) return fmt::format(">= {}", low);
  return fmt::format("in [{}, {}]", low, high);
}

double YamlReader::real(const std::string& key, double low, double high, double fallback) {
  Value value;
  if (!lookup(key, value)) return fallback;
  double number = 0.0;
  const char* begin = value.text.data();
  const char* end = begin + value.text.size();
  const auto [last, error] = std::from_chars(begin, end, number);
  if (error != std::errc() || last != end || !std::isfinite(number))
    throw InputError(fmt::format("{}: '{}' must be a number {}, got '{}'", value.where, key,
                                 range_text(low, high), value.text));
  // A denormal is a typo or a probe, never a physical quantity; -0 is 0.
  if (number != 0.0 && !std::isnormal(number))
    throw InputError(fmt::format("{}: '{}' must be a number {}, got '{}' (too small to be meaningful)", value.where,
                                 key, range_text(low, high), value.text));
  if (number == 0.0) number = 0.0;
  if (number < low || number > high)
    throw InputError(fmt::format("{}: '{}' must be {}, got {}", value.where, key, range_text(low, high),
                                 value.text));
  return number;
}

double YamlReader::real_required(const std::string& key, double low, double high) {
  if (!has(key) && !(overrides_ && std::any_of(overrides_->entries().begin(), overrides_->entries().end(),
                                               [&](const auto& entry) { return entry.first == key; })))
    fail_missing(fmt::format("missing '{}' (a number {})", key, range_text(low, high)));
  return real(key, low, high, 0.0);
}

std::int64_t YamlReader::whole(const std::string& key, std::int64_t low, std::int64_t high,
                               std::int64_t fallback) {
  Value value;
  if (!lookup(key, value)) return fallback;
  std::int64_t number = 0;
  const char* begin = value.text.data();
  const char* end = begin + value.text.size();
  const auto [last, error] = std::from_chars(begin, end, number);
  const std::string range = high == INT64_MAX ? fmt::format(">= {}", low) : fmt::format("in [{}, {}]", low, high);
  if (error != std::errc() || last != end)
    throw InputError(fmt::format("{}: '{}' must be a whole number {}, got '{}'", value.where, key, range,
                                 value.text));
  if (number < low || number > high)
    throw InputError(fmt::format("{}: '{}' must be a whole number {}, got {}", value.where, key, range,
                                 value.text));
  return number;
}

std::uint64_t YamlReader::seed(const std::string& key, std::uint64_t fallback) {
  Value value;
  if (!lookup(key, value)) return fallback;
  std::uint64_t number = 0;
  const char* begin = value.text.data();
  const char* end = begin + value.text.size();
  const auto [last, error] = std::from_chars(begin, end, number);
  if (error != std::errc() || last != end)
    throw InputError(fmt::format("{}: '{}' must be a whole number >= 0, got '{}'", value.where, key, value.text));
  return number;
}

bool YamlReader::flag(const std::string& key, bool fallback) {
  Value value;
  if (!lookup(key, value)) return fallback;
  if (value.text == "true" || value.text == "yes" || value.text == "on") return true;
  if (value.text == "false" || value.text == "no" || value.text == "off") return false;
  throw InputError(fmt::format("{}: '{}' must be true or false, got '{}'", value.where, key, value.text));
}

std::string YamlReader::text(const std::string& key, const std::string& fallback) {
  Value value;
  if (!lookup(key, value)) return fallback;
  return value.text;
}

std::string YamlReader::choice(const std::string& key, const std::vector<std::string>& options,
                               const std::string& fallback) {
  Value value;
  if (!lookup(key, value)) return fallback;
  if (std::find(options.begin(), options.end(), value.text) != options.end()) return value.text;
  std::string listed;
  for (const auto& option : options) listed += (listed.empty() ? "" : ", ") + option;
  throw InputError(fmt::format("{}: '{}' must be one of {}, got '{}'", value.where, key, listed, value.text));
}

void YamlReader::reject_unknown_keys() const {
  for (const auto& entry : root_) {
    const std::string key = entry.first.Scalar();
    if (std::find(keys_read_.begin(), keys_read_.end(), key) != keys_read_.end()) continue;
    const std::string suggestion = closest_match(key, keys_read_.data(), keys_read_.size());
    std::string known;
    for (const auto& name : keys_read_) known += (known.empty() ? "" : ", ") + name;
    throw_input_error(source_, entry.first.Mark().line + 1,
                      fmt::format("unknown key '{}'{}; expected one of: {}", key,
                                  suggestion.empty() ? "" : fmt::format(" (did you mean '{}'?)", suggestion),
                                  known));
  }
}

int YamlReader::line_of(const std::string& key) const {
  for (const auto& entry : root_)
    if (entry.first.Scalar() == key) return entry.first.Mark().line + 1;
  return 0;
}

std::string YamlReader::where(const std::string& key) const {
  if (overrides_)
    for (const auto& [name, value] : overrides_->entries())
      if (name == key) return fmt::format("--set {}={}", key, value);
  const int line = line_of(key);
  return line > 0 ? fmt::format("{}:{}", source_, line) : "the default";
}

void YamlReader::fail(const std::string& key, const std::string& what) const {
  throw_input_error(source_, line_of(key), what);
}

void YamlReader::fail_missing(const std::string& what) const {
  // The mapping's first key is the line a person looks at; an empty file has none.
  int line = 0;
  for (const auto& entry : root_) {
    line = entry.first.Mark().line + 1;
    break;
  }
  throw_input_error(source_, line, line > 0 ? what + " in the mapping that starts here" : what + " (the file is empty)");
}

}  // namespace forage
