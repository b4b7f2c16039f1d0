// Where and with what results were made. The build part (commit, build type,
// compiler, library versions) identifies the binary: a campaign resumed by
// another build would mix the results of two programs, so the runner
// compares it. The rest (host, CPU, cores, load, date) describes the run.
#pragma once

#include <nlohmann/json.hpp>

namespace hst {

// git_commit, build_type, compiler, versions.
nlohmann::ordered_json build_provenance();

// build_provenance() and machine {host, cpu_model, cores, load_average_1min}, date.
nlohmann::ordered_json provenance();

// The current UTC time, ISO 8601.
std::string utc_now();

// Whether two provenance records name the same build (their build parts agree).
bool same_build(const nlohmann::ordered_json& a, const nlohmann::ordered_json& b);

}  // namespace hst
