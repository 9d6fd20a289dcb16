#include <array>
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "server/service_env.h"
#include "spdlog/spdlog.h"

namespace palletplan {
namespace {

// The rejection log's budget: at most kRejectionBurst warning lines per
// kRejectionWindow; the lines over it are counted and the next line logged
// says how many were left out.
constexpr int kRejectionBurst = 20;
constexpr std::chrono::seconds kRejectionWindow(10);

struct RejectionLog {
  std::mutex mu;
  std::chrono::steady_clock::time_point window_start{};
  int logged_in_window = 0;
  long long suppressed = 0;
  std::array<std::atomic<long long>, 17> by_code{};
};

RejectionLog& Rejections() {
  static RejectionLog* log = new RejectionLog();
  return *log;
}

}  // namespace

std::string LogSafe(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    switch (c) {
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      case '\\': out += "\\\\"; break;
      case '"': out += "\\\""; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          out += absl::StrFormat("\\x%02x", c);
        } else {
          out += ch;
        }
    }
  }
  return out;
}

long long RejectedCalls(int code) {
  if (code <= 0 || code >= 17) return 0;
  return Rejections().by_code[code].load();
}

void LogRequest(const char* rpc, const RequestLog& log, int code, const std::string& message,
                double ms, const std::string& peer) {
  std::string line = absl::StrFormat(
      "rpc=%s status=%s ms=%.1f", rpc,
      absl::StatusCodeToString(static_cast<absl::StatusCode>(code)), ms);
  if (!log.caller.empty()) absl::StrAppend(&line, " caller=\"", LogSafe(log.caller), "\"");
  if (!log.order_id.empty()) absl::StrAppend(&line, " order_id=\"", LogSafe(log.order_id), "\"");
  if (log.boxes >= 0) absl::StrAppend(&line, " boxes=", log.boxes);
  if (log.stacked >= 0) absl::StrAppend(&line, " stacked=", log.stacked);
  if (log.density >= 0) absl::StrAppend(&line, absl::StrFormat(" density=%.4f", log.density));
  if (!log.verdict.empty()) absl::StrAppend(&line, " verdict=", log.verdict);
  if (!log.stopped.empty()) absl::StrAppend(&line, " stopped=", log.stopped);
  // The job RPCs' " key=value" pairs may quote caller strings: escaped whole
  // (their own quotes stay quotes only when the value has none).
  for (const char ch : log.fields) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) {
      absl::StrAppend(&line, LogSafe(std::string_view(&ch, 1)));
    } else {
      line += ch;
    }
  }
  if (!peer.empty()) absl::StrAppend(&line, " peer=", LogSafe(peer));
  if (code == 0) {
    spdlog::info("{}", line);
    return;
  }
  absl::StrAppend(&line, " error=\"", LogSafe(message), "\"");
  RejectionLog& r = Rejections();
  if (code > 0 && code < 17) ++r.by_code[code];
  long long suppressed = 0;
  {
    std::lock_guard<std::mutex> lock(r.mu);
    const auto now = std::chrono::steady_clock::now();
    if (now - r.window_start >= kRejectionWindow) {
      r.window_start = now;
      r.logged_in_window = 0;
    }
    if (r.logged_in_window >= kRejectionBurst) {
      ++r.suppressed;
      return;
    }
    ++r.logged_in_window;
    suppressed = r.suppressed;
    r.suppressed = 0;
  }
  if (suppressed > 0) {
    absl::StrAppend(&line, " (", suppressed, " earlier rejections not logged: over ",
                    kRejectionBurst, " per ", kRejectionWindow.count(), " s)");
  }
  spdlog::warn("{}", line);
}

}  // namespace palletplan
