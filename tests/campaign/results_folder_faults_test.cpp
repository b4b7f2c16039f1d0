// The results folder under faults and misuse: two writers at once, a merge
// of a set that is not whole, damaged or wrong-shaped files, a resume by
// another build, a folder that stops being writable mid-run. Each ends in a
// ConfigError or ResultsWriteError that names the folder or file, and in a
// folder that still holds every run finished before.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "campaign/campaign_runner.hpp"
#include "config/campaign_file.hpp"
#include "core/config_error.hpp"
#include "results/folder_lock.hpp"
#include "results/merge.hpp"
#include "results/results_store.hpp"
#include "tests/campaign/small_campaign.hpp"
#include "tests/temp_file.hpp"

namespace hst {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using testing::HasSubstr;
using testing_support::TempDir;
using testing_support::tiny_campaign;

Campaign tiny_into(const TempDir& dir, const std::string& output) {
  return load_campaign(dir.write(output + ".yaml", tiny_campaign(dir.path(output))));
}

template <typename Error, typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

void write_text(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

// Runs the tiny campaign as three shards; returns their folders.
std::vector<fs::path> three_shards(const TempDir& dir) {
  std::vector<fs::path> folders;
  for (int i = 1; i <= 3; ++i) {
    Campaign shard = tiny_into(dir, "tiny");
    shard.output_dir = dir.path("shard" + std::to_string(i));
    run_campaign(shard, {.shard_index = i, .shard_count = 3});
    folders.push_back(shard.output_dir);
  }
  return folders;
}

TEST(ResultsFolder, IsLockedWhileACampaignWritesIt) {
  const TempDir dir;
  const Campaign c = tiny_into(dir, "out");
  {
    const FolderLock other(c.output_dir, FolderLock::Mode::kExclusive);  // another hstbench
    EXPECT_THAT(error_of<ConfigError>([&] { run_campaign(c, {}); }),
                HasSubstr("is in use by another hstbench (pid "));
    EXPECT_FALSE(fs::exists(fs::path(c.output_dir) / "manifest.json"));
  }
  EXPECT_EQ(run_campaign(c, {}).finished, 3);  // released with its holder
  {
    // A running shard is not merged.
    const FolderLock running(c.output_dir, FolderLock::Mode::kExclusive);
    EXPECT_THAT(error_of<ConfigError>([&] { merge_results({c.output_dir}, dir.path("m")); }),
                HasSubstr("is in use by another hstbench"));
  }
}

TEST(ResultsFolder, AFileOrAForeignFolderIsNoResultsFolder) {
  const TempDir dir;
  Campaign c = tiny_into(dir, "out");
  c.output_dir = dir.write("a_file", "x");
  EXPECT_THAT(error_of<ConfigError>([&] { run_campaign(c, {}); }),
              HasSubstr("exists and is not a folder"));
  c.output_dir = dir.path("someone_elses");
  fs::create_directories(c.output_dir);
  write_text(fs::path(c.output_dir) / "thesis.tex", "x");
  EXPECT_THAT(error_of<ConfigError>([&] { run_campaign(c, {}); }),
              HasSubstr("is not empty and holds no results"));
}

TEST(ResultsFolder, MergeTakesOnlyAWholeSetOfCompleteShards) {
  const TempDir dir;
  const std::vector<fs::path> s = three_shards(dir);
  const auto merge_error = [&](const std::vector<fs::path>& shards) {
    return error_of<ConfigError>([&] { merge_results(shards, dir.path("merged")); });
  };
  EXPECT_THAT(merge_error({s[0], s[2]}), HasSubstr("shard 2 of 3 is missing"));
  {  // a shard run with other verdict rules (the runs' hash leaves them out)
    const std::string saved = read_json_file(s[1] / "manifest.json").dump();
    Json other = Json::parse(saved);
    other["config"]["verdict"] = {{"criterion", "tracking"}};
    write_text(s[1] / "manifest.json", other.dump());
    EXPECT_THAT(merge_error({s[0], s[1], s[2]}), HasSubstr("is a shard with other verdict rules"));
    write_text(s[1] / "manifest.json", saved);
  }
  EXPECT_THAT(merge_error({s[0], s[1], s[2], s[1]}), HasSubstr("is given twice"));
  EXPECT_THAT(merge_error({s[0], s[1], s[2], s[1] / "."}), HasSubstr("is given twice"));
  fs::copy(s[1], dir.path("copy_of_2"), fs::copy_options::recursive);
  EXPECT_THAT(merge_error({s[0], s[1], dir.path("copy_of_2"), s[2]}),
              HasSubstr("is shard 2/3 again"));
  // An interrupted shard: its manifest says so.
  Json manifest = read_json_file(s[2] / "manifest.json");
  manifest["status"] = "interrupted";
  write_text(s[2] / "manifest.json", manifest.dump());
  EXPECT_THAT(merge_error({s[0], s[1], s[2]}), HasSubstr("shard 3 of 3 did not finish"));
  EXPECT_FALSE(fs::exists(dir.path("merged")));  // nothing is left behind by a refusal

  const MergeOutcome partial = merge_results({s[0], s[2]}, dir.path("partial"), {true});
  EXPECT_EQ(partial.missing, std::vector<int>{2});
  EXPECT_EQ(partial.unfinished, std::vector<int>{3});
  const Json merged = read_json_file(fs::path(dir.path("partial")) / "manifest.json");
  EXPECT_EQ(merged["status"], "partial");
  EXPECT_EQ(merged["missing_shards"], Json::array({2}));
  EXPECT_EQ(merged["unfinished_shards"], Json::array({3}));
  EXPECT_EQ(merged["merged_from"].size(), 2u);
  // The destination must be new or empty.
  EXPECT_THAT(error_of<ConfigError>([&] {
                merge_results({s[0], s[2]}, dir.path("partial"), {true});
              }),
              HasSubstr("exists and is not an empty folder"));
}

TEST(ResultsFolder, AMergeThatFailsLeavesNothingBehind) {
  const TempDir dir;
  const std::vector<fs::path> s = three_shards(dir);
  const fs::path run = *fs::directory_iterator(s[2] / "runs");  // one file of shard 3
  fs::path record = run;
  record.replace_extension(".json");
  write_text(record, "[1, 2]");  // valid JSON, wrong shape
  EXPECT_THAT(error_of<ConfigError>([&] { merge_results(s, dir.path("merged")); }),
              HasSubstr(record.filename().string() + ": is not a JSON object"));
  EXPECT_FALSE(fs::exists(dir.path("merged")));
  for (const auto& entry : fs::directory_iterator(dir.path(""))) {
    EXPECT_EQ(entry.path().filename().string().find(".merged.merging"), std::string::npos);
  }
}

TEST(ResultsFolder, WrongShapedManifestsAreNamedNotIndexed) {
  const TempDir dir;
  const Campaign c = tiny_into(dir, "out");
  run_campaign(c, {});
  const fs::path manifest = fs::path(c.output_dir) / "manifest.json";
  const Json good = read_json_file(manifest);
  const std::pair<Json, const char*> cases[] = {
      {Json::array({1}), "is not a JSON object"},
      {Json::object(), "has no integer schema_version"},
      {[&] {
         Json m = good;
         m["schema_version"] = 99;
         return m;
       }(),
       "schema version 99, newer"},
      {[&] {
         Json m = good;
         m["config_hash"] = 7;
         return m;
       }(),
       "has no text field 'config_hash'"},
      {[&] {
         Json m = good;
         m["shard"] = {{"index", 4}, {"count", 3}};
         return m;
       }(),
       "has a shard that is not {index, count}"},
      {[&] {
         Json m = good;
         m["provenance"] = "x";
         return m;
       }(),
       "has no provenance object"},
  };
  for (const auto& [content, expected] : cases) {
    write_text(manifest, content.dump());
    EXPECT_THAT(error_of<ConfigError>([&] { run_campaign(c, {.resume = true}); }),
                HasSubstr(expected));
    EXPECT_THAT(error_of<ConfigError>([&] { merge_results({c.output_dir}, dir.path("m")); }),
                HasSubstr(expected));
  }
}

// Found by fuzz_results_folder: nlohmann reports a number beyond double's
// range as out_of_range, not as a parse error.
TEST(ResultsFolder, ANumberBeyondDoublesRangeIsInvalidJsonNotACrash) {
  const TempDir dir;
  const Campaign c = tiny_into(dir, "out");
  run_campaign(c, {});
  const fs::path run = fs::path(c.output_dir) / "runs" / (c.closed_loop[0].id + ".json");
  write_text(run, "{\"id\": 1e400}");
  EXPECT_THAT(error_of<ConfigError>([&] { merge_results({c.output_dir}, dir.path("m")); }),
              HasSubstr("not valid JSON"));
  EXPECT_THAT(error_of<ConfigError>([&] { read_run_record(run); }), HasSubstr("number overflow"));
  std::ostringstream log;
  EXPECT_EQ(run_campaign(c, {.resume = true, .log = &log}).finished, 1);
  EXPECT_THAT(log.str(), HasSubstr("running again a damaged run"));
  write_text(fs::path(c.output_dir) / "manifest.json", "{\"schema_version\": -1e999}");
  EXPECT_THAT(error_of<ConfigError>([&] { run_campaign(c, {.resume = true}); }),
              HasSubstr("not valid JSON"));
}

TEST(ResultsFolder, ResumeRunsDamagedRunsAgain) {
  const TempDir dir;
  const Campaign c = tiny_into(dir, "out");
  run_campaign(c, {});
  const fs::path runs = fs::path(c.output_dir) / "runs";
  write_text(runs / (c.closed_loop[0].id + ".json"), "{\"id\": 3}");  // wrong shape
  fs::remove(runs / (c.closed_loop[1].id + ".csv"));                  // its trajectory lost
  const fs::path cut = runs / (c.closed_loop[2].id + ".csv");
  fs::resize_file(cut, fs::file_size(cut) / 2);  // its trajectory cut short
  std::ostringstream log;
  const CampaignOutcome resumed = run_campaign(c, {.resume = true, .log = &log});
  EXPECT_EQ(resumed.finished, 3);
  EXPECT_EQ(resumed.skipped, 0);
  EXPECT_THAT(log.str(), HasSubstr("lines, expected 7"));
  EXPECT_THAT(log.str(), HasSubstr("running again a damaged run"));
  EXPECT_TRUE(fs::exists(runs / (c.closed_loop[1].id + ".csv")));
}

TEST(ResultsFolder, ResumeByAnotherBuildIsRefusedUnlessAllowedAndThenMarked) {
  const TempDir dir;
  const Campaign c = tiny_into(dir, "out");
  std::atomic<bool> stop{true};  // interrupted before the first run
  run_campaign(c, {.stop = &stop});
  const fs::path manifest_file = fs::path(c.output_dir) / "manifest.json";
  Json manifest = read_json_file(manifest_file);
  manifest["provenance"]["git_commit"] = "0123456789ab";  // as if another binary had started it
  write_text(manifest_file, manifest.dump());
  EXPECT_THAT(error_of<ConfigError>([&] { run_campaign(c, {.resume = true}); }),
              HasSubstr("was run by another build (commit \"0123456789ab\""));
  const CampaignOutcome resumed = run_campaign(c, {.resume = true, .allow_mixed_builds = true});
  EXPECT_EQ(resumed.finished, 3);
  const Json after = read_json_file(manifest_file);
  EXPECT_EQ(after["provenance"]["git_commit"], "0123456789ab");  // the original is kept
  EXPECT_EQ(after["mixed_builds"], true);
  ASSERT_EQ(after["resumes"].size(), 1u);
  EXPECT_NE(after["resumes"][0]["git_commit"], "0123456789ab");
  // Every run file names the build that made it.
  const Json run =
      read_json_file(fs::path(c.output_dir) / "runs" / (c.closed_loop[0].id + ".json"));
  EXPECT_EQ(run["provenance"]["git_commit"], after["resumes"][0]["git_commit"]);
  EXPECT_TRUE(run["provenance"].contains("versions"));
}

TEST(ResultsFolder, AWriteFailureStopsTheCampaignAndResumeFinishesIt) {
  const TempDir dir;
  const Campaign c = tiny_into(dir, "out");
  std::atomic<bool> stop{false};
  int made = 0;
  RunOptions options;
  options.stop = &stop;
  options.make_solver = [&](const Controller& controller) {
    if (++made == 2) stop = true;
    return controller.make_solver();
  };
  run_campaign(c, options);  // one run finished, then interrupted
  const fs::path runs = fs::path(c.output_dir) / "runs";
  const fs::path saved = dir.path("saved_runs");
  fs::rename(runs, saved);
  write_text(runs, "a file where the runs folder belongs: every write into it fails");
  EXPECT_THAT(error_of<ResultsWriteError>([&] { run_campaign(c, {.resume = true}); }),
              HasSubstr("cannot write " + runs.string()));
  const Json failed = read_json_file(fs::path(c.output_dir) / "manifest.json");
  EXPECT_EQ(failed["status"], "failed");
  EXPECT_THAT(failed["message"].get<std::string>(), HasSubstr("cannot write"));

  fs::remove(runs);
  fs::rename(saved, runs);
  const CampaignOutcome resumed = run_campaign(c, {.resume = true});
  EXPECT_EQ(resumed.skipped, 1);  // the run finished before the fault is kept
  EXPECT_EQ(resumed.finished, 2);
  EXPECT_EQ(read_json_file(fs::path(c.output_dir) / "manifest.json")["status"], "complete");
}

TEST(ResultsFolder, JobsAboveTheNumberOfRunsAreCapped) {
  const TempDir dir;
  const Campaign c = tiny_into(dir, "out");
  EXPECT_EQ(run_campaign(c, {.jobs = 100000}).finished, 3);
}

}  // namespace
}  // namespace hst
