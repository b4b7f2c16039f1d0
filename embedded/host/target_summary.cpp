#include "embedded/host/target_summary.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

#include "solvers/solve_result.hpp"

namespace hst::embedded {
namespace {

namespace fs = std::filesystem;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

Answers read_answers(const fs::path& file, std::size_t expected, const TargetSpec& target,
                     const fs::path& elf) {
  std::ifstream in(file, std::ios::binary);
  Answers a;
  in.read(reinterpret_cast<char*>(&a.header), sizeof a.header);
  if (!in || a.header.magic != kAnswersMagic || a.header.version != kVersion ||
      a.header.count != static_cast<double>(expected)) {
    throw std::runtime_error(file.string() + " is not the harness's answers for this set (" +
                             elf.string() + " may be of an older hstbench: rebuild it)");
  }
  if (a.header.built_for != static_cast<double>(target.build)) {
    const TargetSpec* built = target_built_as(a.header.built_for);
    throw std::runtime_error(elf.string() + " was built for " +
                             (built ? built->name : std::string("an unknown target")) + ", not " +
                             target.name + ": cmake --build --preset " + target.name);
  }
  a.records.resize(expected);
  in.read(reinterpret_cast<char*>(a.records.data()),
          static_cast<std::streamsize>(expected * sizeof(AnswerRecord)));
  if (!in) throw std::runtime_error(file.string() + " is truncated");
  return a;
}

std::vector<record::EmbeddedConfiguration> configurations(
    const std::vector<record::EmbeddedAnswer>& rows, double clock_hz) {
  std::map<std::string, std::vector<const record::EmbeddedAnswer*>> by_name;
  for (const auto& row : rows) {
    const char* deadline = row.deadline_instructions > 0 ? " deadline" : "";
    by_name[row.solver + " " + row.precision + " " + row.start + deadline].push_back(&row);
  }
  std::vector<record::EmbeddedConfiguration> out;
  for (const auto& [name, answers] : by_name) {
    record::EmbeddedConfiguration c{.configuration = name};
    std::vector<double> instructions;
    for (const record::EmbeddedAnswer* a : answers) {
      instructions.push_back(a->instructions);
      ++c.solves;
      c.passed += a->check == "ok";
      c.converged += a->status == std::string(to_string(SolveStatus::kConverged));
      c.max_iterations = std::max(c.max_iterations, a->iterations);
      c.max_mallocs_in_a_solve = std::max(c.max_mallocs_in_a_solve, a->mallocs);
      c.max_share_of_ts =
          std::max(c.max_share_of_ts, a->instructions / clock_hz / a->sampling_time_s);
    }
    c.median_instructions = median(instructions);
    c.max_instructions = *std::max_element(instructions.begin(), instructions.end());
    c.max_time_s = c.max_instructions / clock_hz;
    c.fits = c.max_share_of_ts <= kShareOfTs;
    out.push_back(c);
  }
  return out;
}

double instructions_per_tick(const double ticks[2], const double instructions[2]) {
  const double first = instructions[0] / ticks[0];
  const double second = instructions[1] / ticks[1];
  if (!(std::abs(second / first - 1.0) <= 0.01)) {
    throw std::runtime_error("the calibration loops disagree: " + std::to_string(first) + " and " +
                             std::to_string(second) + " instructions a tick");
  }
  return first;
}

record::EmbeddedTarget target_summary(const TargetSpec& target, const AnswersHeader& h,
                                      const std::array<double, 3>& sizes) {
  record::EmbeddedTarget t;
  t.target = target.name;
  t.qemu_machine = target.machine;
  t.fpu = target.fpu;
  t.clock_hz = target.clock_hz;
  t.time_basis = "one instruction a cycle at clock_hz: a lower bound";
  t.share_of_ts = kShareOfTs;
  t.calibration.instructions_per_tick =
      instructions_per_tick(h.calibration_ticks, h.calibration_instructions);
  for (int k = 0; k < 2; ++k) {
    t.calibration.loops.push_back({h.calibration_instructions[k], h.calibration_ticks[k]});
  }
  t.memory = {.flash_bytes = sizes[0] + sizes[1],
              .static_ram_bytes = sizes[1] + sizes[2],
              .solver_storage_bytes = h.solver_heap_bytes,
              .heap_bytes_at_end = h.heap_bytes_at_end,
              .peak_stack_bytes = h.peak_stack_bytes,
              .sbrk_calls_after_setup = h.sbrk_after_setup};
  return t;
}

void add_answers(record::EmbeddedTarget& t, const std::vector<record::EmbeddedAnswer>& rows) {
  t.answers = static_cast<int>(rows.size());
  t.passed = static_cast<int>(
      std::count_if(rows.begin(), rows.end(), [](const auto& row) { return row.check == "ok"; }));
  t.configurations = configurations(rows, t.clock_hz);
}

}  // namespace hst::embedded
