// The statistics every comparison in hstbench uses, written once: the run
// key that pairs runs, quantiles, Student t intervals and one-sided bounds,
// paired differences, Holm's step-down adjustment and Clopper-Pearson bounds
// for rates. The t and beta quantiles are Boost.Math's. Header-only and
// dependent on nothing of hstbench, so the report shares it.
#pragma once

#include <algorithm>
#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <compare>
#include <map>
#include <numeric>
#include <string>
#include <vector>

namespace hst::stats {

// A run's place in a comparison: its plant ("nominal", or what identifies a
// drawn plant) and its sensor-noise seed. Two configurations' runs with one
// key saw the same plant and the same noise.
struct RunKey {
  std::string plant;
  unsigned seed = 0;
  auto operator<=>(const RunKey&) const = default;
};

using Paired = std::map<RunKey, double>;

// The values of a pairing, in key order.
inline std::vector<double> values_of(const Paired& paired) {
  std::vector<double> out;
  out.reserve(paired.size());
  for (const auto& [key, value] : paired) out.push_back(value);
  return out;
}

// The q-quantile of sorted values: the value at index floor(q (n - 1)), so
// the median of an even count is the lower middle one. NaN when empty.
inline double quantile_of_sorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::nan("");
  const auto index = static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1));
  return sorted[std::min(index, sorted.size() - 1)];
}

inline std::vector<double> finite_of(const std::vector<double>& values) {
  std::vector<double> out;
  std::copy_if(values.begin(), values.end(), std::back_inserter(out),
               [](double v) { return std::isfinite(v); });
  return out;
}

// The q-quantile (quantile_of_sorted's) of the finite values.
inline double quantile(std::vector<double> values, double q) {
  std::erase_if(values, [](double v) { return !std::isfinite(v); });
  std::sort(values.begin(), values.end());
  return quantile_of_sorted(values, q);
}

// The p-quantile of Student's t with `dof` degrees of freedom; NaN below 1.
inline double t_quantile(double p, double dof) {
  if (!(dof >= 1.0)) return std::nan("");
  return boost::math::quantile(boost::math::students_t_distribution<double>(dof), p);
}

// P(T <= x) for Student's t with `dof` degrees of freedom.
inline double t_cdf(double x, double dof) {
  if (!(dof >= 1.0) || std::isnan(x)) return std::nan("");
  if (std::isinf(x)) return x > 0 ? 1.0 : 0.0;
  return boost::math::cdf(boost::math::students_t_distribution<double>(dof), x);
}

// The mean of the finite values and its standard error; the two-sided 95 %
// t interval in low, high (none below two values).
struct Interval {
  double mean = std::nan(""), low = std::nan(""), high = std::nan("");
  double standard_error = std::nan("");
  int n = 0;
  bool excludes_zero() const { return n >= 2 && (low > 0.0 || high < 0.0); }
  // The one-sided upper bound at 1 - alpha (95 % by default). NaN without
  // a spread.
  double upper(double alpha = 0.05) const {
    return mean + t_quantile(1.0 - alpha, n - 1) * standard_error;
  }
};

inline Interval mean_interval(const std::vector<double>& values) {
  Interval out;
  const std::vector<double> finite = finite_of(values);
  out.n = static_cast<int>(finite.size());
  if (out.n == 0) return out;
  out.mean = std::accumulate(finite.begin(), finite.end(), 0.0) / out.n;
  if (out.n < 2) return out;
  double squares = 0.0;
  for (double v : finite) squares += (v - out.mean) * (v - out.mean);
  out.standard_error = std::sqrt(squares / (out.n - 1) / out.n);
  const double half = t_quantile(0.975, out.n - 1) * out.standard_error;
  out.low = out.mean - half, out.high = out.mean + half;
  return out;
}

// a minus b on the keys both hold with finite values, in key order.
inline std::vector<double> paired_differences(const Paired& a, const Paired& b) {
  std::vector<double> out;
  for (const auto& [key, value] : a) {
    const auto j = b.find(key);
    if (j != b.end() && std::isfinite(value) && std::isfinite(j->second)) {
      out.push_back(value - j->second);
    }
  }
  return out;
}

inline Interval paired_difference(const Paired& a, const Paired& b) {
  return mean_interval(paired_differences(a, b));
}

// The one-sided p-value that the true mean lies below `margin`
// (H0: mean >= margin), from the t statistic; 1 without a spread.
inline double p_below(const Interval& i, double margin) {
  if (i.n < 2) return 1.0;
  if (!(i.standard_error > 0.0)) return i.mean < margin ? 0.0 : 1.0;
  return t_cdf((i.mean - margin) / i.standard_error, i.n - 1);
}

// ... and that it lies above `margin` (H0: mean <= margin).
inline double p_above(const Interval& i, double margin) {
  if (i.n < 2) return 1.0;
  if (!(i.standard_error > 0.0)) return i.mean > margin ? 0.0 : 1.0;
  return 1.0 - t_cdf((i.mean - margin) / i.standard_error, i.n - 1);
}

// Holm's step-down adjustment: the adjusted p-values, in the input's order.
// Rejecting where adjusted <= alpha holds the family-wise error at alpha.
inline std::vector<double> holm(const std::vector<double>& p) {
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return p[a] < p[b]; });
  std::vector<double> adjusted(p.size());
  double running = 0.0;
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    const double scaled = static_cast<double>(p.size() - rank) * p[order[rank]];
    running = std::max(running, std::min(1.0, scaled));
    adjusted[order[rank]] = running;
  }
  return adjusted;
}

// The exact (Clopper-Pearson) two-sided 95 % interval of a rate, k of n.
struct Rate {
  int k = 0, n = 0;
  double low = std::nan(""), high = std::nan("");
  double value() const { return n > 0 ? static_cast<double>(k) / n : std::nan(""); }
};

inline Rate clopper_pearson(int k, int n, double confidence = 0.95) {
  Rate r{k, n};
  if (n <= 0 || k < 0 || k > n) return r;
  const double tail = (1.0 - confidence) / 2.0;
  using boost::math::beta_distribution;
  r.low = k == 0 ? 0.0 : boost::math::quantile(beta_distribution<double>(k, n - k + 1), tail);
  r.high = k == n ? 1.0 : boost::math::quantile(beta_distribution<double>(k + 1, n - k), 1 - tail);
  return r;
}

// The fewest runs at which a paired difference with this mean and spread
// would be decided against `margin` at one-sided level `alpha` (the mean and
// the spread held), or 0 when more than `cap` are needed.
inline int runs_to_decide(const Interval& i, double margin, double alpha, int cap = 1000) {
  const double spread = i.standard_error * std::sqrt(static_cast<double>(i.n));
  const double gap = std::abs(margin - i.mean);
  if (!(spread > 0.0) || !(gap > 0.0)) return 0;
  for (int n = std::max(i.n, 2); n <= cap; ++n) {
    if (t_quantile(1.0 - alpha, n - 1) * spread / std::sqrt(static_cast<double>(n)) < gap) {
      return n;
    }
  }
  return 0;
}

}  // namespace hst::stats
