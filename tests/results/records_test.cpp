#include "results/records.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "results/record_json.hpp"
#include "results/results_store.hpp"
#include "results/schema.hpp"

namespace hst::record {
namespace {

using testing::ElementsAre;
using testing::IsEmpty;

// Gives every field of a record a value of its own (lists two elements),
// so that a field the reader dropped or swapped shows in the round trip.
struct Filler {
  int next = 1;
  void field(const char*, double& v) { v = next++ + 0.25; }
  void field(const char*, int& v) { v = next++; }
  void field(const char*, bool& v) { v = next++ % 2 == 0; }
  void field(const char*, std::string& v) {
    v = "text \"";  // appended, not concatenated: gcc 12 warns falsely (-Wrestrict) on that
    v.append(std::to_string(next++)).append("\", quoted");
  }
  template <detail::HasFields Nested>
  void field(const char*, Nested& r) {
    r.visit_fields(*this);
  }
  template <typename Element>
  void field(const char* key, std::vector<Element>& v) {
    v.resize(2);
    for (Element& e : v) field(key, e);
  }
};

template <typename Record>
Record filled() {
  Record r{};
  Filler filler;
  r.visit_fields(filler);
  return r;
}

template <typename Record>
void expect_round_trip() {
  const Record written = filled<Record>();
  std::vector<std::string> problems;
  const Record read = from_json<Record>(to_json(written), problems);
  EXPECT_THAT(problems, IsEmpty());
  EXPECT_EQ(to_json(read), to_json(written));
}

TEST(Records, EveryRecordRoundTripsThroughJson) {
  expect_round_trip<EmbeddedAnswer>();
  expect_round_trip<EmbeddedConfiguration>();
  expect_round_trip<EmbeddedMemory>();
  expect_round_trip<EmbeddedProblemSet>();
  expect_round_trip<EmbeddedTarget>();
  expect_round_trip<Provenance>();
  expect_round_trip<ClosedLoopSummary>();
  expect_round_trip<OpenLoopRow>();
  expect_round_trip<Robustness>();
  expect_round_trip<TrajectoryRow>();
}

// The trajectory's columns the report reads by their schema names are the
// row's own.
TEST(Records, TheReportsTrajectoryColumnsAreTheRowsFields) {
  namespace col = schema::trajectory;
  const std::vector<std::string> fields = field_names<TrajectoryRow>();
  for (const char* column :
       {col::kTime, col::kReference, col::kOutput, col::kPumpSpeed, col::kLoadTorque, col::kAlphaM,
        col::kAlphaP, col::kPressure, col::kOmegaM, col::kUM, col::kUP, col::kSolveStatus,
        col::kSolveTime, col::kSolveCpuTime, col::kIterations, col::kStabilityCriterion,
        col::kOptimalCost, col::kSuboptimality}) {
    EXPECT_THAT(fields, testing::Contains(column));
  }
}

TEST(Records, TheProvenancesBuildFieldsStandAtItsTopLevel) {
  EXPECT_EQ(field_names<BuildProvenance>(),
            (std::vector<std::string>{"git_commit", "build_type", "compiler", "versions"}));
  const Json j = to_json(filled<Provenance>());
  EXPECT_TRUE(j.contains("git_commit") && j.contains("versions") && j.contains("machine"));
}

TEST(Records, AMissingOrMistypedFieldIsAbsentAndNamed) {
  Json j = to_json(filled<EmbeddedTarget>());
  j["memory"].erase("solver_storage_bytes");
  j["configurations"][1]["solves"] = "4";
  j["calibration"] = 3;
  std::vector<std::string> problems;
  const auto read = from_json<EmbeddedTarget>(j, problems);
  EXPECT_THAT(problems,
              ElementsAre("calibration is not an object", "memory.solver_storage_bytes is missing",
                          "configurations[1].solves is not an integer"));
  EXPECT_TRUE(std::isnan(read.memory.solver_storage_bytes));
  EXPECT_TRUE(std::isnan(read.memory.ram_bytes()));  // never half of it
  EXPECT_EQ(read.configurations[1].solves, 0);
  EXPECT_EQ(read.memory.peak_stack_bytes, filled<EmbeddedTarget>().memory.peak_stack_bytes);

  problems.clear();
  from_json<EmbeddedTarget>(Json::array(), problems);
  EXPECT_THAT(problems, ElementsAre("the record is not an object"));
}

TEST(Records, NotANumberIsWrittenAsNullAndReadBack) {
  EmbeddedMemory memory;
  memory.peak_stack_bytes = std::nan("");
  const Json j = to_json(memory);
  EXPECT_TRUE(j["peak_stack_bytes"].is_null());
  std::vector<std::string> problems;
  EXPECT_TRUE(std::isnan(from_json<EmbeddedMemory>(j, problems).peak_stack_bytes));
  EXPECT_THAT(problems, IsEmpty());
}

// TARGET.csv: the folder's CSV writer (results_store.hpp) on the JSON rows.
TEST(Records, CsvHeaderAndRowComeFromTheSameFieldList) {
  const std::string csv = to_csv({to_json(filled<EmbeddedAnswer>())});
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header.substr(0, 24), "instance,source,solver,p");
  const std::string row = csv.substr(header.size() + 1);
  // Quotes doubled inside the quoted text, so the commas in it are no columns.
  EXPECT_EQ(row.substr(0, 23), "1,\"text \"\"2\"\", quoted\",");
  const auto columns = [](const std::string& line) {
    int n = 1;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      n += c == ',' && !quoted;
    }
    return n;
  };
  EXPECT_EQ(columns(row), columns(header));
  EXPECT_EQ(columns(header), 15);
}

}  // namespace
}  // namespace hst::record
