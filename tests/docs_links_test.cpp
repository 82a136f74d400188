// The documentation's links: every relative link and picture in README.md and
// docs/*.md names a file of the repository (the shipped reproduction report's
// pictures included), no link leaves the repository, and every #anchor names
// a heading of the file it points into.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

const fs::path kSource = FORAGE_SOURCE_DIR;

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<fs::path> documents() {
  std::vector<fs::path> files{kSource / "README.md"};
  for (const auto& entry : fs::directory_iterator(kSource / "docs"))
    if (entry.path().extension() == ".md") files.push_back(entry.path());
  return files;
}

// Text outside fenced code blocks, where a `](` is not a link.
std::string prose(const std::string& markdown) {
  std::string kept;
  std::istringstream lines(markdown);
  bool in_code = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("```", 0) == 0) {
      in_code = !in_code;
      continue;
    }
    if (!in_code) kept += line + "\n";
  }
  return kept;
}

// GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens.
std::string anchor_of(const std::string& heading) {
  std::string anchor;
  for (const char c : heading) {
    const auto byte = static_cast<unsigned char>(c);
    if (std::isalnum(byte) || c == '-' || c == '_')
      anchor += static_cast<char>(std::tolower(byte));
    else if (c == ' ')
      anchor += '-';
  }
  return anchor;
}

std::set<std::string> anchors(const fs::path& file) {
  std::set<std::string> found;
  std::istringstream lines(prose(read(file)));
  for (std::string line; std::getline(lines, line);) {
    const auto text = line.find_first_not_of('#');
    if (line.rfind('#', 0) == 0 && text != std::string::npos && line[text] == ' ')
      found.insert(anchor_of(line.substr(text + 1)));
  }
  return found;
}

struct Link {
  fs::path document;
  std::string target;
};

std::vector<Link> relative_links() {
  std::vector<Link> links;
  for (const auto& document : documents()) {
    const std::string text = prose(read(document));
    for (auto open = text.find("]("); open != std::string::npos; open = text.find("](", open + 2)) {
      const auto close = text.find(')', open + 2);
      if (close == std::string::npos) break;
      const std::string target = text.substr(open + 2, close - open - 2);
      if (target.empty() || target.find_first_of(" \t\n") != std::string::npos) continue;
      if (target.rfind("http://", 0) == 0 || target.rfind("https://", 0) == 0 || target.rfind("mailto:", 0) == 0)
        continue;
      links.push_back({document, target});
    }
  }
  return links;
}

TEST(DocsLinks, TheDocumentsHaveRelativeLinks) {
  // The checks below must have something to check: README links docs/model.md.
  bool model = false;
  for (const auto& link : relative_links()) model = model || link.target == "docs/model.md";
  EXPECT_TRUE(model);
  EXPECT_EQ(anchor_of("Choosing an optimiser (GA, pagmo)"), "choosing-an-optimiser-ga-pagmo");
}

TEST(DocsLinks, EveryRelativeLinkNamesAFileOfTheRepository) {
  const auto root = fs::weakly_canonical(kSource);
  for (const auto& link : relative_links()) {
    const auto hash = link.target.find('#');
    const std::string file = link.target.substr(0, hash);
    const fs::path target = file.empty() ? link.document : fs::weakly_canonical(link.document.parent_path() / file);
    const std::string where = link.document.filename().string() + ": " + link.target;
    const auto [end, ignored] = std::mismatch(root.begin(), root.end(), target.begin(), target.end());
    EXPECT_TRUE(end == root.end()) << where << " points outside the repository";
    EXPECT_TRUE(fs::exists(target)) << where << " names no file";
    if (hash != std::string::npos && target.extension() == ".md" && fs::exists(target)) {
      EXPECT_EQ(anchors(target).count(link.target.substr(hash + 1)), 1u) << where << " names no heading";
    }
  }
}

}  // namespace
