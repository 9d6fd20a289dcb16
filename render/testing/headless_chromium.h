// Drives Debian's chromium, headless, over the DevTools protocol on a pipe
// (--remote-debugging-pipe: commands on fd 3, answers and events on fd 4,
// each a JSON text ended by NUL). For the 3D page's tests and benchmark;
// nothing in palletctl or palletd links it.
//
// Chromium runs as the machine requires (root included): --headless
// --no-sandbox --disable-gpu --disable-quic --no-first-run
// --disable-background-networking --disable-component-update --disable-sync,
// with a fresh --user-data-dir that the destructor removes. WebGL then runs
// on chromium's software renderer.
//
// Thread safety: none; one thread owns an instance.
#pragma once

#include <sys/types.h>

#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "nlohmann/json.hpp"

namespace palletplan::testing {

class HeadlessChromium {
 public:
  // The chromium binary: $PALLETPLAN_CHROMIUM when set, else
  // /usr/bin/chromium. NOT_FOUND when it is not an executable file.
  static absl::StatusOr<std::string> FindChromium();

  // Starts `chromium` and attaches to its first page, whose viewport is
  // `width` x `height` CSS px at device scale 1. UNAVAILABLE when chromium
  // does not come up within 60 s (its log is in the message).
  static absl::StatusOr<std::unique_ptr<HeadlessChromium>> Start(const std::string& chromium,
                                                                 int width, int height);
  // Closes the browser (Browser.close, then SIGKILL of its process group
  // after 5 s), reaps it and removes the profile directory.
  ~HeadlessChromium();
  HeadlessChromium(const HeadlessChromium&) = delete;
  HeadlessChromium& operator=(const HeadlessChromium&) = delete;

  // Sends a DevTools command to the page (or, with `browser`, to the
  // browser) and returns its result. The protocol's error answer is
  // INVALID_ARGUMENT with its message; no answer within `timeout_s` is
  // DEADLINE_EXCEEDED; a browser that went away is UNAVAILABLE.
  absl::StatusOr<nlohmann::json> Send(const std::string& method, nlohmann::json params = {},
                                      bool browser = false, double timeout_s = 30);

  // Page.navigate to `url`, then waits for the load event.
  absl::Status Navigate(const std::string& url, double timeout_s = 60);
  // Runtime.evaluate of `expression` (returnByValue); a thrown exception is
  // INVALID_ARGUMENT with its text.
  absl::StatusOr<nlohmann::json> Evaluate(const std::string& expression, double timeout_s = 30);
  // Evaluates `expression` every 50 ms until it is true; returns the seconds
  // waited, or DEADLINE_EXCEEDED.
  absl::StatusOr<double> WaitFor(const std::string& expression, double timeout_s);
  // PNG bytes of the page's viewport.
  absl::StatusOr<std::string> Screenshot();
  // A left click (press and release) at CSS px (x, y) of the viewport.
  absl::Status Click(double x, double y);

  // Every event received so far, as {"method", "params"}.
  const std::vector<nlohmann::json>& events() const { return events_; }

 private:
  HeadlessChromium() = default;
  // Reads what chromium wrote until a message with `id` arrives.
  absl::StatusOr<nlohmann::json> ReadAnswer(int id, double timeout_s);
  absl::Status Write(const nlohmann::json& message);
  std::string Log() const;

  pid_t pid_ = -1;
  int to_browser_ = -1, from_browser_ = -1;
  std::string profile_dir_;
  std::string session_;  // the page's DevTools session
  std::string buffer_;   // bytes read but not yet parsed
  int next_id_ = 1;
  std::vector<nlohmann::json> events_;
};

}  // namespace palletplan::testing
