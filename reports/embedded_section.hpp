// The embedded targets section: instructions per solve, memory and the time
// at a stated clock for each solver and precision on the Cortex-M4F and M7
// (embedded/TARGET.json of `hstbench embedded`, as the folder reader
// loaded them). Internal to reports/.
#pragma once

#include "reports/report_page.hpp"

namespace hst::report::detail {

struct EmbeddedView {
  Rows solves;  // per target and configuration
  Rows memory;  // per target
  // Per target, one sentence with its rule: the cheapest configuration (by
  // its worst solve) that converges on every solve, passes every host check
  // and fits its share of Ts, or that none does; the verdict lists them too.
  std::vector<std::string> picks;
  std::vector<std::string> left_out;  // per target, each problem set it left out and why
  double share_of_ts = 0.0;
};

EmbeddedView collect_embedded(const ResultsFolder& results);
void write_embedded(Context& c, const EmbeddedView& view);

}  // namespace hst::report::detail
