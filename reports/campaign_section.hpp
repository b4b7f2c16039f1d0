// The campaign section: what ran, where and with which libraries, and the
// notes on what the results folder lacks. Internal to reports/.
#pragma once

#include <string>
#include <vector>

#include "reports/report_page.hpp"

namespace hst::report::detail {

struct CampaignView {
  Rows facts;                      // name, status, date, commit, build, machine, ...
  std::vector<std::string> notes;  // the folder's, after the parameter note
};

CampaignView collect_campaign(const ResultsFolder& results);
void write_campaign(Context& c, const CampaignView& view);

}  // namespace hst::report::detail
