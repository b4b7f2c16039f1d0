#include "reports/format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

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

std::string percent(double fraction, int digits) {
  const double value = 100.0 * fraction;
  if (std::isnan(value)) return fmt(value);  // n/a, without a unit
  const int whole = std::isfinite(value) && std::abs(value) >= 1.0
                        ? static_cast<int>(std::floor(std::log10(std::abs(value)))) + 1
                        : 0;
  return fmt(value, std::max(digits, whole)) + " %";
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

}  // namespace hst::report::detail
