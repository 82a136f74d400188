// forage view run.replay --out run.html: the browser viewer, one self-contained file.
#include <filesystem>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"
#include "sim/replay.hpp"
#include "tools/commands.hpp"
#include "tools/common_options.hpp"

namespace forage::tools {

extern const char kViewerPage[];

namespace {

struct ViewOptions {
  std::string replay;
  std::string out;
};

std::string base64(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string text;
  text.reserve((bytes.size() + 2) / 3 * 4 + bytes.size() / 57 + 1);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t left = bytes.size() - i;
    std::uint32_t group = static_cast<std::uint8_t>(bytes[i]) << 16;
    if (left > 1) group |= static_cast<std::uint8_t>(bytes[i + 1]) << 8;
    if (left > 2) group |= static_cast<std::uint8_t>(bytes[i + 2]);
    text += kAlphabet[(group >> 18) & 63];
    text += kAlphabet[(group >> 12) & 63];
    text += left > 1 ? kAlphabet[(group >> 6) & 63] : '=';
    text += left > 2 ? kAlphabet[group & 63] : '=';
    if ((i / 3 + 1) % 19 == 0) text += '\n';  // 76-character lines
  }
  return text;
}

std::string html_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

void replace_once(std::string& text, std::string_view placeholder, const std::string& value) {
  const auto at = text.find(placeholder);
  if (at == std::string::npos) throw std::logic_error(fmt::format("viewer page has no {}", placeholder));
  text.replace(at, placeholder.size(), value);
}

int run_view(const ViewOptions& options) {
  const std::string bytes = read_whole_file(options.replay);
  const sim::Replay replay = sim::parse_replay(bytes, options.replay);  // refuse a damaged file before writing
  check_output_path(options.out, "--out");
  const auto& header = replay.header;
  const nlohmann::json run = header.value("run", nlohmann::json::object());
  const std::string title =
      fmt::format("forage replay: {} on {}, seed {} trial {}", run.value("strategy", "?"), run.value("distribution", "?"),
                  header.value("base_seed", std::uint64_t{0}), run.value("trial", 0));
  std::string page = kViewerPage;
  replace_once(page, "__FORAGE_TITLE__", html_escape(title));
  // The key hint names this page, whatever it is called.
  replace_once(page, "__FORAGE_PAGE_NAME__", html_escape(std::filesystem::path(options.out).filename().string()));
  replace_once(page, "__FORAGE_REPLAY_BASE64__", base64(bytes));
  write_file_atomically(options.out, page);
  fmt::print("wrote {} ({:.1f} MB, {} frames of {} robots); open it in a browser\n", options.out, page.size() / 1e6,
             replay.frames.size(), header["world"]["robots"].get<int>());
  return 0;
}

}  // namespace

void add_view_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<ViewOptions>();
  auto* command = app.add_subcommand("view", "Write a replay's animated viewer: one HTML file that needs no network");
  command->add_option("replay", options->replay, "Replay file written by `forage record`")->required();
  command->add_option("--out,-o", options->out, "HTML file to write (e.g. run.html)")->required();
  command->callback([options, &action] { action = [options] { return run_view(*options); }; });
}

}  // namespace forage::tools
