// The messages of mpi/ (internal): tags, the 16-byte trailer, non-blocking sends, matched
// receives, and the job-wide abort. Called only on the thread that opened the MpiSession.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <list>
#include <optional>
#include <string>

namespace wt::mpi_detail {

enum Tag : int {
  kTagHello = 1,   // rank > 0 -> 0: it serves executor `generation` with `threads` threads
  kTagTask = 2,    // 0 -> rank: request bytes + trailer (epoch, index)
  kTagResult = 3,  // rank -> 0: result bytes + trailer (epoch, index)
  kTagStop = 4,    // 0 -> rank: executor `generation` is destroyed
  kTagExit = 5,    // the end of a rank's command: exit code + last stderr line
};

// The session's state (mpi_session.cc).
MPI_Comm Comm();
int Rank();
int Size();
// The threads of `threads` = 0: the cores of this rank's CPU affinity, divided among the
// node's ranks when the rank is not bound (its affinity is the whole machine).
int DefaultThreadsPerRank();
// Throws std::logic_error unless a session is open and this is its thread.
void CheckMpiThread(const char* what);

struct Trailer {
  uint64_t first = 0;   // epoch, or the generation of hello and stop
  uint64_t second = 0;  // task index, or the threads of hello
};
void AppendTrailer(std::string& bytes, Trailer trailer);
// Removes the trailer from `bytes`; aborts the job on a message too short for one.
Trailer TakeTrailer(std::string& bytes);

struct Message {
  int source = 0;
  int tag = 0;
  std::string bytes;
};
// A matched probe and receive (MPI_Improbe, MPI_Mrecv): false at once when nothing is waiting.
bool TryReceive(Message& message, int source);

// Sends in flight (MPI_Isend), each holding its buffer until complete: neither side ever
// blocks in a send, so two large messages crossing cannot deadlock.
class Outbox {
 public:
  ~Outbox() { Flush(); }
  void Send(int destination, int tag, std::string bytes);
  void Progress();  // MPI_Test on each
  bool empty() const { return pending_.empty(); }
  void Flush();  // until every send completed, polling

 private:
  struct Pending {
    std::string bytes;
    MPI_Request request = MPI_REQUEST_NULL;
  };
  std::list<Pending> pending_;  // list: the buffers never move
};

// Prints "rank N: wheeltrack: <message>" to the process's stderr (not the captured std::cerr)
// and aborts the job (MPI_Abort, exit code 3).
[[noreturn]] void AbortJob(const std::string& message);
[[noreturn]] void AbortPrinting(const std::string& line);  // the line as it is

// A rank's exit report (kTagExit).
struct ExitReport {
  int code = 0;
  std::string line;
};
std::string EncodeExit(const ExitReport& report);
ExitReport DecodeExit(const std::string& bytes);
// Rank 0's report as a rank > 0's Serve received it (it ends the serving), kept for RunRank.
void KeepCoordinatorExit(ExitReport report);
std::optional<ExitReport>& CoordinatorExitSlot();  // for RunRank
// Rank 0 inside an executor got rank `source`'s exit report: that rank will never serve.
[[noreturn]] void AbortOnEarlyExit(int source, const std::string& bytes);

}  // namespace wt::mpi_detail
