// The palletd binary as a process: port 0 and the "listening" line, health,
// SIGTERM with a call running (grace period, then exit 0).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <memory>
#include <regex>
#include <string>
#include <thread>

#include "grpc/health/v1/health.grpc.pb.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "gtest/gtest.h"
#include "palletplan/v1/jobs.grpc.pb.h"
#include "palletplan/v1/pallet.grpc.pb.h"
#include "tests/server/slow_order.h"

namespace palletplan {
namespace {

using Clock = std::chrono::steady_clock;

// A child palletd with its stdout on a pipe.
class Palletd {
 public:
  explicit Palletd(std::vector<std::string> args) {
    int out[2];
    if (pipe(out) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      close(out[1]);
      std::vector<char*> argv;
      static std::string binary = PALLETD_BINARY;
      argv.push_back(binary.data());
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(binary.c_str(), argv.data());
      _exit(127);
    }
    close(out[1]);
    stdout_ = fdopen(out[0], "r");
  }
  ~Palletd() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (stdout_) fclose(stdout_);
  }

  // The first line palletd prints.
  std::string ReadLine() {
    char buf[512];
    if (!stdout_ || !fgets(buf, sizeof buf, stdout_)) return "";
    return buf;
  }
  void Signal(int sig) { kill(pid_, sig); }
  pid_t pid() const { return pid_; }
  // Exit status, or -1 if it did not exit within `timeout`.
  int Wait(std::chrono::milliseconds timeout) {
    const Clock::time_point give_up = Clock::now() + timeout;
    while (Clock::now() < give_up) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        reaped_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
  FILE* stdout_ = nullptr;
  bool reaped_ = false;
};

using testing::SlowOrder;

// Starts a long PlanPallet on `channel`, lets it run 300 ms, sends SIGTERM
// and waits (10 s at most) for palletd to exit.
struct Stopped {
  int exit_code = -1;    // -1: still running after 10 s
  long long ms = 0;      // from the signal to the exit
  bool call_ok = false;  // the plan call's outcome (the grace cancels it)
};
Stopped SigtermWhileAPlanRuns(Palletd& palletd, const std::shared_ptr<grpc::Channel>& channel) {
  auto stub = v1::PalletService::NewStub(channel);
  grpc::ClientContext context;
  v1::PlanPalletResponse response;
  auto call = std::async(std::launch::async,
                         [&] { return stub->PlanPallet(&context, SlowOrder(), &response); });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const Clock::time_point sent = Clock::now();
  palletd.Signal(SIGTERM);
  Stopped out;
  out.exit_code = palletd.Wait(std::chrono::seconds(10));
  out.ms = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - sent).count();
  out.call_ok = call.get().ok();
  return out;
}

TEST(PalletdProcess, PrintsItsPortServesHealthAndStopsOnSigterm) {
  Palletd palletd(
      {"--listen", "127.0.0.1:0", "--grace-ms", "300", "--log-level", "warn", "--no-jobs"});
  const std::string line = palletd.ReadLine();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(line, m, std::regex(R"(^palletd listening on 127\.0\.0\.1:(\d+)\n$)")))
      << line;
  const int port = std::stoi(m[1]);
  ASSERT_GT(port, 0);

  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(port),
                                     grpc::InsecureChannelCredentials());
  auto health = grpc::health::v1::Health::NewStub(channel);
  {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    grpc::health::v1::HealthCheckRequest request;
    request.set_service("palletplan.v1.PalletService");
    grpc::health::v1::HealthCheckResponse response;
    ASSERT_TRUE(health->Check(&context, request, &response).ok());
    EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING);
  }

  // A long plan is running when SIGTERM comes: it gets the grace period,
  // then is cancelled, and palletd exits 0.
  const Stopped stopped = SigtermWhileAPlanRuns(palletd, channel);
  EXPECT_EQ(stopped.exit_code, 0);
  EXPECT_LT(stopped.ms, 300 + 1000);  // grace + stop contract, generous
  EXPECT_FALSE(stopped.call_ok);
}

// Issue 20: a running call and a running job share one grace period (it
// was the call grace, then the job grace: twice the grace).
TEST(PalletdProcess, ARunningCallAndARunningJobShareOneGrace) {
  char dir[] = "/tmp/palletd_process_test.XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string store = std::string(dir) + "/jobs.db";
  Palletd palletd({"--listen", "127.0.0.1:0", "--grace-ms", "1000", "--log-level", "warn",
                   "--store", store, "--job-workers", "1"});
  std::smatch m;
  const std::string line = palletd.ReadLine();
  ASSERT_TRUE(std::regex_search(line, m, std::regex(R"(:(\d+)\n$)"))) << line;
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::string(m[1]),
                                     grpc::InsecureChannelCredentials());
  auto jobs = v1::JobService::NewStub(channel);
  v1::SubmitJobRequest submit;
  *submit.mutable_job()->mutable_pallet() = SlowOrder();
  v1::SubmitJobResponse submitted;
  {
    grpc::ClientContext c;
    c.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
    ASSERT_TRUE(jobs->SubmitJob(&c, submit, &submitted).ok());
  }
  // The job runs.
  v1::GetJobRequest get;
  get.set_job_id(submitted.job().job_id());
  v1::Job job;
  const Clock::time_point give_up = Clock::now() + std::chrono::seconds(10);
  do {
    grpc::ClientContext c;
    c.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    ASSERT_TRUE(jobs->GetJob(&c, get, &job).ok());
    if (job.state() == v1::JOB_RUNNING) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  } while (Clock::now() < give_up);
  ASSERT_EQ(job.state(), v1::JOB_RUNNING);
  // And a call runs when SIGTERM comes.
  const Stopped stopped = SigtermWhileAPlanRuns(palletd, channel);
  std::printf("[ measure  ] SIGTERM to exit with a call and a job running: %lld ms (grace 1000 ms)\n",
              stopped.ms);
  EXPECT_EQ(stopped.exit_code, 0);
  EXPECT_LT(stopped.ms, 1000 + 700);  // one grace and the stop contract, not two graces
  EXPECT_FALSE(stopped.call_ok);
  std::filesystem::remove_all(dir);
}

// palletd's peak resident memory (VmHWM), MiB; -1 if unknown.
double PeakRssMiB(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return -1;
}

// Issue 20: a request far over the message limit must not make palletd hold
// it: the resource quota (default 64 MiB) bounds what the transport buffers.
// The bound asserted: 200 MiB peak for a 512 MiB message (it was 1,005 MB
// for 1 GB before).
TEST(PalletdProcess, AnOversizeMessageDoesNotRaiseThePeakMemoryPastTheQuota) {
  Palletd palletd({"--listen", "127.0.0.1:0", "--log-level", "warn", "--no-jobs"});
  std::smatch m;
  const std::string line = palletd.ReadLine();
  ASSERT_TRUE(std::regex_search(line, m, std::regex(R"(:(\d+)\n$)"))) << line;
  grpc::ChannelArguments args;
  args.SetMaxSendMessageSize(1 << 30);
  auto stub = v1::PalletService::NewStub(grpc::CreateCustomChannel(
      "127.0.0.1:" + std::string(m[1]), grpc::InsecureChannelCredentials(), args));
  const double before = PeakRssMiB(palletd.pid());
  v1::PlanPalletRequest request = SlowOrder();
  request.GetReflection()->MutableUnknownFields(&request)->AddLengthDelimited(
      999, std::string(512 << 20, 'x'));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  v1::PlanPalletResponse response;
  const grpc::Status status = stub->PlanPallet(&context, request, &response);
  EXPECT_FALSE(status.ok());
  const double peak = PeakRssMiB(palletd.pid());
  std::printf("[ measure  ] palletd peak RSS %.0f MiB before, %.0f MiB after a 512 MiB request "
              "(%s: %s)\n",
              before, peak, status.ok() ? "OK" : "refused", status.error_message().c_str());
  EXPECT_LT(peak, 200);
  // And it still serves.
  grpc::ClientContext again;
  again.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  v1::PlanPalletRequest small = SlowOrder();
  small.mutable_options()->set_time_limit_s(0.2);
  EXPECT_TRUE(stub->PlanPallet(&again, small, &response).ok());
}

TEST(PalletdProcess, BadFlagsExitWithCode2AndAnUnbindableAddressWith1) {
  {
    Palletd palletd({"--workers", "0"});
    EXPECT_EQ(palletd.Wait(std::chrono::seconds(10)), 2);
  }
  {
    Palletd palletd({"--listen", "256.1.1.1:0", "--insecure", "--log-level", "off", "--no-jobs"});
    EXPECT_EQ(palletd.Wait(std::chrono::seconds(10)), 1);
  }
  {
    // Plaintext off loopback without --insecure is a bad command line.
    Palletd palletd({"--listen", "0.0.0.0:0", "--log-level", "off", "--no-jobs"});
    EXPECT_EQ(palletd.Wait(std::chrono::seconds(10)), 2);
  }
  {
    Palletd palletd({"--listen", "127.0.0.1:0", "--tls-key", "/nonexistent", "--no-jobs"});
    EXPECT_EQ(palletd.Wait(std::chrono::seconds(10)), 2);
  }
}

}  // namespace
}  // namespace palletplan
