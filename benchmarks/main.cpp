// hstbench: the command line, one Command per subcommand and main() that
// dispatches. Bad input of any kind ends in one message on stderr and exit
// code 2, before anything is printed on stdout; stdout carries only the
// command's result. Exit codes are listed in --help and in docs/usage.md.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "campaign/campaign_runner.hpp"
#include "campaign/slurm_jobs.hpp"
#include "config/campaign_file.hpp"
#include "config/instance_file.hpp"
#include "config/solver_options_file.hpp"
#include "core/text.hpp"
#include "embedded/host/target_run.hpp"
#include "reports/report.hpp"
#include "results/merge.hpp"
#include "results/output_path.hpp"
#include "results/results_store.hpp"
#include "results/solve_result_json.hpp"

namespace {

constexpr int kExitInterrupted = 130;

std::atomic<bool> stop_requested{false};
extern "C" void request_stop(int) { stop_requested = true; }

constexpr int kExitSolveFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitCannotWrite = 3;
constexpr int kExitInternalError = 4;
constexpr int kMaxJobs = 1024;

// CLI11 checks: an empty name or path given on the command line is an error,
// never "not given"; a target must be a positive finite number.
const CLI::Validator kNonEmpty(
    [](std::string& value) { return value.empty() ? std::string("must not be empty") : ""; }, "",
    "NonEmpty");
const CLI::Validator kPositiveFinite(
    [](std::string& value) {
      double number = 0.0;
      const bool parsed = CLI::detail::lexical_cast(value, number);
      return parsed && number > 0.0 && std::isfinite(number) ? std::string()
                                                             : "must be a positive number";
    },
    "", "PositiveFinite");

// While alive, whatever writes to stdout (a library's message, say) goes to
// stderr instead, so that stdout holds the JSON result alone.
class StdoutToStderr {
 public:
  StdoutToStderr() : saved_(::dup(STDOUT_FILENO)) {
    std::fflush(stdout);
    std::cout.flush();
    ::dup2(STDERR_FILENO, STDOUT_FILENO);
  }
  ~StdoutToStderr() {
    std::fflush(stdout);
    std::cout.flush();
    if (saved_ >= 0) {
      ::dup2(saved_, STDOUT_FILENO);
      ::close(saved_);
    }
  }
  StdoutToStderr(const StdoutToStderr&) = delete;
  StdoutToStderr& operator=(const StdoutToStderr&) = delete;

 private:
  int saved_;
};

// The file's options with the command line's on top. Not cloned: a clone
// loses the line numbers that error messages point to.
YAML::Node with_overrides(YAML::Node options, const std::vector<std::string>& overrides) {
  // The loader refused any other shape; null (no options) starts empty.
  YAML::Node merged = options.IsMap() ? options : YAML::Node(YAML::NodeType::Map);
  for (const std::string& entry : overrides) {
    const auto equals = entry.find('=');
    if (equals == std::string::npos || equals == 0) {
      throw hst::ConfigError("--option", "expected key=value, got '" + hst::shortened(entry) + "'");
    }
    // A plain scalar node (no source line): the value came from the command line.
    merged[entry.substr(0, equals)] = YAML::Node(entry.substr(equals + 1));
  }
  return merged;
}

int run_solve(const std::string& file, const std::string& solver_name,
              const std::vector<std::string>& overrides) {
  hst::OcpInstance instance = hst::load_instance_file(file);
  const std::string name = solver_name.empty() ? instance.solver_name : solver_name;
  // The file's options belong to the file's solver.
  const YAML::Node file_options =
      name == instance.solver_name ? instance.solver_options : YAML::Node();
  hst::SolverOptions options;
  std::unique_ptr<hst::Solver> solver;
  hst::SolveResult result;
  {
    const StdoutToStderr quiet;  // Ipopt prints option errors and banners on stdout
    try {
      options = hst::read_solver_options(name, with_overrides(file_options, overrides));
    } catch (const hst::ConfigError& e) {
      throw hst::ConfigError(file, e.what());
    }
    solver = hst::make_solver(options);
    const hst::Ocp ocp(instance.definition);
    result = solver->solve(ocp, instance.initial_guess, instance.budget);
  }
  nlohmann::ordered_json out = hst::to_json(result);
  out["solver_options"] = hst::to_json(options)["options"];
  out["instance"] = hst::describe(instance.definition);
  out["instance"]["file"] = file;
  std::cout << hst::json_file_text(out, 2);
  return hst::is_success(result.status) ? 0 : kExitSolveFailed;
}

// A run computed twice, or a setting that is valid but likely not meant, is
// not an error, but the user wants to know.
void warn_repeated_runs(const hst::Campaign& campaign) {
  for (const std::string& message : hst::repeated_runs(campaign)) {
    std::cerr << "hstbench: note: " << message << "\n";
  }
  for (const std::string& message : campaign.notes) {
    std::cerr << "hstbench: note: " << message << "\n";
  }
}

int run_validate(const std::string& file) {
  const hst::Campaign campaign = hst::load_campaign(file);
  warn_repeated_runs(campaign);
  std::cout << file << ": campaign '" << campaign.name
            << "' is valid: " << campaign.closed_loop.size() << " closed-loop runs, "
            << campaign.problem_sets.size() << " problem sets, " << campaign.open_loop.size()
            << " open-loop runs -> " << campaign.output_dir << "\n";
  return 0;
}

std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  try {
    if (slash != std::string::npos) {
      std::size_t used_i = 0, used_n = 0;
      const int i = std::stoi(text.substr(0, slash), &used_i);
      const int n = std::stoi(text.substr(slash + 1), &used_n);
      if (used_i == slash && used_n == text.size() - slash - 1 && n >= 1 && i >= 1 && i <= n) {
        return {i, n};
      }
    }
  } catch (const std::logic_error&) {
  }
  throw hst::ConfigError("--shard",
                         "expected I/N with 1 <= I <= N, got '" + hst::shortened(text) + "'");
}

// What `run` was asked for beyond the campaign file.
struct RunFlags {
  int jobs = 1;
  std::string shard, output, problem_sets_from;
  bool resume = false, allow_mixed_builds = false, problem_sets_only = false;
};

int run_campaign_command(const std::string& file, const RunFlags& flags) {
  hst::Campaign campaign = hst::load_campaign(file);
  if (!flags.output.empty()) campaign.output_dir = flags.output;
  hst::check_output_path(campaign.output_dir, hst::OutputKind::kFolder);
  warn_repeated_runs(campaign);
  hst::RunOptions options;
  options.jobs = flags.jobs;
  std::tie(options.shard_index, options.shard_count) =
      flags.shard.empty() ? std::pair{1, 1} : parse_shard(flags.shard);
  options.resume = flags.resume;
  options.allow_mixed_builds = flags.allow_mixed_builds;
  options.problem_sets_only = flags.problem_sets_only;
  options.prepared_problem_sets = flags.problem_sets_from;
  options.live_progress = isatty(STDERR_FILENO);
  options.stop = &stop_requested;
  options.log = &std::cerr;
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  hst::CampaignOutcome outcome;
  try {
    outcome = hst::run_campaign(campaign, options);
  } catch (const hst::ResultsWriteError& e) {
    std::cerr
        << "hstbench: error: " << e.what() << "\nhstbench: the campaign stopped; the runs "
        << "finished before are kept: free space or fix the folder, then rerun with --resume\n";
    return kExitCannotWrite;
  }
  std::cerr << "hstbench: " << outcome.folder.string() << ": " << outcome.finished << " finished ("
            << outcome.failed << " not ok), " << outcome.skipped << " already done, of "
            << outcome.total << "\n";
  if (outcome.interrupted) {
    std::cerr << "hstbench: interrupted; rerun with --resume to finish\n";
    return kExitInterrupted;
  }
  return outcome.failed > 0 ? kExitSolveFailed : 0;
}

int run_slurm_command(const hst::SlurmOptions& options, bool dry_run) {
  // A script that cannot be written is exit 3 through main's handlers.
  const hst::SlurmJobs jobs = hst::write_slurm_jobs(options);
  std::cerr << "hstbench: wrote prepare.sbatch, shards.sbatch (" << options.shards
            << " tasks), merge.sbatch and submit.sh into " << jobs.folder.string() << "\n";
  if (dry_run) {
    std::cerr << "hstbench: --dry-run: submit with: bash " << jobs.submit.string() << "\n";
    return 0;
  }
  const std::string command = "bash '" + jobs.submit.string() + "'";
  if (std::system(command.c_str()) != 0) {
    std::cerr << "hstbench: error: sbatch did not take the jobs (its message is above)\n";
    return kExitSolveFailed;
  }
  std::cerr << "hstbench: the merged results will be in " << jobs.merged.string() << "\n";
  return 0;
}

// ---- The subcommands: each declares its options and runs -----------------

// One `hstbench` subcommand: its options on its CLI11 subcommand, and what
// it does once parsed. Errors are exceptions, mapped to exit codes by main().
class Command {
 public:
  virtual ~Command() = default;
  virtual const char* name() const = 0;
  virtual void define(CLI::App& command) = 0;
  virtual int run() = 0;
  const char* description() const { return description_; }

 protected:
  explicit Command(const char* description) : description_(description) {}

 private:
  const char* description_;
};

// The positional campaign file of validate, run and slurm.
void add_campaign_file(CLI::App& command, std::string& file) {
  command.add_option("CAMPAIGN", file, "campaign file (YAML, see configs/README.md)")
      ->required()
      ->check(kNonEmpty);
}

class SolveCommand final : public Command {
 public:
  SolveCommand()
      : Command(
            "Solve one OCP instance (one NMPC step, 2N inputs) and print the SolveResult as "
            "JSON.\nExit codes: 0 solved, 1 the solver reported a failure status, 2 bad input.") {}
  const char* name() const override { return "solve"; }
  void define(CLI::App& c) override {
    c.add_option("INSTANCE", file_, "OCP instance file (YAML, see docs/instance-format.md)")
        ->required()
        ->check(kNonEmpty);
    c.add_option("--solver", solver_,
                 "solver name, overrides the file's solver.name; the file's solver.options then "
                 "apply only if it names the same solver (see 'hstbench solvers')")
        ->check(kNonEmpty);
    c.add_option("--option", overrides_,
                 "solver option key=value, overrides the file's solver.options (repeatable)")
        ->type_name("KEY=VALUE");
  }
  int run() override { return run_solve(file_, solver_, overrides_); }

 private:
  std::string file_, solver_;
  std::vector<std::string> overrides_;
};

class SolversCommand final : public Command {
 public:
  SolversCommand() : Command("List the registered solvers.") {}
  const char* name() const override { return "solvers"; }
  void define(CLI::App&) override {}
  int run() override {
    for (const hst::SolverEntry& entry : hst::registered_solvers()) {
      std::cout << entry.name << "\t" << entry.summary << "\n";
    }
    return 0;
  }
};

class ValidateCommand final : public Command {
 public:
  ValidateCommand()
      : Command(
            "Check a campaign file without running it: every key, type, range, scenario file, "
            "solver\nand solver option. Exit codes: 0 valid, 2 invalid (the message names the "
            "YAML path).") {}
  const char* name() const override { return "validate"; }
  void define(CLI::App& c) override { add_campaign_file(c, file_); }
  int run() override { return run_validate(file_); }

 private:
  std::string file_;
};

class RunCommand final : public Command {
 public:
  RunCommand()
      : Command(
            "Run a campaign into its results folder (docs/results.md). Exit codes: 0 every run "
            "ok,\n1 some runs did not end ok (recorded in the folder: a failure or a lost "
            "reference),\n2 bad input (or the folder is in use or not writable), 3 a result could "
            "not be written\nmid-run (the finished runs are kept: free space, then --resume), 130 "
            "interrupted\n(--resume).") {}
  const char* name() const override { return "run"; }
  void define(CLI::App& c) override {
    add_campaign_file(c, file_);
    c.add_option("-j,--jobs", flags_.jobs,
                 "runs in parallel (default 1; at most " + std::to_string(kMaxJobs) +
                     ", and never more than there are runs)")
        ->check(CLI::Range(1, kMaxJobs));
    c.add_option("--shard", flags_.shard, "run only shard I of N (deterministic), e.g. 2/4")
        ->type_name("I/N")
        ->check(kNonEmpty);
    c.add_flag("--resume", flags_.resume,
               "continue an interrupted or failed run: skip the finished runs, run again the "
               "damaged ones");
    c.add_flag("--allow-mixed-builds", flags_.allow_mixed_builds,
               "with --resume: continue results made by another build of hstbench (the "
               "manifest and the report then say that the folder mixes builds)");
    c.add_option("-o,--output", flags_.output, "results folder, overrides the campaign's output")
        ->check(kNonEmpty);
    c.add_flag("--problem-sets-only", flags_.problem_sets_only,
               "build the campaign's open-loop problem sets (harvest and reference solves) and "
               "run nothing else: the preparation step of a sharded study");
    c.add_option("--problem-sets-from", flags_.problem_sets_from,
                 "take the problem sets from this results folder (made with "
                 "--problem-sets-only) instead of building them again in every shard")
        ->check(CLI::ExistingDirectory)
        ->excludes("--problem-sets-only");
  }
  int run() override { return run_campaign_command(file_, flags_); }

 private:
  std::string file_;
  RunFlags flags_;
};

class MergeCommand final : public Command {
 public:
  MergeCommand()
      : Command(
            "Join the results folders of the shards of one campaign (run --shard I/K) into one\n"
            "folder. Every shard 1..K must be given once and be complete. Exit codes: 0 merged,\n"
            "2 refused (nothing is written), 3 the merged folder could not be written.") {}
  const char* name() const override { return "merge"; }
  void define(CLI::App& c) override {
    c.add_option("-o,--output", output_, "the merged results folder (new, or an empty folder)")
        ->required()
        ->check(kNonEmpty);
    c.add_option("SHARDS", shards_, "shard results folders")->required()->check(kNonEmpty);
    c.add_flag("--allow-partial", allow_partial_,
               "merge even with shards missing or unfinished (the manifest's status is then "
               "'partial' and the report says which shards are missing)");
  }
  int run() override {
    const std::vector<std::filesystem::path> folders(shards_.begin(), shards_.end());
    const hst::MergeOutcome merged = hst::merge_results(folders, output_, {allow_partial_});
    std::cerr << "hstbench: merged " << merged.shards << " of " << merged.shard_count
              << " shards into " << output_ << (merged.partial() ? " (partial)" : "") << "\n";
    return 0;
  }

 private:
  std::string output_;
  std::vector<std::string> shards_;
  bool allow_partial_ = false;
};

class SlurmCommand final : public Command {
 public:
  SlurmCommand()
      : Command(
            "Run a campaign on a Slurm cluster in K shards: write a preparation job (the "
            "open-loop\nproblem sets, built once), an array job of K tasks (run --shard I/K, "
            "reusing them) and a\nmerge job (after every task succeeded) into OUTPUT/slurm/, then "
            "submit them with sbatch\nunless --dry-run. OUTPUT must be on a file system the nodes "
            "share; the merged results go\nto OUTPUT/merged. Exit codes: 0 submitted (or "
            "written), 1 sbatch refused the jobs,\n2 bad input, 3 the job scripts could not be "
            "written.") {}
  const char* name() const override { return "slurm"; }
  void define(CLI::App& c) override {
    add_campaign_file(c, file_);
    c.add_option("--shards", options_.shards, "the number of shards, array tasks")
        ->required()
        ->check(CLI::Range(1, hst::kMaxShards));
    c.add_option("--partition", options_.partition, "the partition to submit to")->check(kNonEmpty);
    c.add_option("--time", options_.time_limit,
                 "each job's time limit, as sbatch --time takes it (e.g. 2:00:00)")
        ->check(kNonEmpty);
    c.add_option("--cpus-per-task", options_.cpus_per_task,
                 "CPUs per job, and hstbench's -j (default 1)")
        ->check(CLI::Range(1, 1024));
    c.add_flag("--dry-run", dry_run_, "write the job scripts and submit nothing");
    c.add_option("-o,--output", output_, "the study's folder (default: the campaign's output)")
        ->check(kNonEmpty);
  }
  int run() override {
    const hst::Campaign campaign =
        hst::load_campaign(file_);  // bad input fails here, not on a node
    options_.campaign_file = file_;
    options_.output = output_.empty() ? campaign.output_dir : output_;
    options_.hstbench = std::filesystem::read_symlink("/proc/self/exe");
    return run_slurm_command(options_, dry_run_);
  }

 private:
  std::string file_, output_;
  hst::SlurmOptions options_;
  bool dry_run_ = false;
};

class ReportCommand final : public Command {
 public:
  ReportCommand()
      : Command(
            "Render a results folder as one self-contained HTML page (figures by gnuplot, "
            "inlined as\nSVG) and a Markdown summary beside it (NAME.md for NAME.html); the "
            "gnuplot scripts and\nSVG files go to NAME_files/. Reads only the folder; run files "
            "of the wrong shape and\ndamaged CSV files are left out with a note. Exit codes: 0 "
            "written, 2 the folder cannot be\nread (no manifest, a manifest of the wrong shape or "
            "of another schema version), a file\ncannot be written, gnuplot failed or Chromium "
            "could not print the PDF.") {}
  const char* name() const override { return "report"; }
  void define(CLI::App& c) override {
    c.add_option("RESULTS", results_, "results folder of 'hstbench run'")
        ->required()
        ->check(kNonEmpty);
    c.add_option("-o,--output", output_, "the HTML file (default report.html)")->check(kNonEmpty);
    c.add_option("--velocity-target", options_.velocity_target,
                 "accuracy target of the recommendation: RMS velocity error after settling, "
                 "rad/s")
        ->check(kPositiveFinite)
        ->capture_default_str();
    c.add_flag("--pdf", pdf_,
               "also print the page to NAME.pdf beside NAME.html (headless Chromium), its "
               "collapsed tables open");
    c.add_option("--torque-target", options_.torque_target,
                 "accuracy target of the recommendation: RMS torque error after settling, N m")
        ->check(kPositiveFinite)
        ->capture_default_str();
  }
  int run() override {
    options_.html = output_;
    if (pdf_) options_.pdf = std::filesystem::path(output_).replace_extension(".pdf");
    try {
      hst::check_output_path(options_.html, hst::OutputKind::kFile);
      if (!options_.pdf.empty()) hst::check_output_path(options_.pdf, hst::OutputKind::kFile);
      const auto written = hst::report::write_report(results_, options_);
      std::cerr << "hstbench: wrote " << written.html.string() << " (" << written.figures
                << " figures), " << written.markdown.string()
                << (written.pdf.empty() ? "" : " and " + written.pdf.string()) << "\n";
      return 0;
    } catch (const std::runtime_error& e) {
      std::cerr << "hstbench: error: " << e.what() << "\n";
      return kExitBadInput;
    }
  }

 private:
  std::string results_, output_ = "report.html";
  hst::report::ReportOptions options_;
  bool pdf_ = false;
};

class EmbeddedCommand final : public Command {
 public:
  EmbeddedCommand()
      : Command(
            "Solve a results folder's problem sets on a bare-metal target under QEMU "
            "(-icount shift=0):\ncoordinate_newton (10 sweeps) and projected_newton, double and "
            "single precision, warm\nand cold, instructions counted by SysTick. Every answer is "
            "checked on the host; writes\nembedded/TARGET.csv and .json into the folder "
            "(docs/embedded.md), locked while it runs. One\nhorizon a run (N <= 10, at most 1000 "
            "instances): every set is run or named as left out.\nBuild the harness first: "
            "cmake --preset TARGET && cmake --build --preset TARGET.\nExit codes: 0 every answer "
            "passed, 1 some failed (recorded), 2 bad input, a folder in\nuse, another target's "
            "ELF or the harness could not run.") {}
  const char* name() const override { return "embedded"; }
  void define(CLI::App& c) override {
    c.add_option("RESULTS", options_.results, "results folder with problem sets (problem_sets/)")
        ->required()
        ->check(CLI::ExistingDirectory);
    c.add_option("--target", target_, "cortex-m4f (mps2-an386) or cortex-m7 (mps2-an500)")
        ->required()
        ->check(CLI::IsMember({"cortex-m4f", "cortex-m7"}));
    c.add_option("--elf", elf_, "the harness (default: build/TARGET/embedded/hst_target.elf)");
    c.add_option("--limit", options_.limit, "at most this many instances a set (0: all)")
        ->check(CLI::Range(0, 1000000))
        ->capture_default_str();
    c.add_option("--horizon", options_.horizon,
                 "run the sets' instances of this N (default: the first set's); the others are "
                 "named as left out")
        ->check(CLI::Range(1, hst::embedded::kHarnessMaxHorizon));
    c.add_option("--qemu", options_.qemu, "the QEMU program (run without a shell)")
        ->check([](const std::string& program) {
          return program.empty() ? std::string("must name a program") : std::string();
        })
        ->capture_default_str();
  }
  int run() override {
    const hst::embedded::TargetSpec& target = hst::embedded::target_spec(target_);
    options_.elf = elf_.empty() ? std::string(HST_SOURCE_DIR) + "/build/" + target_ +
                                      "/embedded/hst_target.elf"
                                : elf_;
    if (!std::filesystem::exists(options_.elf)) {
      std::cerr << "hstbench: error: " << options_.elf.string() << " is missing: cmake --preset "
                << target_ << " && cmake --build --preset " << target_ << "\n";
      return kExitBadInput;
    }
    try {
      const auto summary = hst::embedded::run_on_target(target, options_);
      std::cerr << "hstbench: " << summary.passed << " of " << summary.answers
                << " answers passed their host check; wrote " << summary.csv.string() << " and "
                << summary.json.string() << "\n";
      return summary.passed == summary.answers ? 0 : 1;
    } catch (const std::runtime_error& e) {
      std::cerr << "hstbench: error: " << e.what() << "\n";
      return kExitBadInput;
    }
  }

 private:
  hst::embedded::TargetRunOptions options_;
  std::string target_, elf_;
};

// ---- Dispatch ----------------------------------------------------------------

// The registration table, in --help's order.
std::vector<std::unique_ptr<Command>> all_commands() {
  std::vector<std::unique_ptr<Command>> out;
  out.push_back(std::make_unique<SolveCommand>());
  out.push_back(std::make_unique<SolversCommand>());
  out.push_back(std::make_unique<ValidateCommand>());
  out.push_back(std::make_unique<RunCommand>());
  out.push_back(std::make_unique<MergeCommand>());
  out.push_back(std::make_unique<SlurmCommand>());
  out.push_back(std::make_unique<ReportCommand>());
  out.push_back(std::make_unique<EmbeddedCommand>());
  return out;
}

// A first argument that names no command: the message, with the nearest
// name; empty when it names one (or is an option).
std::string unknown_command(int argc, char** argv, const std::vector<std::string>& names) {
  if (argc < 2 || argv[1][0] == '-' ||
      std::find(names.begin(), names.end(), argv[1]) != names.end()) {
    return "";
  }
  std::string message = "unknown command '" + hst::shortened(argv[1]) + "'";
  const std::string suggestion = hst::closest_match(argv[1], names);
  if (!suggestion.empty()) message += " (did you mean '" + suggestion + "'?)";
  std::string listed;
  for (std::size_t i = 0; i < names.size(); ++i) {
    listed += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  }
  return message + "; the commands are " + listed + " (see --help)";
}

// The command's errors as exit codes (the list in --help's footer).
int run_guarded(Command& command) {
  try {
    return command.run();
  } catch (const hst::ConfigError& e) {
    std::cerr << "hstbench: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const hst::ResultsWriteError& e) {
    std::cerr << "hstbench: error: " << e.what() << "\n";
    return kExitCannotWrite;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "hstbench: error: " << e.what() << "\n";
    return kExitCannotWrite;
  } catch (const std::exception& e) {
    std::cerr << "hstbench: internal error: " << e.what() << " (please report it)\n";
    return kExitInternalError;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "hstbench: benchmarks NMPC optimisers on the hydrostatic transmission problem of\n"
      "Dang and Aschemann (coordinate-wise Newton-Raphson NMPC)."};
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 done; 1 a solve or some runs failed (recorded); 2 bad input, nothing\n"
      "written; 3 a result could not be written (the finished runs are kept); 4 an internal\n"
      "error (please report it); 130 interrupted. Each command's --help says more.");
  const std::vector<std::unique_ptr<Command>> commands = all_commands();
  std::vector<std::pair<CLI::App*, Command*>> parsed;
  std::vector<std::string> names;
  for (const auto& command : commands) {
    CLI::App* sub = app.add_subcommand(command->name(), command->description());
    command->define(*sub);
    parsed.emplace_back(sub, command.get());
    names.emplace_back(command->name());
  }
  if (const std::string message = unknown_command(argc, argv, names); !message.empty()) {
    std::cerr << "hstbench: error: " << message << "\n";
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "hstbench: error: " << e.what() << " (see --help)\n";
    return kExitBadInput;
  }
  for (const auto& [sub, command] : parsed) {
    if (sub->parsed()) return run_guarded(*command);
  }
  return kExitInternalError;  // require_subcommand(1): not reached
}
