#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "server/service_env.h"
#include "spdlog/spdlog.h"

namespace palletplan {

void LogRequest(const char* rpc, const RequestLog& log, int code, const std::string& message,
                double ms, const std::string& peer) {
  std::string line = absl::StrFormat(
      "rpc=%s status=%s ms=%.1f", rpc,
      absl::StatusCodeToString(static_cast<absl::StatusCode>(code)), ms);
  if (!log.order_id.empty()) absl::StrAppend(&line, " order_id=\"", log.order_id, "\"");
  if (log.boxes >= 0) absl::StrAppend(&line, " boxes=", log.boxes);
  if (log.stacked >= 0) absl::StrAppend(&line, " stacked=", log.stacked);
  if (log.density >= 0) absl::StrAppend(&line, absl::StrFormat(" density=%.4f", log.density));
  if (!log.verdict.empty()) absl::StrAppend(&line, " verdict=", log.verdict);
  if (!log.stopped.empty()) absl::StrAppend(&line, " stopped=", log.stopped);
  absl::StrAppend(&line, log.fields);
  if (!peer.empty()) absl::StrAppend(&line, " peer=", peer);
  if (code == 0) {
    spdlog::info("{}", line);
  } else {
    absl::StrAppend(&line, " error=\"", message, "\"");
    spdlog::warn("{}", line);
  }
}

}  // namespace palletplan
