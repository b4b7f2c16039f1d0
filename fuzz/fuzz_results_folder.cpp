// libFuzzer target: a results folder (docs/results.md) as resume, merge, the
// summaries and the report read it. The input is the folder's files joined
// by kSeparator lines, in the order of kFiles (scripts/fuzz.sh builds seeds
// so from a real run).
#include <array>
#include <filesystem>
#include <stdexcept>

#include "fuzz/fuzz_input.hpp"
#include "reports/results_folder.hpp"
#include "results/merge.hpp"
#include "results/results_store.hpp"

namespace {

namespace fs = std::filesystem;

constexpr const char* kSeparator = "\n#--8<--\n";
constexpr std::array<const char*, 6> kFiles{"manifest.json",         "runs/cl-fuzz.json",
                                            "runs/cl-fuzz.csv",      "open_loop/ol-fuzz.json",
                                            "open_loop_summary.csv", "performance_ratios.csv"};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path root = hst::fuzzing::fresh_folder("results");
  const fs::path folder = root / "shard";
  const std::string input = hst::fuzzing::as_text(data, size);
  std::size_t begin = 0;
  for (const char* name : kFiles) {
    const std::size_t end = std::min(input.find(kSeparator, begin), input.size());
    if (begin > input.size()) break;
    hst::fuzzing::write(folder / name, input.substr(begin, end - begin));
    begin = end + std::string(kSeparator).size();
  }
  hst::fuzzing::expect_only_config_errors([&] { hst::read_manifest(folder); });
  hst::fuzzing::expect_only_config_errors([&] { hst::write_summaries(folder); });
  hst::fuzzing::expect_only_config_errors([&] { hst::merge_results({folder}, root / "merged"); });
  try {
    hst::report::read_results_folder(folder);
  } catch (const std::runtime_error&) {  // the report's answer to an unreadable folder
  }
  return 0;
}
