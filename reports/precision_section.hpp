// The single-precision section: each closed-loop configuration that runs
// in single precision beside its twin in double (the same solver, options
// and runs but for `precision`): the closed-loop cost, tracking, runs not
// ok and single's suboptimality against the double optimum J*. Internal to
// reports/.
#pragma once

#include "reports/report_page.hpp"

namespace hst::report::detail {

struct PrecisionView {
  Rows pairs;  // per scenario and twin pair, on the runs both share
};

PrecisionView collect_precision(const ResultsFolder& results);
void write_precision(Context& c, const PrecisionView& view);

}  // namespace hst::report::detail
