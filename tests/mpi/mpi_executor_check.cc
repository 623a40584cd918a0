// The MPI executor (mpi/mpi_executor.h) under mpirun: `mpirun -n 3 wheeltrack_mpi_check`.
// Without arguments: the checks below, exit 0 on every rank when all hold. Other modes:
//   --bench          per-task overhead, efficiency on 20 ms tasks, idle CPU of the polling
//   --bench-cpu      wall time of 40 compute tasks of ~20 ms (speed-up of -n 2 over -n 1)
//   --init-anyway    opens an MpiSession without a launcher (the control of no_launcher_check.sh)
//   --launcher       prints StartedByMpiLauncher()
//   --exit-same      every rank fails with the same error (rank_errors_check.sh)
//   --exit-rank2     only rank 2 fails, before its executor, while rank 0 maps
//   --exit-rank2-alone  only rank 2 fails, no executor
//   --throw          the handler throws on rank 1
//   --interrupt-demo 200 tasks of 0.3 s (3 s on rank 0): signal mpirun, see what returns
#include <mpi.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "base/interrupt.h"
#include "mpi/mpi_executor.h"

namespace {

using Clock = std::chrono::steady_clock;
int g_failures = 0;
int g_rank = 0;

void Check(bool ok, const std::string& what) {
  if (ok) return;
  ++g_failures;
  std::fprintf(stderr, "rank %d: FAILED: %s\n", g_rank, what.c_str());
}

std::string U64(uint64_t v) { return std::string(reinterpret_cast<const char*>(&v), sizeof v); }
uint64_t ReadU64(const std::string& s, size_t at) {
  uint64_t v = 0;
  std::memcpy(&v, s.data() + at, sizeof v);
  return v;
}

// A deterministic floating-point computation of `iterations` steps from the request's seed: the
// result's bytes must be the same whichever rank computes it.
std::string Compute(const std::string& request) {
  const uint64_t seed = ReadU64(request, 0), iterations = ReadU64(request, 8);
  double x = 0.1 + 1e-3 * static_cast<double>(seed), y = 1.0;
  for (uint64_t i = 0; i < iterations; ++i) {
    x = std::sin(x) * 1.7 + std::sqrt(y) * 1e-3;
    y = std::fma(y, 0.999, x * x);
  }
  return U64(seed) + std::string(reinterpret_cast<const char*>(&x), sizeof x) +
         std::string(reinterpret_cast<const char*>(&y), sizeof y);
}

std::vector<std::string> ComputeRequests(size_t n) {
  std::vector<std::string> requests;
  for (size_t i = 0; i < n; ++i) requests.push_back(U64(i) + U64(2000 + 20000 * (i % 3)));
  return requests;
}

// Handler of the checks: request = kind (u64) + argument.
//  0: Compute;  1: sleep arg ms (x10 on rank 0), result = rank;  2: `arg` bytes of a pattern.
std::string Handler(const std::string& request) {
  const uint64_t kind = ReadU64(request, 0);
  const std::string rest = request.substr(8);
  if (kind == 0) return Compute(rest);
  if (kind == 1) {
    const uint64_t ms = ReadU64(rest, 0) * (g_rank == 0 ? 10 : 1);
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    return U64(static_cast<uint64_t>(g_rank));
  }
  std::string big(ReadU64(rest, 0), '\0');
  for (size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>((i * 31 + 7) % 251);
  return big;
}

std::vector<std::string> Prefixed(uint64_t kind, const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (const std::string& a : args) out.push_back(U64(kind) + a);
  return out;
}

void CheckMatchesThreads(wt::Executor& executor) {
  const std::vector<std::string> requests = Prefixed(0, ComputeRequests(60));
  std::vector<std::string> mpi(requests.size()), threads(requests.size());
  std::vector<int> seen(requests.size(), 0);
  const size_t given = executor.Map(requests, [&](size_t i, std::string&& r) {
    Check(i < requests.size(), "index in range");
    if (i < requests.size()) ++seen[i], mpi[i] = std::move(r);
  });
  wt::MakeThreadExecutor(Handler, 2)->Map(requests, [&](size_t i, std::string&& r) {
    threads[i] = r;
  });
  Check(given == requests.size(), "Map returns the count of results");
  for (size_t i = 0; i < requests.size(); ++i) {
    Check(seen[i] == 1, "task " + std::to_string(i) + " delivered exactly once");
    Check(mpi[i] == threads[i], "task " + std::to_string(i) + " equals the thread executor's");
    Check(mpi[i].size() == 24 && ReadU64(mpi[i], 0) == i,
          "task " + std::to_string(i) + " carries its own seed");
  }
}

// Ranks > 0 take more of the tasks that are 10x slower on rank 0; every rank computes some.
void CheckBalance(wt::Executor& executor) {
  std::vector<std::string> args;
  for (int i = 0; i < 40; ++i) args.push_back(U64(i % 4 == 0 ? 20 : 2));
  std::vector<int> per_rank(executor.processes(), 0);
  executor.Map(Prefixed(1, args), [&](size_t, std::string&& r) {
    const uint64_t rank = ReadU64(r, 0);
    Check(rank < per_rank.size(), "rank of a result");
    if (rank < per_rank.size()) ++per_rank[rank];
  });
  std::string counts;
  for (int c : per_rank) counts += std::to_string(c) + " ";
  std::fprintf(stderr, "balance (tasks per rank): %s\n", counts.c_str());
  for (size_t r = 0; r < per_rank.size(); ++r)
    Check(per_rank[r] > 0, "rank " + std::to_string(r) + " computed some tasks");
  for (size_t r = 1; r < per_rank.size(); ++r)
    Check(per_rank[r] > per_rank[0], "rank " + std::to_string(r) + " took more than slow rank 0");
}

void CheckLargeAndEmpty(wt::Executor& executor) {
  constexpr uint64_t kBig = 8u << 20;  // 8 MiB: far above the eager limit
  const std::vector<std::string> requests = Prefixed(2, {U64(kBig), U64(kBig), U64(3)});
  std::vector<std::string> got(requests.size());
  executor.Map(requests, [&](size_t i, std::string&& r) { got[i] = std::move(r); });
  const std::string expected = Handler(requests[0]);
  Check(got[0] == expected && got[1] == expected, "8 MiB results travel intact");
  Check(got[2] == Handler(requests[2]), "a 3-byte result");
  bool called = false;
  const size_t none = executor.Map({}, [&](size_t, std::string&&) { called = true; });
  Check(none == 0 && !called, "zero tasks: no result, returns 0");
}

// Once interrupted (here: SIGINT at the 5th result), Map hands out nothing more, collects the
// tasks it gave out (one per worker, and one queued on each other rank) and returns.
void CheckInterrupt(wt::Executor& executor) {
  wt::InstallInterruptHandler();
  const std::vector<std::string> requests = Prefixed(1, std::vector<std::string>(60, U64(5)));
  size_t got = 0;
  const size_t given = executor.Map(requests, [&](size_t, std::string&&) {
    if (++got == 5) std::raise(SIGINT);
  });
  Check(wt::InterruptRequested(), "SIGINT sets the flag");
  Check(given == got, "Map counts what it gave");
  const size_t out = executor.workers() + (executor.processes() - 1);  // kQueuedPerRank
  Check(given >= 5 && given <= 5 + out,
        "interrupted: the running tasks only, got " + std::to_string(given));
  wt::ClearInterrupt();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

// A sink that throws leaves tasks running on every rank; the next Map must not see their results.
void CheckSinkThrows(wt::Executor& executor) {
  const std::vector<std::string> requests = Prefixed(1, std::vector<std::string>(30, U64(5)));
  bool threw = false;
  try {
    executor.Map(requests, [](size_t, std::string&&) { throw std::runtime_error("sink"); });
  } catch (const std::runtime_error&) {
    threw = true;
  }
  Check(threw, "the sink's exception leaves Map");
  CheckMatchesThreads(executor);  // exactly once, right bytes: no stale result slips in
}

int RunChecks() {
  {
    std::unique_ptr<wt::Executor> executor = wt::MakeMpiExecutor(Handler, 1);
    Check(executor->coordinator() == (g_rank == 0), "coordinator() is rank 0");
    if (executor->coordinator()) {
      CheckMatchesThreads(*executor);
      if (executor->processes() > 1) CheckBalance(*executor);
      CheckLargeAndEmpty(*executor);
      CheckInterrupt(*executor);
      CheckSinkThrows(*executor);
      CheckMatchesThreads(*executor);  // a later Map on the same executor
    } else {
      executor->Serve();  // returns when rank 0 destroys its executor
    }
  }
  {  // A second executor, with 2 threads per rank.
    std::unique_ptr<wt::Executor> executor = wt::MakeMpiExecutor(Handler, 2);
    Check(executor->workers() == 2 * executor->processes(), "workers() = threads x ranks");
    if (executor->coordinator())
      CheckMatchesThreads(*executor);
    else
      executor->Serve();
  }
  int failures = 0;
  MPI_Allreduce(&g_failures, &failures, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  if (g_rank == 0) std::fprintf(stderr, "%d checks failed over all ranks\n", failures);
  return failures == 0 ? 0 : 1;
}

double CpuSeconds() {
  rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Sleep tasks: no CPU of their own, so the CPU a rank uses is its polling.
std::string SleepHandler(const std::string& request) {
  std::this_thread::sleep_for(std::chrono::microseconds(ReadU64(request, 0)));
  return request;
}

int RunBench() {
  std::unique_ptr<wt::Executor> executor = wt::MakeMpiExecutor(SleepHandler, 1);
  const double cpu_start = CpuSeconds();
  if (!executor->coordinator()) {
    executor->Serve();
    std::fprintf(stderr, "rank %d: CPU %.3f s over the bench\n", g_rank, CpuSeconds() - cpu_start);
    return 0;
  }
  const int ranks = executor->processes();
  const auto run = [&](size_t n, uint64_t us) {
    const std::vector<std::string> requests(n, U64(us));
    const auto start = Clock::now();
    const double cpu = CpuSeconds();
    executor->Map(requests, [](size_t, std::string&&) {});
    return std::pair{Seconds(start), CpuSeconds() - cpu};
  };
  run(30, 0);  // every rank's hello
  const auto [empty_s, empty_cpu] = run(2000, 0);
  std::fprintf(stderr, "2000 empty tasks over %d ranks: %.4f s, %.0f tasks/s (rank 0 takes most)\n",
               ranks, empty_s, 2000 / empty_s);
  const auto [short_s, short_cpu] = run(2000, 1000);
  std::fprintf(stderr, "2000 tasks of 1 ms over %d ranks: %.3f s, %.0f us per task over 1 ms\n",
               ranks, short_s, 1e6 * (short_s * ranks / 2000 - 1e-3));
  const size_t tasks = 50 * ranks;
  const auto [work_s, work_cpu] = run(tasks, 20000);
  const double ideal = tasks * 0.020 / ranks;
  std::fprintf(stderr, "%zu tasks of 20 ms over %d ranks: %.3f s, ideal %.3f s, overhead %.2f%%\n",
               tasks, ranks, work_s, ideal, 100 * (work_s / ideal - 1));
  const auto thread_start = Clock::now();
  wt::MakeThreadExecutor(SleepHandler, ranks)
      ->Map(std::vector<std::string>(tasks, U64(20000)), [](size_t, std::string&&) {});
  const double thread_s = Seconds(thread_start);
  std::fprintf(stderr, "the same on %d threads of one process: %.3f s, overhead %.2f%%\n", ranks,
               thread_s, 100 * (thread_s / ideal - 1));
  const double quiet_cpu = CpuSeconds();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  std::fprintf(stderr, "rank 0 outside Map for 1 s (MPI's own threads): CPU %.4f s\n",
               CpuSeconds() - quiet_cpu);
  const auto [idle_s, idle_cpu] = run(ranks, 2000000);
  std::fprintf(stderr, "%d tasks sleeping 2 s: rank 0 CPU %.4f s in %.2f s (%.2f%% of a core)\n",
               ranks, idle_cpu, idle_s, 100 * idle_cpu / idle_s);
  return 0;
}

std::string SpinHandler(const std::string& request) { return Compute(request); }

int RunBenchCpu() {
  std::unique_ptr<wt::Executor> executor = wt::MakeMpiExecutor(SpinHandler, 1);
  if (!executor->coordinator()) {
    executor->Serve();
    return 0;
  }
  std::vector<std::string> requests;
  for (uint64_t i = 0; i < 40; ++i) requests.push_back(U64(i) + U64(400000));
  const auto one = Clock::now();
  SpinHandler(requests[0]);
  const double task_s = Seconds(one);
  const auto start = Clock::now();
  executor->Map(requests, [](size_t, std::string&&) {});
  std::fprintf(stderr, "40 compute tasks of %.1f ms over %d ranks: %.3f s\n", 1e3 * task_s,
               executor->processes(), Seconds(start));
  const auto threads = Clock::now();  // the reference: as many threads of this process
  wt::MakeThreadExecutor(SpinHandler, executor->processes())
      ->Map(requests, [](size_t, std::string&&) {});
  std::fprintf(stderr, "the same on %d threads of one process: %.3f s\n", executor->processes(),
               Seconds(threads));
  return 0;
}

// Rank 2 fails before its executor (an input only it cannot read); rank 0 maps.
int ExitRank2() {
  if (g_rank == 2) {
    std::cerr << "wheeltrack: error: only rank 2 cannot read it\n";
    return 2;
  }
  std::unique_ptr<wt::Executor> executor = wt::MakeMpiExecutor(Handler, 1);
  if (!executor->coordinator()) {
    executor->Serve();
    return 0;
  }
  executor->Map(Prefixed(0, ComputeRequests(6)), [](size_t, std::string&&) {});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "--launcher") {
    std::printf("%s\n", wt::StartedByMpiLauncher() ? "launcher" : "no launcher");
    return 0;
  }
  if (mode != "--init-anyway" && !wt::StartedByMpiLauncher()) {
    std::fprintf(stderr, "start me with mpirun\n");
    return 1;
  }
  wt::MpiSession session(&argc, &argv);
  g_rank = session.rank();
  if (mode == "--init-anyway") return 0;
  if (mode == "--pml") {  // the PML the session left for MPI_Init (pml_choice_check.sh)
    const char* pml = std::getenv("OMPI_MCA_pml");
    if (g_rank == 0) std::printf("%s\n", pml != nullptr ? pml : "(unset)");
    return 0;
  }
  wt::SetExecutorFactory(&wt::MakeMpiExecutor);
  if (mode == "--bench") return RunBench();
  if (mode == "--bench-cpu") return RunBenchCpu();
  if (mode == "--exit-same")
    return session.RunRank([] {
      std::cout << "normal output\n";
      std::cerr << "wheeltrack: error: the same on every rank\n";
      return 2;
    });
  if (mode == "--exit-rank2") return session.RunRank(ExitRank2);
  if (mode == "--throw")  // a handler that breaks its contract on rank 1
    return session.RunRank([] {
      auto executor = wt::MakeMpiExecutor(
          [](const std::string& request) -> std::string {
            if (g_rank == 1) throw std::runtime_error("boom");
            return Handler(request);
          },
          1);
      if (!executor->coordinator()) return executor->Serve(), 0;
      executor->Map(Prefixed(1, std::vector<std::string>(20, U64(5))),
                    [](size_t, std::string&&) {});
      return 0;
    });
  if (mode == "--interrupt-demo") {  // signal mpirun by hand: what do the ranks see?
    wt::InstallInterruptHandler();
    auto executor = wt::MakeMpiExecutor(Handler, 1);
    if (!executor->coordinator()) {
      executor->Serve();
      std::fprintf(stderr, "rank %d: Serve returned\n", g_rank);
      return 0;
    }
    const auto start = Clock::now();
    const size_t n = executor->Map(Prefixed(1, std::vector<std::string>(200, U64(300))),
                                   [](size_t, std::string&&) {});
    std::fprintf(stderr, "rank 0: Map returned %zu of 200 after %.2f s, interrupted %d\n", n,
                 Seconds(start), wt::InterruptRequested());
    return 130;
  }
  if (mode == "--exit-rank2-alone")  // no executor: every rank reaches the end of its command
    return session.RunRank([] {
      if (g_rank != 2) return 0;
      std::cerr << "wheeltrack: error: only rank 2 cannot write it\n";
      return 2;
    });
  return RunChecks();
}
