// The failures section: runs that did not end ok, closed-loop steps whose
// solve was not a success, and open-loop solves that failed. Internal to
// reports/.
#pragma once

#include "reports/report_page.hpp"

namespace hst::report::detail {

struct FailuresView {
  Rows runs;               // closed- and open-loop runs not ok, with their messages
  Rows steps;              // per run: failed steps, their statuses, the first failure
  Rows instance_failures;  // per open-loop controller and status: the solves
};

FailuresView collect_failures(const ResultsFolder& results);
void write_failures(Context& c, const FailuresView& view);

}  // namespace hst::report::detail
