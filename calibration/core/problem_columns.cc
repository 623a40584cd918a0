// The finite-difference Jacobian of CalibrationProblem: its model columns on the problem's
// threads or as tasks of a column executor (study/executor.h: MPI ranks under mpirun).
//
// With an executor, a model column is a request (u, j, step, band_hz as raw doubles) that any
// process answers with ColumnTask: the same perturbation and the same Evaluate as the local
// column, so the residuals, sent back as raw doubles, are the serial run's bit for bit, and the
// difference (r_j - r0) / step is taken here as there. The coordinator then keeps the books as
// the serial run (threads = 1) does, column by column in order: the model run's count and cache
// entry (NoteRemoteModelRun: a cache entry of the key alone, computed unseen if a later
// evaluation asks for it), then the evaluation's record (cost, status, its wall time on the
// worker). The nuisance columns (offset, gain: the cached run at u) stay local, in their place.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <thread>

#include "core/problem.h"
#include "core/wire.h"

namespace wt::calib {
namespace {

// What ColumnTask answers, decoded.
struct ColumnResult {
  bool model_run = false;  // Evaluate ran the model (u was inside the bounds)
  bool model_ok = false, model_interrupted = false;
  std::string model_error;
  double cost = NAN, wall_s = 0.0;
  std::string status;
};

ColumnResult DecodeColumn(const std::string& bytes, std::span<double> residuals) {
  WireReader in(bytes);
  ColumnResult r;
  const auto flags = in.Get<uint8_t>();
  r.model_run = flags & 1;
  r.model_ok = flags & 2;
  r.model_interrupted = flags & 4;
  r.model_error = in.GetText();
  r.cost = in.Get<double>();
  r.wall_s = in.Get<double>();
  r.status = in.GetText();
  in.GetRaw(residuals);
  return r;
}

}  // namespace

std::string CalibrationProblem::ColumnTask(const std::string& request) const {
  const auto start = std::chrono::steady_clock::now();
  const int n = num_parameters(), m = num_residuals();
  WireReader in(request);
  std::vector<double> perturbed(n);
  in.GetRaw(perturbed);
  const auto j = in.Get<int32_t>();
  const double step = in.Get<double>(), band_hz = in.Get<double>();
  perturbed[j] += step;  // as Jacobian's local column
  std::vector<double> residuals(m, 0.0);
  std::string status;
  std::shared_ptr<const ModelOutputs> model;
  const double cost =
      Evaluate(perturbed, residuals, band_hz, &CalibrationProblem::ComputeModel, &status, &model);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string bytes;
  Put(bytes, static_cast<uint8_t>((model ? 1 : 0) | (model && model->ok ? 2 : 0) |
                                  (model && model->interrupted ? 4 : 0)));
  PutText(bytes, model ? model->error : std::string());
  Put(bytes, cost);
  Put(bytes, wall);
  PutText(bytes, status);
  bytes.append(reinterpret_cast<const char*>(residuals.data()), residuals.size() * sizeof(double));
  return bytes;
}

void CalibrationProblem::NoteRemoteModelRun(const std::vector<double>& model_values, bool ok,
                                            const std::string& error) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (cache_.count(model_values)) return;  // the serial run would have had it cached
  auto entry = std::make_shared<ModelOutputs>();
  entry->ok = ok;
  entry->error = error;
  entry->remote = true;
  CountAndCacheRun(model_values, std::move(entry));
}

std::vector<CalibrationProblem::ModelRun> CalibrationProblem::model_runs() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return model_runs_;
}

void CalibrationProblem::Adopt(const std::vector<EvaluationRecord>& records,
                               const std::vector<ModelRun>& runs) const {
  for (const ModelRun& run : runs)
    if (!run.interrupted) NoteRemoteModelRun(run.model_values, run.ok, run.error);
  std::lock_guard<std::mutex> lock(mutex_);
  for (EvaluationRecord r : records) {
    r.index = static_cast<long>(log_.size());
    if (r.status != "ok") ++failures_;
    log_.push_back(std::move(r));
  }
}

std::vector<std::string> CalibrationProblem::MapModelColumns(std::span<const double> u,
                                                             const std::vector<double>& step,
                                                             double band_hz) const {
  std::vector<int> columns;
  std::vector<std::string> requests;
  for (int j = 0; j < num_parameters(); ++j) {
    if (parameters_[j].kind != ParameterInfo::Kind::kModel) continue;
    std::string request;
    request.append(reinterpret_cast<const char*>(u.data()), u.size_bytes());
    Put(request, static_cast<int32_t>(j));
    Put(request, step[j]);
    Put(request, band_hz);
    columns.push_back(j);
    requests.push_back(std::move(request));
  }
  std::vector<std::string> results(num_parameters());
  column_executor_->Map(requests, [&](size_t task, std::string&& result) {
    results[columns[task]] = std::move(result);
  });
  return results;
}

bool CalibrationProblem::Jacobian(std::span<const double> u, std::span<const double> r0,
                                  std::span<double> jacobian, std::string* error,
                                  double band_hz) const {
  const int n = num_parameters(), m = num_residuals();
  // Steps: a fraction of each parameter's range (in optimiser coordinates), inwards at the
  // upper bound. With the default 1e-4 this is far above the simulator's noise (~1e-10).
  std::vector<double> step(n);
  for (int j = 0; j < n; ++j) {
    const ParameterInfo& p = parameters_[j];
    step[j] = spec_.optimizer.fd_relative_step * (p.upper - p.lower);
    if (u[j] + step[j] > p.upper) step[j] = -step[j];
  }
  // Model columns in parallel (each is a full simulation); nuisance columns reuse u's run.
  std::vector<std::string> errors(n);
  std::vector<char> ok(n, 1);
  auto difference = [&](int j, std::span<double> col) {
    for (int i = 0; i < m; ++i) col[i] = (col[i] - r0[i]) / step[j];
  };
  auto column = [&](int j) {
    std::vector<double> perturbed(u.begin(), u.end());
    perturbed[j] += step[j];
    std::span<double> col(jacobian.data() + static_cast<size_t>(j) * m, m);
    if (!Residuals(perturbed, col, &errors[j], "jacobian", band_hz)) {
      ok[j] = 0;
      return;
    }
    difference(j, col);
  };
  if (column_executor_) {
    const std::vector<std::string> results = MapModelColumns(u, step, band_hz);
    for (int j = 0; j < n; ++j) {
      if (parameters_[j].kind != ParameterInfo::Kind::kModel) {
        column(j);
        continue;
      }
      std::vector<double> perturbed(u.begin(), u.end());
      perturbed[j] += step[j];
      std::span<double> col(jacobian.data() + static_cast<size_t>(j) * m, m);
      ColumnResult r;
      if (results[j].empty())  // Map stopped handing out columns: interrupted
        r.status = "interrupted";
      else
        r = DecodeColumn(results[j], col);
      if (r.model_run && !r.model_interrupted)
        NoteRemoteModelRun(ModelValues(perturbed), r.model_ok, r.model_error);
      Record(perturbed, r.status == "ok" ? r.cost : NAN, r.status, r.wall_s, "jacobian");
      if (r.status != "ok") {
        ok[j] = 0;
        errors[j] = r.status;
        continue;
      }
      difference(j, col);
    }
  } else {
    std::atomic<int> next{0};
    auto worker = [&] {
      for (int j = next++; j < n; j = next++) column(j);
    };
    const int pool_size = std::min(threads_, n);
    std::vector<std::thread> pool;
    for (int t = 1; t < pool_size; ++t) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();
  }
  for (int j = 0; j < n; ++j) {
    if (!ok[j]) {
      if (error) *error = parameters_[j].name + " column: " + errors[j];
      return false;
    }
  }
  return true;
}

}  // namespace wt::calib
