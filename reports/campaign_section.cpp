#include "reports/campaign_section.hpp"

#include <set>

#include "results/schema.hpp"

namespace hst::report::detail {

CampaignView collect_campaign(const ResultsFolder& results) {
  const Json& m = results.manifest;
  const Json& p = at(m, "provenance");
  std::set<std::string> parameter_sets;
  for (const ClosedLoopRecord& run : results.runs) {
    const Json& resolved = at(run.record, schema::key::kResolved);
    if (resolved.is_null()) continue;
    parameter_sets.insert("plant " + json_text(at(resolved, schema::resolved::kPlantParameters)));
    parameter_sets.insert("model " + json_text(at(resolved, schema::resolved::kModelParameters)));
  }
  const std::string sets = join({parameter_sets.begin(), parameter_sets.end()}, ", ");
  const Json& v = at(p, "versions");
  const Json& machine = at(p, "machine");
  return {
      {{"campaign", json_text(at(m, "campaign"))},
       {"status", json_text(at(m, "status"))},
       {"date", json_text(at(p, "date"))},
       {"git commit", json_text(at(p, "git_commit"))},
       {"build", json_text(at(p, "build_type")) + ", " + json_text(at(p, "compiler"))},
       {"machine", json_text(at(machine, "cpu_model")) + ", " + json_text(at(machine, "cores")) +
                       " cores, load average " + fmt(number(at(machine, "load_average_1min"))) +
                       " at start, " + fmt(number(at(m, "load_average_at_end"))) + " at end"},
       {"libraries", "Ipopt " + json_text(at(v, "ipopt")) + ", NLopt " + json_text(at(v, "nlopt")) +
                         ", SUNDIALS " + json_text(at(v, "sundials")) + ", Eigen " +
                         json_text(at(v, "eigen"))},
       {"parameter sets", sets.empty() ? "n/a" : sets},
       {"results", results.path.string()}},
      results.notes};
}

void write_campaign(Context& c, const CampaignView& view) {
  c.doc.table({"", ""}, view.facts);
  c.doc.note(
      "rostock_like is an assumed parameter set: the test rig's values are not published, so the "
      "figures show the method on a plausible HST, not the rig (docs/parameters.md).");
  for (const std::string& note : view.notes) c.doc.note(note);
}

}  // namespace hst::report::detail
