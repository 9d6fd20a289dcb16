// Truss job and plan files in the JSON shapes of docs/FORMATS.md (the same keys as
// the canonical protobuf JSON of proto/palletplan/v1/truss.proto), without
// protobuf: for palletbench, the tests and anything in-process.
//
// Thread safety: all functions are reentrant.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "planner/truss/truss_placer.h"

namespace palletplan::truss {

// Parses a truss job. `source` names the input in errors. Malformed JSON, an
// unknown key, a key of the wrong type or an unknown side or role name is
// INVALID_ARGUMENT naming the key; a missing side or role is left as
// std::nullopt for BuildTrussJob, which names the part.
absl::StatusOr<RawTrussJob> ParseTrussJobJson(const std::string& text,
                                              const std::string& source = "job");
// Reads and parses a file; NOT_FOUND when it cannot be opened.
absl::StatusOr<RawTrussJob> ReadTrussJobFile(const std::string& path);

// True when `text` is a JSON object with a truss job key, `parts` or `bins`,
// which a pallet order never has (how palletbench tells a truss job from a
// pallet order; a truss job that lacks one of them then says which).
bool LooksLikeTrussJob(const std::string& text);

// The plan in the docs/FORMATS.md truss plan shape: job_id, bin size, parts[] (one
// per job part: part_id, truss_id, status, bin, seq, box, layer, stability,
// reason), bins[] (slot, truss, complete, left / right metrics, verification),
// buffer_events[], runtime_s.
std::string TrussPlanToJson(const TrussJob& job, const TrussPlan& plan, bool pretty = true);

}  // namespace palletplan::truss
