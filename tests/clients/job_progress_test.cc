// How palletctl shows a job's progress: the text, the bar's share, and the
// two ways of printing (a bar redrawn on a terminal, plain lines otherwise).
#include "clients/palletctl/job_progress.h"

#include <gtest/gtest.h>

#include <sstream>

namespace palletplan::palletctl {
namespace {

v1::JobEvent Event(v1::JobState state, const std::string& phase) {
  v1::JobEvent e;
  e.set_state(state);
  e.mutable_progress()->set_phase(phase);
  return e;
}

// A pallet job's events, in order: planning, the build's replay, the
// transport test's directions.
std::vector<v1::JobEvent> PalletJob() {
  std::vector<v1::JobEvent> out;
  v1::JobEvent e = Event(v1::JOB_RUNNING, "PLANNING");
  v1::JobProgress* p = e.mutable_progress();
  p->set_boxes_total(40);
  p->set_runs_total(2);
  for (int run = 0; run < 2; ++run) {
    p->set_runs_done(run);
    p->set_boxes_placed(20);
    out.push_back(e);
  }
  p->set_runs_done(2);
  p->set_phase("VERIFYING");
  p->set_replay_total(40);
  for (int built : {0, 20, 40}) {
    p->set_replay_done(built);
    out.push_back(e);
  }
  p->set_transport_directions_total(4);
  for (int done = 0; done <= 4; ++done) {
    p->set_transport_direction(done % 2 ? "-y" : "+x");
    p->set_transport_g(0.25);
    p->set_transport_directions_done(done);
    out.push_back(e);
  }
  e.set_state(v1::JOB_SUCCEEDED);
  p->set_phase("DONE");
  out.push_back(e);
  return out;
}

TEST(JobProgressTest, TextNamesTheReplayAndTheTransportTest) {
  v1::JobProgress p;
  p.set_phase("VERIFYING");
  p.set_replay_done(12);
  p.set_replay_total(40);
  p.set_transport_direction("-x");
  p.set_transport_g(0.35);
  p.set_transport_directions_done(1);
  p.set_transport_directions_total(4);
  EXPECT_EQ(ProgressText(p), "VERIFYING replayed 12/40 transport -x 0.35 g directions 1/4");
}

TEST(JobProgressTest, TheBarOnlyMovesForwardAndIsFullAtTheEnd) {
  double last = 0;
  const std::vector<v1::JobEvent> events = PalletJob();
  for (const v1::JobEvent& e : events) {
    const double f = ProgressFraction(e);
    EXPECT_GE(f, last) << ProgressText(e.progress());
    last = f;
  }
  EXPECT_EQ(ProgressFraction(events.back()), 1.0);
  // The build's replay done: three quarters; every direction ended: 0.99.
  v1::JobEvent built = events[4];
  ASSERT_EQ(built.progress().replay_done(), 40);
  EXPECT_DOUBLE_EQ(ProgressFraction(built), 0.75);
  EXPECT_DOUBLE_EQ(ProgressFraction(events[events.size() - 2]), 0.99);
}

TEST(JobProgressTest, PlainLinesWhenNotATerminal) {
  std::ostringstream out;
  ProgressPrinter printer(out, /*tty=*/false);
  v1::JobEvent e = PalletJob()[7];
  printer.Print(e);
  EXPECT_EQ(out.str(),
            "RUNNING VERIFYING runs 2/2 boxes 20/40 replayed 40/40 transport +x "
            "0.25 g directions 2/4\n");
}

TEST(JobProgressTest, ABarRedrawnInPlaceOnATerminal) {
  std::ostringstream out;
  ProgressPrinter printer(out, /*tty=*/true);
  const std::vector<v1::JobEvent> events = PalletJob();
  printer.Print(events[4]);      // the build replayed: 75 %
  printer.Print(events.back());  // SUCCEEDED: 100 %, then a newline
  const std::string s = out.str();
  EXPECT_EQ(s.find('\n'), s.size() - 1) << s;  // one line, redrawn with \r
  EXPECT_EQ(s.rfind("\r[", 0), 0u) << s;
  EXPECT_NE(s.find("[#######################.......]  75% RUNNING VERIFYING"), std::string::npos)
      << s;
  EXPECT_NE(s.find("\r[##############################] 100% SUCCEEDED DONE"), std::string::npos)
      << s;
}

// A whole order's events: the cases planned pallet by pallet, then the
// pallets verified; the text names the pallet, the bar never goes back.
TEST(JobProgressTest, AWholeOrderShowsItsPalletsAndTheBarOnlyGrows) {
  v1::JobEvent e = Event(v1::JOB_RUNNING, "PLANNING");
  v1::JobProgress* p = e.mutable_progress();
  p->set_boxes_total(90);
  p->set_pallets_lower_bound(3);
  p->set_pallet(2);
  p->set_pallets_done(1);
  p->set_boxes_placed(55);
  EXPECT_EQ(ProgressText(*p), "PLANNING pallet 2 (1 done, lower bound 3) boxes 55/90");
  double last = 0;
  std::vector<v1::JobEvent> events;
  for (int placed : {0, 40, 80}) {
    p->set_boxes_placed(placed);
    events.push_back(e);
  }
  p->set_phase("VERIFYING");
  p->set_pallets_total(3);
  for (int done = 0; done <= 3; ++done) {
    p->set_pallets_done(done);
    events.push_back(e);
  }
  EXPECT_EQ(ProgressText(events.back().progress()).rfind("VERIFYING pallet 2 of 3 (3 done)", 0), 0u);
  for (const v1::JobEvent& ev : events) {
    const double f = ProgressFraction(ev);
    EXPECT_GE(f, last);
    EXPECT_LT(f, 1);
    last = f;
  }
  EXPECT_GT(last, 0.9);
}

}  // namespace
}  // namespace palletplan::palletctl
