#include "server/sequence_plan_handler.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "absl/strings/str_cat.h"
#include "planner/sequence/loading_sequence.h"
#include "planner/status.h"
#include "server/call_runner.h"
#include "server/convert.h"
#include "server/request_checks.h"

namespace palletplan {
namespace {

constexpr double kMaxValueMm = 100000;  // 100 m, as the order builder

// An extent > 0, a position >= 0 (on the pallet, not under its deck); both
// finite and at most 100 m.
absl::Status CheckValue(double v, int i, const char* field, bool extent) {
  if (!std::isfinite(v) || v > kMaxValueMm || (extent ? !(v > 0) : v < 0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("plan.placements[", i, "].", field, ": must be ",
                     extent ? "> 0" : ">= 0", " and finite, at most 100 m, got ", v));
  }
  return absl::OkStatus();
}

// The boxes of `plan` in loading-order position (by seq, or list order when
// every seq is 0), with index_of[k] = the placement at position k.
absl::Status ToBoxes(const v1::Plan& plan, std::vector<Box>* boxes, std::vector<int>* index_of) {
  const int n = plan.placements_size();
  bool all_zero = true;
  for (const v1::Placement& p : plan.placements()) all_zero &= p.seq() == 0;
  index_of->assign(n, -1);
  std::vector<Box> by_index(n);
  for (int i = 0; i < n; ++i) {
    const v1::Placement& p = plan.placements(i);
    RETURN_IF_ERROR(CheckValue(p.x_mm(), i, "x_mm", false));
    RETURN_IF_ERROR(CheckValue(p.y_mm(), i, "y_mm", false));
    RETURN_IF_ERROR(CheckValue(p.z_mm(), i, "z_mm", false));
    RETURN_IF_ERROR(CheckValue(p.size_x_mm(), i, "size_x_mm", true));
    RETURN_IF_ERROR(CheckValue(p.size_y_mm(), i, "size_y_mm", true));
    RETURN_IF_ERROR(CheckValue(p.size_z_mm(), i, "size_z_mm", true));
    Box b{std::llround(p.x_mm()), std::llround(p.y_mm()), std::llround(p.z_mm()),
          std::llround(p.size_x_mm()), std::llround(p.size_y_mm()), std::llround(p.size_z_mm())};
    if (b.size_x <= 0 || b.size_y <= 0 || b.size_z <= 0)
      return absl::InvalidArgumentError(
          absl::StrCat("plan.placements[", i, "]: extents must be >= 1 mm after rounding"));
    by_index[i] = b;
    const int k = all_zero ? i : p.seq() - 1;
    if (k < 0 || k >= n || (*index_of)[k] >= 0)
      return absl::InvalidArgumentError(absl::StrCat("plan.placements[", i,
                                                     "].seq: must be a permutation of 1..", n,
                                                     " (or all 0), got ", p.seq()));
    (*index_of)[k] = i;
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (Interpenetrate(by_index[i], by_index[j]))
        return absl::InvalidArgumentError(
            absl::StrCat("plan.placements[", i, "] and plan.placements[", j, "]: boxes overlap"));
  // On the pallet, when the plan says which (its deck from 0 to length, width).
  const v1::Pallet& pallet = plan.pallet();
  for (int i = 0; i < n; ++i) {
    const Box& b = by_index[i];
    if ((pallet.length_mm() > 0 && b.max_x() > std::llround(pallet.length_mm())) ||
        (pallet.width_mm() > 0 && b.max_y() > std::llround(pallet.width_mm()))) {
      return absl::InvalidArgumentError(absl::StrCat(
          "plan.placements[", i, "]: reaches past the pallet (", pallet.length_mm(), " x ",
          pallet.width_mm(), " mm) to x = ", b.max_x(), ", y = ", b.max_y()));
    }
  }
  // Every box on the deck or on a box (within 1 mm: sizes are rounded).
  for (int i = 0; i < n; ++i) {
    const Box& b = by_index[i];
    if (b.z <= 1) continue;
    bool supported = false;
    for (int j = 0; j < n && !supported; ++j)
      supported = j != i && std::llabs(by_index[j].max_z() - b.z) <= 1 &&
                  FootprintOverlap(by_index[j], b) > 0;
    if (!supported) {
      return absl::InvalidArgumentError(absl::StrCat(
          "plan.placements[", i, "]: floats: nothing under it at z = ", b.z, " mm"));
    }
  }
  boxes->clear();
  for (int k = 0; k < n; ++k) boxes->push_back(by_index[(*index_of)[k]]);
  return absl::OkStatus();
}

}  // namespace

absl::Status HandleSequencePlan(const ServiceEnv& env, const CallContext& call,
                                const v1::SequencePlanRequest& request,
                                v1::SequencePlanResponse* response, RequestLog* log) {
  const v1::Plan& in = request.plan();
  log->order_id = in.order_id().substr(0, kMaxIdLength);
  log->boxes = in.placements_size();
  if (in.placements_size() == 0)
    return absl::InvalidArgumentError("plan.placements: must not be empty");
  if (in.placements_size() > env.options.max_boxes)
    return absl::ResourceExhaustedError(absl::StrCat("plan.placements: at most ",
                                                     env.options.max_boxes, " boxes per plan, got ",
                                                     in.placements_size()));
  const std::optional<RobotModel> robot = RobotModelFromProto(request.robot_model());
  if (!robot)
    return absl::InvalidArgumentError(
        absl::StrCat("robot_model: unknown value ", request.robot_model()));
  std::vector<Box> boxes;
  std::vector<int> index_of;
  RETURN_IF_ERROR(ToBoxes(in, &boxes, &index_of));

  RunLimits limits;
  limits.queue_wait = std::chrono::milliseconds(env.options.queue_wait_ms);
  std::optional<sequence::SequenceResult> result;
  RETURN_IF_ERROR(RunStoppable(*env.pool, call, limits,
                               [&](StopToken) { result = sequence::Sequence(boxes, *robot); }));

  // seq of the box at loading position k in the input plan.
  auto input_seq = [&](int k) { return k + 1; };
  v1::Plan* out = response->mutable_plan();
  *out = in;
  out->set_robot_model(ToProto(*robot));
  if (const auto* proof = std::get_if<sequence::NotRobotPackable>(&*result)) {
    response->set_robot_packable(false);
    for (int k : proof->blocked) response->add_blocked_seq(input_seq(k));
    for (const auto& cycle : proof->cycles) {
      v1::BlockingCycle* c = response->add_cycles();
      c->set_approach(ToProto(cycle.approach));
      for (int k : cycle.boxes) c->add_seq(input_seq(k));
    }
    out->set_robot_packable(false);
    out->set_sequence_note(proof->Describe([&](int k) {
      return absl::StrCat("seq ", input_seq(k), " (", in.placements(index_of[k]).sku(), ")");
    }));
    for (v1::Placement& p : *out->mutable_placements()) p.set_approach(v1::APPROACH_UNKNOWN);
    log->verdict = "NOT_ROBOT_PACKABLE";
    return absl::OkStatus();
  }
  const auto& seq = std::get<sequence::LoadingSequence>(*result);
  response->set_robot_packable(true);
  out->set_robot_packable(true);
  out->clear_sequence_note();
  out->clear_placements();
  bool changed = false;
  for (size_t k = 0; k < seq.order.size(); ++k) {
    const int pos = seq.order[k];
    changed |= pos != static_cast<int>(k) || in.placements(index_of[pos]).seq() != pos + 1;
    v1::Placement* p = out->add_placements();
    *p = in.placements(index_of[pos]);
    p->set_seq(static_cast<int>(k) + 1);
    p->set_approach(ToProto(seq.approach[pos]));
  }
  // A new order makes the old replay's verdict stale: NOT_RUN until replayed.
  if (changed) {
    out->clear_verification();
    out->mutable_verification()->set_verdict(v1::NOT_RUN);
    out->mutable_verification()->set_reason(
        "re-sequenced: the replay of the earlier loading order no longer applies");
    out->mutable_verification()->set_first_moved_index(-1);
    out->mutable_verification()->set_first_moved_step(-1);
  }
  log->stacked = static_cast<long long>(seq.order.size());
  log->verdict = "ROBOT_PACKABLE";
  return absl::OkStatus();
}

grpc::Status SequenceService::SequencePlan(grpc::ServerContext* context,
                                           const v1::SequencePlanRequest* request,
                                           v1::SequencePlanResponse* response) {
  const auto start = std::chrono::steady_clock::now();
  GrpcCallContext call(context);
  RequestLog log;
  const absl::Status status = HandleSequencePlan(*env_, call, *request, response, &log);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  LogRequest("SequencePlan", log, static_cast<int>(status.code()), std::string(status.message()),
             ms, call.peer());
  if (!status.ok()) response->Clear();
  return ToGrpcStatus(status);
}

}  // namespace palletplan
