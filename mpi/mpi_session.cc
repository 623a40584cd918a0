// The MPI session, the launcher's detection and the settling of a rank's exit
// (mpi/mpi_executor.h), and the message helpers of mpi_wire.h.
#include <sched.h>

#include <chrono>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <thread>
#include <utility>

#include "mpi/mpi_executor.h"
#include "mpi/mpi_wire.h"

namespace wt {
namespace mpi_detail {
namespace {

bool g_open = false;
int g_rank = 0;
int g_size = 1;
int g_local_size = 1;  // ranks on this node
MPI_Comm g_comm = MPI_COMM_NULL;
std::optional<ExitReport> g_coordinator_exit;

constexpr auto kSettlePoll = std::chrono::microseconds(500);  // ends of commands: not hot

void PutU64(std::string& bytes, uint64_t value) {
  char raw[sizeof value];
  std::memcpy(raw, &value, sizeof value);
  bytes.append(raw, sizeof value);
}

}  // namespace

MPI_Comm Comm() { return g_comm; }
int Rank() { return g_rank; }
int Size() { return g_size; }

void CheckMpiThread(const char* what) {
  int main_thread = 0;
  if (g_open) MPI_Is_thread_main(&main_thread);
  if (!main_thread)
    throw std::logic_error(std::string(what) +
                           ": needs an open MpiSession and its thread (MPI_THREAD_FUNNELED)");
}

int DefaultThreadsPerRank() {
  const int machine = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  cpu_set_t set;
  CPU_ZERO(&set);
  int cpus = sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : machine;
  if (cpus >= machine) cpus = machine / std::max(1, g_local_size);
  return std::max(1, cpus);
}

void AppendTrailer(std::string& bytes, Trailer trailer) {
  PutU64(bytes, trailer.first);
  PutU64(bytes, trailer.second);
}

Trailer TakeTrailer(std::string& bytes) {
  Trailer trailer;
  if (bytes.size() < 2 * sizeof(uint64_t)) AbortJob("internal error: a message without trailer");
  const size_t at = bytes.size() - 2 * sizeof(uint64_t);
  std::memcpy(&trailer.first, bytes.data() + at, sizeof(uint64_t));
  std::memcpy(&trailer.second, bytes.data() + at + sizeof(uint64_t), sizeof(uint64_t));
  bytes.resize(at);
  return trailer;
}

bool TryReceive(Message& message, int source) {
  int flag = 0;
  MPI_Message handle;
  MPI_Status status;
  MPI_Improbe(source, MPI_ANY_TAG, g_comm, &flag, &handle, &status);
  if (!flag) return false;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  message.source = status.MPI_SOURCE;
  message.tag = status.MPI_TAG;
  message.bytes.resize(static_cast<size_t>(count));
  MPI_Mrecv(message.bytes.data(), count, MPI_BYTE, &handle, MPI_STATUS_IGNORE);
  return true;
}

void Outbox::Send(int destination, int tag, std::string bytes) {
  if (bytes.size() > static_cast<size_t>(INT_MAX))
    AbortJob("a task's request or result of " + std::to_string(bytes.size()) +
             " bytes: MPI messages here are limited to 2 GiB");
  Pending& sent = pending_.emplace_back();
  sent.bytes = std::move(bytes);
  MPI_Isend(sent.bytes.data(), static_cast<int>(sent.bytes.size()), MPI_BYTE, destination, tag,
            g_comm, &sent.request);
}

void Outbox::Progress() {
  for (auto it = pending_.begin(); it != pending_.end();) {
    int done = 0;
    MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
    it = done ? pending_.erase(it) : std::next(it);
  }
}

void Outbox::Flush() {
  for (Progress(); !empty(); Progress()) std::this_thread::sleep_for(kSettlePoll);
}

void AbortPrinting(const std::string& line) {
  std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
  MPI_Abort(g_open ? MPI_COMM_WORLD : MPI_COMM_SELF, 3);
  std::_Exit(3);  // MPI_Abort does not return; in case it does
}

void AbortJob(const std::string& message) {
  AbortPrinting("rank " + std::to_string(g_rank) + ": wheeltrack: " + message);
}

std::string EncodeExit(const ExitReport& report) {
  std::string bytes = report.line;
  AppendTrailer(bytes, {static_cast<uint64_t>(static_cast<uint32_t>(report.code)), 0});
  return bytes;
}

ExitReport DecodeExit(const std::string& bytes) {
  std::string line = bytes;
  const Trailer trailer = TakeTrailer(line);
  return {static_cast<int>(static_cast<int32_t>(trailer.first)), std::move(line)};
}

void KeepCoordinatorExit(ExitReport report) { g_coordinator_exit = std::move(report); }
std::optional<ExitReport>& CoordinatorExitSlot() { return g_coordinator_exit; }

void AbortOnEarlyExit(int source, const std::string& bytes) {
  const ExitReport report = DecodeExit(bytes);
  AbortPrinting("rank " + std::to_string(source) + ": " +
                (report.line.empty() ? "wheeltrack: its command ended (exit code " +
                                           std::to_string(report.code) + ") without serving"
                                     : report.line));
}

}  // namespace mpi_detail

bool StartedByMpiLauncher() {
  for (const char* name :
       {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "MPI_LOCALNRANKS"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

namespace {

// The PML OpenMPI's parameter files choose: the files of its list (OMPI_MCA_mca_base_param_files,
// else the user's, then the system's in WHEELTRACK_OMPI_SYSCONFDIR), of which the first with
// a `pml = ...` line wins (OpenMPI reads the list from its end), and in it the last such line.
// "" if none has one; nullopt if the system's file is not known (a build without ompi_info).
std::optional<std::string> PmlOfParameterFiles() {
  const char* list = std::getenv("OMPI_MCA_mca_base_param_files");
  if (list == nullptr) list = std::getenv("OMPI_MCA_mca_param_files");
  std::string files = list != nullptr ? list : "";
  if (list == nullptr) {
    if (std::string(WHEELTRACK_OMPI_SYSCONFDIR).empty()) return std::nullopt;
    if (const char* home = std::getenv("HOME"))
      files = std::string(home) + "/.openmpi/mca-params.conf,";
    files += WHEELTRACK_OMPI_SYSCONFDIR "/openmpi-mca-params.conf";
  }
  constexpr const char* kBlanks = " \t\r";
  std::stringstream names(files);
  for (std::string name; std::getline(names, name, ',');) {
    std::ifstream file(name);
    std::optional<std::string> value;
    for (std::string line; std::getline(file, line);) {
      const size_t key = line.find_first_not_of(kBlanks), eq = line.find('=');
      if (key == std::string::npos || line[key] == '#' || eq == std::string::npos) continue;
      const size_t key_end = line.find_last_not_of(kBlanks, eq - 1);
      if (key_end == std::string::npos || line.compare(key, key_end + 1 - key, "pml") != 0)
        continue;
      const size_t from = line.find_first_not_of(kBlanks, eq + 1);
      value = from == std::string::npos
                  ? ""
                  : line.substr(from, line.find_last_not_of(kBlanks) + 1 - from);
    }
    if (value) return value;
  }
  return "";
}

// OpenMPI on one node with no PML chosen: ob1 (shared memory through vader). Debian's default,
// `pml = ^ucx`, leaves it to pick between ob1 and cm, and cm's probes of the PSM and PSM2
// transports (Omni-Path, TrueScale) waited 0.2 s of every run here (MPI_Init 0.25 s of wall,
// 0.04 s of CPU; 0.04 s with ob1), for messages of a few kB per point. A PML named by
// `--mca pml`, OMPI_MCA_pml or a parameter file (other than an exclusion that spares ob1) is
// obeyed; a job over several nodes is left alone.
void PreferOb1OnOneNode() {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  const char* local_size = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  if (size == nullptr || local_size == nullptr || std::strcmp(size, local_size) != 0) return;
  if (std::getenv("OMPI_MCA_pml") != nullptr) return;
  const std::optional<std::string> chosen = PmlOfParameterFiles();
  if (!chosen) return;
  if (!chosen->empty() && ((*chosen)[0] != '^' || chosen->find("ob1") != std::string::npos)) return;
  setenv("OMPI_MCA_pml", "ob1", /*overwrite=*/0);
}

}  // namespace

MpiSession::MpiSession(int* argc, char*** argv) {
  using namespace mpi_detail;
  if (g_open) throw std::logic_error("MpiSession: one per process");
  PreferOb1OnOneNode();
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw std::runtime_error("the MPI library gives no MPI_THREAD_FUNNELED (threads per rank)");
  }
  MPI_Comm_dup(MPI_COMM_WORLD, &g_comm);
  MPI_Comm_rank(g_comm, &g_rank);
  MPI_Comm_size(g_comm, &g_size);
  MPI_Comm node;
  MPI_Comm_split_type(g_comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &g_local_size);
  MPI_Comm_free(&node);
  rank_ = g_rank;
  size_ = g_size;
  g_open = true;
}

MpiSession::~MpiSession() {
  using namespace mpi_detail;
  MPI_Comm_free(&g_comm);
  MPI_Finalize();
  g_open = false;
  g_rank = 0;
  g_size = 1;
}

}  // namespace wt
