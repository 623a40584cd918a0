// libFuzzer target: bytes -> a well-formed .mat file (v5 or v7 compressed, written with
// matio's API) of fuzzed variables -> wt::ReadMeasuredTrace and wt::ReadMeasuredFrf.
//
// The bytes choose each variable's name, class (every numeric class, logical, char, struct),
// dimensions, complexity and values (raw bytes: any NaN or Inf; or a ramp, so that time vectors
// increase), then the request (variables, time or rate, unit). Expected outcomes: a Trace or
// FrfTable that keeps the promises of io/measured_file.h, or an InputError "file: ..." on one
// line (measured_fuzz_support.h). Corrupt .mat bytes are not fuzzed (matio's to handle).
#include <fuzzer/FuzzedDataProvider.h>
#include <matio.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "measured_fuzz_support.h"

namespace {

// Vector lengths: few, so that a time (or frequency) and its data often match. The first of
// each list is what an exhausted input gets: a usable value, so that short inputs read.
constexpr size_t kLengths[] = {40, 2, 5, 1, 0};
constexpr size_t kShortExtents[] = {1, 2, 3, 0};

const char* const kNames[] = {"time", "x", "y", "meas", "f"};
const char* const kPaths[] = {"time", "x", "y", "meas", "meas.x", "meas.y", "x.y", "f", ""};
const char* const kUnits[] = {"m/s^2", "g", "", "furlong", "m/N"};

struct ClassInfo {
  matio_classes class_type;
  matio_types data_type;
  size_t size;
};
const ClassInfo kClasses[] = {
    {MAT_C_DOUBLE, MAT_T_DOUBLE, 8}, {MAT_C_SINGLE, MAT_T_SINGLE, 4},
    {MAT_C_INT8, MAT_T_INT8, 1},     {MAT_C_UINT8, MAT_T_UINT8, 1},
    {MAT_C_INT16, MAT_T_INT16, 2},   {MAT_C_UINT16, MAT_T_UINT16, 2},
    {MAT_C_INT32, MAT_T_INT32, 4},   {MAT_C_UINT32, MAT_T_UINT32, 4},
    {MAT_C_INT64, MAT_T_INT64, 8},   {MAT_C_UINT64, MAT_T_UINT64, 8},
    {MAT_C_CHAR, MAT_T_UINT16, 2}};  // UTF-16 code units: matio writes v7.3 text as 16-bit

template <class T>
void Ramp(std::vector<uint8_t>& bytes, size_t n, double start, double step) {
  for (size_t i = 0; i < n; ++i) {
    const T value = static_cast<T>(start + step * static_cast<double>(i));
    std::memcpy(bytes.data() + i * sizeof(T), &value, sizeof(T));
  }
}

// n elements of `info`'s type: raw fuzz bytes, or a small increasing ramp.
std::vector<uint8_t> Elements(FuzzedDataProvider& in, const ClassInfo& info, size_t n) {
  std::vector<uint8_t> bytes(n * info.size);
  if (in.ConsumeBool()) {
    const std::vector<uint8_t> raw = in.ConsumeBytes<uint8_t>(bytes.size());
    std::copy(raw.begin(), raw.end(), bytes.begin());
    return bytes;
  }
  const int start = in.ConsumeIntegralInRange<int>(0, 50),
            step = in.ConsumeIntegralInRange<int>(0, 3);
  if (info.data_type == MAT_T_DOUBLE) {
    Ramp<double>(bytes, n, start / 7.0, step / 3.0);
  } else if (info.data_type == MAT_T_SINGLE) {
    Ramp<float>(bytes, n, start / 7.0, step / 3.0);
  } else {
    for (size_t i = 0; i < n; ++i)
      bytes[i * info.size] = static_cast<uint8_t>((start + step * static_cast<int>(i)) & 0x7f);
  }
  return bytes;  // integers: the low byte (little-endian), enough to increase
}

matvar_t* Variable(FuzzedDataProvider& in, const char* name, int depth) {
  if (depth < 1 && in.ConsumeIntegralInRange<int>(0, 5) == 0) {  // a 1x1 (or 1x2) struct
    size_t dims[2] = {1, in.ConsumeBool() ? 1u : 2u};
    const char* const fields[] = {"x", "y", nullptr};  // null-terminated
    matvar_t* s = Mat_VarCreateStruct2(name, 2, dims, fields);
    if (!s) return nullptr;
    for (size_t k = 0; k < dims[1]; ++k)
      for (size_t j = 0; j < 2; ++j)
        Mat_VarSetStructFieldByName(s, fields[j], k, Variable(in, fields[j], depth + 1));
    return s;
  }
  const ClassInfo& info = kClasses[in.ConsumeIntegralInRange<size_t>(0, std::size(kClasses) - 1)];
  size_t dims[3] = {in.PickValueInArray(kShortExtents), in.PickValueInArray(kLengths), 2};
  if (in.ConsumeBool()) std::swap(dims[0], dims[1]);
  const int rank = in.ConsumeIntegralInRange<int>(0, 8) == 8 ? 3 : 2;
  size_t n = dims[0] * dims[1] * (rank == 3 ? dims[2] : 1);
  // Never complex and empty: matio 1.5.23's Mat_VarCreate then keeps the caller's split
  // pointer, and Mat_VarFree frees it (a writer-side quirk, not the reader's).
  const bool complex =
      n > 0 && info.class_type != MAT_C_CHAR && in.ConsumeIntegralInRange<int>(0, 3) == 0;
  const bool logical = info.class_type == MAT_C_UINT8 && in.ConsumeBool();
  std::vector<uint8_t> re = Elements(in, info, n),
                       im = complex ? Elements(in, info, n) : std::vector<uint8_t>{};
  mat_complex_split_t split{re.data(), im.data()};
  const int flags = (complex ? MAT_F_COMPLEX : 0) | (logical ? MAT_F_LOGICAL : 0);
  matvar_t* var =
      Mat_VarCreate(name, info.class_type, info.data_type, rank, dims,
                    complex ? static_cast<void*>(&split) : static_cast<void*>(re.data()), flags);
  if (var) return var;
  size_t empty[2] = {0, 0};  // never a null field in a struct
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, empty, nullptr, 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const wt::fuzz::InTarget in_target;
  FuzzedDataProvider in(data, size);
  // The request's choices from their own generator, seeded first: the file's content takes
  // the bytes that follow, and an exhausted input must not always name the same variables.
  std::minstd_rand choose(in.ConsumeIntegral<uint32_t>());
  static const wt::fuzz::ScratchFile scratch(".mat");
  const std::string& path = scratch.path();
  // v5 or v7 (zlib). Not v7.3: matio 1.5.23's v7.3 writer reads past the caller's buffer for
  // some variables (found by this fuzzer within seconds, in Mat_VarWrite -> H5Dwrite); v7.3
  // reading is tested on h5py's files (tests/io/measured_file_test.cc), and the reader's checks
  // after matio are the same for every version.
  const int version = in.ConsumeIntegralInRange<int>(0, 1);
  {
    mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
    if (!mat) return 0;
    const int count = in.ConsumeIntegralInRange<int>(1, 4);
    for (int v = 0; v < count; ++v) {
      matvar_t* var =
          Variable(in, kNames[in.ConsumeIntegralInRange<size_t>(0, std::size(kNames) - 1)], 0);
      if (!var) continue;
      Mat_VarWrite(mat, var, version == 1 ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE);
      Mat_VarFree(var);
    }
    Mat_Close(mat);
  }
  auto pick = [&](const auto& list) { return std::string(list[choose() % std::size(list)]); };
  wt::MeasuredTraceRequest trace;
  trace.file = path;
  trace.time = choose() % 2 ? pick(kPaths) : "";
  if (in.ConsumeBool()) trace.rate_hz = in.ConsumeFloatingPoint<double>();
  if (in.ConsumeBool()) trace.start_s = in.ConsumeFloatingPoint<double>();
  const int channels = 1 + static_cast<int>(choose() % 2);
  for (int c = 0; c < channels; ++c)
    trace.channels.push_back({pick(kNames), pick(kPaths), pick(kUnits)});
  wt::MeasuredFrfRequest frf;
  frf.file = path;
  frf.id = "H";
  frf.variable = pick(kPaths);
  frf.frequency = pick(kPaths);
  frf.unit = choose() % 2 ? "m/N" : pick(kUnits);
  wt::fuzz::ReadAndCheck(trace, frf);
  return 0;
}
