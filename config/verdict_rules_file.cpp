#include "config/verdict_rules_file.hpp"

#include <array>
#include <cmath>
#include <sstream>

#include "results/schema.hpp"

namespace hst {
namespace {

constexpr std::array<const char*, 2> kCriteria{schema::verdict_rules::kClosedLoopCost,
                                               schema::verdict_rules::kTracking};
constexpr double kDefaultRelativeMargin = 0.05;
constexpr double kWideRelativeMargin = 0.5;

nlohmann::ordered_json parse_margin(YamlMap& margins, const char* criterion,
                                    std::vector<std::string>& notes) {
  namespace v = schema::verdict_rules;
  if (!margins.has(criterion)) return {{v::kRelative, kDefaultRelativeMargin}};
  YamlMap margin(margins.child_mapping(criterion), margins.child_path(criterion));
  margin.expect_keys({v::kRelative, v::kAbsolute});
  if (margin.has(v::kRelative) == margin.has(v::kAbsolute)) {
    margins.fail(criterion, "give one of relative (of the best mean) or absolute");
  }
  const char* kind = margin.has(v::kRelative) ? v::kRelative : v::kAbsolute;
  const double value = margin.require_double(kind);
  if (!(value > 0.0) || !std::isfinite(value)) margin.fail(kind, "must be positive and finite");
  if (kind == v::kRelative && value > kWideRelativeMargin) {
    std::ostringstream note;
    note << margin.child_path(kind) << ": " << value << " is " << 100 * value
         << " % of the best mean, so that nearly any configuration is equivalent (a fraction: "
            "0.05 is 5 %)";
    notes.push_back(note.str());
  }
  margin.finish();
  return {{kind, value}};
}

}  // namespace

nlohmann::ordered_json parse_verdict_rules(YAML::Node node, const std::string& path,
                                           std::vector<std::string>& notes) {
  YamlMap map(node, path);
  namespace v = schema::verdict_rules;
  map.expect_keys({v::kCriterion, "margin"});
  const std::string criterion = map.get_string(v::kCriterion, kCriteria[0]);
  if (criterion != kCriteria[0] && criterion != kCriteria[1]) {
    map.fail(v::kCriterion,
             "expected closed_loop_cost or tracking, got '" + shortened(criterion) + "'");
  }
  YamlMap margins(map.child_mapping("margin"), map.child_path("margin"));
  margins.expect_keys({kCriteria[0], kCriteria[1]});
  nlohmann::ordered_json out = {{v::kCriterion, criterion},
                                {v::kMargins, nlohmann::ordered_json::object()}};
  for (const char* c : kCriteria) out[v::kMargins][c] = parse_margin(margins, c, notes);
  margins.finish();
  map.finish();
  return out;
}

}  // namespace hst
