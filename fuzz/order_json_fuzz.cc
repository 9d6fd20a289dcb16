// libFuzzer target: an order file's text (docs/FORMATS.md pallet order), read
// as palletctl and palletbench read it: the strict JSON reader, then the
// request checks and the domain builder (ReadPalletRequest).
#include <cstddef>
#include <cstdint>
#include <string>

#include "api/plan_files.h"
#include "api/request_checks.h"
#include "fuzz/fuzz_limits.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace palletplan;
  const std::string text(reinterpret_cast<const char*>(data), size);
  v1::PlanPalletRequest request;
  if (!ParseJson(text, "order", &request).ok()) return 0;
  (void)ReadPalletRequest(request, fuzz::Limits(), PipelineOptions{});
  return 0;
}
