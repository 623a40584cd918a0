// The study executor (src/study/executor.h) over MPI ranks, and the session of a binary started
// by an MPI launcher. Only mpi/ and src/cli/main.cc include MPI; the core and the Python module
// never do.
//
// Running: `mpirun -n 4 wheeltrack sweep ...` (OpenMPI also prints a banner when a rank exits
// non-zero). main() sees the launcher (StartedByMpiLauncher),
// opens an MpiSession and installs MakeMpiExecutor as the executor factory. The same binary
// started without a launcher never calls MPI_Init (a singleton init would exec orted and probe
// the network) and runs on threads. With every rank on one node and no PML chosen, the session
// sets OpenMPI's ob1 (OMPI_MCA_pml), sparing the 0.2 s that the cm PML's probes of PSM
// transports waited at every start here (mpi_session.cc).
//
// Work sharing. Rank 0 is the coordinator: its calling thread talks MPI and feeds the sink, and
// it computes too, on its own worker threads, which take the next task themselves when they
// finish one (no hop through the MPI thread). Every other rank's calling thread sits in Serve,
// receives tasks and sends results; with one thread per rank it runs the handler itself, with
// more its worker threads do and hand results back through a queue. Each free worker of any
// rank gets the next task (chunk 1), so tasks of 10x differing cost balance; while more tasks
// are left than workers, each other rank also holds one queued, which it starts as it sends a
// result (no wait for the coordinator's poll). Results arrive in completion order. Only the
// thread that opened the MpiSession calls MPI (MPI_THREAD_FUNNELED).
// Messages (MPI_BYTE, on a duplicate of MPI_COMM_WORLD): a task is its request bytes followed
// by a 16-byte trailer (Map's epoch, task index), a result its bytes and the same trailer; sizes
// come from the matched probe (MPI_Improbe, MPI_Mrecv), so results of MBs travel (< 2 GiB
// each); sends are non-blocking, so two large messages crossing cannot deadlock. A result of an
// earlier Map (left running by a sink that threw) is recognised by its epoch and dropped.
//
// Waiting without eating a core: OpenMPI's blocking receives spin, so both sides poll
// (MPI_Improbe, MPI_Test) between short sleeps on the local result queue: the coordinator,
// while remote tasks run, every 250 us, and while a worker holds a queued task at an interval
// of a tenth of the time since the last remote result, up to 5 ms; a worker rank, idle, at an
// interval growing from 20 us to 2 ms, and every 10 ms while all its threads compute. Local
// results wake the calling thread at once. Measured (tests/mpi/mpi_executor_check.cc --bench,
// 3 ranks on 2 idle cores): 150 tasks of 20 ms lose 0.7% (0.6% on threads of one process),
// 1 ms tasks cost 82-84 us each, rank 0 waiting on 3 remote tasks uses 4.6% of a core; in a
// 2-rank study of 200 points, rank 0 woke 3000 times, against 5900 with the fixed poll.
//
// Threads per rank: `threads` > 0 as given; 0 = the cores this rank may run on (its CPU
// affinity), shared among the ranks of the node when the rank is not bound. The commands pass 1
// under MPI (one rank per core is the usual layout). workers() assumes every rank has this
// rank's thread count.
//
// Interrupt: mpirun forwards SIGINT/SIGTERM to every rank. Once wt::InterruptRequested() on the
// coordinator, Map hands out no more tasks, collects the running ones and returns; worker ranks
// finish what they hold and keep serving until the executor is destroyed.
//
// Failures. A handler that throws breaks the contract: the rank prints "rank N: ..." and calls
// MPI_Abort. A rank that dies (a crash, the OOM killer) makes OpenMPI abort the whole job; the
// results already given to the sink stay with the caller (what it wrote is kept). Errors of
// the command itself (bad input) are settled by MpiSession::RunRank, below.
#pragma once

#include <functional>
#include <memory>

#include "study/executor.h"

namespace wt {

// True when the environment shows an MPI launcher: OpenMPI's mpirun (OMPI_COMM_WORLD_SIZE),
// PMIx (PMIX_RANK), PMI-1/2 as MPICH's hydra or srun --mpi=pmi2 (PMI_RANK, PMI_SIZE), Intel
// MPI (MPI_LOCALNRANKS). SLURM_PROCID alone is not one: a batch script also has it.
bool StartedByMpiLauncher();

// MPI for the lifetime of the object: MPI_Init_thread(FUNNELED) in the constructor (throws
// std::runtime_error when the library provides less), MPI_Finalize in the destructor. At most
// one per process, opened on the main thread; every MPI call of mpi/ happens on that thread.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

  // Runs the command (`body`, returning the exit code) on this rank and settles its exit:
  // * Ranks > 0 print nothing of their own: their std::cout is discarded and their std::cerr
  //   kept; rank 0 prints as without MPI.
  // * At the end every rank > 0 reports (exit code, last stderr line) to rank 0, and rank 0
  //   sends its own to every rank. A rank > 0 whose report differs from rank 0's and is a
  //   failure prints its stderr prefixed "rank N: " (an error only it saw: a file unreadable
  //   on its node). The same failure on every rank (the same input) is printed once, by rank 0.
  // * A rank > 0 that fails while rank 0 waits for it in an executor (its hello, a result)
  //   would hang the job: rank 0's executor sees the report, prints "rank N: <line>" and calls
  //   MPI_Abort. A rank 0 that fails while the others serve releases them (its report ends
  //   their Serve), so they all come here.
  // Each rank returns its own code; mpirun exits with the first non-zero one.
  int RunRank(const std::function<int()>& body);

 private:
  int rank_ = 0;
  int size_ = 1;
};

// The executor over the ranks of the open MpiSession (an ExecutorFactory: install it with
// SetExecutorFactory). Every rank must create its executors in the same order, one at a time
// (the commands do, running the same code on the same input); a mismatch aborts the job. Map only
// on the coordinator, Serve on the others. The coordinator's destructor waits for every rank to
// reach this executor and for the results still running, then sends stop; Serve returns then.
std::unique_ptr<Executor> MakeMpiExecutor(TaskHandler handler, int threads);

}  // namespace wt
