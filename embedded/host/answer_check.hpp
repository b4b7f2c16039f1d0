// The host's check of a target's answer: the same solve on the host, and
// the answer's J evaluated in double against it (or, for projected_newton
// in single precision, its claim verified in double).
#pragma once

#include <string>

#include "core/ocp.hpp"
#include "embedded/instance_blob.hpp"
#include "experiments/problem_set.hpp"
#include "results/records.hpp"

namespace hst::embedded {

struct CheckedAnswer {
  AnswerRecord answer;
  double instructions = 0.0;
  double deadline_instructions = 0.0;  // 0: the solve had none
  double cost = 0.0, host_cost = 0.0;
  bool passed = false;
  std::string detail;  // what the check measured
};

// `ocp` is the instance's, built once for its answers.
CheckedAnswer check_answer(const Ocp& ocp, const ProblemInstance& instance, const AnswerRecord& a,
                           double instructions_per_tick);

// The answer's row of embedded/TARGET.csv.
record::EmbeddedAnswer answer_row(const CheckedAnswer& c, const ProblemInstance& instance);

}  // namespace hst::embedded
