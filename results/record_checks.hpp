// Checks of the shape of the results folder's JSON (docs/results.md): what
// resume, merge and the report need of a manifest and of a run record before
// they index it. A file can be valid JSON and still a list, or carry a
// number where a name belongs; each check returns what is wrong in words,
// or "" when the record has the shape. Header-only and dependent on nothing
// of hstbench but the schema, so the report shares it without linking more.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "results/schema.hpp"

namespace hst::schema {

// object[key], or null when `object` is not an object or has no such key
// (a const json must not be indexed by a missing key).
inline const nlohmann::ordered_json& at(const nlohmann::ordered_json& object, const char* key) {
  static const nlohmann::ordered_json null;
  if (!object.is_object()) return null;
  const auto it = object.find(key);
  return it == object.end() ? null : *it;
}

inline std::string schema_version_problem(const nlohmann::ordered_json& record) {
  const auto& version = at(record, key::kSchemaVersion);
  if (!version.is_number_integer()) return "has no integer schema_version";
  const long long v = version.get<long long>();
  if (v == kVersion) return "";
  return "is of results schema version " + std::to_string(v) +
         (v > kVersion ? ", newer" : ", older") + " than the version " + std::to_string(kVersion) +
         " this hstbench reads" +
         (v > kVersion ? ": use a newer hstbench" : ": rerun the campaign with this hstbench");
}

inline std::string manifest_problem(const nlohmann::ordered_json& manifest) {
  if (!manifest.is_object()) return "is not a JSON object";
  if (std::string p = schema_version_problem(manifest); !p.empty()) return p;
  for (const char* name : {key::kCampaign, key::kConfigHash, key::kStatus}) {
    if (!at(manifest, name).is_string()) return std::string("has no text field '") + name + "'";
  }
  if (!at(manifest, key::kProvenance).is_object()) return "has no provenance object";
  const auto& shard = at(manifest, key::kShard);
  if (!shard.is_null()) {
    const auto& index = at(shard, "index");
    const auto& count = at(shard, "count");
    if (!index.is_number_integer() || !count.is_number_integer() || index.get<long long>() < 1 ||
        index.get<long long>() > count.get<long long>()) {
      return "has a shard that is not {index, count} with 1 <= index <= count";
    }
  }
  return "";
}

// A closed-loop run, problem set or open-loop run record, stored as
// <expected_id>.json.
inline std::string run_record_problem(const nlohmann::ordered_json& record,
                                      const std::string& expected_id) {
  if (!record.is_object()) return "is not a JSON object";
  if (std::string p = schema_version_problem(record); !p.empty()) return p;
  const auto& id = at(record, key::kId);
  if (!id.is_string() || id.get<std::string>() != expected_id) {
    return "does not carry its own id '" + expected_id + "'";
  }
  if (!at(record, key::kDefinition).is_object()) return "has no definition object";
  if (!at(record, key::kStatus).is_string()) return "has no text status";
  if (!at(record, key::kMessage).is_string()) return "has no text message";
  return "";
}

}  // namespace hst::schema
