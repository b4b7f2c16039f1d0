// The worst case of a step on a target (docs/embedded.md): its largest
// fixed part plus `cap` iterations of the longest one measured, in
// instructions or in cycles. Header-only: the report computes it too.
#pragma once

namespace hst {

inline double worst_case_bound(double fixed_max, int cap, double longest_iteration) {
  return fixed_max + cap * longest_iteration;
}

}  // namespace hst
