// The verdict of a physics replay, shared by every result that carries one:
// the pallet plan's report (physics::StabilityReport), the truss bins
// (truss::BinVerification), jobs and the API (palletplan.v1.Verdict).
#pragma once

namespace palletplan {

enum class Verdict { kNotRun, kStable, kUnstable };

// "NOT_RUN", "STABLE", "UNSTABLE" (the proto and file spellings).
inline const char* VerdictName(Verdict v) {
  static constexpr const char* kNames[] = {"NOT_RUN", "STABLE", "UNSTABLE"};
  return kNames[static_cast<int>(v)];
}

}  // namespace palletplan
