// PalletService.PlanOrder end to end, in process: a PalletServer on
// 127.0.0.1 port 0, called through the generated stub. Whole orders come
// back as pallets, each a verified plan the independent checker accepts; a
// case that fits no pallet is reported (or, with reject_unfit, refused);
// malformed orders are INVALID_ARGUMENT naming the field.
#include <chrono>
#include <string>

#include "api/convert.h"
#include "gmock/gmock.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "gtest/gtest.h"
#include "palletplan/v1/pallet.grpc.pb.h"
#include "planner/plan_checker.h"
#include "server/server.h"
#include "spdlog/spdlog.h"
#include "tests/server/whole_order.h"

namespace palletplan {
namespace {

using ::testing::HasSubstr;
using testing::OversizeOrder;
using testing::ThreePalletOrder;

class PlanOrderRpcTest : public ::testing::Test {
 protected:
  void SetUp() override {
    spdlog::set_level(spdlog::level::warn);
    ServerOptions o;
    o.listen = "127.0.0.1:0";
    o.jobs.enabled = false;
    absl::StatusOr<std::unique_ptr<PalletServer>> s = PalletServer::Start(o);
    ASSERT_TRUE(s.ok()) << s.status();
    server_ = std::move(*s);
    stub_ = v1::PalletService::NewStub(
        grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials()));
  }

  template <typename Request, typename Response>
  grpc::Status Call(grpc::Status (v1::PalletService::Stub::*method)(grpc::ClientContext*,
                                                                     const Request&, Response*),
                    const Request& request, Response* response) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
    return (stub_.get()->*method)(&context, request, response);
  }
  grpc::Status Plan(const v1::PlanOrderRequest& request, v1::PlanOrderResponse* response) {
    return Call(&v1::PalletService::Stub::PlanOrder, request, response);
  }

  std::unique_ptr<PalletServer> server_;
  std::unique_ptr<v1::PalletService::Stub> stub_;
};

// The pallets as the client received them, against the order: each a valid
// plan, every case on a pallet or unplaced.
void ExpectAccounted(const v1::PlanOrderRequest& request, const v1::PlanOrderResponse& response) {
  absl::StatusOr<Order> order = BuildOrder(FromProto(PalletRequestOf(request)));
  ASSERT_TRUE(order.ok()) << order.status();
  std::vector<palletplan::Plan> plans;
  for (const v1::Plan& p : response.pallets()) {
    absl::StatusOr<palletplan::Plan> plan = FromProto(p, *order);
    ASSERT_TRUE(plan.ok()) << plan.status();
    plan->unplaced.clear();
    plans.push_back(*std::move(plan));
  }
  std::vector<const palletplan::Plan*> pallets;
  for (const palletplan::Plan& p : plans) pallets.push_back(&p);
  std::vector<Unplaced> unplaced;
  for (const v1::Unplaced& u : response.unplaced())
    unplaced.push_back({u.sku(), u.quantity(), u.reason()});
  EXPECT_THAT(CheckOrderPlan(*order, pallets, unplaced), ::testing::IsEmpty());
}

TEST_F(PlanOrderRpcTest, AThreePalletOrderComesBackAsThreeFullStablePallets) {
  const v1::PlanOrderRequest request = ThreePalletOrder();
  v1::PlanOrderResponse response;
  const grpc::Status status = Plan(request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.order_id(), "three");
  ASSERT_EQ(response.pallets_size(), 3);
  for (const v1::Plan& p : response.pallets()) {
    EXPECT_EQ(p.order_id(), "three");
    EXPECT_EQ(p.verification().verdict(), v1::STABLE) << p.verification().reason();
    EXPECT_EQ(p.verification().transport_size(), 4);  // the default transport test
    EXPECT_EQ(p.verification().boxes_size(), p.placements_size());
    EXPECT_EQ(p.verification().attempts(), 1);
    EXPECT_TRUE(p.robot_packable()) << p.sequence_note();
    EXPECT_DOUBLE_EQ(p.metrics().utilisation(), 1.0);
    EXPECT_EQ(p.metrics().boxes_ordered(), p.placements_size());
    EXPECT_EQ(p.unplaced_size(), 0);
  }
  const v1::OrderMetrics& m = response.metrics();
  EXPECT_EQ(m.pallets(), 3);
  EXPECT_EQ(m.lower_bound(), 3);
  EXPECT_EQ(m.cases_ordered(), 32);
  EXPECT_EQ(m.cases_placed(), 32);
  EXPECT_EQ(m.cases_unplaced(), 0);
  EXPECT_DOUBLE_EQ(m.utilisation(), 1.0);
  EXPECT_EQ(m.stable_pallets(), 3);
  EXPECT_GT(m.planning_s(), 0);
  EXPECT_GT(m.verification_s(), 0);
  EXPECT_GE(m.runtime_s(), m.planning_s());
  EXPECT_EQ(m.stopped(), v1::STOP_NONE);
  EXPECT_EQ(response.verdict(), v1::STABLE);
  EXPECT_EQ(response.reason(), "");
  ExpectAccounted(request, response);
}

TEST_F(PlanOrderRpcTest, AnOversizeCaseIsReportedAndTheOtherCasesArePlanned) {
  v1::PlanOrderRequest request = OversizeOrder();
  request.mutable_options()->mutable_replay()->set_transport_test(false);
  v1::PlanOrderResponse response;
  const grpc::Status status = Plan(request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.metrics().cases_placed(), 32);
  ASSERT_EQ(response.unplaced_size(), 1);
  EXPECT_EQ(response.unplaced(0).sku(), "BIG");
  EXPECT_EQ(response.unplaced(0).quantity(), 1);
  EXPECT_THAT(response.unplaced(0).reason(), HasSubstr("1251 x 1035 x 1061 mm does not fit"));
  EXPECT_EQ(response.verdict(), v1::STABLE) << response.reason();
  ExpectAccounted(request, response);

  // PlanPallet too plans the rest and reports the case (the default) ...
  v1::PlanPalletResponse one;
  ASSERT_TRUE(Call(&v1::PalletService::Stub::PlanPallet, PalletRequestOf(request), &one).ok());
  EXPECT_THAT(one.plan().unplaced(),
              ::testing::Contains(::testing::Property(&v1::Unplaced::sku, "BIG")));
  // ... and both refuse it with reject_unfit, naming the item.
  request.set_reject_unfit(true);
  grpc::Status refused = Plan(request, &response);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(refused.error_message(), HasSubstr("items[2]"));
  refused = Call(&v1::PalletService::Stub::PlanPallet, PalletRequestOf(request), &one);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(refused.error_message(), HasSubstr("items[2]: case 1251 x 1035 x 1061 mm"));
}

TEST_F(PlanOrderRpcTest, MalformedOrdersAreInvalidArgumentNamingTheField) {
  const std::pair<void (*)(v1::PlanOrderRequest&), const char*> cases[] = {
      {[](v1::PlanOrderRequest& r) { r.set_max_pallets(-2); }, "max_pallets: must be >= 0"},
      {[](v1::PlanOrderRequest& r) { r.mutable_items(1)->set_height_mm(0); },
       "items[1].height_mm"},
      {[](v1::PlanOrderRequest& r) { r.clear_pallet(); }, "pallet: required"},
      {[](v1::PlanOrderRequest& r) { r.mutable_options()->set_com_margin_fraction(0.7); },
       "options.com_margin_fraction"},
  };
  for (const auto& [edit, field] : cases) {
    v1::PlanOrderRequest request = ThreePalletOrder();
    edit(request);
    v1::PlanOrderResponse response;
    const grpc::Status status = Plan(request, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << field;
    EXPECT_THAT(status.error_message(), HasSubstr(field));
  }
}

TEST_F(PlanOrderRpcTest, MaxPalletsCapsTheOrderAndVerifyOffIsNotRun) {
  v1::PlanOrderRequest request = ThreePalletOrder();
  request.set_max_pallets(2);
  request.mutable_options()->set_verify(false);
  v1::PlanOrderResponse response;
  ASSERT_TRUE(Plan(request, &response).ok());
  EXPECT_EQ(response.pallets_size(), 2);
  EXPECT_EQ(response.metrics().cases_placed() + response.metrics().cases_unplaced(), 32);
  ASSERT_GT(response.unplaced_size(), 0);
  EXPECT_THAT(response.unplaced(0).reason(), HasSubstr("max_pallets (2) reached"));
  EXPECT_EQ(response.verdict(), v1::NOT_RUN);
  EXPECT_TRUE(response.not_requested());
  for (const v1::Plan& p : response.pallets()) EXPECT_TRUE(p.verification().not_requested());
  ExpectAccounted(request, response);
}

}  // namespace
}  // namespace palletplan
