// The configuration section: each controller and scenario as the runs
// resolved them (plant draws left out), the parameter values, and the
// campaign file as it was read. Internal to reports/.
#pragma once

#include <string>

#include "reports/report_page.hpp"

namespace hst::report::detail {

struct ConfigurationView {
  Rows controllers, scenarios, parameters;
  std::string source;  // the campaign file as JSON, or "n/a"
};

ConfigurationView collect_configuration(const ResultsFolder& results);
void write_configuration(Context& c, const ConfigurationView& view);

}  // namespace hst::report::detail
