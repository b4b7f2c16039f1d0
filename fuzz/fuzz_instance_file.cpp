// libFuzzer target: an OCP instance file (docs/instance-format.md), read and
// its solver options checked as `hstbench solve` does.
#include "config/instance_file.hpp"
#include "config/solver_options_file.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hst::fuzzing::expect_only_config_errors([&] {
    const hst::OcpInstance instance =
        hst::parse_instance(YAML::Load(hst::fuzzing::as_text(data, size)));
    hst::read_solver_options(instance.solver_name, instance.solver_options);
  });
  return 0;
}
