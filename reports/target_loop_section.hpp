// The processor-in-the-loop rows of the embedded section: per target and
// configuration, the whole step's instructions, the solve's share, the
// worst case as a bound and whether it fits; and the agreement with the
// host's run of the same configuration, scenario and seed (docs/embedded.md,
// "Processor in the loop"). Internal to reports/.
#pragma once

#include "reports/report_page.hpp"

namespace hst::report::detail {

struct TargetLoopView {
  Rows steps;      // per target and configuration
  Rows bounds;     // per target and configuration: the bound in instructions and cycles
  Rows agreement;  // per target and configuration, where host runs match
  // Per target: the configuration in the loop with the smallest pessimistic
  // bound of those that fit by it and whose runs all ended ok, or none.
  std::vector<std::string> picks;
  double share_of_ts = 0.5;
};

TargetLoopView collect_target_loops(const ResultsFolder& results);
void write_target_loops(Context& c, const TargetLoopView& view);

}  // namespace hst::report::detail
