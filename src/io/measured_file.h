// Measured traces and FRFs from CSV, MATLAB .mat or HDF5 files: one entry point for the
// calibration (docs/calibration.md, "Measured data formats"). CSV goes to io/trace_csv.h and
// io/frf_csv.h unchanged; .mat (v5, v7 and v7.3, through matio) and HDF5 files are read by
// variable or dataset path into the same Trace and FrfTable.
//
// Conventions for .mat and HDF5:
//  * a channel is a real vector (1xN, Nx1 or 1-D; any real numeric class, converted to double)
//    named by `variable`: a .mat variable, optionally a field of a 1x1 struct ("meas.s8"), or
//    an HDF5 dataset path ("/sensors/s8");
//  * the time is a vector (`time`, in s), or a sample rate and a start time: t_i = start_s +
//    i / rate_hz. rate_hz and start_s come from the request or, in HDF5, from attributes of the
//    same names on each channel's dataset (start_s defaults to 0); a value given in both must
//    agree;
//  * the unit comes from the request or, in HDF5, from an attribute `unit` (or `units`) of the
//    dataset; given in both, they must agree; a time or frequency attribute must be s or Hz;
//  * an FRF is a complex vector (matio's complex split; h5py's compound {r, i} or
//    {real, imag}) with a real frequency vector (Hz, strictly increasing, > 0).
// Every error is an InputError(file, variable, reason) on one line.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "io/frf_csv.h"
#include "io/trace_csv.h"

namespace wt {

enum class MeasuredFormat { kAuto, kCsv, kMat, kHdf5 };

// `format`, or for kAuto the format of the extension (.mat; .h5, .hdf5; any case); any other
// name is a CSV, as every trace was before the other formats.
MeasuredFormat ResolveMeasuredFormat(MeasuredFormat format, const std::string& file);

struct MeasuredChannelRequest {
  std::string name;      // the Trace channel's name (the spec's column)
  std::string variable;  // variable or dataset path; empty: `name`
  std::string unit;      // empty: the file's attribute
};

struct MeasuredTraceRequest {
  std::string file;
  MeasuredFormat format = MeasuredFormat::kAuto;
  std::string time;  // time vector's variable or dataset; empty: a sample rate
  std::optional<double> rate_hz, start_s;
  std::vector<MeasuredChannelRequest> channels;  // ignored for CSV (the header names them)
  size_t max_samples = 5'000'000;                // per vector, as TraceCsvOptions::max_rows
  std::uintmax_t max_file_bytes = std::uintmax_t{2} << 30;  // 2 GiB, checked before opening
};

// Reads a trace (CSV: ReadTraceCsv(file), the other fields unused). Throws InputError.
Trace ReadMeasuredTrace(const MeasuredTraceRequest& request);

struct MeasuredFrfRequest {
  std::string file;
  MeasuredFormat format = MeasuredFormat::kAuto;
  std::string id;                  // the FrfSeries id (the spec's column)
  std::string variable;            // the complex FRF's variable or dataset path; empty: `id`
  std::string frequency;           // the frequency vector's variable or dataset path (required)
  std::string unit;                // m/N, m/s/N or m/s^2/N; empty: the file's attribute
  size_t max_samples = 1'000'000;  // as FrfCsvOptions::max_rows
  std::uintmax_t max_file_bytes = std::uintmax_t{256} << 20;  // 256 MiB
};

// Reads one FRF (CSV: ReadFrfCsv(file), every FRF of the file). Throws InputError.
FrfTable ReadMeasuredFrf(const MeasuredFrfRequest& request);

}  // namespace wt
