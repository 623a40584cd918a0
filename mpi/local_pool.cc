#include "mpi/local_pool.h"

#include <exception>
#include <utility>

namespace wt::mpi_detail {

LocalPool::LocalPool(const TaskHandler& handler, int threads) : handler_(handler) {
  for (int t = 0; t < threads; ++t) threads_.emplace_back([this] { Work(); });
}

LocalPool::~LocalPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  task_ready_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void LocalPool::SetRefill(Refill refill) {
  std::lock_guard<std::mutex> lock(refill_mutex_);
  refill_ = std::move(refill);
}

int LocalPool::busy() {
  std::lock_guard<std::mutex> lock(mutex_);
  return busy_;
}

void LocalPool::Push(PoolTask task) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++busy_;
    tasks_.push_back(std::move(task));
  }
  task_ready_.notify_one();
}

bool LocalPool::PopDone(PoolDone& done) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (done_.empty()) return false;
  done = std::move(done_.front());
  done_.pop_front();
  return true;
}

void LocalPool::WaitDone(std::chrono::microseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  done_ready_.wait_for(lock, timeout, [this] { return !done_.empty(); });
}

void LocalPool::Work() {
  PoolTask task;
  bool have_task = false;
  while (true) {
    if (!have_task) {
      std::unique_lock<std::mutex> lock(mutex_);
      task_ready_.wait(lock, [this] { return stop_ || !tasks_.empty(); });
      if (stop_) return;
      task = std::move(tasks_.front());
      tasks_.pop_front();
    }
    PoolDone done{task.epoch, task.index, {}, {}};
    try {
      done.result = handler_(task.request);
    } catch (const std::exception& e) {
      done.error = e.what();
    } catch (...) {
      done.error = "an exception that is not a std::exception";
    }
    {
      std::lock_guard<std::mutex> refill_lock(refill_mutex_);
      have_task = refill_ && refill_(task);
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_.push_back(std::move(done));
      if (!have_task) --busy_;
    }
    done_ready_.notify_one();
  }
}

}  // namespace wt::mpi_detail
