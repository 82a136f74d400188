#pragma once
// Validated reading of the YAML files a person edits (scenarios, strategies,
// GA settings), with `--set key=value` overrides from the command line.
//
// A reader is asked for each known key with its type and range; whatever it is
// never asked for is an unknown key and is refused with a "did you mean".
// Every error names the file and line (or the --set) and what was expected.
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace forage {

// The `--set key=value` assignments of one command. Several readers (scenario,
// GA settings) take the keys they know; any left over is an error.
class Overrides {
 public:
  Overrides() = default;
  // Each assignment is "key=value"; a malformed one and a key given twice are InputErrors.
  explicit Overrides(const std::vector<std::string>& assignments);

  // The value given for `key`, or nullptr. Marks it as used.
  const std::string* take(const std::string& key);
  // Sets `value` to the whole number given for `key`, if one was; anything
  // but a whole number in [low, high] is an InputError naming the assignment.
  void take_whole_number(const std::string& key, long low, long high, int& value);
  bool empty() const { return entries_.empty(); }
  bool contains(const std::string& key) const;
  // Throws for the first assignment no reader took, naming the known keys.
  void reject_unused(const std::vector<std::string>& known_keys) const;
  // "key=value" pairs in the order given (for recording a run's settings).
  const std::vector<std::pair<std::string, std::string>>& entries() const { return entries_; }

 private:
  std::vector<std::pair<std::string, std::string>> entries_;
  std::set<std::string> used_;
};

// Parses YAML text that must be one flat mapping of key: value lines (an empty
// text is an empty mapping). Malformed YAML, a non-mapping, a key that is not a
// plain word and a key given twice (naming both lines) are InputErrors naming
// `source` and the line.
YAML::Node parse_yaml_mapping(const std::string& text, const std::string& source);

class YamlReader {
 public:
  // Parses `path`; a missing file, anything but a regular file, a file larger
  // than kMaxYamlFileBytes and malformed YAML are InputErrors.
  static YamlReader load_file(const std::string& path, Overrides* overrides = nullptr);
  // Parses YAML text (for files embedded in the binary and for tests).
  static YamlReader load_text(const std::string& text, const std::string& source,
                              Overrides* overrides = nullptr);

  const std::string& source() const { return source_; }
  bool has(const std::string& key) const;
  // Whether `key` is given at all: in the file or by a --set.
  bool given(const std::string& key) const;

  double real(const std::string& key, double low, double high, double fallback);
  double real_required(const std::string& key, double low, double high);
  std::int64_t whole(const std::string& key, std::int64_t low, std::int64_t high, std::int64_t fallback);
  bool flag(const std::string& key, bool fallback);
  std::string text(const std::string& key, const std::string& fallback);
  std::string choice(const std::string& key, const std::vector<std::string>& options,
                     const std::string& fallback);
  std::uint64_t seed(const std::string& key, std::uint64_t fallback);

  // Every key read so far (the known keys, for --set error messages).
  const std::vector<std::string>& keys_read() const { return keys_read_; }
  // Refuses the first key in the file that was never read.
  void reject_unknown_keys() const;
  // An error at `key`'s line in this file.
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  // An error for a required key that is absent: at the line the mapping starts.
  [[noreturn]] void fail_missing(const std::string& what) const;
  // The line of `key` in the file (1-based), or 0 when it is not there.
  int line_of(const std::string& key) const;
  // Where `key`'s value comes from, for errors that involve two keys:
  // "--set key=value", "file:line", or "the default".
  std::string where(const std::string& key) const;

 private:
  YamlReader(YAML::Node root, std::string source, Overrides* overrides);
  // The raw text for `key` (from --set first, then the file), or nullptr.
  struct Value {
    std::string text;
    std::string where;  // "file:line" or "--set key=value"
  };
  bool lookup(const std::string& key, Value& value);

  YAML::Node root_;
  std::string source_;
  Overrides* overrides_;
  std::vector<std::string> keys_read_;
};

}  // namespace forage
