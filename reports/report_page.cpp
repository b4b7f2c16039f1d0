#include "reports/report_page.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "reports/gnuplot.hpp"
#include "results/schema.hpp"

namespace hst::report::detail {

std::string escape(const std::string& text) {
  std::string out;
  for (char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

std::string fmt(double value, int digits) {
  if (!std::isfinite(value)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  return text;
}

std::string fmt_time(double seconds) {
  if (!std::isfinite(seconds)) return "n/a";
  if (seconds < 1e-3) return fmt(seconds * 1e6) + " us";
  if (seconds < 1.0) return fmt(seconds * 1e3) + " ms";
  return fmt(seconds) + " s";
}

double number(const Json& value) { return value.is_number() ? value.get<double>() : std::nan(""); }

double mean(const std::vector<double>& values) {
  double sum = 0.0;
  int n = 0;
  for (double v : values) {
    if (std::isfinite(v)) {
      sum += v;
      ++n;
    }
  }
  return n ? sum / n : std::nan("");
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

std::string with_interval(const stats::Interval& i, bool time) {
  const auto f = [&](double v) { return time ? fmt_time(v) : fmt(v); };
  if (!std::isfinite(i.mean)) return "";
  if (!std::isfinite(i.low)) return f(i.mean);
  return f(i.mean) + " [" + f(i.low) + ", " + f(i.high) + "]";
}

void add_figure(Context& c, const std::string& name, const std::string& script, int width,
                int height, const std::string& caption) {
  const std::string svg = render_svg(c.figure_folder, name, script, width, height);
  c.doc.figure(svg, c.figure_link + "/" + name + ".svg", caption);
}

double summary_number(const ClosedLoopRecord& run, const char* key) {
  return number(at(at(run.record, schema::key::kSummary), key));
}

double solve_cpu_time(const ClosedLoopRecord& run, const char* cpu, const char* wall) {
  const double value = summary_number(run, cpu);
  return std::isfinite(value) ? value : summary_number(run, wall);
}

std::string summary_text(const ClosedLoopRecord& run, const char* key) {
  return fmt(summary_number(run, key));
}

// A number of the run's resolved block (NaN for a run file without one).
double resolved_number(const ClosedLoopRecord& run, const char* key, std::size_t index) {
  const Json& value = at(at(run.record, schema::key::kResolved), key);
  return number(value.is_array() && index < value.size() ? value[index] : value);
}

// The scenario's settling time as the run's definition has it (0 if none).
double resolved_settling(const ClosedLoopRecord& run) {
  const double t =
      number(at(at(at(run.record, schema::key::kDefinition), "scenario"), "settling_time_s"));
  return std::isfinite(t) ? t : 0.0;
}

std::vector<std::string> scenarios_of(const ResultsFolder& r) {
  std::vector<std::string> names;
  for (const ClosedLoopRecord& run : r.runs) {
    if (std::find(names.begin(), names.end(), run.scenario) == names.end()) {
      names.push_back(run.scenario);
    }
  }
  return names;
}

// The tracked output's unit in a scenario: rad/s, or N m for torque.
std::string unit_of(const ClosedLoopRecord& run) {
  return run.objective == "torque" ? "N m" : "rad/s";
}

std::string unit_of(const ResultsFolder& r, const std::string& scenario) {
  for (const ClosedLoopRecord& run : r.runs) {
    if (run.scenario == scenario) return unit_of(run);
  }
  return "rad/s";
}

// ---- Plot helpers ---------------------------------------------------------

// A key entry shown as written, also where enhanced text is on (the log
// axes' 10^{n} labels): names hold underscores.
std::string title(const std::string& text) {
  return " title " + gnuplot_quote(text) + " noenhanced";
}

// Series k's line: 16 distinct colours (Okabe-Ito, then Tol's), and a dash
// pattern that changes every four series, so that neighbours differ twice.
std::string series_colour(std::size_t k) {
  static constexpr const char* kColours[] = {
      "#0072B2", "#E69F00", "#009E73", "#CC79A7", "#56B4E9", "#D55E00", "#000000", "#999933",
      "#882255", "#44AA99", "#117733", "#AA4499", "#332288", "#DDCC77", "#661100", "#6699CC"};
  return std::string(" lc rgb '") + kColours[k % 16] + "'";
}
std::string series_style(std::size_t k) {
  return series_colour(k) + " dt " + std::to_string(1 + (k / 4) % 4);
}

std::string plot_list(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", \\\n     ") + item;
  return out;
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
  if (!set.is_object() || !set.contains("set") || !set["set"].is_string()) return value;
  const auto base = bases.find(set["set"].get<std::string>());
  std::string out;
  for (const auto& [key, v] : set.items()) {
    if (key == "set") continue;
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
  return out.empty() ? set["set"].get<std::string>() : out;
}

}  // namespace

std::string without_field(const std::string& variant, const std::string& field) {
  std::string kept;
  for (const std::string& part : variant_parts(variant)) {
    if (part.rfind(field + "=", 0) != 0) kept += (kept.empty() ? "" : ",") + part;
  }
  return kept;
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
