#include "reports/report_page.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "reports/gnuplot.hpp"
#include "results/schema.hpp"

namespace hst::report::detail {

void add_figure(Context& c, const std::string& name, const std::string& script, int width,
                int height, const std::string& caption) {
  const std::string svg = render_svg(c.figure_folder, name, script, width, height);
  c.doc.figure(svg, c.figure_link + "/" + name + ".svg", caption);
}

// The variant label without `field=...`. Parts are split at the commas
// outside the braces and brackets of a list or mapping value (compact JSON).
namespace {

// A variant's `field=value` parts, split at the commas outside a list or mapping.
std::vector<std::string> variant_parts(const std::string& variant) {
  std::vector<std::string> parts;
  std::string part;
  int depth = 0;
  for (std::size_t i = 0; i <= variant.size(); ++i) {
    const char ch = i < variant.size() ? variant[i] : ',';
    if (ch == ',' && depth == 0) {
      if (!part.empty()) parts.push_back(part);
      part.clear();
      continue;
    }
    depth += (ch == '{' || ch == '[') - (ch == '}' || ch == ']');
    part += ch;
  }
  return parts;
}

// Each plant parameter set's values, from a run that used the set as named.
std::map<std::string, Json> base_sets(const ResultsFolder& results) {
  std::map<std::string, Json> out;
  for (const ClosedLoopRecord& run : results.runs) {
    const Json& resolved = at(run.record, schema::key::kResolved);
    const Json& name = at(resolved, schema::resolved::kPlantParameters);
    if (name.is_string())
      out.emplace(name.get<std::string>(), at(resolved, schema::resolved::kPlantParameterValues));
  }
  return out;
}

// `{"set":"rostock_like","C_H":1.5e-12}` as "C_H x0.5" against the base set's
// values (as written without them); anything else as it is.
std::string parameter_set_text(const std::string& value, const std::map<std::string, Json>& bases) {
  const Json set = Json::parse(value, nullptr, false);
  const char* kBase = schema::definition::kParameterSet;
  if (!set.is_object() || !set.contains(kBase) || !set[kBase].is_string()) return value;
  const auto base = bases.find(set[kBase].get<std::string>());
  std::string out;
  for (const auto& [key, v] : set.items()) {
    if (key == kBase) continue;
    const double b = base == bases.end() ? std::nan("") : number(at(base->second, key.c_str()));
    const bool ratio = v.is_number() && std::isfinite(b) && b != 0.0;
    if (!out.empty()) out += ", ";
    out += key;
    if (ratio) {
      out += " x";
      out += fmt(v.get<double>() / b, 2);
    } else {
      out += '=';
      out += json_text(v);
    }
  }
  return out.empty() ? set[kBase].get<std::string>() : out;
}

}  // namespace

std::string without_field(const std::string& variant, const std::string& field) {
  std::vector<std::string> kept;
  for (const std::string& part : variant_parts(variant)) {
    if (part.rfind(field + "=", 0) != 0) kept.push_back(part);
  }
  return join(kept, ",");
}

std::vector<std::string> short_labels(const ResultsFolder& results,
                                      const std::vector<std::string>& labels) {
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> parsed;
  std::map<std::string, std::set<std::string>> values;  // field -> its values ("" when absent)
  for (const std::string& label : labels) {
    const auto open = label.find(" [");
    const bool has = open != std::string::npos && label.back() == ']';
    std::map<std::string, std::string> fields;
    const std::string variant =
        has ? std::string(label.begin() + static_cast<long>(open) + 2, label.end() - 1)
            : std::string();
    for (const std::string& part : variant_parts(variant)) {
      const auto eq = part.find('=');
      fields[part.substr(0, eq)] = eq == std::string::npos ? "" : part.substr(eq + 1);
    }
    parsed.emplace_back(has ? label.substr(0, open) : label, fields);
    for (const auto& [field, value] : fields) values[field];
  }
  for (const auto& [name, fields] : parsed) {
    for (auto& [field, seen] : values) seen.insert(fields.count(field) ? fields.at(field) : "");
  }
  const std::map<std::string, Json> bases = base_sets(results);
  std::vector<std::string> out;
  for (const auto& [name, fields] : parsed) {
    std::string varying;
    for (const auto& [field, value] : fields) {
      if (values.at(field).size() < 2) continue;  // the same in every label
      if (!varying.empty()) varying += ", ";
      varying += field == "parameter_set" ? parameter_set_text(value, bases) : field + "=" + value;
    }
    out.push_back(varying.empty() ? name : name + " [" + varying + ']');
  }
  return out;
}

}  // namespace hst::report::detail
