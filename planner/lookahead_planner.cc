#include "planner/lookahead_planner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <thread>

#include "absl/strings/str_cat.h"
#include "planner/beam_search.h"
#include "planner/lookahead_state.h"
#include "planner/metrics.h"

namespace palletplan::lookahead {
namespace {

// The best finished stack seen so far, over every run.
struct Best {
  std::optional<State> state;
  double value = 0;
  int width = 0;
  bool finished = false;  // false: a partial stack (the first completion was stopped)
  // Keeps `s` when it is better (ties: the one seen first).
  void Offer(const Context& ctx, const State& s, int w) {
    const double v = s.Value(ctx);
    if (state && v <= value) return;
    state = s;
    value = v;
    width = w;
    finished = true;
  }
};

// Runs fn(i) for i in [0, n) on `threads` threads.
template <typename Fn>
void ParallelFor(int n, int threads, Fn&& fn) {
  threads = std::clamp(threads, 1, std::max(1, n));
  if (threads == 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<int> next{0};
  auto work = [&] {
    for (int i; (i = next.fetch_add(1)) < n;) fn(i);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
}

// The scheme for the generic beam search: children from State::Children,
// each scored by its greedy completion.
class LookaheadScheme {
 public:
  using State = lookahead::State;
  using Child = lookahead::State;
  LookaheadScheme(const Context& ctx, int width, int threads, int64_t budget, int64_t& effort,
                  Best& best, const StopToken& stop)
      : ctx_(ctx), width_(width), threads_(threads), budget_(budget), effort_(effort),
        best_(best), stop_(stop) {}

  void Expand(const State& s, std::vector<Child>& out) {
    State copy = s;
    for (State& c : copy.Children(ctx_, width_, effort_)) out.push_back(std::move(c));
  }
  void ScoreAll(const std::vector<State>&, const std::vector<int>&,
                const std::vector<Child*>& children, std::vector<double>& scores) {
    const int n = static_cast<int>(children.size());
    std::vector<std::optional<State>> done(n);
    std::vector<int64_t> effort(n, 0);
    ParallelFor(n, threads_, [&](int i) {
      State c = *children[i];
      if (c.Complete(ctx_, effort[i], stop_)) {
        scores[i] = c.Value(ctx_);
        done[i] = std::move(c);
      }
    });
    for (int i = 0; i < n; ++i) {
      effort_ += effort[i];
      if (done[i]) best_.Offer(ctx_, *done[i], width_);
    }
  }
  uint64_t Key(const State&, const Child& c) { return c.hash(); }
  double Tiebreak(const Child& c) { return static_cast<double>(c.volume()); }
  State Make(const State&, Child& c) { return std::move(c); }
  double Score(const State& s) { return s.Value(ctx_); }
  bool Exhausted() { return effort_ >= budget_; }

 private:
  const Context& ctx_;
  int width_, threads_;
  int64_t budget_;
  int64_t& effort_;
  Best& best_;
  const StopToken& stop_;
};

Plan ToPlan(const Order& order, const Problem& problem, const State& s) {
  Plan plan;
  plan.order_id = order.order_id;
  plan.pallet = order.pallet;
  std::vector<int32_t> order_of(s.cases().size());
  for (size_t k = 0; k < order_of.size(); ++k) order_of[k] = static_cast<int32_t>(k);
  if (const robot::LoadingOrder* lo = s.loading_order()) order_of = lo->order();
  std::vector<Box> boxes;
  int seq = 0;
  for (int32_t k : order_of) {
    const PlacedCase& c = s.cases()[k];
    const Orientation& o = problem.orientations[c.orientation];
    Placement pl;
    pl.seq = ++seq;
    pl.case_type = o.type;
    pl.sku = order.case_types[o.type].sku;
    pl.box = c.box;
    pl.up = o.up;
    pl.turned = o.turned;
    pl.weight_g = c.weight_g;
    plan.placements.push_back(std::move(pl));
    boxes.push_back(c.box);
  }
  plan.metrics = ComputeMetrics(boxes, order.total_boxes());
  return plan;
}

void AddUnplaced(const Order& order, const Problem& problem, const State& s, StopReason stopped,
                 Plan& plan) {
  for (size_t t = 0; t < order.case_types.size(); ++t) {
    const int64_t left = s.remaining()[t];
    if (left == 0) continue;
    const CaseType& c = order.case_types[t];
    const bool fits = std::any_of(problem.orientations.begin(), problem.orientations.end(),
                                  [&](const Orientation& o) { return o.type == static_cast<int>(t); });
    std::string reason;
    if (stopped != StopReason::kNone) {
      reason = absl::StrCat("planning stopped (", StopReasonName(stopped),
                            ") before a place was found");
    } else if (!fits) {
      reason = "larger than the pallet's load space in every allowed orientation";
    } else if (order.pallet.max_load_weight_g > 0 &&
               s.total_weight_g() + c.weight_g > order.pallet.max_load_weight_g) {
      reason = "pallet.max_load_weight_kg would be exceeded";
    } else {
      reason =
          "no room left on the pallet where it meets the placement rules (space, max load "
          "height, support, load on top, loading order)";
    }
    plan.unplaced.push_back({c.sku, left, std::move(reason)});
  }
}

}  // namespace

Plan PlanLookahead(const Order& order, const BeamSearchParams& params, StopToken stop,
                   const ProgressFn& progress) {
  const auto start = std::chrono::steady_clock::now();
  const Problem problem(order, params);
  const Context ctx(problem);
  const int threads = params.threads > 0 ? params.threads
                                         : static_cast<int>(std::thread::hardware_concurrency());
  const int64_t budget = params.search_effort_k * 1000;
  int64_t effort = 0;
  Best best;
  StopReason stopped = StopReason::kNone;

  // Width 1 is the greedy completion of the empty pallet.
  State root(ctx);
  {
    State greedy = root;
    if (greedy.Complete(ctx, effort, stop)) {
      best.Offer(ctx, greedy, 1);
    } else {
      stopped = stop.Poll();
      best.state = std::move(greedy);  // the partial stack: nothing finished
    }
  }
  std::vector<int> widths;
  for (int w = 2; w <= params.max_beam_width; w *= 2) widths.push_back(w);
  int runs_done = 1;
  const int runs_total = 1 + static_cast<int>(widths.size());
  auto report = [&](int w, int iteration) {
    if (!progress || !best.state) return;
    progress({w, iteration, static_cast<int>(best.state->cases().size()), best.value, runs_done,
              runs_total});
  };
  report(1, 0);
  int64_t last_run = effort;
  for (int w : widths) {
    if (stopped != StopReason::kNone || effort >= budget) break;
    // A run of twice the width costs about four times the last: do not start
    // one that the budget cannot hold.
    if (effort + 2 * last_run > budget) break;
    const int64_t before = effort;
    LookaheadScheme scheme(ctx, w, threads, budget, effort, best, stop);
    BeamResult<State> r = BeamSearch(scheme, root, w, stop,
                                     [&](int iteration, const std::vector<State>&) {
                                       report(w, iteration);
                                     });
    if (r.best_finished) best.Offer(ctx, *r.best_finished, w);
    stopped = r.stopped;
    last_run = effort - before;
    ++runs_done;
  }
  report(best.width, 0);

  Plan plan = ToPlan(order, problem, *best.state);
  plan.best_k = best.width;
  AddUnplaced(order, problem, *best.state, best.finished ? StopReason::kNone : stopped, plan);
  plan.stopped = stopped;
  plan.metrics.runtime_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return plan;
}

}  // namespace palletplan::lookahead
