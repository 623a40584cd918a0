// The worker threads of one rank (mpi/mpi_executor.h): tasks in, results out through queues,
// so that only the calling thread talks MPI. No MPI here.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "study/executor.h"

namespace wt::mpi_detail {

struct PoolTask {
  uint64_t epoch = 0;  // the Map call it belongs to
  uint64_t index = 0;
  std::string request;
};

struct PoolDone {
  uint64_t epoch = 0;
  uint64_t index = 0;
  std::string result;
  std::string error;  // non-empty when the handler threw (a broken contract)
};

class LocalPool {
 public:
  LocalPool(const TaskHandler& handler, int threads);
  ~LocalPool();  // lets the running tasks finish, drops the queued ones
  LocalPool(const LocalPool&) = delete;
  LocalPool& operator=(const LocalPool&) = delete;

  // Gives the task to the next free thread, queued until one is (a worker rank may hold one
  // task more than its threads: mpi_executor.cc kQueuedPerRank).
  void Push(PoolTask task);
  // What a thread that finished a task calls for its next one, false when there is none (rank 0
  // during a Map: the threads take the next task themselves, no hop through the MPI thread).
  // Called under a lock of the pool; after SetRefill returns no call of the old one runs.
  using Refill = std::function<bool(PoolTask& task)>;
  void SetRefill(Refill refill);
  int busy();  // tasks given and not finished
  bool PopDone(PoolDone& done);
  // Returns when a result is ready or after `timeout`.
  void WaitDone(std::chrono::microseconds timeout);

 private:
  void Work();

  const TaskHandler& handler_;
  std::mutex mutex_;
  std::condition_variable task_ready_, done_ready_;
  std::deque<PoolTask> tasks_;
  std::deque<PoolDone> done_;
  bool stop_ = false;
  int busy_ = 0;
  std::mutex refill_mutex_;
  Refill refill_;
  std::vector<std::thread> threads_;
};

}  // namespace wt::mpi_detail
