// The executor over MPI ranks (mpi/mpi_executor.h).
#include "mpi/mpi_executor.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "base/interrupt.h"
#include "mpi/local_pool.h"
#include "mpi/mpi_wire.h"

namespace wt {
namespace {

using namespace mpi_detail;
using std::chrono::microseconds;

// The coordinator's poll of remote results while they run. While a worker rank holds a queued
// task (kQueuedPerRank), a result noticed late delays only its delivery: the interval grows
// from the first with the time since the last remote result (a tenth of it) to the last. Each
// wake costs ~15 us of CPU and preempts a computing thread: at a fixed 250 us that was ~6% of
// a core (tests/mpi/mpi_executor_check.cc --bench). Without a queued task (a Map's end, a Map
// of few tasks: a Jacobian's columns) a late look would idle a worker: the first interval.
constexpr microseconds kCoordinatorPollFirst(250), kCoordinatorPollLast(5000);
// A worker rank's poll grows with its idleness, from the first to the idle bound (or the busy
// bound while all its threads compute: then only the executor's stop can come).
constexpr microseconds kWorkerPollFirst(20), kWorkerPollIdle(2000), kWorkerPollBusy(10000);
// Tasks a worker rank holds beyond its threads: it starts the next one as it sends a result,
// not a round trip through the coordinator's poll later (that wait, on a loaded 2-core machine,
// was most of what 2 ranks lost to 2 threads). Only while more tasks are left than workers.
constexpr int kQueuedPerRank = 1;
// Waiting for local results alone: nothing else can arrive.
constexpr microseconds kLocalOnlyWait(50000);

uint64_t g_generation = 0;  // executors created by this process: every rank counts the same

class MpiExecutor final : public Executor {
 public:
  MpiExecutor(TaskHandler handler, int threads)
      : handler_(std::move(handler)),
        threads_(threads > 0 ? threads : DefaultThreadsPerRank()),
        generation_(++g_generation),
        slots_(Size(), 0),
        busy_(Size(), 0) {
    CheckMpiThread("MakeMpiExecutor");
    slots_[0] = threads_;
  }
  ~MpiExecutor() override;

  bool coordinator() const override { return Rank() == 0; }
  int workers() const override { return threads_ * Size(); }
  int processes() const override { return Size(); }
  size_t Map(std::span<const std::string> requests, const ResultSink& sink) override;
  void Serve() override;

 private:
  using Deliver = std::function<void(size_t, std::string&&)>;
  LocalPool& Pool() {
    if (!pool_) pool_.emplace(handler_, threads_);
    return *pool_;
  }
  // Sleeps until a local result or `timeout` (no pool: nothing local can come).
  void Wait(microseconds timeout) {
    if (pool_)
      pool_->WaitDone(timeout);
    else
      std::this_thread::sleep_for(timeout);
  }
  int FreeRank(size_t untaken);  // -1: none
  void Hand(int rank, uint64_t epoch, size_t index, const std::string& request);
  bool TakeLocal(uint64_t epoch, const Deliver& deliver);
  bool TakeRemote(uint64_t epoch, const Deliver& deliver);
  bool RemoteWaiting() const;
  // The coordinator's sleep between looks for remote results (kCoordinatorPoll*).
  microseconds CoordinatorPoll(std::chrono::steady_clock::duration idle) const;
  bool ServeMessages();
  bool SendResults();
  void ComputeHere(Trailer task, const std::string& request);

  TaskHandler handler_;
  int threads_;
  uint64_t generation_;
  uint64_t epoch_ = 0;
  std::vector<int> slots_;  // threads per rank: 0 until its hello
  std::vector<int> busy_;   // tasks in flight per rank, of any Map
  std::optional<LocalPool> pool_;
  Outbox outbox_;
  bool stopped_ = false;  // a rank > 0: stop (or rank 0's exit) received
};

int MpiExecutor::FreeRank(size_t untaken) {
  for (int r = 1; r < Size(); ++r)
    if (busy_[r] < slots_[r]) return r;
  if (Pool().busy() < threads_) return 0;
  // Queued tasks only while more are left than workers: at the end of a Map (and in a Map of
  // few tasks, a Jacobian's columns) a queued task would wait while another worker idles.
  if (untaken <= static_cast<size_t>(workers())) return -1;
  for (int r = 1; r < Size(); ++r)
    if (slots_[r] > 0 && busy_[r] < slots_[r] + kQueuedPerRank) return r;
  return -1;
}

void MpiExecutor::Hand(int rank, uint64_t epoch, size_t index, const std::string& request) {
  if (rank == 0) {
    Pool().Push({epoch, index, request});
    return;
  }
  ++busy_[rank];
  std::string bytes;
  bytes.reserve(request.size() + 2 * sizeof(uint64_t));
  bytes = request;
  AppendTrailer(bytes, {epoch, index});
  outbox_.Send(rank, kTagTask, std::move(bytes));
}

bool MpiExecutor::TakeLocal(uint64_t epoch, const Deliver& deliver) {
  if (!pool_) return false;
  bool any = false;
  PoolDone done;
  while (pool_->PopDone(done)) {
    if (!done.error.empty())
      AbortJob("internal error: task " + std::to_string(done.index) +
               ": the handler threw (it must not): " + done.error);
    if (done.epoch == epoch) deliver(done.index, std::move(done.result));
    any = true;
  }
  return any;
}

// Rank 0: results, hellos, and the exit reports of ranks that will never serve.
bool MpiExecutor::TakeRemote(uint64_t epoch, const Deliver& deliver) {
  bool any = false;
  Message message;
  while (Size() > 1 && TryReceive(message, MPI_ANY_SOURCE)) {
    any = true;
    const int from = message.source;
    if (message.tag == kTagExit) AbortOnEarlyExit(from, message.bytes);
    const Trailer trailer = TakeTrailer(message.bytes);
    if (message.tag == kTagHello) {
      if (trailer.first != generation_ || slots_[from] != 0)
        AbortJob("rank " + std::to_string(from) + ": serves executor " +
                 std::to_string(trailer.first) + " while rank 0 runs executor " +
                 std::to_string(generation_) + " (the ranks run different code)");
      slots_[from] = static_cast<int>(trailer.second);
    } else if (message.tag == kTagResult && busy_[from] > 0) {
      --busy_[from];
      if (trailer.first == epoch) deliver(trailer.second, std::move(message.bytes));
    } else {
      AbortJob("internal error: rank 0 got message " + std::to_string(message.tag) + " from rank " +
               std::to_string(from));
    }
  }
  return any;
}

microseconds MpiExecutor::CoordinatorPoll(std::chrono::steady_clock::duration idle) const {
  bool queued = false;  // then a late look at a result costs no worker any time
  for (int r = 1; r < Size(); ++r) queued = queued || busy_[r] > slots_[r];
  if (!queued) return kCoordinatorPollFirst;
  return std::clamp(std::chrono::duration_cast<microseconds>(idle) / 10, kCoordinatorPollFirst,
                    kCoordinatorPollLast);
}

bool MpiExecutor::RemoteWaiting() const {
  if (!outbox_.empty()) return true;
  for (int r = 1; r < Size(); ++r)
    if (busy_[r] > 0 || slots_[r] == 0) return true;
  return false;
}

size_t MpiExecutor::Map(std::span<const std::string> requests, const ResultSink& sink) {
  CheckMpiThread("Executor::Map");
  if (!coordinator()) throw std::logic_error("Executor::Map: only on the coordinator (rank 0)");
  const uint64_t epoch = ++epoch_;
  // Tasks are taken in order by this thread (for other ranks) and by rank 0's own threads.
  std::atomic<size_t> next{0};
  const auto take = [&next, &requests]() -> std::optional<size_t> {
    if (InterruptRequested()) return std::nullopt;
    const size_t task = next++;
    if (task < requests.size()) return task;
    return std::nullopt;
  };
  const auto taken = [&] { return std::min(next.load(), requests.size()); };
  struct RefillOff {  // no local thread takes a task after Map (a sink that throws included)
    LocalPool& pool;
    ~RefillOff() { pool.SetRefill({}); }
  } refill_off{Pool()};
  Pool().SetRefill([&](PoolTask& task) {
    const std::optional<size_t> i = take();
    if (i) task = {epoch, *i, requests[*i]};
    return i.has_value();
  });
  size_t delivered = 0;
  const Deliver deliver = [&](size_t task, std::string&& result) {
    sink(task, std::move(result));
    ++delivered;
  };
  bool refilling = true;
  auto last_remote = std::chrono::steady_clock::now();
  while (true) {
    for (int r; (r = FreeRank(requests.size() - taken())) >= 0;) {
      const std::optional<size_t> i = take();
      if (!i) break;
      Hand(r, epoch, *i, requests[*i]);
    }
    if (delivered == taken() && (taken() == requests.size() || InterruptRequested())) {
      if (!refilling) break;
      Pool().SetRefill({});  // then look again: a thread may have taken one meanwhile
      refilling = false;
      continue;
    }
    bool progressed = TakeLocal(epoch, deliver);
    const auto now = std::chrono::steady_clock::now();
    if (TakeRemote(epoch, deliver)) {
      progressed = true;
      last_remote = now;
    }
    outbox_.Progress();
    if (progressed) continue;
    Wait(RemoteWaiting() ? CoordinatorPoll(now - last_remote) : kLocalOnlyWait);
  }
  return delivered;
}

// Rank > 0: tasks, stop, or rank 0's exit report (rank 0 failed: stop serving).
bool MpiExecutor::ServeMessages() {
  bool any = false;
  Message message;
  while (!stopped_ && TryReceive(message, 0)) {
    any = true;
    if (message.tag == kTagExit) {
      KeepCoordinatorExit(DecodeExit(message.bytes));
      stopped_ = true;
      break;
    }
    const Trailer trailer = TakeTrailer(message.bytes);
    if (message.tag == kTagTask && threads_ == 1) {
      ComputeHere(trailer, message.bytes);  // no hop to a thread and back
    } else if (message.tag == kTagTask) {
      ++busy_[Rank()];
      Pool().Push({trailer.first, trailer.second, std::move(message.bytes)});
    } else if (message.tag == kTagStop && trailer.first == generation_) {
      stopped_ = true;
    } else {
      AbortJob("internal error: got message " + std::to_string(message.tag) + " from rank 0");
    }
  }
  return any;
}

void MpiExecutor::ComputeHere(Trailer task, const std::string& request) {
  std::string result;
  try {
    result = handler_(request);
  } catch (const std::exception& e) {
    AbortJob("internal error: task " + std::to_string(task.second) +
             ": the handler threw (it must not): " + e.what());
  } catch (...) {
    AbortJob("internal error: task " + std::to_string(task.second) +
             ": the handler threw (it must not)");
  }
  AppendTrailer(result, task);
  outbox_.Send(0, kTagResult, std::move(result));
}

bool MpiExecutor::SendResults() {
  if (!pool_) return false;
  bool any = false;
  PoolDone done;
  while (pool_->PopDone(done)) {
    any = true;
    if (!done.error.empty())
      AbortJob("internal error: task " + std::to_string(done.index) +
               ": the handler threw (it must not): " + done.error);
    --busy_[Rank()];
    if (stopped_) continue;  // rank 0 has gone
    std::string bytes = std::move(done.result);
    AppendTrailer(bytes, {done.epoch, done.index});
    outbox_.Send(0, kTagResult, std::move(bytes));
  }
  return any;
}

void MpiExecutor::Serve() {
  if (coordinator() || stopped_) return;
  CheckMpiThread("Executor::Serve");
  std::string hello;
  AppendTrailer(hello, {generation_, static_cast<uint64_t>(threads_)});
  outbox_.Send(0, kTagHello, std::move(hello));
  auto last_event = std::chrono::steady_clock::now();
  while (!stopped_) {
    bool progressed = ServeMessages();
    progressed = SendResults() || progressed;
    outbox_.Progress();
    const auto now = std::chrono::steady_clock::now();
    if (progressed) {
      last_event = now;
      continue;
    }
    const microseconds bound = busy_[Rank()] >= threads_ ? kWorkerPollBusy : kWorkerPollIdle;
    const auto idle = std::chrono::duration_cast<microseconds>(now - last_event);
    Wait(std::clamp(idle / 10, kWorkerPollFirst, bound));
  }
  pool_.reset();  // the tasks still running (rank 0 gone) finish; their results are dropped
  outbox_.Flush();
}

MpiExecutor::~MpiExecutor() {
  if (!coordinator() || Size() == 1) return;
  // Every rank must reach this executor (its hello) and hand back its tasks before it stops.
  const Deliver drop = [](size_t, std::string&&) {};
  while (RemoteWaiting()) {
    bool progressed = TakeRemote(0, drop);
    progressed = TakeLocal(0, drop) || progressed;
    outbox_.Progress();
    if (!progressed) Wait(kCoordinatorPollFirst);
  }
  for (int r = 1; r < Size(); ++r) {
    std::string stop;
    AppendTrailer(stop, {generation_, 0});
    outbox_.Send(r, kTagStop, std::move(stop));
  }
  outbox_.Flush();
}

}  // namespace

std::unique_ptr<Executor> MakeMpiExecutor(TaskHandler handler, int threads) {
  return std::make_unique<MpiExecutor>(std::move(handler), threads);
}

}  // namespace wt
