// The verdicts (results/verdict.hpp's rule, docs/results.md "The verdict"):
// per scenario, one on the nominal plant and one over the random plant
// draws, each on the runs its configurations share and on two criteria, the
// closed-loop cost and tracking; the first screen that opens the page; the
// figure of tracking against the closed-loop cost with its Pareto front, and
// the one of tracking against suboptimality that says whether the solver or
// the formulation decides. Internal to reports/.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "reports/report_page.hpp"

namespace hst::report::detail {

// Per scenario: the nominal verdict and the one over plant draws (empty
// without draws), by the campaign's rules and the report's targets.
std::vector<ScenarioVerdict> collect_verdicts(const ResultsFolder& results,
                                              const ReportOptions& options);
// The configurations of `scenario` whose every run repeats a run of one
// earlier configuration, each mapped to the one it repeats.
std::map<std::string, std::string> repeated_configurations(const ResultsFolder& results,
                                                           const std::string& scenario);
const char* criterion_key(verdict::Criterion k);    // as in the campaign's `verdict:` block
const char* criterion_title(verdict::Criterion k);  // as the page names it

// The first screen: each scenario's recommendations and what changes them.
void write_first_screen(Context& c);
// A scenario's criteria and compute tables, with their figures.
void write_verdict_tables(Context& c, const ScenarioVerdict& s);

}  // namespace hst::report::detail
