# Durable jobs: the Job types, the JobStore interface, the SQLite store and
# the JobRunner. No proto and no gRPC here: the JobService and the job work
# functions (what a job kind runs, over app/) are in server/.
find_package(SQLite3 REQUIRED)
find_package(spdlog CONFIG REQUIRED)

palletplan_library(palletplan_jobs DIR jobs
  SOURCES job.cc sqlite_job_store.cc job_runner.cc
  PUBLIC palletplan::app absl::status absl::statusor absl::synchronization absl::time
    Threads::Threads
  PRIVATE SQLite::SQLite3 spdlog::spdlog nlohmann_json::nlohmann_json absl::strings)
