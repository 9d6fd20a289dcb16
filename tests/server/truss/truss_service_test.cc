// PlanTruss through palletd: an in-process server on 127.0.0.1:0 and the
// generated client. The saw file is read as the canonical protobuf JSON of
// PlanTrussRequest (so docs/FORMATS.md's truss job and the proto agree), the plan
// must equal the in-process placer's, and every bin replays STABLE.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>

#include "grpcpp/grpcpp.h"
#include "palletplan/v1/truss.grpc.pb.h"
#include "planner/truss/truss_json.h"
#include "planner/truss/truss_placer.h"
#include "api/plan_files.h"
#include "server/server.h"
#include "server/server_options.h"

namespace palletplan {
namespace {

namespace v1 = palletplan::v1;

const std::string kSaw06 = std::string(PALLETPLAN_TEST_DATA) + "/truss/saw-06.json";

class TrussServiceTest : public ::testing::Test {
 protected:
  void Start(int max_boxes = 5000) {
    ServerOptions options;
    options.listen = "127.0.0.1:0";
    options.log_level = "off";
    options.max_boxes = max_boxes;
    absl::StatusOr<std::unique_ptr<PalletServer>> server = PalletServer::Start(options);
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    stub_ = v1::TrussService::NewStub(
        grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials()));
  }
  void SetUp() override { Start(); }
  void TearDown() override {
    if (server_) server_->Shutdown(std::chrono::milliseconds(0));
  }

  grpc::Status Call(const v1::PlanTrussRequest& request, v1::PlanTrussResponse* out) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    return stub_->PlanTruss(&context, request, out);
  }

  v1::PlanTrussRequest Saw06() {
    v1::PlanTrussRequest request;
    absl::Status read = ReadJsonFile(kSaw06, &request);
    EXPECT_TRUE(read.ok()) << read;
    return request;
  }

  std::unique_ptr<PalletServer> server_;
  std::unique_ptr<v1::TrussService::Stub> stub_;
};

TEST_F(TrussServiceTest, SawFilePlansLikeTheLibraryAndEveryBinIsStable) {
  v1::PlanTrussResponse response;
  const grpc::Status status = Call(Saw06(), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  const v1::TrussPlan& plan = response.plan();
  EXPECT_EQ(plan.job_id(), "saw-06");
  EXPECT_EQ(plan.bin_length_mm(), 3353);

  auto raw = truss::ReadTrussJobFile(kSaw06);
  ASSERT_TRUE(raw.ok());
  auto job = truss::BuildTrussJob(*raw);
  ASSERT_TRUE(job.ok());
  const truss::TrussPlan local = truss::PlanTruss(*job);
  ASSERT_EQ(plan.parts_size(), static_cast<int>(local.parts.size()));
  for (int i = 0; i < plan.parts_size(); ++i) {
    const v1::TrussPartPlacement& p = plan.parts(i);
    const truss::PartPlacement& q = local.parts[i];
    EXPECT_EQ(p.part_id(), q.part_id);
    EXPECT_EQ(p.bin(), q.bin);
    EXPECT_EQ(p.seq(), q.seq);
    if (q.status == truss::PartStatus::kInBin) {
      EXPECT_EQ(p.status(), v1::IN_BIN);
      EXPECT_EQ(p.x_mm(), q.box.x);
      EXPECT_EQ(p.y_mm(), q.box.y);
      EXPECT_EQ(p.z_mm(), q.box.z);
      EXPECT_EQ(p.size_x_mm(), q.box.size_x);
    } else {
      EXPECT_FALSE(p.reason().empty()) << p.part_id();
    }
  }
  ASSERT_EQ(plan.bins_size(), 4);
  for (const v1::TrussBin& b : plan.bins()) {
    EXPECT_EQ(b.verification().verdict(), v1::STABLE) << b.truss_id() << ": "
                                                      << b.verification().reason();
    EXPECT_GT(b.left().in_bin_volume_utilisation(), 0);
  }
}

TEST_F(TrussServiceTest, SkipReplayLeavesVerdictsNotRun) {
  v1::PlanTrussRequest request = Saw06();
  request.mutable_options()->set_skip_replay(true);
  v1::PlanTrussResponse response;
  ASSERT_TRUE(Call(request, &response).ok());
  for (const v1::TrussBin& b : response.plan().bins()) {
    EXPECT_EQ(b.verification().verdict(), v1::NOT_RUN);
  }
}

TEST_F(TrussServiceTest, InvalidJobsNameThePartAndTheServerStaysUp) {
  struct Case {
    std::function<void(v1::PlanTrussRequest*)> spoil;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](v1::PlanTrussRequest* r) { r->mutable_parts(7)->set_length_mm(0); },
       "parts[7] (T4-LCT1).length_mm: must be > 0, got 0"},
      {[](v1::PlanTrussRequest* r) { r->mutable_parts(2)->set_side(v1::TRUSS_SIDE_UNSPECIFIED); },
       "parts[2] (T1-RCT1).side: required: LEFT or RIGHT"},
      {[](v1::PlanTrussRequest* r) { r->clear_bins(); }, "bins: required"},
      {[](v1::PlanTrussRequest* r) {
         r->mutable_parts(2)->set_side(static_cast<v1::TrussSide>(7));
       },
       "parts[2] (T1-RCT1).side: unknown value 7 (must be LEFT or RIGHT)"},
      {[](v1::PlanTrussRequest* r) {
         r->mutable_parts(2)->set_role(static_cast<v1::TrussRole>(9));
       },
       "parts[2] (T1-RCT1).role: unknown value 9 (must be TOP_CHORD, BOTTOM_CHORD, WEB_MIDDLE or "
       "WEB_SIDE)"},
      {[](v1::PlanTrussRequest* r) { r->mutable_parts(3)->set_part_id(r->parts(0).part_id()); },
       "parts[3] (T2-LWM2).part_id: duplicate of parts[0]"},
      {[](v1::PlanTrussRequest* r) { r->add_truss_ids("T1"); },
       "unknown truss"},
      {[](v1::PlanTrussRequest* r) { r->mutable_bins()->set_min_inside_fraction(2); },
       "bins.min_inside_fraction: must be in (0, 1], got 2"},
      {[](v1::PlanTrussRequest* r) { r->mutable_options()->set_chord_lane_mm(-1); },
       "options.chord_lane_mm: must be in [0, 100000], got -1"},
  };
  const v1::PlanTrussRequest good = Saw06();
  for (const Case& c : cases) {
    v1::PlanTrussRequest request = good;
    c.spoil(&request);
    v1::PlanTrussResponse response;
    const grpc::Status status = Call(request, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.expected;
    EXPECT_NE(status.error_message().find(c.expected), std::string::npos)
        << status.error_message();
    EXPECT_EQ(response.plan().parts_size(), 0);
  }
  v1::PlanTrussResponse response;
  EXPECT_TRUE(Call(good, &response).ok());
}

TEST_F(TrussServiceTest, OverThePartLimitIsResourceExhausted) {
  server_->Shutdown(std::chrono::milliseconds(0));
  Start(/*max_boxes=*/10);
  v1::PlanTrussResponse response;
  const grpc::Status status = Call(Saw06(), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(status.error_message().find("at most 10 parts"), std::string::npos)
      << status.error_message();
}

}  // namespace
}  // namespace palletplan
