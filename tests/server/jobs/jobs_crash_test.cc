// The crash test: palletd (a subprocess on 127.0.0.1, port 0, a temporary
// store) accepts 100 small pallet jobs, is killed with SIGKILL while they
// run, and is started again on the same store. Every job must reach
// SUCCEEDED exactly once: jobs that had succeeded before the kill are not run
// again, every job is logged as SUCCEEDED once over both runs, and the
// results of re-run jobs equal the others (the planner is deterministic).
// Then SQLite's integrity check passes on the store.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "absl/strings/str_cat.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "palletplan/v1/jobs.grpc.pb.h"
#include "tests/server/jobs/small_order.h"
#include "tests/jobs/test_util.h"

namespace palletplan {
namespace {

namespace v1 = palletplan::v1;
using jobs::testing::TempDir;
using Clock = std::chrono::steady_clock;

constexpr int kJobs = 100;

// A palletd subprocess; killed (SIGKILL) on destruction if still alive.
class Palletd {
 public:
  // Starts palletd on `store`, stderr to `log`; waits for its "listening"
  // line. address() is empty when it did not start.
  Palletd(const std::string& store, const std::string& log) {
    int out[2];
    if (pipe(out) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      const int err = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(err, STDERR_FILENO);
      close(out[0]);
      execl(PALLETD_PATH, PALLETD_PATH, "--listen", "127.0.0.1:0", "--store", store.c_str(),
            "--job-workers", "2", "--workers", "1", "--plan-threads", "1", "--grace-ms", "2000",
            static_cast<char*>(nullptr));
      _exit(127);
    }
    close(out[1]);
    std::string line;
    const auto deadline = Clock::now() + std::chrono::seconds(30);
    while (Clock::now() < deadline) {
      pollfd p{out[0], POLLIN, 0};
      if (poll(&p, 1, 100) <= 0) continue;
      char c;
      if (read(out[0], &c, 1) != 1) break;
      if (c == '\n') {
        const std::string prefix = "palletd listening on ";
        if (line.rfind(prefix, 0) == 0) address_ = line.substr(prefix.size());
        break;
      }
      line.push_back(c);
    }
    close(out[0]);
  }
  ~Palletd() {
    if (pid_ > 0) Kill(SIGKILL);
  }
  const std::string& address() const { return address_; }
  // Sends `sig` and reaps the process; returns its wait status.
  int Kill(int sig) {
    kill(pid_, sig);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }

 private:
  pid_t pid_ = -1;
  std::string address_;
};

v1::SubmitJobRequest SmallJob(int i) {
  v1::SubmitJobRequest s;
  *s.mutable_job()->mutable_pallet() = jobs::testing::SmallOrder(absl::StrCat("crash-", i));
  s.set_idempotency_key(absl::StrCat("crash-key-", i));
  return s;
}

std::unique_ptr<grpc::ClientContext> Ctx(int seconds = 30) {
  auto c = std::make_unique<grpc::ClientContext>();
  c->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
  return c;
}

// The plan's placements, serialized: equal for equal plans of the same order
// whatever the order id and the timings.
std::string PlacementsKey(const v1::Plan& plan) {
  std::string key;
  for (const auto& p : plan.placements()) key += p.SerializeAsString();
  return key;
}

// Lines "jobs: <id> SUCCEEDED attempt" per job id in a palletd log.
std::map<std::string, int> SucceededLines(const std::string& log) {
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  std::map<std::string, int> out;
  static const std::regex re("jobs: (j[0-9a-f]{16}) SUCCEEDED attempt");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), re); it != std::sregex_iterator(); ++it) {
    out[(*it)[1]]++;
  }
  return out;
}

TEST(JobsCrashTest, HundredJobsSurviveKillMinus9AndSucceedExactlyOnce) {
  TempDir dir;
  const std::string store = dir.File("jobs.db");
  std::vector<std::string> ids;
  std::map<std::string, int64_t> done_before;  // id -> finished_unix_ms seen before the kill
  {
    Palletd first(store, dir.File("palletd-1.log"));
    ASSERT_FALSE(first.address().empty()) << "palletd did not start";
    auto stub = v1::JobService::NewStub(
        grpc::CreateChannel(first.address(), grpc::InsecureChannelCredentials()));
    for (int i = 0; i < kJobs; ++i) {
      v1::SubmitJobResponse out;
      auto c = Ctx();
      const grpc::Status s = stub->SubmitJob(c.get(), SmallJob(i), &out);
      ASSERT_TRUE(s.ok()) << s.error_message();
      ids.push_back(out.job().job_id());
    }
    // Kill once some jobs are done and some run.
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    bool ready = false;
    while (!ready && Clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      v1::ListJobsRequest r;
      r.set_page_size(1000);
      v1::ListJobsResponse page;
      auto c = Ctx();
      ASSERT_TRUE(stub->ListJobs(c.get(), r, &page).ok());
      int succeeded = 0, running = 0;
      done_before.clear();
      for (const auto& j : page.jobs()) {
        if (j.state() == v1::JOB_SUCCEEDED) {
          ++succeeded;
          done_before[j.job_id()] = j.finished_unix_ms();
        }
        running += j.state() == v1::JOB_RUNNING;
      }
      ready = succeeded >= 10 && running >= 1;
    }
    ASSERT_TRUE(ready) << "jobs did not start running";
    const int status = first.Kill(SIGKILL);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  }
  ASSERT_LT(done_before.size(), static_cast<size_t>(kJobs)) << "all done before the kill";

  Palletd second(store, dir.File("palletd-2.log"));
  ASSERT_FALSE(second.address().empty()) << "palletd did not restart on the store";
  auto stub = v1::JobService::NewStub(
      grpc::CreateChannel(second.address(), grpc::InsecureChannelCredentials()));
  // Resubmitting is idempotent across the crash: same ids.
  for (int i = 0; i < kJobs; i += 17) {
    v1::SubmitJobResponse out;
    auto c = Ctx();
    ASSERT_TRUE(stub->SubmitJob(c.get(), SmallJob(i), &out).ok());
    EXPECT_EQ(out.job().job_id(), ids[i]);
    EXPECT_FALSE(out.created());
  }
  std::string reference;
  int rerun = 0;
  for (const std::string& id : ids) {
    auto c = Ctx(120);
    v1::WatchJobRequest w;
    w.set_job_id(id);
    auto reader = stub->WatchJob(c.get(), w);
    v1::JobEvent e, last;
    while (reader->Read(&e)) last = e;
    ASSERT_TRUE(reader->Finish().ok());
    ASSERT_EQ(last.state(), v1::JOB_SUCCEEDED) << id << ": " << last.error().message();

    v1::GetJobRequest g;
    g.set_job_id(id);
    g.set_include_result(true);
    v1::Job job;
    auto c2 = Ctx();
    ASSERT_TRUE(stub->GetJob(c2.get(), g, &job).ok());
    EXPECT_EQ(job.state(), v1::JOB_SUCCEEDED);
    EXPECT_LE(job.attempts(), 2) << id;
    rerun += job.attempts() == 2;
    if (auto it = done_before.find(id); it != done_before.end()) {
      // Succeeded before the kill: not run again.
      EXPECT_EQ(job.finished_unix_ms(), it->second) << id;
      EXPECT_EQ(job.attempts(), 1) << id;
    }
    const std::string key = PlacementsKey(job.result().pallet().plan());
    EXPECT_FALSE(key.empty());
    if (reference.empty()) reference = key;
    EXPECT_EQ(key, reference) << id << ": a different plan for the same order";
  }
  EXPECT_GE(rerun, 1) << "no job was running at the kill";
  {
    v1::ListJobsRequest r;
    r.set_page_size(1000);
    v1::ListJobsResponse page;
    auto c = Ctx();
    ASSERT_TRUE(stub->ListJobs(c.get(), r, &page).ok());
    EXPECT_EQ(page.jobs_size(), kJobs);
  }
  const int status = second.Kill(SIGTERM);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;

  // Each job logged SUCCEEDED at most once over both runs (a log line can be
  // lost only if the kill fell between the commit and the log write).
  std::map<std::string, int> lines = SucceededLines(dir.File("palletd-1.log"));
  for (const auto& [id, n] : SucceededLines(dir.File("palletd-2.log"))) lines[id] += n;
  int logged = 0;
  for (const auto& [id, n] : lines) {
    EXPECT_EQ(n, 1) << id << " succeeded " << n << " times";
    logged += n;
  }
  EXPECT_GE(logged, kJobs - 2);

  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(store.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  auto one = [&](const char* sql) {
    sqlite3_stmt* st = nullptr;
    std::string out = "<error>";
    if (sqlite3_prepare_v2(db, sql, -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW) {
      out = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    }
    sqlite3_finalize(st);
    return out;
  };
  EXPECT_EQ(one("PRAGMA integrity_check"), "ok");
  EXPECT_EQ(one("SELECT count(*) FROM jobs WHERE state = 'SUCCEEDED' AND result IS NOT NULL"),
            absl::StrCat(kJobs));
  EXPECT_EQ(one("SELECT count(*) FROM jobs"), absl::StrCat(kJobs));
  sqlite3_close(db);
}

}  // namespace
}  // namespace palletplan
