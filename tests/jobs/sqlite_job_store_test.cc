#include "jobs/sqlite_job_store.h"

#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/jobs/test_util.h"

namespace palletplan::jobs {
namespace {

using ::testing::HasSubstr;
using testing::FakeClock;
using testing::TempDir;

NewJob Pallet(std::string request, std::string key = "", std::string client = "c1") {
  NewJob j;
  j.request = std::move(request);
  j.idempotency_key = std::move(key);
  j.client_id = std::move(client);
  return j;
}

class SqliteJobStoreTest : public ::testing::Test {
 protected:
  std::unique_ptr<SqliteJobStore> OpenStore(bool lock = true) {
    SqliteStoreOptions o;
    o.path = path_;
    o.lock = lock;
    o.clock = [this] { return clock_.Now(); };
    auto s = SqliteJobStore::Open(o);
    EXPECT_TRUE(s.ok()) << s.status();
    return s.ok() ? std::move(*s) : nullptr;
  }
  // The value of a one-row SQL query, through a connection of its own.
  std::string Query(const std::string& sql) {
    sqlite3* db = nullptr;
    sqlite3_open_v2(path_.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
    sqlite3_stmt* st = nullptr;
    std::string out = "<error>";
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW) {
      const unsigned char* t = sqlite3_column_text(st, 0);
      out = t ? reinterpret_cast<const char*>(t) : "";
    }
    sqlite3_finalize(st);
    sqlite3_close(db);
    return out;
  }

  TempDir dir_;
  std::string path_ = dir_.File("jobs.db");
  FakeClock clock_;
};

TEST_F(SqliteJobStoreTest, CreatedOnFirstOpenInWalMode) {
  ASSERT_FALSE(std::filesystem::exists(path_));
  auto store = OpenStore();
  ASSERT_NE(store, nullptr);
  EXPECT_TRUE(std::filesystem::exists(path_));
  EXPECT_EQ(Query("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(Query("SELECT value FROM palletplan_meta WHERE key = 'schema_version'"), "1");
}

TEST_F(SqliteJobStoreTest, AcceptedJobSurvivesReopen) {
  std::string id;
  {
    auto store = OpenStore();
    auto out = store->Submit(Pallet("order-1", "k1"), {});
    ASSERT_TRUE(out.ok()) << out.status();
    EXPECT_TRUE(out->created);
    EXPECT_EQ(out->job.state, JobState::kQueued);
    id = out->job.id;
  }
  auto store = OpenStore();
  auto job = store->Get(id, true);
  ASSERT_TRUE(job.ok()) << job.status();
  EXPECT_EQ(job->request, "order-1");
  EXPECT_EQ(job->request_hash, RequestHash("order-1"));
  EXPECT_EQ(job->idempotency_key, "k1");
  EXPECT_EQ(job->client_id, "c1");
  EXPECT_EQ(job->state, JobState::kQueued);
  EXPECT_EQ(job->created_ms, clock_.Now());
}

TEST_F(SqliteJobStoreTest, SameKeySameRequestReturnsTheSameJob) {
  auto store = OpenStore();
  auto a = store->Submit(Pallet("order-1", "key-A"), {});
  auto b = store->Submit(Pallet("order-1", "key-A"), {});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(a->created);
  EXPECT_FALSE(b->created);
  EXPECT_EQ(a->job.id, b->job.id);
  // Without a key, the same request is a new job.
  auto c = store->Submit(Pallet("order-1"), {});
  auto d = store->Submit(Pallet("order-1"), {});
  ASSERT_TRUE(c.ok() && d.ok());
  EXPECT_NE(c->job.id, d->job.id);
  EXPECT_NE(c->job.id, a->job.id);
  EXPECT_EQ(store->Counts()->queued, 3);
}

TEST_F(SqliteJobStoreTest, SameKeyDifferentRequestIsAnError) {
  auto store = OpenStore();
  auto a = store->Submit(Pallet("order-1", "key-A"), {});
  ASSERT_TRUE(a.ok());
  auto b = store->Submit(Pallet("order-2", "key-A"), {});
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.status().code(), absl::StatusCode::kAlreadyExists);
  EXPECT_THAT(b.status().message(), HasSubstr("key-A"));
  EXPECT_THAT(b.status().message(), HasSubstr(a->job.id));
  EXPECT_THAT(b.status().message(), HasSubstr("different request"));
  EXPECT_EQ(store->Counts()->queued, 1);
}

// Ten threads submit the same keyed request at once, through one store and
// through ten connections of their own: one job.
TEST_F(SqliteJobStoreTest, TenParallelDuplicatesCreateOneJob) {
  for (bool separate_connections : {false, true}) {
    SCOPED_TRACE(separate_connections ? "ten connections" : "one store");
    std::unique_ptr<SqliteJobStore> shared = OpenStore(/*lock=*/false);
    std::vector<std::unique_ptr<SqliteJobStore>> own;
    for (int i = 0; i < 10 && separate_connections; ++i) own.push_back(OpenStore(false));
    const std::string key = separate_connections ? "dup-2" : "dup-1";
    std::vector<absl::StatusOr<SubmitOutcome>> results(10, absl::UnknownError("not run"));
    std::atomic<int> ready{0};
    std::vector<std::thread> threads;
    for (int i = 0; i < 10; ++i) {
      threads.emplace_back([&, i] {
        SqliteJobStore* s = separate_connections ? own[i].get() : shared.get();
        ready++;
        while (ready.load() < 10) std::this_thread::yield();
        results[i] = s->Submit(Pallet("same-order", key), {});
      });
    }
    for (auto& t : threads) t.join();
    std::set<std::string> ids;
    int created = 0;
    for (const auto& r : results) {
      ASSERT_TRUE(r.ok()) << r.status();
      ids.insert(r->job.id);
      created += r->created;
    }
    EXPECT_EQ(ids.size(), 1u);
    EXPECT_EQ(created, 1);
    EXPECT_EQ(Query(absl::StrCat("SELECT count(*) FROM jobs WHERE idempotency_key = '", key, "'")),
              "1");
  }
}

TEST_F(SqliteJobStoreTest, NotADatabaseIsAClearError) {
  std::ofstream(path_) << "this is a text file, not a job store\n" << std::string(5000, 'x');
  SqliteStoreOptions o;
  o.path = path_;
  auto s = SqliteJobStore::Open(o);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(s.status().message(), HasSubstr(path_));
  EXPECT_THAT(s.status().message(), HasSubstr("not an SQLite database"));
}

TEST_F(SqliteJobStoreTest, ForeignDatabaseIsAClearError) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path_.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE invoices(id INTEGER)", nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  SqliteStoreOptions o;
  o.path = path_;
  auto s = SqliteJobStore::Open(o);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(s.status().message(), HasSubstr("not a palletd job store"));
}

// Makes `path` unwritable for this process: chmod for a normal user; root
// ignores modes, so the immutable attribute for root. False if neither works.
bool MakeReadOnly(const std::string& path) {
  if (geteuid() != 0) return chmod(path.c_str(), 0444) == 0;
  return std::system(("chattr +i '" + path + "' 2>/dev/null").c_str()) == 0;
}
void MakeWritable(const std::string& path) {
  if (geteuid() != 0) {
    chmod(path.c_str(), 0644);
  } else {
    (void)!std::system(("chattr -i '" + path + "' 2>/dev/null").c_str());
  }
}

TEST_F(SqliteJobStoreTest, ReadOnlyFileIsAClearError) {
  { ASSERT_NE(OpenStore(), nullptr); }
  if (!MakeReadOnly(path_)) GTEST_SKIP() << "cannot make a file read-only here";
  SqliteStoreOptions o;
  o.path = path_;
  auto s = SqliteJobStore::Open(o);
  MakeWritable(path_);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(s.status().message(), HasSubstr(path_));
  EXPECT_THAT(s.status().message(), HasSubstr("read-only"));
}

TEST_F(SqliteJobStoreTest, SecondProcessOnTheSameStoreIsRefused) {
  auto first = OpenStore();
  SqliteStoreOptions o;
  o.path = path_;
  auto second = SqliteJobStore::Open(o);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(second.status().message(), HasSubstr("in use by another process"));
}

TEST_F(SqliteJobStoreTest, ClaimsOldestFirstAndEachJobOnce) {
  auto store = OpenStore();
  std::vector<std::string> ids;
  for (int i = 0; i < 20; ++i) ids.push_back(store->Submit(Pallet(absl::StrCat("o", i)), {})->job.id);
  auto first = store->ClaimNext("w", 1000);
  ASSERT_TRUE(first.ok() && first->has_value());
  EXPECT_EQ((*first)->id, ids[0]);
  EXPECT_EQ((*first)->state, JobState::kRunning);
  EXPECT_EQ((*first)->attempts, 1);
  EXPECT_EQ((*first)->lease_owner, "w");
  EXPECT_EQ((*first)->lease_expires_ms, clock_.Now() + 1000);

  std::vector<std::vector<std::string>> got(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (;;) {
        auto c = store->ClaimNext(absl::StrCat("w", t), 1000);
        if (!c.ok() || !c->has_value()) return;
        got[t].push_back((*c)->id);
      }
    });
  }
  for (auto& t : threads) t.join();
  std::multiset<std::string> all;
  for (const auto& g : got) all.insert(g.begin(), g.end());
  EXPECT_EQ(all.size(), 19u);
  EXPECT_EQ(std::set<std::string>(all.begin(), all.end()).size(), 19u);
  EXPECT_EQ(store->Counts()->running, 20);
}

// The heart of exactly-once: a worker that lost its claim cannot write.
TEST_F(SqliteJobStoreTest, OnlyTheCurrentOwnerCanFinish) {
  auto store = OpenStore();
  const std::string id = store->Submit(Pallet("o"), {})->job.id;
  auto c1 = store->ClaimNext("w1", 1000);
  ASSERT_TRUE(c1.ok() && c1->has_value());
  // The owner "crashed": its lease runs out and the job is claimed again.
  clock_.Advance(2000);
  EXPECT_EQ(*store->RequeueExpired(false, 0), 1);
  auto c2 = store->ClaimNext("w2", 1000);
  ASSERT_TRUE(c2.ok() && c2->has_value());
  EXPECT_EQ((*c2)->attempts, 2);

  JobOutcome ok{JobState::kSucceeded, absl::OkStatus(), std::string("result-of-w1"), {}};
  EXPECT_EQ(store->Finish(id, "w1", 1, ok).code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(store->UpdateProgress(id, "w1", 1, {}).code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(store->RenewLease(id, "w1", 1, 10).status().code(),
            absl::StatusCode::kFailedPrecondition);
  ok.result = "result-of-w2";
  EXPECT_TRUE(store->Finish(id, "w2", 2, ok).ok());
  // Twice is refused too: a job ends once.
  ok.result = "again";
  EXPECT_EQ(store->Finish(id, "w2", 2, ok).code(), absl::StatusCode::kFailedPrecondition);

  auto job = store->Get(id, true);
  ASSERT_TRUE(job.ok());
  EXPECT_EQ(job->state, JobState::kSucceeded);
  EXPECT_EQ(job->result, "result-of-w2");
  EXPECT_EQ(job->attempts, 2);
  EXPECT_EQ(job->finished_ms, clock_.Now());
  EXPECT_TRUE(job->lease_owner.empty());
  EXPECT_EQ(job->progress.phase, "DONE");
}

TEST_F(SqliteJobStoreTest, FailedKeepsTheError) {
  auto store = OpenStore();
  const std::string id = store->Submit(Pallet("o"), {})->job.id;
  auto c = store->ClaimNext("w", 1000);
  ASSERT_TRUE(c.ok() && c->has_value());
  JobOutcome o{JobState::kFailed, absl::InvalidArgumentError("items[0].length_mm: must be > 0"), {},
               {}};
  ASSERT_TRUE(store->Finish(id, "w", 1, o).ok());
  auto job = store->Get(id, true);
  EXPECT_EQ(job->state, JobState::kFailed);
  EXPECT_EQ(job->error, absl::InvalidArgumentError("items[0].length_mm: must be > 0"));
  EXPECT_FALSE(job->has_result);
}

// A process that dies with jobs claimed (kill -9): on reopen they are RUNNING,
// and RequeueExpired(all) puts them back; the file stays intact.
TEST_F(SqliteJobStoreTest, RunningJobsOfAKilledProcessAreRequeuedOnReopen) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    SqliteStoreOptions o;
    o.path = path_;
    auto s = SqliteJobStore::Open(o);
    if (!s.ok()) _exit(3);
    for (int i = 0; i < 3; ++i) (void)(*s)->Submit(Pallet(absl::StrCat("o", i)), {});
    (void)(*s)->ClaimNext("dead-worker", 60000);
    (void)(*s)->ClaimNext("dead-worker", 60000);
    kill(getpid(), SIGKILL);
    _exit(4);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;

  auto store = OpenStore();  // the dead child's lock is gone with it
  ASSERT_NE(store, nullptr);
  EXPECT_TRUE(store->IntegrityCheck().ok());
  auto before = store->Counts();
  EXPECT_EQ(before->running, 2);
  EXPECT_EQ(before->queued, 1);
  // The leases have not expired: only `all` re-queues them.
  EXPECT_EQ(*store->RequeueExpired(false, 5), 0);
  EXPECT_EQ(*store->RequeueExpired(true, 5), 2);
  auto after = store->Counts();
  EXPECT_EQ(after->running, 0);
  EXPECT_EQ(after->queued, 3);
  auto c = store->ClaimNext("w", 1000);
  ASSERT_TRUE(c.ok() && c->has_value());
  EXPECT_EQ((*c)->attempts, 2);  // the oldest was claimed before
  EXPECT_EQ((*c)->request, "o0");
}

TEST_F(SqliteJobStoreTest, AJobThatKeepsKillingItsWorkerFails) {
  auto store = OpenStore();
  const std::string id = store->Submit(Pallet("poison"), {})->job.id;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    auto c = store->ClaimNext("w", 1000);
    ASSERT_TRUE(c.ok() && c->has_value());
    EXPECT_EQ(*store->RequeueExpired(true, 3), attempt < 3 ? 1 : 0);
  }
  auto job = store->Get(id, false);
  EXPECT_EQ(job->state, JobState::kFailed);
  EXPECT_EQ(job->error.code(), absl::StatusCode::kAborted);
  EXPECT_THAT(job->error.message(), HasSubstr("gave up after 3 attempts"));
}

TEST_F(SqliteJobStoreTest, CancelQueuedIsImmediateRunningIsRequested) {
  auto store = OpenStore();
  const std::string a = store->Submit(Pallet("a"), {})->job.id;
  const std::string b = store->Submit(Pallet("b"), {})->job.id;
  auto ca = store->Cancel(b);  // b is queued
  ASSERT_TRUE(ca.ok());
  EXPECT_EQ(ca->state, JobState::kCancelled);
  EXPECT_EQ(ca->finished_ms, clock_.Now());

  ASSERT_TRUE(store->ClaimNext("w", 1000)->has_value());  // a
  auto cr = store->Cancel(a);
  EXPECT_EQ(cr->state, JobState::kRunning);
  EXPECT_TRUE(cr->cancel_requested);
  EXPECT_EQ(*store->RenewLease(a, "w", 1, 1000), true);
  ASSERT_TRUE(store->Finish(a, "w", 1, {JobState::kCancelled, absl::OkStatus(), {}, {}}).ok());
  // Terminal jobs do not change.
  EXPECT_EQ(store->Cancel(a)->state, JobState::kCancelled);
  EXPECT_EQ(store->Cancel("jnope").status().code(), absl::StatusCode::kNotFound);
  // Nothing left to claim: the cancelled queued job never runs.
  EXPECT_FALSE(store->ClaimNext("w", 1000)->has_value());
}

TEST_F(SqliteJobStoreTest, CancelledWhileItsWorkerDiedStaysCancelled) {
  auto store = OpenStore();
  const std::string id = store->Submit(Pallet("a"), {})->job.id;
  ASSERT_TRUE(store->ClaimNext("w", 1000)->has_value());
  ASSERT_TRUE(store->Cancel(id).ok());
  EXPECT_EQ(*store->RequeueExpired(true, 5), 0);
  EXPECT_EQ(store->Get(id, false)->state, JobState::kCancelled);
}

TEST_F(SqliteJobStoreTest, ReleaseGivesTheJobBack) {
  auto store = OpenStore();
  const std::string id = store->Submit(Pallet("a"), {})->job.id;
  ASSERT_TRUE(store->ClaimNext("w", 1000)->has_value());
  ASSERT_TRUE(store->Release(id, "w", 1).ok());
  auto job = store->Get(id, false);
  EXPECT_EQ(job->state, JobState::kQueued);
  EXPECT_TRUE(job->lease_owner.empty());
  EXPECT_EQ((*store->ClaimNext("w", 1000))->attempts, 2);
}

TEST_F(SqliteJobStoreTest, QueueLimits) {
  auto store = OpenStore();
  SubmitLimits total{2, 0};
  ASSERT_TRUE(store->Submit(Pallet("a"), total).ok());
  ASSERT_TRUE(store->Submit(Pallet("b"), total).ok());
  auto c = store->Submit(Pallet("c"), total);
  EXPECT_EQ(c.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(c.status().message(), HasSubstr("queue full"));
  // A duplicate of an accepted job is not a new one: no limit applies.
  ASSERT_TRUE(store->Submit(Pallet("a", "k"), {}).ok());
  EXPECT_TRUE(store->Submit(Pallet("a", "k"), {1, 1}).ok());

  SubmitLimits per_client{0, 4};  // c1 has a, b, a(k): 3 queued
  EXPECT_TRUE(store->Submit(Pallet("d"), per_client).ok());
  auto e = store->Submit(Pallet("e"), per_client);
  EXPECT_EQ(e.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(e.status().message(), HasSubstr("\"c1\""));
  EXPECT_TRUE(store->Submit(Pallet("e", "", "c2"), per_client).ok());
}

TEST_F(SqliteJobStoreTest, PruneDeletesOnlyOldFinishedJobs) {
  auto store = OpenStore();
  const std::string old_done = store->Submit(Pallet("a", "ka"), {})->job.id;
  const std::string still_queued = store->Submit(Pallet("b"), {})->job.id;
  ASSERT_TRUE(store->ClaimNext("w", 100000)->has_value());
  ASSERT_TRUE(store->Finish(old_done, "w", 1, {JobState::kSucceeded, {}, std::string("r"), {}}).ok());
  const TimestampMs t_old = clock_.Now();
  clock_.Advance(10000);
  const std::string new_done = store->Submit(Pallet("c"), {})->job.id;
  ASSERT_TRUE(store->Cancel(new_done).ok());

  // Only old_done finished before t_old + 1; still_queued never finished.
  EXPECT_EQ(*store->PruneFinishedBefore(t_old + 1), 1);
  EXPECT_EQ(store->Get(old_done, false).status().code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE(store->Get(new_done, false).ok());
  EXPECT_TRUE(store->Get(still_queued, false).ok());
  // Its key is free again.
  auto again = store->Submit(Pallet("other", "ka"), {});
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again->created);
}

TEST_F(SqliteJobStoreTest, PruneNeverTouchesQueuedOrRunningJobs) {
  auto store = OpenStore();
  const std::string q = store->Submit(Pallet("q"), {})->job.id;
  const std::string r = store->Submit(Pallet("r"), {})->job.id;
  ASSERT_TRUE(store->ClaimNext("w", 1000)->has_value());  // q runs
  clock_.Advance(1'000'000);
  EXPECT_EQ(*store->PruneFinishedBefore(clock_.Now()), 0);
  EXPECT_TRUE(store->Get(q, false).ok());
  EXPECT_TRUE(store->Get(r, false).ok());
}

TEST_F(SqliteJobStoreTest, ListFiltersAndPages) {
  auto store = OpenStore();
  std::vector<std::string> ids;
  for (int i = 0; i < 7; ++i) ids.push_back(store->Submit(Pallet(absl::StrCat("o", i)), {})->job.id);
  ASSERT_TRUE(store->Cancel(ids[1]).ok());
  ASSERT_TRUE(store->Cancel(ids[4]).ok());

  std::vector<std::string> seen;
  std::string token;
  int pages = 0;
  do {
    auto page = store->List({}, 3, token);
    ASSERT_TRUE(page.ok()) << page.status();
    for (const Job& j : page->jobs) {
      seen.push_back(j.id);
      EXPECT_TRUE(j.request.empty());
    }
    token = page->next_page_token;
    ++pages;
  } while (!token.empty());
  EXPECT_EQ(pages, 3);
  EXPECT_EQ(seen, std::vector<std::string>(ids.rbegin(), ids.rend()));  // newest first

  auto cancelled = store->List({{JobState::kCancelled}, ""}, 0, "");
  ASSERT_EQ(cancelled->jobs.size(), 2u);
  EXPECT_EQ(cancelled->jobs[0].id, ids[4]);
  EXPECT_EQ(cancelled->jobs[1].id, ids[1]);
  EXPECT_TRUE(store->List({{}, "nobody"}, 0, "")->jobs.empty());
  EXPECT_EQ(store->List({}, 10, "garbage").status().code(), absl::StatusCode::kInvalidArgument);
}

TEST_F(SqliteJobStoreTest, ProgressIsPersisted) {
  auto store = OpenStore();
  const std::string id = store->Submit(Pallet("a"), {})->job.id;
  ASSERT_TRUE(store->ClaimNext("w", 1000)->has_value());
  JobProgress p;
  p.phase = "PLANNING";
  p.k = 6;
  p.iteration = 17;
  p.boxes_placed = 17;
  p.boxes_total = 40;
  p.best_score = 1.25;
  p.runs_done = 1;
  p.runs_total = 5;
  ASSERT_TRUE(store->UpdateProgress(id, "w", 1, p).ok());
  EXPECT_EQ(store->Get(id, false)->progress, p);
  p.phase = "VERIFYING";
  p.replay_done = p.replay_total = 40;
  p.transport_direction = "-y";
  p.transport_g = 0.35;
  p.transport_directions_done = 2;
  p.transport_directions_total = 4;
  ASSERT_TRUE(store->UpdateProgress(id, "w", 1, p).ok());
  EXPECT_EQ(store->Get(id, false)->progress, p);

  // Finish stores the last progress given (the periodic saves may lag it).
  p.transport_g = 0.5;
  JobOutcome done;
  done.progress = p;
  ASSERT_TRUE(store->Finish(id, "w", 1, done).ok());
  p.phase = "DONE";
  EXPECT_EQ(store->Get(id, false)->progress, p);
}

}  // namespace
}  // namespace palletplan::jobs
