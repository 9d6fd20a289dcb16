// How palletctl shows a job's progress (`watch`, `submit --wait`): one line
// of text per event, and on a terminal a bar redrawn in place.
#pragma once

#include <ostream>
#include <string>

#include "palletplan/v1/jobs.pb.h"

namespace palletplan::palletctl {

// "SUCCEEDED" for JOB_SUCCEEDED (the state's name without "JOB_").
std::string StateName(palletplan::v1::JobState state);
bool IsTerminal(palletplan::v1::JobState state);

// "PLANNING k=6 runs 2/5 boxes 17/40 best 1.234", later
// "VERIFYING ... replayed 40/40 transport -x 0.25 g directions 2/4"; a whole
// order's "PLANNING pallet 2 (1 done, lower bound 3) ..." and "VERIFYING
// pallet 2 of 3 (1 done) ...".
std::string ProgressText(const palletplan::v1::JobProgress& progress);

// Share of the work done, 0..1, for the bar: the planner's k sweep up to
// 0.5, the build's replay (boxes) up to 0.75, the transport test (directions
// ended) up to 0.99; a whole order: its cases on planned pallets up to 0.5,
// its pallets verified up to 0.99; 1 once SUCCEEDED. It does not go back
// within a phase.
double ProgressFraction(const palletplan::v1::JobEvent& event);

// Prints events to `out`: on a terminal (`tty`) a bar redrawn in place with
// "\r" (a newline after the last event), otherwise one plain line per event.
// Not thread-safe.
class ProgressPrinter {
 public:
  ProgressPrinter(std::ostream& out, bool tty) : out_(out), tty_(tty) {}
  void Print(const palletplan::v1::JobEvent& event);

 private:
  std::ostream& out_;
  bool tty_;
  size_t last_width_ = 0;
};

}  // namespace palletplan::palletctl
