#include "embedded/host/target_run.hpp"

#include <unistd.h>

#include <array>
#include <fstream>
#include <functional>
#include <iostream>
#include <stdexcept>

#include "core/config_error.hpp"
#include "core/text.hpp"
#include "embedded/host/answer_check.hpp"
#include "embedded/host/program_run.hpp"
#include "embedded/host/target_instances.hpp"
#include "embedded/host/target_summary.hpp"
#include "results/folder_lock.hpp"
#include "results/record_json.hpp"
#include "results/results_store.hpp"

namespace hst::embedded {
namespace {

namespace fs = std::filesystem;

// The time figures take one instruction a cycle at these clocks: a lower
// bound (QEMU counts instructions, not cycles).
const std::array<TargetSpec, 2> kTargets = {{
    {"cortex-m4f", "mps2-an386", 168e6, "single precision", TargetBuild::kCortexM4F},
    {"cortex-m7", "mps2-an500", 216e6, "double precision", TargetBuild::kCortexM7},
}};

// The harness under QEMU, in `dir` (its semihosting files are relative).
void run_harness(const TargetSpec& target, const TargetRunOptions& options, const fs::path& dir) {
  const std::vector<std::string> command = qemu_command(target, options.qemu, options.elf);
  const fs::path log = dir / "qemu.log";
  const ProgramOutcome outcome = run_program(command, dir, log, options.timeout_s);
  if (!outcome.ok) {
    std::vector<std::string> words;
    for (const std::string& a : command) words.push_back(shell_quoted(a));
    const std::string quoted = join(words, " ");
    const std::string said = last_lines(log, 5);
    throw std::runtime_error("QEMU " + outcome.outcome + " running the harness (" + quoted + ")" +
                             (said.empty() ? ", and printed nothing" : "; it printed:\n" + said));
  }
}

// Every answer checked on the host, as rows of TARGET.csv.
std::vector<record::EmbeddedAnswer> checked_rows(const Answers& answers,
                                                 const std::vector<ProblemInstance>& instances,
                                                 double instructions_per_tick) {
  std::vector<Ocp> problems;  // one for the eight answers of each instance
  for (const ProblemInstance& instance : instances) problems.emplace_back(instance.definition);
  std::vector<record::EmbeddedAnswer> rows;
  for (const AnswerRecord& a : answers.records) {
    const auto i = static_cast<std::size_t>(a.instance);
    rows.push_back(answer_row(check_answer(problems[i], instances[i], a, instructions_per_tick),
                              instances[i]));
  }
  return rows;
}

}  // namespace

std::vector<std::string> qemu_command(const TargetSpec& target, const std::string& qemu,
                                      const fs::path& elf) {
  return {qemu,
          "-M",
          target.machine,
          "-nographic",
          "-monitor",
          "none",
          "-serial",
          "none",
          "-icount",
          "shift=0",
          "-semihosting-config",
          "enable=on,target=native",
          "-kernel",
          fs::absolute(elf).string()};
}

std::array<double, 3> elf_sections(const std::string& size_tool, const fs::path& elf) {
  const fs::path output =
      fs::temp_directory_path() / ("hstbench-size-" + std::to_string(::getpid()) + "-" +
                                   std::to_string(std::hash<std::string>{}(elf.string())) + ".txt");
  const ProgramOutcome outcome =
      run_program({size_tool, "-B", fs::absolute(elf).string()}, fs::current_path(), output, 60);
  std::ifstream in(output);
  std::string header;
  std::getline(in, header);
  std::array<double, 3> sizes{};
  const bool read = static_cast<bool>(in >> sizes[0] >> sizes[1] >> sizes[2]);
  const std::string said = last_lines(output, 3);
  std::error_code ignored;
  fs::remove(output, ignored);
  if (!outcome.ok) {
    throw std::runtime_error(size_tool + " " + outcome.outcome + " on " + elf.string() + ": " +
                             said);
  }
  if (!read) throw std::runtime_error("cannot read the sizes of " + elf.string());
  return sizes;
}

const TargetSpec& target_spec(const std::string& name) {
  for (const TargetSpec& t : kTargets) {
    if (t.name == name) return t;
  }
  throw ConfigError("--target", "'" + name + "' is not a target (cortex-m4f, cortex-m7)");
}

const TargetSpec* target_built_as(double build) {
  for (const TargetSpec& t : kTargets) {
    if (static_cast<double>(t.build) == build) return &t;
  }
  return nullptr;
}

TargetRunSummary run_on_target(const TargetSpec& target, const TargetRunOptions& options) {
  const LoadedInstances loaded = load_instances(options.results, options.limit, options.horizon);
  const FolderLock lock(options.results, FolderLock::Mode::kExclusive);  // before QEMU runs
  const fs::path dir = options.results / "embedded" / (target.name + "_files");
  fs::create_directories(dir);
  write_instances(dir / "instances.bin", loaded.instances);
  fs::remove(dir / "answers.bin");
  std::cerr << "hstbench: " << loaded.instances.size() << " instances of N = " << loaded.horizon
            << " on " << target.name << " (" << target.machine << ") under QEMU\n";
  for (const auto& set : loaded.sets) {
    if (!set.left_out.empty())
      std::cerr << "hstbench: " << set.name << " left out " << set.left_out << "\n";
  }
  run_harness(target, options, dir);
  const Answers answers = read_answers(
      dir / "answers.bin", loaded.instances.size() * kAnswersPerInstance, target, options.elf);
  if (answers.header.sbrk_after_setup != 0.0) {
    throw std::runtime_error("the heap grew after the set-up");  // the harness fails first
  }
  record::EmbeddedTarget summary =
      target_summary(target, answers.header, elf_sections(options.size_tool, options.elf));
  summary.problem_sets = loaded.sets;
  const std::vector<record::EmbeddedAnswer> rows =
      checked_rows(answers, loaded.instances, summary.calibration.instructions_per_tick);
  add_answers(summary, rows);
  TargetRunSummary out{summary.answers, summary.passed,
                       options.results / "embedded" / (target.name + ".csv"),
                       options.results / "embedded" / (target.name + ".json")};
  std::vector<nlohmann::ordered_json> csv;
  for (const auto& row : rows) csv.push_back(record::to_json(row));
  write_file_atomically(out.csv, to_csv(csv));
  write_file_atomically(out.json, record::to_json(summary).dump(2) + "\n");
  return out;
}

}  // namespace hst::embedded
