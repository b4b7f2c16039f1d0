// A target run's summary (embedded/TARGET.json, results/records.hpp) from
// the harness's answers file: the calibration, the memory figures and each
// configuration over its answers.
#pragma once

#include <array>
#include <filesystem>
#include <vector>

#include "embedded/host/target_run.hpp"
#include "embedded/instance_blob.hpp"
#include "results/records.hpp"

namespace hst::embedded {

// The largest share of its Ts a solve may take: the estimator, I/O and the
// rest of the control task need the other half.
inline constexpr double kShareOfTs = 0.5;

struct Answers {
  AnswersHeader header;
  std::vector<AnswerRecord> records;
};

// Throws std::runtime_error when `file` is not `expected` answers of this
// version, or when the harness that wrote them was built for another target.
Answers read_answers(const std::filesystem::path& file, std::size_t expected,
                     const TargetSpec& target, const std::filesystem::path& elf);

// Ticks to instructions by the first loop; throws when the second does not
// agree to 1 %.
double instructions_per_tick(const double ticks[2], const double instructions[2]);

// The target's figures; `sizes` are the ELF's text, data and bss.
record::EmbeddedTarget target_summary(const TargetSpec& target, const AnswersHeader& h,
                                      const std::array<double, 3>& sizes);

// Each configuration over its answers; a solve fits when it takes at most
// kShareOfTs of its own instance's Ts.
std::vector<record::EmbeddedConfiguration> configurations(
    const std::vector<record::EmbeddedAnswer>& rows, double clock_hz);

// The answers' counts and the configurations, into `t`.
void add_answers(record::EmbeddedTarget& t, const std::vector<record::EmbeddedAnswer>& rows);

}  // namespace hst::embedded
