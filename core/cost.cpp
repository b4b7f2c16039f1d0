#include "core/cost.hpp"

namespace hst {

CostWeights paper_simulation_weights(Objective objective) {
  if (objective == Objective::kTorque) {
    return {.w1 = 4.5e7, .w2 = 5.1e-7, .w3 = 1.5e7, .w4 = 9e6, .p = 0.6};
  }
  return {.w1 = 8e4, .w2 = 1e-6, .w3 = 1e6, .w4 = 1.1e5, .p = 0.6};
}

}  // namespace hst
