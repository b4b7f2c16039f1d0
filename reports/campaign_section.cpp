#include "reports/campaign_section.hpp"

#include <set>

#include "results/record_json.hpp"
#include "results/records.hpp"
#include "results/schema.hpp"

namespace hst::report::detail {

CampaignView collect_campaign(const ResultsFolder& results) {
  const Json& m = results.manifest;
  std::vector<std::string> notes = results.notes, problems;
  const auto p = record::from_json<record::Provenance>(at(m, schema::key::kProvenance), problems);
  if (!problems.empty()) {
    notes.push_back("The manifest's provenance is not as hstbench writes it (" +
                    join(problems, "; ") + "): those facts read n/a.");
  }
  std::set<std::string> parameter_sets;
  for (const ClosedLoopRecord& run : results.runs) {
    const Json& resolved = at(run.record, schema::key::kResolved);
    if (resolved.is_null()) continue;
    parameter_sets.insert("plant " + json_text(at(resolved, schema::resolved::kPlantParameters)));
    parameter_sets.insert("model " + json_text(at(resolved, schema::resolved::kModelParameters)));
  }
  const std::string sets = join({parameter_sets.begin(), parameter_sets.end()}, ", ");
  const record::LibraryVersions& v = p.build.versions;
  return {
      {{"campaign", json_text(at(m, schema::key::kCampaign))},
       {"status", json_text(at(m, schema::key::kStatus))},
       {"date", p.date},
       {"git commit", p.build.git_commit},
       {"build", p.build.build_type + ", " + p.build.compiler},
       {"machine", p.machine.cpu_model + ", " + std::to_string(p.machine.cores) +
                       " cores, load average " + fmt(p.machine.load_average_1min) + " at start, " +
                       fmt(number(at(m, schema::key::kLoadAverageAtEnd))) + " at end"},
       {"libraries", "Ipopt " + v.ipopt + ", NLopt " + v.nlopt + ", SUNDIALS " + v.sundials +
                         ", Eigen " + v.eigen},
       {"parameter sets", sets.empty() ? "n/a" : sets},
       {"results", results.path.string()}},
      notes};
}

void write_campaign(Context& c, const CampaignView& view) {
  c.doc.table({"", ""}, view.facts);
  c.doc.note(
      "rostock_like is an assumed parameter set: the test rig's values are not published, so the "
      "figures show the method on a plausible HST, not the rig (docs/parameters.md).");
  for (const std::string& note : view.notes) c.doc.note(note);
}

}  // namespace hst::report::detail
