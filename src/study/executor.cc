#include "study/executor.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "base/interrupt.h"

namespace wt {
namespace {

class ThreadExecutor final : public Executor {
 public:
  ThreadExecutor(TaskHandler handler, int threads) : handler_(std::move(handler)) {
    threads_ = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
    threads_ = std::max(1, threads_);
  }
  bool coordinator() const override { return true; }
  int workers() const override { return threads_; }
  int processes() const override { return 1; }
  void Serve() override {}

  size_t Map(std::span<const std::string> requests, const ResultSink& sink) override {
    std::atomic<size_t> next{0};
    std::mutex mutex;
    std::condition_variable ready;
    std::deque<std::pair<size_t, std::string>> done;
    const int pool_size = std::min<int>(threads_, static_cast<int>(requests.size()));
    int running = pool_size;  // threads not yet done, under `mutex`
    auto work = [&] {
      for (size_t i = next++; i < requests.size() && !InterruptRequested(); i = next++) {
        std::string result = handler_(requests[i]);
        std::lock_guard<std::mutex> lock(mutex);
        done.emplace_back(i, std::move(result));
        ready.notify_one();
      }
      std::lock_guard<std::mutex> lock(mutex);
      --running;
      ready.notify_one();
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < pool_size; ++t) pool.emplace_back(work);
    size_t delivered = 0;
    std::exception_ptr failure;  // a sink that threw: no more tasks, the pool joined, rethrown
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      ready.wait(lock, [&] { return !done.empty() || running == 0; });
      if (done.empty()) break;
      auto [task, result] = std::move(done.front());
      done.pop_front();
      if (failure) continue;
      lock.unlock();
      try {
        sink(task, std::move(result));
        ++delivered;
      } catch (...) {
        failure = std::current_exception();
        next = requests.size();
      }
      lock.lock();
    }
    lock.unlock();
    for (std::thread& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
    return delivered;
  }

 private:
  TaskHandler handler_;
  int threads_ = 1;
};

std::atomic<ExecutorFactory> g_factory{nullptr};
std::atomic<bool> g_coordinator{true};

}  // namespace

std::unique_ptr<Executor> MakeThreadExecutor(TaskHandler handler, int threads) {
  return std::make_unique<ThreadExecutor>(std::move(handler), threads);
}

void SetExecutorFactory(ExecutorFactory factory) { g_factory = factory; }

std::unique_ptr<Executor> MakeExecutor(TaskHandler handler, int threads) {
  if (ExecutorFactory factory = g_factory.load()) return factory(std::move(handler), threads);
  return MakeThreadExecutor(std::move(handler), threads);
}

bool ExecutorIsDistributed() { return g_factory.load() != nullptr; }

void SetCoordinatorProcess(bool coordinator) { g_coordinator = coordinator; }
bool IsCoordinatorProcess() { return g_coordinator.load(); }

}  // namespace wt
