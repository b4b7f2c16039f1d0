// libFuzzer target: a scenario file (configs/README.md).
#include "config/instance_file.hpp"
#include "config/scenario_file.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hst::fuzzing::expect_only_config_errors(
      [&] { hst::parse_scenario(YAML::Load(hst::fuzzing::as_text(data, size)), "fuzz.yaml"); });
  return 0;
}
