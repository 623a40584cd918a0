// libFuzzer target: bytes -> a well-formed HDF5 file (written with libhdf5's API) of fuzzed
// datasets -> wt::ReadMeasuredTrace and wt::ReadMeasuredFrf.
//
// The bytes choose each dataset's path (in groups or not), type (every integer and float
// width, fixed-length text, complex compounds {r, i} and {real, imag}, another compound, an
// enumeration), rank and extents (scalar, null, empty, vectors, matrices), values (raw bytes:
// any NaN or Inf; or a ramp, so that time vectors increase) and the attributes unit, units,
// rate_hz and start_s (text of either kind, numbers, arrays), then the request. Expected
// outcomes: a Trace or FrfTable that keeps the promises of io/measured_file.h, or an InputError
// "file: ..." on one line (measured_fuzz_support.h). Corrupt HDF5 bytes are not fuzzed.
#include <fuzzer/FuzzedDataProvider.h>
#include <hdf5.h>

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

const char* const kPaths[] = {"time", "x", "/g/x", "g", "f", "/g/h/y", "y", ""};
const char* const kUnits[] = {"m/s^2", "g", "s", "Hz", "", "m/N", "furlong"};
const char* const kAttributes[] = {"unit", "units", "rate_hz", "start_s"};

// A file type and the memory type its bytes are written in (the same for numbers).
hid_t TypeOf(int choice, bool* owned) {
  *owned = false;
  const hid_t numbers[] = {H5T_NATIVE_DOUBLE, H5T_NATIVE_FLOAT,  H5T_NATIVE_INT8,
                           H5T_NATIVE_UINT8,  H5T_NATIVE_INT16,  H5T_NATIVE_UINT16,
                           H5T_NATIVE_INT32,  H5T_NATIVE_UINT32, H5T_NATIVE_INT64,
                           H5T_NATIVE_UINT64, H5T_STD_I32BE,     H5T_IEEE_F64BE};
  if (choice < static_cast<int>(std::size(numbers))) return numbers[choice];
  *owned = true;
  if (choice == 12) {  // fixed-length text
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, 4);
    return t;
  }
  if (choice == 16) {  // an enumeration (h5py's booleans)
    const hid_t t = H5Tenum_create(H5T_NATIVE_INT8);
    int8_t no = 0, yes = 1;
    H5Tenum_insert(t, "FALSE", &no);
    H5Tenum_insert(t, "TRUE", &yes);
    return t;
  }
  const char* names[][2] = {{"r", "i"}, {"real", "imag"}, {"a", "b"}};
  const hid_t t = H5Tcreate(H5T_COMPOUND, 2 * sizeof(double));
  const int pick = choice - 13;  // 13, 14, 15: {r, i}, {real, imag}, {a, b}
  H5Tinsert(t, names[pick][0], 0, H5T_NATIVE_DOUBLE);
  H5Tinsert(t, names[pick][1], sizeof(double), H5T_NATIVE_DOUBLE);
  return t;
}

// Writes the n elements of `dataset` (of `type`): raw bytes, or a ramp of doubles that HDF5
// converts to a number type (a pair per element of a two-double compound).
void WriteElements(FuzzedDataProvider& in, hid_t dataset, hid_t type, size_t n) {
  if (n == 0) return;
  const H5T_class_t type_class = H5Tget_class(type);
  const bool pairs = type_class == H5T_COMPOUND;
  const bool ramp =
      in.ConsumeBool() && (type_class == H5T_INTEGER || type_class == H5T_FLOAT || pairs);
  if (!ramp) {
    std::vector<uint8_t> bytes(n * H5Tget_size(type));
    const std::vector<uint8_t> raw = in.ConsumeBytes<uint8_t>(bytes.size());
    std::copy(raw.begin(), raw.end(), bytes.begin());
    H5Dwrite(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
    return;
  }
  const double start = in.ConsumeIntegralInRange<int>(-5, 50) / 7.0;
  const double step = in.ConsumeIntegralInRange<int>(0, 3) / 3.0;
  std::vector<double> values(pairs ? 2 * n : n);
  for (size_t k = 0; k < values.size(); ++k) values[k] = start + step * static_cast<double>(k);
  H5Dwrite(dataset, pairs ? type : H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
}

void Attribute(FuzzedDataProvider& in, hid_t dataset, const char* name) {
  const int kind = in.ConsumeIntegralInRange<int>(0, 5);
  if (kind == 0) return;
  const hsize_t two = 2;
  const hid_t space = kind == 5 ? H5Screate_simple(1, &two, nullptr) : H5Screate(H5S_SCALAR);
  hid_t type = H5T_NATIVE_DOUBLE;
  std::string text = kUnits[in.ConsumeIntegralInRange<size_t>(0, std::size(kUnits) - 1)];
  double numbers[2] = {in.ConsumeFloatingPoint<double>(), in.ConsumeFloatingPoint<double>()};
  if (in.ConsumeBool()) numbers[0] = in.ConsumeIntegralInRange<int>(1, 4) * 1000.0;
  const char* texts[2] = {text.c_str(), text.c_str()};
  const void* data = numbers;
  if (kind == 2 || kind == 3) {  // variable-length or fixed-length text
    type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, kind == 2 ? H5T_VARIABLE : text.size() + 1);
    data = kind == 2 ? static_cast<const void*>(texts) : static_cast<const void*>(text.c_str());
  } else if (kind == 4) {
    type = H5T_NATIVE_INT32;
    static const int32_t ints[2] = {2000, 2};
    data = ints;
  }
  const hid_t attribute = H5Acreate2(dataset, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  if (attribute >= 0 && !(kind == 3 && space >= 0 && H5Sget_simple_extent_npoints(space) > 1))
    H5Awrite(attribute, type, data);
  if (attribute >= 0) H5Aclose(attribute);
  if (kind == 2 || kind == 3) H5Tclose(type);
  H5Sclose(space);
}

// Writes one dataset; its path.
std::string Dataset(FuzzedDataProvider& in, hid_t file, hid_t create_groups) {
  const char* path = kPaths[in.ConsumeIntegralInRange<size_t>(0, std::size(kPaths) - 2)];
  bool owned = false;
  const hid_t type = TypeOf(in.ConsumeIntegralInRange<int>(0, 16), &owned);
  const int rank = in.PickValueInArray({1, 2, 0, -1, 3});  // -1: a null dataspace
  hsize_t dims[3] = {in.PickValueInArray(kLengths), in.PickValueInArray(kShortExtents),
                     in.ConsumeIntegralInRange<hsize_t>(1, 2)};
  if (in.ConsumeBool()) std::swap(dims[0], dims[1]);
  const hid_t space = rank < 0    ? H5Screate(H5S_NULL)
                      : rank == 0 ? H5Screate(H5S_SCALAR)
                                  : H5Screate_simple(rank, dims, nullptr);
  size_t n = rank < 0 ? 0 : 1;
  for (int k = 0; k < rank; ++k) n *= dims[k];
  const hid_t dataset =
      H5Dcreate2(file, path, type, space, create_groups, H5P_DEFAULT, H5P_DEFAULT);
  if (dataset >= 0) {
    WriteElements(in, dataset, type, n);
    for (const char* name : kAttributes) Attribute(in, dataset, name);
    H5Dclose(dataset);
  }
  H5Sclose(space);
  if (owned) H5Tclose(type);
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const wt::fuzz::InTarget in_target;
  FuzzedDataProvider in(data, size);
  // The request's choices from their own generator, seeded first: the file's content takes
  // the bytes that follow, and an exhausted input must not always name the same variables.
  std::minstd_rand choose(in.ConsumeIntegral<uint32_t>());
  static const wt::fuzz::ScratchFile scratch(".h5");
  const std::string& path = scratch.path();
  std::vector<std::string> written;  // the datasets' paths
  {
    const std::lock_guard<std::mutex> lock(wt::Hdf5Lock());
    wt::SilenceHdf5Errors();
    // Built in memory, written to the file once at close (the core driver's backing store):
    // several times faster than the default driver's many small writes.
    const hid_t access = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_fapl_core(access, 64 * 1024, 1);
    const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access);
    H5Pclose(access);
    if (file < 0) return 0;
    const hid_t create_groups = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(create_groups, 1);
    const int count = in.ConsumeIntegralInRange<int>(1, 4);
    for (int d = 0; d < count; ++d) written.push_back(Dataset(in, file, create_groups));
    H5Pclose(create_groups);
    H5Fclose(file);
  }
  auto pick = [&](const auto& list) { return std::string(list[choose() % std::size(list)]); };
  // Mostly a written dataset, so that the reads get past "no dataset".
  auto path_of = [&] {
    return choose() % 4 > 0 ? written[choose() % written.size()] : pick(kPaths);
  };
  wt::MeasuredTraceRequest trace;
  trace.file = path;
  trace.time = choose() % 2 ? path_of() : "";
  if (in.ConsumeBool()) trace.rate_hz = in.ConsumeFloatingPoint<double>();
  if (in.ConsumeBool()) trace.start_s = in.ConsumeFloatingPoint<double>();
  const int channels = 1 + static_cast<int>(choose() % 2);
  for (int c = 0; c < channels; ++c)
    trace.channels.push_back({pick(kPaths), path_of(), pick(kUnits)});
  wt::MeasuredFrfRequest frf;
  frf.file = path;
  frf.id = "H";
  frf.variable = path_of();
  frf.frequency = path_of();
  frf.unit = choose() % 2 ? "m/N" : pick(kUnits);
  wt::fuzz::ReadAndCheck(trace, frf);
  return 0;
}
