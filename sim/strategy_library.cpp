#include "core/text.hpp"
#include "sim/strategy_library.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"

namespace forage::sim {

namespace fs = std::filesystem;

namespace {


bool is_yaml(const fs::path& path) { return path.extension() == ".yaml" || path.extension() == ".yml"; }

// Whether a YAML file is meant as a strategy file (has an `algorithm:` or a
// CPFA parameter key) rather than a scenario or GA settings file.
// A file larger than any YAML input may be is not one (and is not read).
bool looks_like_strategy(const fs::path& path) {
  std::error_code error;
  const auto size = fs::file_size(path, error);
  if (error || size > static_cast<std::uintmax_t>(kMaxYamlFileBytes)) return false;
  const std::string text = read_whole_file(path.string(), kMaxYamlFileBytes);
  return text.find("\nalgorithm:") != std::string::npos || text.rfind("algorithm:", 0) == 0 ||
         text.find("probability_of_switching_to_search:") != std::string::npos;
}


std::vector<fs::path> yaml_files(const std::string& directory) {
  std::vector<fs::path> files;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(directory, error))
    if (entry.is_regular_file() && is_yaml(entry.path())) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// The library's sub-directory `name` when it holds strategy files (the
// shipped evolved library is params/evolved/), else "".
std::string sub_library_of(const std::string& name, const std::string& library) {
  if (name.empty() || name.front() == '/' || name.find("..") != std::string::npos) return {};
  const fs::path directory = fs::path(library) / name;
  std::error_code error;
  if (!fs::is_directory(directory, error) || library_names(directory.string()).empty()) return {};
  return directory.string();
}

// ", and the sub-libraries evolved/ (name one as evolved, a strategy in it as
// evolved/NAME)" for the library's sub-directories holding strategy files.
std::string sub_libraries_text(const std::string& library) {
  std::vector<std::string> subs;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(library, error))
    if (!sub_library_of(entry.path().filename().string(), library).empty())
      subs.push_back(entry.path().filename().string() + "/");
  if (subs.empty()) return {};
  std::sort(subs.begin(), subs.end());
  return fmt::format(", and the sub-librar{} {} (name one as {}, a strategy in it as {}NAME)",
                     subs.size() == 1 ? "y" : "ies", joined(subs), subs.front().substr(0, subs.front().size() - 1),
                     subs.front());
}

std::string find_by_name(const std::string& name, const std::string& library, const std::string& option) {
  std::vector<fs::path> files;
  for (const auto& file : yaml_files(library))
    if (looks_like_strategy(file)) files.push_back(file);
  for (const auto& file : files)
    if (file.stem().string() == name) return file.string();
  std::vector<std::string> matches;
  for (const auto& file : files)
    if (lower(file.stem().string()) == lower(name)) matches.push_back(file.string());
  if (matches.size() == 1) return matches.front();
  if (matches.size() > 1)
    throw InputError(fmt::format("{} {}: the name matches {} in the strategy library {} (ignoring case); give the "
                                 "file instead",
                                 option, name, joined(matches), library));
  const auto names = library_names(library);
  const std::string suggestion = closest_match(name, names.data(), names.size());
  throw InputError(fmt::format("{} {}: no such file, directory or strategy name{}; the strategy library {} holds {}{}",
                               option, name, suggestion.empty() ? "" : " (did you mean " + suggestion + "?)", library,
                               names.empty() ? "no strategy files" : joined(names), sub_libraries_text(library)));
}

}  // namespace

FoundStrategy load_found_strategy(const std::string& path) {
  FoundStrategy found;
  found.path = path;
  found.file = load_strategy(path);
  found.files.push_back(path);
  if (const auto* adma = std::get_if<AdmaSettings>(&found.file.strategy)) {
    found.files.push_back(adma->uniform_strategy_file);
    found.files.push_back(adma->clustered_strategy_file);
  }
  for (const auto& file : found.files) found.hashes.push_back(content_hash(read_whole_file(file, kMaxYamlFileBytes)));
  return found;
}

std::vector<std::string> library_names(const std::string& library) {
  std::vector<std::string> names;
  for (const auto& file : yaml_files(library))
    if (looks_like_strategy(file)) names.push_back(file.stem().string());
  return names;
}

namespace {

// find_strategies, also telling which sub-library the spec named
// (`evolved` for `evolved` or `evolved/CPFA_u`; "" for a path or a top-level name).
std::vector<FoundStrategy> find_strategies_through(const std::string& spec, const std::string& library,
                                                   const std::string& option, std::string& through) {
  through.clear();
  std::error_code error;
  if (fs::is_directory(spec, error)) {
    std::vector<FoundStrategy> found;
    for (const auto& file : yaml_files(spec))
      if (looks_like_strategy(file)) found.push_back(load_found_strategy(file.string()));
    if (found.empty())
      throw InputError(fmt::format("{} {}: the directory holds no strategy files (*.yaml with an 'algorithm:' key)",
                                   option, spec));
    return found;
  }
  if (fs::exists(spec, error) || is_yaml(spec)) return {load_found_strategy(spec)};
  const std::string sub_library = sub_library_of(spec, library);
  if (!sub_library.empty()) {
    auto found = find_strategies_through(sub_library, library, option, through);
    through = spec.substr(0, spec.find_last_not_of('/') + 1);
    return found;
  }
  const auto slash = spec.rfind('/');
  if (slash == std::string::npos) return {load_found_strategy(find_by_name(spec, library, option))};
  // SUB/NAME: a name in one of the library's sub-libraries; anything else
  // with a slash can only be a path, and the loader says what is wrong with it.
  const std::string in_library = sub_library_of(spec.substr(0, slash), library);
  if (in_library.empty()) return {load_found_strategy(spec)};
  auto found = load_found_strategy(find_by_name(spec.substr(slash + 1), in_library, option));
  through = spec.substr(0, slash);
  return {found};
}

}  // namespace

std::vector<FoundStrategy> find_strategies(const std::string& spec, const std::string& library,
                                           const std::string& option) {
  std::string through;
  return find_strategies_through(spec, library, option, through);
}

FoundStrategy find_strategy(const std::string& spec, const std::string& library, const std::string& option) {
  auto found = find_strategies(spec, library, option);
  if (found.size() != 1)
    throw InputError(fmt::format("{} {}: the directory holds {} strategy files; this command takes one (give a file "
                                 "or a name)",
                                 option, spec, found.size()));
  return std::move(found.front());
}

std::vector<FoundStrategy> find_strategy_list(const std::string& list, const std::string& library,
                                              const std::string& option) {
  std::vector<FoundStrategy> all;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = list.find(',', start);
    const std::string item = trim(list.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (item.empty())
      throw InputError(fmt::format("{} \"{}\": an empty item; give a comma-separated list of strategy names, files "
                                   "or directories",
                                   option, list));
    std::string sub_library;
    for (auto& found : find_strategies_through(item, library, option, sub_library)) {
      if (!sub_library.empty()) found.file.name = sub_library + "/" + found.file.name;
      const auto same = std::find_if(all.begin(), all.end(),
                                     [&](const FoundStrategy& known) { return known.file.name == found.file.name; });
      if (same != all.end())
        throw InputError(fmt::format("{}: two strategies are named {} ({} and {}); every strategy compared needs its "
                                     "own name: change one file's 'name:'",
                                     option, found.file.name, same->path, found.path));
      all.push_back(std::move(found));
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return all;
}

std::string params_directory() {
  if (const char* environment = std::getenv("FORAGE_PARAMS")) return environment;
  return FORAGE_PARAMS_DIR;
}

FoundStrategy find_strategy_option(const std::string& spec, const std::string& option) {
  return find_strategy(spec, params_directory(), option);
}

std::vector<FoundStrategy> find_strategies_option(const std::string& spec, const std::string& option) {
  return find_strategies(spec, params_directory(), option);
}

}  // namespace forage::sim
