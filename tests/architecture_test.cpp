// The layout's rules (docs/architecture.md), checked on the sources: every
// project include points down the dependency order, no solver and no
// experiment sees YAML (only config/ and the programs do), experiments open
// no files, the report includes nothing of the results but the schema and
// its record checks, no folder holds more than 30 % of the code, no
// function outside tests/ is over 80 lines, and the bare-metal build reaches
// only core/, the two solvers' kernels and the harness.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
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
    // A controller with a target runs there (embedded/host/pil_run.hpp).
    {"campaign",
     {"core", "solvers", "plant", "experiments", "config", "results", "embedded", "campaign"}},
    {"reports", {"reports"}},  // and results' header-only schema files, below
    {"benchmarks",
     {"core", "solvers", "plant", "experiments", "config", "results", "campaign", "reports",
      "embedded", "benchmarks"}},
    {"fuzz",
     {"core", "solvers", "plant", "experiments", "config", "results", "campaign", "reports",
      "fuzz"}},
    // The harness and its host side (which writes into a results folder);
    // what the target build compiles is held to core/ and the kernels below.
    {"embedded", {"core", "solvers", "experiments", "config", "results", "embedded"}},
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
          (s.folder == "config" &&
           (header == "results/run_identity.hpp" || header == "results/schema.hpp" ||
            header == "embedded/instance_blob.hpp")) ||  // a target's horizon limit
          (s.folder == "experiments" && header == "results/records.hpp") ||
          (s.folder == "reports" &&
           (header == "results/schema.hpp" || header == "results/record_checks.hpp" ||
            header == "results/run_identity.hpp" || header == "results/verdict.hpp" ||
            header == "results/statistics.hpp" || header == "results/records.hpp" ||
            header == "results/record_json.hpp" || header == "results/worst_case_bound.hpp"));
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

// The sources embedded/CMakeLists.txt compiles for the target: the kernel
// library's ${PROJECT_SOURCE_DIR}/... files and the harness's own.
std::vector<std::string> target_sources() {
  std::ifstream in(fs::path(HST_SOURCE_DIR) / "embedded" / "CMakeLists.txt");
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) {
    const std::string prefix = "${PROJECT_SOURCE_DIR}/";
    if (const auto at = line.find(prefix); at != std::string::npos) {
      out.push_back(line.substr(at + prefix.size()));
    }
  }
  for (const char* own : {"harness.cpp", "semihosting.cpp", "target_runtime.cpp"}) {
    out.push_back(std::string("embedded/") + own);
  }
  return out;
}

bool reachable_on_the_target(const std::string& file) {
  const bool folder = file.rfind("core/", 0) == 0 || file.rfind("solvers/", 0) == 0 ||
                      (file.rfind("embedded/", 0) == 0 && file.rfind("embedded/host/", 0) != 0);
  const bool host_back_end =
      file.find("ipopt") != std::string::npos || file.find("nlopt") != std::string::npos ||
      file.find("ceres") != std::string::npos || file.find("registry") != std::string::npos;
  return folder && !host_back_end;
}

TEST(Architecture, TheTargetBuildReachesOnlyCoreAndTheKernels) {
  std::vector<std::string> queue = target_sources();
  ASSERT_GE(queue.size(), 9u);
  std::set<std::string> seen(queue.begin(), queue.end());
  while (!queue.empty()) {
    const std::string file = queue.back();
    queue.pop_back();
    EXPECT_TRUE(reachable_on_the_target(file)) << file << " is in the target build";
    std::ifstream in(fs::path(HST_SOURCE_DIR) / file);
    ASSERT_TRUE(in) << file;
    for (std::string line; std::getline(in, line);) {
      for (const char* host : {"<yaml-cpp", "<nlohmann", "<Ip", "<nlopt", "<ceres", "<cvode",
                               "<sundials", "<CLI", "<fstream", "<thread"}) {
        EXPECT_NE(line.rfind(std::string("#include ") + host, 0), 0u) << file << ": " << line;
      }
      const std::string header = project_include(line);
      if (!header.empty() && seen.insert(header).second) queue.push_back(header);
    }
  }
  EXPECT_GT(seen.size(), 25u);  // the walk did follow the includes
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

// A function found by function_lengths(): where it starts and its lines.
struct FunctionSpan {
  std::string header;
  std::size_t first_line;
  std::size_t lines;
};

// Whether the code before a `{` (comments, strings and preprocessor lines
// taken out) opens a function body: a parameter list, then only
// qualifiers or a trailing return type. Classes, namespaces, enums and
// initialisers end otherwise.
bool opens_function(const std::string& header) {
  const std::size_t close = header.rfind(')');
  if (close == std::string::npos) return false;
  std::string tail = header.substr(close + 1);
  tail.erase(std::min(tail.find("->"), tail.size()));  // a trailing return type
  std::replace(tail.begin(), tail.end(), '&', ' ');
  std::istringstream words(tail);
  for (std::string word; words >> word;) {
    if (word != "const" && word != "override" && word != "final" && word != "noexcept" &&
        word != "mutable") {
      return false;
    }
  }
  return true;
}

// The outermost functions of a source (lambdas and blocks count within
// theirs), from the first line of the signature to the closing brace.
std::vector<FunctionSpan> function_lengths(const std::vector<std::string>& lines) {
  std::vector<FunctionSpan> out;
  std::string header;           // code since the last ;, { or }
  std::size_t header_line = 0;  // where it starts
  int depth = 0, function_depth = -1;
  std::size_t function_start = 0;
  std::string function_header;
  bool block_comment = false;
  for (std::size_t n = 0; n < lines.size(); ++n) {
    const std::string& line = lines[n];
    const std::size_t first = line.find_first_not_of(" \t");
    if (!block_comment && first != std::string::npos && line[first] == '#') continue;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (block_comment) {
        if (c == '*' && i + 1 < line.size() && line[i + 1] == '/') block_comment = false, ++i;
        continue;
      }
      if (c == '/' && i + 1 < line.size() && line[i + 1] == '/') break;
      if (c == '/' && i + 1 < line.size() && line[i + 1] == '*') {
        block_comment = true, ++i;
        continue;
      }
      if (c == 'R' && i + 1 < line.size() && line[i + 1] == '"') {  // a raw string, on one line
        const std::size_t open = line.find('(', i);
        if (open == std::string::npos) break;
        const std::string delimiter(line.begin() + static_cast<std::ptrdiff_t>(i) + 2,
                                    line.begin() + static_cast<std::ptrdiff_t>(open));
        const std::size_t close = line.find(")" + delimiter + "\"", open);
        if (close == std::string::npos) break;
        i = close + delimiter.size() + 1;
        continue;
      }
      if (c == '"' ||
          (c == '\'' && (i == 0 || !std::isalnum(static_cast<unsigned char>(line[i - 1]))))) {
        for (++i; i < line.size() && line[i] != c; ++i) {
          if (line[i] == '\\') ++i;
        }
        continue;
      }
      if (c == '{') {
        if (function_depth < 0 && opens_function(header)) {
          function_depth = depth;
          function_start = header_line;
          function_header = header;
        }
        ++depth;
      } else if (c == '}') {
        --depth;
        if (depth == function_depth) {
          out.push_back({function_header, function_start + 1, n - function_start + 1});
          function_depth = -1;
        }
      }
      if (c == '{' || c == '}' || c == ';') {
        header.clear();
      } else if (!std::isspace(static_cast<unsigned char>(c))) {
        if (header.empty()) header_line = n;
        header += c;
      } else if (!header.empty()) {
        header += ' ';
      }
    }
    if (!header.empty()) header += ' ';
  }
  return out;
}

TEST(Architecture, TheFunctionScannerFindsFunctionsAndOnlyThem) {
  const std::vector<std::string> code = {
      "#include <map>",
      "namespace hst {",
      "const std::map<int, int> kTable = {{1, 2}, {3, 4}};",
      "struct Box : Base<decltype(f())> {",
      "  int size() const override { return 1; }",
      "};",
      "// void commented() {",
      "template <typename T>",
      "auto twice(T x)",
      "    -> decltype(x + x) {",
      "  const auto f = [](int y) { return \"}{\"; };",
      "  /* } */ if (x) { return x + x; }",
      "  return '}' + x;",
      "}",
      "}  // namespace hst",
  };
  const std::vector<FunctionSpan> found = function_lengths(code);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].first_line, 5u);
  EXPECT_EQ(found[0].lines, 1u);
  EXPECT_EQ(found[1].first_line, 8u);
  EXPECT_EQ(found[1].lines, 7u);
}

// A function fits on a screen (docs/architecture.md); tests/ is exempt.
TEST(Architecture, NoFunctionOutsideTestsIsOverEightyLines) {
  constexpr std::size_t kMaxLines = 80;
  std::size_t functions = 0;
  for (const Source& s : sources()) {
    for (const FunctionSpan& f : function_lengths(s.lines)) {
      ++functions;
      EXPECT_LE(f.lines, kMaxLines) << s.path.string() << ":" << f.first_line << " " << f.header
                                    << " has " << f.lines << " lines";
    }
  }
  EXPECT_GT(functions, 500u);  // 850 when it was written: the scanner sees them
}

}  // namespace
}  // namespace hst
