#include "server/handlers.h"

#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "absl/strings/str_cat.h"
#include "api/convert.h"
#include "api/request_checks.h"
#include "app/operations.h"
#include "planner/status.h"

namespace palletplan {

absl::StatusOr<UnaryCall::Work> HandleSequencePlan(const ServiceEnv& env, const CallContext&,
                                                   const v1::SequencePlanRequest& request,
                                                   v1::SequencePlanResponse* response,
                                                   RequestLog* log) {
  const v1::Plan& in = request.plan();
  log->order_id = in.order_id().substr(0, kMaxIdLength);
  log->boxes = in.placements_size();
  ASSIGN_OR_RETURN(SequenceRequest read, ReadSequenceRequest(request, env.limits()));
  auto input = std::make_shared<SequenceRequest>(std::move(read));
  return [input, &in, response, log]() -> absl::Status {
    const std::vector<int>& index_of = input->boxes.index_of;
    std::vector<Box> boxes;
    for (int i : index_of) boxes.push_back(input->boxes.boxes[i]);
    const RobotModel* robot = &input->robot;
    const sequence::SequenceResult result_value = app::SequencePlan(boxes, *robot);
    const sequence::SequenceResult* result = &result_value;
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
  };
}

}  // namespace palletplan
