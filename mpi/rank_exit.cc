// MpiSession::RunRank (mpi/mpi_executor.h): the output of ranks > 0 and the settling of every
// rank's exit code and error.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <thread>
#include <vector>

#include "mpi/mpi_executor.h"
#include "mpi/mpi_wire.h"

namespace wt {
namespace mpi_detail {
namespace {

constexpr auto kSettlePoll = std::chrono::microseconds(500);  // ends of commands: not hot

// Discards everything (the std::cout of ranks > 0).
class NullBuffer final : public std::streambuf {
 protected:
  int overflow(int c) override { return traits_type::not_eof(c); }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

// Writes to `out` and keeps a copy (rank 0's std::cerr, printed and compared).
class TeeBuffer final : public std::streambuf {
 public:
  TeeBuffer(std::streambuf* out, std::streambuf* copy) : out_(out), copy_(copy) {}

 protected:
  int overflow(int c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    copy_->sputc(traits_type::to_char_type(c));
    return out_->sputc(traits_type::to_char_type(c));
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    copy_->sputn(s, n);
    return out_->sputn(s, n);
  }
  int sync() override { return out_->pubsync(); }

 private:
  std::streambuf* out_;
  std::streambuf* copy_;
};

// Puts std::cout and std::cerr back at the end of the scope.
class StreamRestore {
 public:
  StreamRestore() : out_(std::cout.rdbuf()), err_(std::cerr.rdbuf()) {}
  ~StreamRestore() {
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
  }

 private:
  std::streambuf* out_;
  std::streambuf* err_;
};

std::string LastLine(const std::string& text) {
  size_t end = text.find_last_not_of('\n');
  if (end == std::string::npos) return "";
  const size_t begin = text.rfind('\n', end);
  return text.substr(begin == std::string::npos ? 0 : begin + 1, end + 1 - (begin + 1));
}

// Rank 0: every other rank's report; messages left over from executors are dropped.
std::vector<ExitReport> CollectReports() {
  std::vector<ExitReport> reports(Size());
  std::vector<bool> got(Size(), false);
  int missing = Size() - 1;
  Message message;
  while (missing > 0) {
    if (!TryReceive(message, MPI_ANY_SOURCE)) {
      std::this_thread::sleep_for(kSettlePoll);
      continue;
    }
    if (message.tag != kTagExit || got[message.source]) continue;
    reports[message.source] = DecodeExit(message.bytes);
    got[message.source] = true;
    --missing;
  }
  return reports;
}

// Rank > 0: rank 0's report (kept by Serve, or received now; anything else is dropped).
ExitReport CoordinatorReport(std::optional<ExitReport>& kept) {
  Message message;
  while (!kept) {
    if (!TryReceive(message, 0))
      std::this_thread::sleep_for(kSettlePoll);
    else if (message.tag == kTagExit)
      kept = DecodeExit(message.bytes);
  }
  return *kept;
}

void PrintPrefixed(int rank, const std::string& text) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    std::fprintf(stderr, "rank %d: %s\n", rank, line.c_str());
  std::fflush(stderr);
}

}  // namespace

}  // namespace mpi_detail

int MpiSession::RunRank(const std::function<int()>& body) {
  using namespace mpi_detail;
  CheckMpiThread("MpiSession::RunRank");
  std::ostringstream captured;
  NullBuffer discard;
  int code = 0;
  {
    StreamRestore restore;
    TeeBuffer tee(std::cerr.rdbuf(), captured.rdbuf());
    if (rank_ > 0) {
      std::cout.rdbuf(&discard);
      std::cerr.rdbuf(captured.rdbuf());
    } else {
      std::cerr.rdbuf(&tee);
    }
    try {
      code = body();
    } catch (const std::exception& e) {  // the commands catch their errors: this is a bug
      AbortJob(std::string("internal error: ") + e.what());
    }
    std::cout.flush();
    std::cerr.flush();
  }
  if (size_ == 1) return code;
  const ExitReport mine{code, LastLine(captured.str())};
  Outbox outbox;
  if (rank_ == 0) {
    for (int r = 1; r < size_; ++r) outbox.Send(r, kTagExit, EncodeExit(mine));
    CollectReports();  // ranks > 0 judge for themselves; this only waits for them
  } else {
    outbox.Send(0, kTagExit, EncodeExit(mine));
    const ExitReport coordinator = CoordinatorReport(CoordinatorExitSlot());
    const bool same = coordinator.code == mine.code && coordinator.line == mine.line;
    if (code != 0 && !same) PrintPrefixed(rank_, captured.str());
  }
  outbox.Flush();
  return code;
}

}  // namespace wt
