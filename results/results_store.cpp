#include "results/results_store.hpp"

#include <coin/IpoptConfig.h>
#include <sundials/sundials_config.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlopt.hpp>
#include <sstream>
#include <thread>

#include "results/metrics.hpp"
#include "results/schema.hpp"
#include "core/config_error.hpp"

#ifndef HST_GIT_COMMIT
#define HST_GIT_COMMIT "unknown"
#endif
#ifndef HST_BUILD_TYPE
#define HST_BUILD_TYPE "unknown"
#endif

namespace hst {
namespace {

namespace fs = std::filesystem;
namespace key = schema::key;
using Json = nlohmann::ordered_json;

std::string csv_field(const Json& value) {
  if (value.is_null()) return "";
  if (!value.is_string()) return value.dump();
  const std::string text = value.get<std::string>();
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

std::string cpu_model() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown";
}

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return text;
}

std::vector<fs::path> files_in(const fs::path& dir, const std::string& extension) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == extension) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// One flat row per closed-loop run.
Json summary_row(const Json& run) {
  const Json& d = run[key::kDefinition];
  Json row = {{key::kId, run[key::kId]},
              {"experiment", d["experiment"]},
              {"scenario", d["scenario"]["name"]},
              {"controller", d["controller"]["name"]},
              {"variant", d["variant"]},
              {"solver", d["controller"]["solver"]},
              {"seed", d["seed"]},
              {key::kStatus, run[key::kStatus]},
              {key::kMessage, run[key::kMessage]},
              {key::kSteps, run.value(key::kSteps, 0)}};
  const Json& s = run.contains(key::kSummary) ? run[key::kSummary] : Json::object();
  for (const char* metric : schema::summary::kMetrics) {
    row[metric] = s.contains(metric) ? s[metric] : Json(nullptr);
  }
  const char* estimation = schema::summary::kEstimationRmsError;
  for (const char* state : schema::summary::kEstimatedStates) {
    row[std::string("estimation_rms_") + state] =
        s.contains(estimation) ? s[estimation][state] : Json(nullptr);
  }
  row[key::kSolverFailures] = run.value(key::kSolverFailures, 0);
  row[key::kWallTime] = run.value(key::kWallTime, 0.0);
  return row;
}

void write_open_loop_summaries(const fs::path& dir) {
  // (problem set, start) -> controller -> instance -> row
  std::map<std::pair<std::string, std::string>, std::map<std::string, std::map<int, Json>>> table;
  namespace col = schema::open_loop;
  for (const fs::path& file : files_in(dir / schema::file::kOpenLoop, ".json")) {
    const Json run = read_json_file(file);
    const std::string set = run[key::kDefinition][col::kProblemSet];
    const std::string controller = run[key::kDefinition][col::kController]["name"];
    for (const Json& row : run[key::kInstances]) {
      table[{set, row[col::kStart]}][controller][row[col::kInstance].get<int>()] = row;
    }
  }
  std::vector<Json> summary, ratios;
  for (const auto& [key, by_controller] : table) {
    const auto& [set, start] = key;
    for (const schema::ToleranceProfile& profile : schema::kToleranceProfiles) {
      const auto solved = [&](const Json& row) {
        return row[col::kSuccess].get<bool>() && row[col::kSuboptimality].is_number() &&
               row[col::kSuboptimality].get<double>() <= profile.max_suboptimality;
      };
      std::map<int, double> best_time;
      for (const auto& [controller, rows] : by_controller) {
        for (const auto& [instance, row] : rows) {
          if (!solved(row)) continue;
          const double t = row[col::kMedianTime];
          auto [it, inserted] = best_time.emplace(instance, t);
          if (!inserted) it->second = std::min(it->second, t);
        }
      }
      for (const auto& [controller, rows] : by_controller) {
        int successes = 0, claimed = 0, verified = 0, local_minima = 0, premature = 0;
        std::vector<double> times;
        double Ts = 0.0;
        for (const auto& [instance, row] : rows) {
          Ts = row[col::kSamplingTime];
          const bool claim = row.value(col::kClaimedConverged, false);
          claimed += claim;
          verified += claim && row[col::kStatus] == schema::status::kConverged;
          const std::string outcome = row.value(col::kOutcome, "");
          local_minima += outcome == "local_minimum";
          premature += outcome == "premature_stop";
          const bool ok = solved(row);
          successes += ok;
          // A failure costs the whole sampling interval: the step is lost.
          const double time = row[col::kMedianTime].get<double>();
          times.push_back(ok ? time : Ts);
          const auto best = best_time.find(instance);
          ratios.push_back({{col::kProblemSet, set},
                            {col::kStart, start},
                            {col::kProfile, profile.name},
                            {col::kController, controller},
                            {col::kInstance, instance},
                            {col::kRatio, ok ? Json(time / best->second) : Json(nullptr)}});
        }
        const double n = static_cast<double>(rows.size());
        const double shift = schema::kGeometricMeanShiftPerSamplingTime * Ts;
        summary.push_back({{col::kProblemSet, set},
                           {col::kStart, start},
                           {col::kProfile, profile.name},
                           {col::kMaxSuboptimality, profile.max_suboptimality},
                           {col::kController, controller},
                           {col::kInstances, rows.size()},
                           {col::kSuccesses, successes},
                           {col::kSuccessRate, successes / n},
                           {col::kShift, shift},
                           {col::kShiftedGeometricMean, shifted_geometric_mean(times, shift)},
                           {col::kClaimed, claimed},
                           {col::kVerified, verified},
                           {col::kCorrectRate, claimed ? Json(double(verified) / claimed) : Json()},
                           {col::kLocalMinima, local_minima},
                           {col::kPrematureStops, premature}});
      }
    }
  }
  write_file_atomically(dir / schema::file::kOpenLoopSummary, to_csv(summary));
  write_file_atomically(dir / schema::file::kPerformanceRatios, to_csv(ratios));
}

}  // namespace

void write_file_atomically(const fs::path& path, const std::string& content) {
  fs::create_directories(path.parent_path());
  std::ostringstream suffix;
  suffix << ".tmp." << ::getpid() << "." << std::this_thread::get_id();
  const fs::path temporary = path.string() + suffix.str();
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << content;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  }
  fs::rename(temporary, path);
}

std::string to_csv(const std::vector<Json>& rows) {
  if (rows.empty()) return "";
  std::string csv;
  const auto append_row = [&](const Json& row, bool header) {
    bool first = true;
    for (const auto& [key, value] : row.items()) {
      if (!first) csv += ',';
      csv += header ? key : csv_field(value);
      first = false;
    }
    csv += '\n';
  };
  append_row(rows.front(), true);
  for (const Json& row : rows) append_row(row, false);
  return csv;
}

Json provenance() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt::version(major, minor, bugfix);
  double load[3] = {0.0, 0.0, 0.0};
  const int loads = getloadavg(load, 3);
  char host[256] = "unknown";
  gethostname(host, sizeof host - 1);
  return {
      {"git_commit", HST_GIT_COMMIT},
      {"build_type", HST_BUILD_TYPE},
      {"compiler", __VERSION__},
      {"versions",
       {{"ipopt", IPOPT_VERSION},
        {"nlopt",
         std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix)},
        {"sundials", SUNDIALS_VERSION},
        {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                      "." + std::to_string(EIGEN_MINOR_VERSION)}}},
      {"machine",
       {{"host", host},
        {"cpu_model", cpu_model()},
        {"cores", std::thread::hardware_concurrency()},
        {"load_average_1min", loads > 0 ? Json(load[0]) : Json(nullptr)}}},
      {"date", utc_now()},
  };
}

Json read_json_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string(), "cannot open");
  try {
    return Json::parse(in);
  } catch (const Json::parse_error& e) {
    throw ConfigError(path.string(), std::string("JSON syntax error: ") + e.what());
  }
}

void write_summaries(const fs::path& dir) {
  std::vector<Json> rows;
  for (const fs::path& file : files_in(dir / schema::file::kRuns, ".json")) {
    rows.push_back(summary_row(read_json_file(file)));
  }
  write_file_atomically(dir / schema::file::kSummary, to_csv(rows));
  write_open_loop_summaries(dir);
}

void merge_results(const std::vector<fs::path>& shards, const fs::path& out) {
  if (shards.empty()) throw ConfigError("merge", "no shard folders given");
  Json manifest;
  Json shard_list = Json::array();
  for (const fs::path& shard : shards) {
    const Json m = read_json_file(shard / schema::file::kManifest);
    if (manifest.is_null()) {
      manifest = m;
    } else if (m[key::kConfigHash] != manifest[key::kConfigHash]) {
      throw ConfigError(shard.string(), "is a shard of another campaign (config hash " +
                                            m[key::kConfigHash].get<std::string>() + ", expected " +
                                            manifest[key::kConfigHash].get<std::string>() + ")");
    }
    shard_list.push_back({{"folder", shard.string()}, {key::kShard, m[key::kShard]}});
    for (const char* sub : {schema::file::kRuns, schema::file::kProblemSets, schema::file::kOpenLoop}) {
      if (!fs::is_directory(shard / sub)) continue;
      for (const auto& entry : fs::directory_iterator(shard / sub)) {
        const fs::path target = out / sub / entry.path().filename();
        std::ifstream in(entry.path(), std::ios::binary);
        const std::string content{std::istreambuf_iterator<char>(in), {}};
        if (fs::exists(target) && sub != std::string(schema::file::kProblemSets)) {
          std::ifstream old(target, std::ios::binary);
          const std::string existing{std::istreambuf_iterator<char>(old), {}};
          if (existing != content) {
            throw ConfigError(entry.path().string(), "differs from the same run in another shard");
          }
        }
        write_file_atomically(target, content);
      }
    }
  }
  manifest[key::kShard] = nullptr;
  manifest[key::kMergedFrom] = shard_list;
  write_file_atomically(out / schema::file::kManifest, manifest.dump(2) + "\n");
  write_summaries(out);
}

}  // namespace hst
