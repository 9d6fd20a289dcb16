// app::PlanOrder (app/operations.h): a whole order on pallets, each verified.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <optional>
#include <thread>
#include <utility>

#include "absl/base/thread_annotations.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "app/operations.h"
#include "planner/order_planner.h"

namespace palletplan::app {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// `order` with the quantities of the cases on `plan` (the same case types in
// the same order, so case_type indices carry over).
Order CasesOf(const Order& order, const Plan& plan) {
  Order mine = order;
  for (CaseType& c : mine.case_types) c.quantity = 0;
  for (const Placement& p : plan.placements) ++mine.case_types[p.case_type].quantity;
  return mine;
}

// The progress of the verification phase, from the verifying threads.
class VerifyProgress {
 public:
  VerifyProgress(const ProgressSink& sink, Progress base) : sink_(sink), base_(std::move(base)) {}

  // A report about pallet `index` (from 0): `edit` fills its own figures
  // into a copy of the last report of that pallet.
  template <typename Edit>
  void Report(int index, Edit&& edit) {
    if (!sink_) return;
    absl::MutexLock lock(&mu_);
    Progress& p = Last(index);
    edit(p);
    p.pallets_done = done_;
    sink_(p);
  }
  void Done() {
    absl::MutexLock lock(&mu_);
    ++done_;
  }

 private:
  Progress& Last(int index) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    if (static_cast<size_t>(index) >= last_.size()) last_.resize(index + 1, base_);
    last_[index].pallet = index + 1;
    return last_[index];
  }

  const ProgressSink& sink_;
  const Progress base_;
  absl::Mutex mu_;
  std::vector<Progress> last_ ABSL_GUARDED_BY(mu_);  // per pallet
  int done_ ABSL_GUARDED_BY(mu_) = 0;                // pallets verified
};

}  // namespace

int64_t VerifiedOrder::cases_placed() const {
  int64_t n = 0;
  for (const VerifiedPlan& p : pallets) n += static_cast<int64_t>(p.plan.placements.size());
  return n;
}

int64_t VerifiedOrder::cases_unplaced() const {
  int64_t n = 0;
  for (const Unplaced& u : unplaced) n += u.quantity;
  return n;
}

int VerifiedOrder::stable_pallets() const {
  return static_cast<int>(std::count_if(pallets.begin(), pallets.end(), [](const VerifiedPlan& p) {
    return p.report.verdict == Verdict::kStable;
  }));
}

int VerifiedOrder::replanned_pallets() const {
  return static_cast<int>(std::count_if(pallets.begin(), pallets.end(),
                                        [](const VerifiedPlan& p) { return p.attempts.size() > 1; }));
}

double VerifiedOrder::utilisation() const {
  if (pallets.empty()) return 0;
  double volume = 0;
  for (const VerifiedPlan& p : pallets)
    for (const Placement& pl : p.plan.placements) volume += static_cast<double>(pl.box.volume());
  const double space = static_cast<double>(pallet.length_mm) * pallet.width_mm *
                       pallet.max_load_height_mm * static_cast<double>(pallets.size());
  return space > 0 ? volume / space : 0;
}

Verdict VerifiedOrder::verdict() const {
  if (pallets.empty()) return Verdict::kNotRun;
  Verdict v = Verdict::kStable;
  for (const VerifiedPlan& p : pallets) {
    if (p.report.verdict == Verdict::kUnstable) return Verdict::kUnstable;
    if (p.report.verdict == Verdict::kNotRun) v = Verdict::kNotRun;
  }
  return v;
}

std::string VerifiedOrder::verdict_reason() const {
  const Verdict v = verdict();
  if (v == Verdict::kStable) return "";
  if (pallets.empty()) {
    return stopped != StopReason::kNone
               ? absl::StrCat("no pallet: planning stopped (", StopReasonName(stopped), ")")
               : "no pallet: no case of the order can go on one";
  }
  for (size_t i = 0; i < pallets.size(); ++i) {
    const physics::StabilityReport& r = pallets[i].report;
    if (r.verdict != v) continue;
    return absl::StrCat("pallet ", i + 1, ": ", VerdictName(r.verdict),
                        r.reason.empty() ? "" : ": ", r.reason);
  }
  return "";
}

absl::StatusOr<VerifiedOrder> PlanOrder(const Order& order, const PipelineOptions& options,
                                        int max_pallets, StopToken stop,
                                        const ProgressSink& progress) {
  const Clock::time_point start = Clock::now();
  const StopSource limited = TimeLimited(stop, options.time_limit_s);
  const StopToken token = limited.token();

  VerifiedOrder out;
  out.order_id = order.order_id;
  out.pallet = order.pallet;
  out.cases_ordered = order.total_boxes();
  out.not_requested = !options.verify;

  Progress base;
  base.phase = "PLANNING";
  base.boxes_total = static_cast<int>(out.cases_ordered);
  base.pallets_lower_bound = PalletLowerBound(order);
  base.pallet = 1;
  if (progress) progress(base);
  OrderProgressFn on_plan;
  if (progress) {
    on_plan = [&](const OrderProgress& op) {
      Progress p = base;
      p.pallet = op.pallet;
      p.pallets_done = op.pallets_done;
      p.k = op.plan.k;
      p.iteration = op.plan.iteration;
      p.boxes_placed = op.cases_placed + op.plan.boxes_placed;
      p.best_score = op.plan.best_score;
      p.runs_done = op.plan.runs_done;
      p.runs_total = op.plan.runs_total;
      progress(p);
    };
  }
  OrderPlan planned = palletplan::PlanOrder(order, WithRobotConstraint(options, options.beam),
                                            max_pallets, token, on_plan);
  out.planning_s = planned.runtime_s;
  out.lower_bound = planned.lower_bound;
  out.stopped = planned.stopped;
  out.unplaced = std::move(planned.unplaced);

  // Every pallet: its loading order, then its replay and safety net on its
  // own cases, on `threads` threads; each result lands at its pallet's index.
  const Clock::time_point verify_start = Clock::now();
  const int n = static_cast<int>(planned.pallets.size());
  const int threads = std::clamp(options.beam.threads > 0
                                     ? options.beam.threads
                                     : static_cast<int>(std::thread::hardware_concurrency()),
                                 1, std::max(1, n));
  Progress verifying = base;
  verifying.phase = "VERIFYING";
  verifying.pallets_total = n;
  verifying.boxes_placed = static_cast<int>(out.cases_ordered - out.cases_unplaced());
  VerifyProgress report(progress, verifying);
  std::vector<std::optional<absl::StatusOr<VerifiedPlan>>> results(n);
  std::atomic<int> next{0};
  auto work = [&] {
    for (int i; (i = next.fetch_add(1)) < n;) {
      const Order mine = CasesOf(order, planned.pallets[i]);
      PipelineOptions o = options;
      if (threads > 1) o.beam.threads = 1;  // the pallets share the cores
      o.replay.on_box = [&report, i](int done, int total) {
        report.Report(i, [&](Progress& p) {
          p.replay_done = done, p.replay_total = total;
          p.transport_direction.clear(), p.transport_g = 0;
        });
      };
      o.replay.on_transport_level = [&report, i](const std::string& direction, double g) {
        report.Report(i, [&](Progress& p) { p.transport_direction = direction, p.transport_g = g; });
      };
      const ProgressFn on_replan = [&report, i](const PlanProgress& pp) {
        report.Report(i, [&](Progress& p) { p.k = pp.k, p.iteration = pp.iteration; });
      };
      report.Report(i, [](Progress&) {});
      ApplyLoadingSequence(planned.pallets[i], options.robot);
      results[i] = VerifyAndReplan(mine, std::move(planned.pallets[i]), o, token, on_replan);
      report.Done();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  out.verification_s = Since(verify_start);

  for (int i = 0; i < n; ++i) {
    if (!results[i]->ok()) return results[i]->status();
    VerifiedPlan& v = **results[i];
    // What a stricter re-plan left off this pallet is the order's.
    for (Unplaced& u : v.plan.unplaced) {
      u.reason = absl::StrCat("left off pallet ", i + 1,
                              " by the replay safety net's re-plan with stricter statics: ",
                              u.reason);
      out.unplaced.push_back(std::move(u));
    }
    v.plan.unplaced.clear();
    out.pallets.push_back(std::move(v));
  }
  out.runtime_s = Since(start);
  if (progress) {
    Progress done = verifying;
    done.pallet = n;
    done.pallets_done = n;
    done.boxes_placed = static_cast<int>(out.cases_placed());
    progress(done);
  }
  return out;
}

}  // namespace palletplan::app
