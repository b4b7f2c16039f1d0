// A run's identity. definition_hash() names a run's, a problem set's or a
// campaign's definition (its file names and ids). What a closed-loop run
// computes, as one text: two runs whose texts are
// equal give the same numbers (timings aside), whatever experiment or
// variant they were listed under. The runner names such repeats when it
// loads a campaign; the report lists their configuration once. Header-only
// and dependent on nothing of hstbench, so the report shares it.
#pragma once

#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace hst::schema {

// FNV-1a over the compact dump, as 12 hex digits: stable across machines.
inline std::string definition_hash(const nlohmann::ordered_json& definition) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const unsigned char byte :
       definition.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace)) {
    hash ^= byte;
    hash *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return std::string(hex, 12);
}

// `definition` is a run record's definition (scenario, controller, seed as
// written), `resolved` its resolved block. Of the definition, what the
// resolved block already says is left out, so that a sweep value equal to a
// default or a parameter set restated by name reads the same.
inline std::string closed_loop_content(const nlohmann::ordered_json& definition,
                                       const nlohmann::ordered_json& resolved) {
  if (!definition.is_object()) return resolved.dump();
  nlohmann::ordered_json scenario = definition.value("scenario", nlohmann::ordered_json{});
  if (scenario.contains("plant") && scenario["plant"].is_object()) {
    scenario["plant"].erase("parameters");
  }
  nlohmann::ordered_json controller = definition.value("controller", nlohmann::ordered_json{});
  if (controller.is_object()) {
    for (const char* said :
         {"model_parameters", "discretisation", "horizon", "sampling_time_s", "options", "cost"}) {
      controller.erase(said);
    }
  }
  return nlohmann::ordered_json{resolved, scenario, controller,
                                definition.value("seed", nlohmann::ordered_json{})}
      .dump();
}

}  // namespace hst::schema
