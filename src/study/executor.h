// Running independent tasks (the points of a study, the starts of a calibration, the columns of
// a finite-difference Jacobian): on this process's threads, or spread over MPI ranks (mpi/),
// behind one small contract. A task is a request (bytes) and gives a result (bytes). Every
// process holds the same handler and the same inputs, so only requests and results travel.
//
// Tasks are handed out one at a time to the next free worker (dynamic load balancing: the
// runs of a study differ in cost by 10x), so results arrive in completion order; the caller
// puts them in input order. A result depends only on its request, never on the worker that
// computed it, which is what makes a run on N ranks give the serial run's table bit for bit.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>

namespace wt {

// Computes one task's result from its request. Must not throw: a failure of the task (a
// simulation that diverges, say) is part of the result the handler encodes. Called
// concurrently from several threads.
using TaskHandler = std::function<std::string(const std::string& request)>;
// Receives a result on the coordinator's calling thread: the task's index in the requests
// given to Map, and its result.
using ResultSink = std::function<void(size_t task, std::string&& result)>;

class Executor {
 public:
  virtual ~Executor() = default;
  // True on the process that calls Map and writes the results: rank 0, or the only process.
  virtual bool coordinator() const = 0;
  // Workers over all processes (threads per process times processes).
  virtual int workers() const = 0;
  // Processes taking part (1 without MPI).
  virtual int processes() const = 0;
  // Coordinator only. Runs the handler on every request and gives each result to `sink` as it
  // completes (on the calling thread, one at a time). Once InterruptRequested(), hands out no
  // more tasks and returns when the running ones have finished. Returns the number of results
  // given to `sink`. May be called several times; the workers wait in between. If `sink`
  // throws, no more tasks are handed out and the exception leaves Map once the running tasks
  // have finished.
  virtual size_t Map(std::span<const std::string> requests, const ResultSink& sink) = 0;
  // Every process other than the coordinator: runs the tasks the coordinator's Map calls hand
  // out until the coordinator's executor is destroyed. Returns at once on the coordinator.
  virtual void Serve() = 0;
};

// The executor of this process's `threads` threads (0: one per core). The coordinator's
// calling thread waits while the pool works.
std::unique_ptr<Executor> MakeThreadExecutor(TaskHandler handler, int threads);

// How commands obtain their executor: threads, unless the binary was started by an MPI
// launcher (mpi/mpi_executor.h installs its factory from main()). `threads` is per process.
using ExecutorFactory = std::unique_ptr<Executor> (*)(TaskHandler handler, int threads);
void SetExecutorFactory(ExecutorFactory factory);
std::unique_ptr<Executor> MakeExecutor(TaskHandler handler, int threads);
// True when an MPI factory is installed (the process is one rank of several, or a single
// rank started by mpirun): commands then default to one thread per rank.
bool ExecutorIsDistributed();
// False on every MPI rank but the coordinator (set by main() under an MPI launcher): such a
// process prints nothing and writes no file, the coordinator does.
void SetCoordinatorProcess(bool coordinator);
bool IsCoordinatorProcess();

}  // namespace wt
