// libFuzzer target: a campaign file (configs/README.md), expanded into its
// runs as `hstbench validate` does. It is written into a folder that also
// holds the shipped scenario files, so `file: scenarios/...` entries resolve.
#include <filesystem>

#include "config/campaign_file.hpp"
#include "fuzz/fuzz_input.hpp"

#ifndef HST_SOURCE_DIR
#error "HST_SOURCE_DIR must name the source tree"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path folder = [] {
    const std::filesystem::path f = hst::fuzzing::fresh_folder("campaign");
    std::filesystem::copy(std::filesystem::path(HST_SOURCE_DIR) / "configs" / "scenarios",
                          f / "scenarios", std::filesystem::copy_options::recursive);
    return f;
  }();
  const std::filesystem::path file = folder / "campaign.yaml";
  hst::fuzzing::write(file, hst::fuzzing::as_text(data, size));
  // At most 1000 runs: expanding 100000 under the sanitizers outlasts the
  // 10 s a single input is given (a timeout CI's 60 s found).
  hst::fuzzing::expect_only_config_errors([&] { hst::load_campaign(file.string(), 1000); });
  return 0;
}
