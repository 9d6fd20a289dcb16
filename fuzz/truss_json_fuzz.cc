// libFuzzer target: a truss job's text, through both readers: the
// benchmarks' truss file reader (ParseTrussJobJson, BuildTrussJob) and the
// PlanTrussRequest JSON that palletctl, PlanTruss and truss jobs read
// (ParseJson, ReadTrussRequest).
#include <cstddef>
#include <cstdint>
#include <string>

#include "api/plan_files.h"
#include "api/request_checks.h"
#include "fuzz/fuzz_limits.h"
#include "planner/truss/truss_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace palletplan;
  const std::string text(reinterpret_cast<const char*>(data), size);
  absl::StatusOr<truss::RawTrussJob> raw = truss::ParseTrussJobJson(text, "job");
  if (raw.ok()) {
    truss::TrussLimits limits;
    limits.max_parts = fuzz::Limits().max_truss_parts;
    (void)truss::BuildTrussJob(*raw, truss::TrussParams{}, limits);
  }
  v1::PlanTrussRequest request;
  if (ParseJson(text, "job", &request).ok()) (void)ReadTrussRequest(request, fuzz::Limits());
  return 0;
}
