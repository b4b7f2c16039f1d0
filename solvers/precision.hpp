// The precision a solver computes in, and the thresholds that follow from it.
//
// In single precision the OCP is BasicOcp<float> (core/ocp.hpp): the same
// source, rounded to float. Thresholds on a decrease relative to |J| keep
// their double value where float can resolve it and become a fixed number
// of float's ulps of J where it cannot: a test below float's rounding would
// never pass. The central differences of eq. 15 take their step at the same
// place in the error balance as in double: the truncation error of a second
// difference grows as h^2, its rounding error as eps / h^2, so the best h
// scales as eps^(1/4) (docs/solvers.md, "Single precision").
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/enum_names.hpp"

namespace hst {

enum class Precision { kDouble, kSingle };

inline constexpr EnumNames<Precision, 2> kPrecisionNames{
    {{Precision::kDouble, "double"}, {Precision::kSingle, "single"}}};

inline std::string_view to_string(Precision p) { return enum_name(kPrecisionNames, p); }

template <typename T>
struct PrecisionTraits {
  static constexpr T epsilon = std::numeric_limits<T>::epsilon();
  // A relative decrease that `ulps` of J's rounding hide, or `in_double`.
  static constexpr T relative_decrease(double in_double, int ulps) {
    return std::max(T(in_double), T(ulps) * epsilon);
  }
  // The central-difference step for `in_double` chosen in double.
  static T perturbation(double in_double) {
    constexpr double ratio = double(epsilon) / std::numeric_limits<double>::epsilon();
    return T(in_double * std::pow(ratio, 0.25));
  }
};

// The ulps of J below which the framework's check (convergence_check.hpp)
// counts no decrease, where the precision cannot resolve its double threshold.
inline constexpr int kVerifiedDecreaseUlps = 64;

// The threshold of that check for an answer computed in `precision`, by the
// same rule as a solver's own check in T.
inline double verified_decrease_threshold(Precision precision, double in_double) {
  return precision == Precision::kDouble
             ? double(PrecisionTraits<double>::relative_decrease(in_double, kVerifiedDecreaseUlps))
             : double(PrecisionTraits<float>::relative_decrease(in_double, kVerifiedDecreaseUlps));
}

}  // namespace hst
