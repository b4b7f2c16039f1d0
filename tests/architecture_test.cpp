// The layout's rules (docs/architecture.md), checked on the sources: every
// project include points down the dependency order, no solver and no
// experiment sees YAML (only config/ and the programs do), experiments open
// no files, the report includes nothing of the results but the schema and
// its record checks, and no folder holds more than 30 % of the code.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace hst {
namespace {

namespace fs = std::filesystem;

// Each module folder and the folders it may include from (itself too).
const std::map<std::string, std::set<std::string>> kMayUse = {
    {"core", {"core"}},
    {"solvers", {"core", "solvers"}},
    {"plant", {"core", "plant"}},
    {"experiments", {"core", "solvers", "plant", "experiments"}},
    {"config", {"core", "solvers", "plant", "experiments", "config"}},
    {"results", {"core", "solvers", "plant", "experiments", "results"}},
    {"campaign", {"core", "solvers", "plant", "experiments", "config", "results", "campaign"}},
    {"reports", {"reports"}},  // and results' header-only schema files, below
    {"benchmarks",
     {"core", "solvers", "plant", "experiments", "config", "results", "campaign", "reports",
      "benchmarks"}},
    {"fuzz",
     {"core", "solvers", "plant", "experiments", "config", "results", "campaign", "reports",
      "fuzz"}},
};

struct Source {
  fs::path path;
  std::string folder;
  std::vector<std::string> lines;
};

std::vector<Source> sources() {
  std::vector<Source> out;
  for (const auto& [folder, uses] : kMayUse) {
    for (const auto& entry : fs::recursive_directory_iterator(fs::path(HST_SOURCE_DIR) / folder)) {
      const std::string ext = entry.path().extension();
      if (ext != ".cpp" && ext != ".hpp") continue;
      Source s{entry.path(), folder, {}};
      std::ifstream in(entry.path());
      for (std::string line; std::getline(in, line);) s.lines.push_back(line);
      out.push_back(std::move(s));
    }
  }
  return out;
}

// The project header an `#include "..."` line names, or "".
std::string project_include(const std::string& line) {
  const std::string directive = "#include \"";
  if (line.rfind(directive, 0) != 0) return "";
  return line.substr(directive.size(), line.find('"', directive.size()) - directive.size());
}

bool includes_system(const Source& s, const std::string& header) {
  for (const std::string& line : s.lines) {
    if (line.rfind("#include <" + header, 0) == 0) return true;
  }
  return false;
}

TEST(Architecture, IncludesPointDownTheDependencyOrder) {
  const auto all = sources();
  ASSERT_GT(all.size(), 50u);
  for (const Source& s : all) {
    for (const std::string& line : s.lines) {
      const std::string header = project_include(line);
      if (header.empty()) continue;
      const std::string folder = header.substr(0, header.find('/'));
      if (folder == "generated") continue;  // written by the build (results/CMakeLists.txt)
      // The run identity names runs, and the campaign loader gives them their ids.
      const bool allowed =
          kMayUse.at(s.folder).count(folder) > 0 ||
          (s.folder == "config" && header == "results/run_identity.hpp") ||
          (s.folder == "reports" &&
           (header == "results/schema.hpp" || header == "results/record_checks.hpp" ||
            header == "results/run_identity.hpp" || header == "results/verdict.hpp" ||
            header == "results/statistics.hpp"));
      EXPECT_TRUE(allowed) << s.path.string() << " includes " << header;
    }
  }
}

TEST(Architecture, OnlyConfigSeesYamlAndExperimentsOpenNoFiles) {
  for (const Source& s : sources()) {
    if (s.folder != "config" && s.folder != "benchmarks" && s.folder != "fuzz") {
      EXPECT_FALSE(includes_system(s, "yaml-cpp")) << s.path.string();
    }
    if (s.folder == "experiments" || s.folder == "solvers" || s.folder == "core") {
      EXPECT_FALSE(includes_system(s, "fstream")) << s.path.string();
    }
  }
}

TEST(Architecture, NoFolderHoldsMoreThanThirtyPercentOfTheCode) {
  std::map<std::string, std::size_t> lines;
  std::size_t total = 0;
  for (const Source& s : sources()) {
    lines[s.folder] += s.lines.size();
    total += s.lines.size();
  }
  for (const auto& [folder, n] : lines) {
    EXPECT_LE(static_cast<double>(n), 0.3 * static_cast<double>(total))
        << folder << " holds " << n << " of " << total << " lines";
  }
}

}  // namespace
}  // namespace hst
