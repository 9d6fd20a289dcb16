// libFuzzer target: a plan file's text from any planner (palletctl verify /
// sequence read it): the foreign-plan reader (unknown keys surveyed), then
// the plan reader and its geometry checks.
#include <cstddef>
#include <cstdint>
#include <string>

#include "api/plan_files.h"
#include "api/plan_reader.h"
#include "fuzz/fuzz_limits.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace palletplan;
  const std::string text(reinterpret_cast<const char*>(data), size);
  v1::Plan plan;
  if (!ParseForeignPlan(text, "plan", &plan).ok()) return 0;
  if (plan.placements_size() > 200) return 0;  // the server's limit comes first
  absl::StatusOr<PlanBoxes> boxes = ReadPlanBoxes(plan, "plan.");
  if (boxes.ok()) (void)CheckPlanGeometry(plan, *boxes, "plan.");
  return 0;
}
