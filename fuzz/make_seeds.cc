// make_seeds TESTDATA OUT: the seed corpora of the fuzz targets, from the
// test data. The JSON targets get the files of their kind as they are; the
// binary targets get the same inputs as protobuf bytes (proto_convert: one
// byte naming the message, then the message).
//   OUT/order_json     orders/*.json, server/*order*.json and palDay1R1.json,
//                      plans/*.order.json, clients/*order*.json
//   OUT/plan_json      plans/*.plan.json, server/formats_plan.json, clients/*plan*.json
//   OUT/truss_json     truss/*.json
//   OUT/proto_convert  each order as PlanPalletRequest (0) and JobRequest (4),
//                      each order + plan pair as VerifyPlanRequest (1), each plan
//                      as SequencePlanRequest (2), each truss job as PlanTrussRequest (3)
//   OUT/plan_checks    each order + plan pair as VerifyPlanRequest
// Exit 0, or 1 when a file does not parse (the test data is the project's own).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "api/plan_files.h"
#include "palletplan/v1/jobs.pb.h"
#include "palletplan/v1/sequence.pb.h"
#include "palletplan/v1/truss.pb.h"

namespace fs = std::filesystem;
using namespace palletplan;

namespace {

std::vector<fs::path> Matching(const fs::path& dir, const std::string& part) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".json" && name.find(part) != std::string::npos) {
      out.push_back(e.path());
    }
  }
  return out;
}

void Put(const fs::path& dir, const std::string& name, const std::string& bytes) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
}

template <typename M>
bool Read(const fs::path& path, M* message) {
  v1::Plan* plan = nullptr;
  if constexpr (std::is_same_v<M, v1::Plan>) plan = message;
  if (plan != nullptr) {
    if (ReadForeignPlanFile(path.string(), plan).ok()) return true;
  } else if (ReadJsonFile(path.string(), message).ok()) {
    return true;
  }
  std::cerr << "make_seeds: " << path << " does not parse\n";
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: make_seeds TESTDATA OUT\n";
    return 2;
  }
  const fs::path data = argv[1], out = argv[2];
  bool ok = true;
  std::vector<fs::path> orders = Matching(data / "orders", "");
  for (auto& p : Matching(data / "server", "order")) orders.push_back(p);
  orders.push_back(data / "server" / "palDay1R1.json");
  for (auto& p : Matching(data / "plans", ".order.")) orders.push_back(p);
  for (auto& p : Matching(data / "clients", "order")) orders.push_back(p);
  std::vector<fs::path> plans = Matching(data / "plans", ".plan.");
  plans.push_back(data / "server" / "formats_plan.json");
  for (auto& p : Matching(data / "clients", "plan")) plans.push_back(p);
  const std::vector<fs::path> trusses = Matching(data / "truss", "");

  int n = 0;
  for (const fs::path& p : orders) {
    const std::string name = p.parent_path().filename().string() + "-" + p.filename().string();
    std::ifstream in(p, std::ios::binary);
    Put(out / "order_json", name, std::string(std::istreambuf_iterator<char>(in), {}));
    v1::PlanPalletRequest r;
    if (!Read(p, &r)) { ok = false; continue; }
    Put(out / "proto_convert", "order-" + std::to_string(n), std::string(1, '\0') + r.SerializeAsString());
    v1::JobRequest job;
    *job.mutable_pallet() = r;
    Put(out / "proto_convert", "job-" + std::to_string(n++), std::string(1, '\4') + job.SerializeAsString());
  }
  n = 0;
  for (const fs::path& p : plans) {
    const std::string name = p.parent_path().filename().string() + "-" + p.filename().string();
    std::ifstream in(p, std::ios::binary);
    Put(out / "plan_json", name, std::string(std::istreambuf_iterator<char>(in), {}));
    v1::Plan plan;
    if (!Read(p, &plan)) { ok = false; continue; }
    v1::SequencePlanRequest seq;
    *seq.mutable_plan() = plan;
    Put(out / "proto_convert", "sequence-" + std::to_string(n), std::string(1, '\2') + seq.SerializeAsString());
    // Its order: X.plan.json beside X.order.json, or the tipping order.
    std::string stem = p.filename().string();
    stem = stem.substr(0, stem.find('.'));
    fs::path order = p.parent_path() / (stem + ".order.json");
    if (!fs::exists(order)) order = p.parent_path() / (stem.substr(0, stem.find('_')) + "_order.json");
    if (!fs::exists(order)) { ++n; continue; }
    v1::VerifyPlanRequest verify;
    if (!Read(order, verify.mutable_order())) { ok = false; continue; }
    *verify.mutable_plan() = plan;
    verify.mutable_replay()->set_transport_test(false);
    Put(out / "plan_checks", "verify-" + std::to_string(n), verify.SerializeAsString());
    Put(out / "proto_convert", "verify-" + std::to_string(n++), std::string(1, '\1') + verify.SerializeAsString());
  }
  n = 0;
  for (const fs::path& p : trusses) {
    std::ifstream in(p, std::ios::binary);
    Put(out / "truss_json", p.filename().string(), std::string(std::istreambuf_iterator<char>(in), {}));
    v1::PlanTrussRequest r;
    if (!Read(p, &r)) { ok = false; continue; }
    Put(out / "proto_convert", "truss-" + std::to_string(n++), std::string(1, '\3') + r.SerializeAsString());
  }
  return ok ? 0 : 1;
}
