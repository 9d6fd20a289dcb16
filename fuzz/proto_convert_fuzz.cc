// libFuzzer target: request bytes off the wire, proto -> domain: the first
// byte picks the message (PlanPallet, VerifyPlan, SequencePlan, PlanTruss,
// a job), the rest is its protobuf encoding, read by the request checks
// every door uses (api/request_checks.h) and, for a job, its normalisation.
#include <cstddef>
#include <cstdint>
#include <string>

#include "api/job_proto.h"
#include "api/request_checks.h"
#include "fuzz/fuzz_limits.h"
#include "palletplan/v1/jobs.pb.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace palletplan;
  if (size == 0) return 0;
  const void* bytes = data + 1;
  const int n = static_cast<int>(size - 1);
  const app::Limits limits = fuzz::Limits();
  switch (data[0] % 5) {
    case 0: {
      v1::PlanPalletRequest r;
      if (r.ParseFromArray(bytes, n)) (void)ReadPalletRequest(r, limits, PipelineOptions{});
      break;
    }
    case 1: {
      v1::VerifyPlanRequest r;
      if (r.ParseFromArray(bytes, n)) (void)ReadVerifyRequest(r, limits, physics::ReplayParams{});
      break;
    }
    case 2: {
      v1::SequencePlanRequest r;
      if (r.ParseFromArray(bytes, n)) (void)ReadSequenceRequest(r, limits);
      break;
    }
    case 3: {
      v1::PlanTrussRequest r;
      if (r.ParseFromArray(bytes, n)) (void)ReadTrussRequest(r, limits);
      break;
    }
    case 4: {
      v1::JobRequest r;
      if (r.ParseFromArray(bytes, n)) {
        const std::string normalised = jobs::NormalizedJobRequest(r, PipelineOptions{});
        v1::JobRequest again;
        // Normalising is idempotent: the stored bytes normalise to themselves.
        if (!again.ParseFromString(normalised) ||
            jobs::NormalizedJobRequest(again, PipelineOptions{}) != normalised) {
          __builtin_trap();
        }
      }
      break;
    }
  }
  return 0;
}
