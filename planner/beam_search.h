// A small generic beam search (the engine); the pallet planner is one scheme
// for it. Deterministic: children are generated, deduplicated and selected in
// a fixed order, so the same scheme and root give the same result.
//
// A Scheme provides:
//   using State = ...; using Child = ...;
//   void Expand(const State&, std::vector<Child>&);   // appends children
//   double Score(const State& parent, const Child&);  // global score of the child
//   double Tiebreak(const Child&);                    // orders children of equal score
//   uint64_t Key(const State& parent, const Child&);  // dedupe key of the child
//   State Make(const State& parent, const Child&);
//   double Score(const State&);                       // of a built state
// Optionally (a scheme whose scores are expensive, e.g. look-ahead):
//   void ScoreAll(const std::vector<State>& beam, const std::vector<int>& parents,
//                 const std::vector<Child*>& children, std::vector<double>& scores);
//       scores every child of an iteration at once (it may do so in
//       parallel); children are then deduplicated (the first generated of a
//       key wins) before they are scored, so each distinct state is scored
//       once. Score(parent, child) is not called.
//   bool Exhausted();
//       checked before each iteration: true ends the search as a stop does
//       (best_frontier set), with stopped = kNone and exhausted = true.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "planner/stop_token.h"

namespace palletplan {

template <typename State>
struct BeamResult {
  std::optional<State> best_finished;  // best state that had no children
  std::optional<State> best_frontier;  // best state of the last beam (set when stopped)
  int iterations = 0;
  StopReason stopped = StopReason::kNone;
  bool exhausted = false;  // Scheme::Exhausted() ended it
};

// Runs the beam of `width` states from `root` until no state has children.
// `on_iteration(iteration, beam)` is called after each selection.
template <typename Scheme, typename OnIteration>
BeamResult<typename Scheme::State> BeamSearch(Scheme& scheme, typename Scheme::State root,
                                              int width, StopToken stop,
                                              OnIteration&& on_iteration) {
  using State = typename Scheme::State;
  using Child = typename Scheme::Child;
  BeamResult<State> result;
  std::vector<State> beam;
  beam.push_back(std::move(root));
  double best_finished_score = 0;

  struct Entry {
    int parent;
    Child child;
    double score;
    double tiebreak;
  };
  // Children are ranked by score, then tiebreak, then generation order.
  auto better = [](const Entry& a, const Entry& b) {
    if (a.score != b.score) return a.score > b.score;
    return a.tiebreak > b.tiebreak;
  };
  std::vector<Entry> entries;
  std::vector<Child> children;
  constexpr bool kBatch = requires(const std::vector<State>& b, const std::vector<int>& p,
                                   const std::vector<Child*>& c, std::vector<double>& s) {
    scheme.ScoreAll(b, p, c, s);
  };
  auto frontier = [&] {
    auto best = std::max_element(beam.begin(), beam.end(), [&](const State& a, const State& b) {
      return scheme.Score(a) < scheme.Score(b);
    });
    result.best_frontier = std::move(*best);
  };
  while (!beam.empty()) {
    if constexpr (requires { scheme.Exhausted(); }) {
      if (scheme.Exhausted()) {
        result.exhausted = true;
        frontier();
        return result;
      }
    }
    entries.clear();
    for (int p = 0; p < static_cast<int>(beam.size()); ++p) {
      if (StopReason r = stop.Poll(); r != StopReason::kNone) {
        result.stopped = r;
        frontier();
        return result;
      }
      children.clear();
      scheme.Expand(beam[p], children);
      if (children.empty()) {
        const double s = scheme.Score(beam[p]);
        if (!result.best_finished || s > best_finished_score) {
          best_finished_score = s;
          result.best_finished = beam[p];
        }
        continue;
      }
      for (Child& c : children) {
        if constexpr (kBatch) {
          entries.push_back({p, std::move(c), 0, 0});
        } else {
          const double s = scheme.Score(beam[p], c);
          const double t = scheme.Tiebreak(c);
          entries.push_back({p, std::move(c), s, t});
        }
      }
    }
    if constexpr (kBatch) {
      // Distinct children only (the first generated of a key), then scored
      // together.
      std::unordered_map<uint64_t, int> seen;
      std::vector<Entry> distinct;
      for (Entry& e : entries)
        if (seen.emplace(scheme.Key(beam[e.parent], e.child), 0).second)
          distinct.push_back(std::move(e));
      entries = std::move(distinct);
      std::vector<int> parents;
      std::vector<Child*> batch;
      for (Entry& e : entries) {
        parents.push_back(e.parent);
        batch.push_back(&e.child);
      }
      std::vector<double> scores(entries.size(), 0);
      scheme.ScoreAll(beam, parents, batch, scores);
      if (StopReason r = stop.Poll(); r != StopReason::kNone) {
        result.stopped = r;
        frontier();
        return result;
      }
      for (size_t e = 0; e < entries.size(); ++e) {
        entries[e].score = scores[e];
        entries[e].tiebreak = scheme.Tiebreak(entries[e].child);
      }
    }
    // Duplicate states (same key) are removed before selection; the first
    // generated of equal-scored duplicates is kept.
    std::unordered_map<uint64_t, int> first;
    std::vector<int> order;
    for (int e = 0; e < static_cast<int>(entries.size()); ++e) {
      const uint64_t key = scheme.Key(beam[entries[e].parent], entries[e].child);
      auto [it, inserted] = first.emplace(key, e);
      if (inserted) {
        order.push_back(e);
      } else if (better(entries[e], entries[it->second])) {
        std::replace(order.begin(), order.end(), it->second, e);
        it->second = e;
      }
    }
    const size_t keep = std::min<size_t>(order.size(), static_cast<size_t>(width));
    std::partial_sort(order.begin(), order.begin() + keep, order.end(), [&](int a, int b) {
      if (better(entries[a], entries[b])) return true;
      if (better(entries[b], entries[a])) return false;
      return a < b;
    });
    std::vector<State> next;
    next.reserve(keep);
    for (size_t n = 0; n < keep; ++n) {
      Entry& e = entries[order[n]];
      next.push_back(scheme.Make(beam[e.parent], e.child));
    }
    beam = std::move(next);
    if (beam.empty()) break;
    ++result.iterations;
    on_iteration(result.iterations, beam);
  }
  return result;
}

}  // namespace palletplan
