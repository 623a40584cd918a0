#include "io/channels_hdf5.h"

#include <hdf5.h>

#include <algorithm>
#include <functional>
#include <mutex>
#include <utility>

#include "base/errors.h"
#include "io/measured_vector.h"  // Hdf5Lock

namespace wt {
namespace fs = std::filesystem;

namespace {

// The in-memory file grows by this much at a time.
constexpr size_t kCoreIncrementBytes = size_t{16} << 20;

// HDF5's automatic error printing off for the life of the object (restored after), so that a
// failure reaches the user as one InputError line, not HDF5's stack dump on stderr.
class QuietHdf5Errors {
 public:
  QuietHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;

 private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

// The error stack walked from the most specific entry up to the API call.
struct Hdf5Failure {
  std::string api;       // "H5Fcreate"
  std::string specific;  // the innermost description
};

herr_t CollectFailure(unsigned n, const H5E_error2_t* entry, void* data) {
  auto* failure = static_cast<Hdf5Failure*>(data);
  if (n == 0 && entry->desc) failure->specific = entry->desc;
  if (entry->func_name) failure->api = entry->func_name;  // the last one is the API call
  return 0;
}

// One clause for the error of the last failed call: "H5Fcreate: Is a directory".
std::string FailureText() {
  Hdf5Failure failure;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, CollectFailure, &failure);
  H5Eclear2(H5E_DEFAULT);
  std::string reason = failure.specific;
  // A system call's failure: its errno text, e.g. "No space left on device".
  const std::string marker = "error message = '";
  const size_t at = reason.find(marker);
  if (at != std::string::npos) {
    const size_t end = reason.find('\'', at + marker.size());
    reason = reason.substr(at + marker.size(), end - at - marker.size());
  }
  std::replace(reason.begin(), reason.end(), '\n', ' ');
  if (reason.empty()) reason = "unknown HDF5 error";
  return failure.api.empty() ? reason : failure.api + ": " + reason;
}

// An HDF5 identifier closed by `close` when the object goes (RAII); Close() reports the
// failure of the close itself (a file's, where the cached data reach the disk).
class Hdf5WriteHandle {
 public:
  Hdf5WriteHandle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Hdf5WriteHandle() {
    if (id_ >= 0) close_(id_);
  }
  Hdf5WriteHandle(Hdf5WriteHandle&& other) noexcept
      : id_(std::exchange(other.id_, -1)), close_(other.close_) {}
  Hdf5WriteHandle(const Hdf5WriteHandle&) = delete;
  Hdf5WriteHandle& operator=(const Hdf5WriteHandle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }
  bool Close() { return close_(std::exchange(id_, -1)) >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// Throws InputError naming `path` (and the object `where`) with HDF5's reason.
[[noreturn]] void Fail(const fs::path& path, const std::string& where, const std::string& what) {
  throw InputError(path.string(), where, what + " (" + FailureText() + ")");
}

Hdf5WriteHandle Require(Hdf5WriteHandle handle, const fs::path& path, const std::string& where,
                        const std::string& what) {
  if (!handle.ok()) Fail(path, where, what);
  return handle;
}

void RequireOk(herr_t status, const fs::path& path, const std::string& where,
               const std::string& what) {
  if (status < 0) Fail(path, where, what);
}

// A variable-length UTF-8 string type (h5py reads it as str).
Hdf5WriteHandle StringType() {
  Hdf5WriteHandle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  return type;
}

void WriteStringAttribute(hid_t object, const char* name, const std::string& value,
                          const fs::path& path, const std::string& where) {
  const Hdf5WriteHandle type = StringType();
  const Hdf5WriteHandle space(H5Screate(H5S_SCALAR), H5Sclose);
  const Hdf5WriteHandle attribute = Require(
      Hdf5WriteHandle(H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                      H5Aclose),
      path, where, std::string("cannot create the attribute ") + name);
  const char* text = value.c_str();
  RequireOk(H5Awrite(attribute.get(), type.get(), &text), path, where,
            std::string("cannot write the attribute ") + name);
}

void WriteIntAttribute(hid_t object, const char* name, int value, const fs::path& path) {
  const Hdf5WriteHandle space(H5Screate(H5S_SCALAR), H5Sclose);
  const Hdf5WriteHandle attribute = Require(
      Hdf5WriteHandle(
          H5Acreate2(object, name, H5T_STD_I32LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose),
      path, "/", std::string("cannot create the attribute ") + name);
  RequireOk(H5Awrite(attribute.get(), H5T_NATIVE_INT, &value), path, "/",
            std::string("cannot write the attribute ") + name);
}

// Group and file creation properties that keep the creation order of the links, so that a
// reader lists the channels in the CSV's column order.
Hdf5WriteHandle OrderedCreation(hid_t property_class) {
  Hdf5WriteHandle properties(H5Pcreate(property_class), H5Pclose);
  H5Pset_link_creation_order(properties.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  if (property_class == H5P_GROUP_CREATE) H5Pset_obj_track_times(properties.get(), false);
  return properties;
}

void WriteDataset(hid_t group, const std::string& name, std::span<const double> values,
                  const std::string& unit, const fs::path& path, const std::string& where) {
  const hsize_t rows = values.size();
  const Hdf5WriteHandle space(H5Screate_simple(1, &rows, nullptr), H5Sclose);
  const Hdf5WriteHandle creation(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_obj_track_times(creation.get(), false);  // the same data give the same bytes
  if (values.size() >= kChannelsHdf5CompressedRows) {
    const hsize_t chunk = std::min<hsize_t>(rows, kChannelsHdf5ChunkRows);
    H5Pset_chunk(creation.get(), 1, &chunk);
    H5Pset_shuffle(creation.get());  // bytes of equal significance together: deflates better
    H5Pset_deflate(creation.get(), kChannelsHdf5DeflateLevel);
  }
  Hdf5WriteHandle dataset =
      Require(Hdf5WriteHandle(H5Dcreate2(group, name.c_str(), H5T_IEEE_F64LE, space.get(),
                                         H5P_DEFAULT, creation.get(), H5P_DEFAULT),
                              H5Dclose),
              path, where, "cannot create the dataset");
  if (rows > 0)  // an empty table (a shard without points): the dataset alone
    RequireOk(
        H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
        path, where, "cannot write the dataset");
  WriteStringAttribute(dataset.get(), "unit", unit, path, where);
  // Closing writes the last chunks (compressed) of the dataset.
  if (!dataset.Close()) Fail(path, where, "cannot write the dataset");
}

// A dataset or group name HDF5 takes as one link: not empty, no '/', not "." (the channel labels
// are plain names; WT_CHECK because they come from the program, not the user).
void CheckLinkName(const std::string& name) {
  WT_CHECK(!name.empty() && name != "." && name.find('/') == std::string::npos,
           "not an HDF5 link name: '" + name + "'");
}

void WriteGroup(hid_t file, const ChannelsHdf5GroupView& view, const fs::path& path) {
  CheckLinkName(view.name);
  const std::string where = "/" + view.name;
  const Hdf5WriteHandle creation = OrderedCreation(H5P_GROUP_CREATE);
  const Hdf5WriteHandle group = Require(
      Hdf5WriteHandle(H5Gcreate2(file, view.name.c_str(), H5P_DEFAULT, creation.get(), H5P_DEFAULT),
                      H5Gclose),
      path, where, "cannot create the group");
  WriteDataset(group.get(), "time", view.time, "s", path, where + "/time");
  for (const Channel& channel : view.channels) {
    CheckLinkName(channel.name);
    WT_CHECK(channel.values.size() == view.time.size(),
             "channel " + channel.name + " is not as long as its time");
    WT_CHECK(channel.name != "time", "a channel named time in " + view.name);
    WriteDataset(group.get(), channel.name, channel.values, channel.unit, path,
                 where + "/" + channel.name);
  }
}

}  // namespace

namespace {

void WriteTextDataset(hid_t group, const Hdf5TableColumn& column, const fs::path& path,
                      const std::string& where) {
  const hsize_t rows = column.texts.size();
  const Hdf5WriteHandle space(H5Screate_simple(1, &rows, nullptr), H5Sclose);
  const Hdf5WriteHandle type = StringType();
  const Hdf5WriteHandle creation(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_obj_track_times(creation.get(), false);
  Hdf5WriteHandle dataset =
      Require(Hdf5WriteHandle(H5Dcreate2(group, column.name.c_str(), type.get(), space.get(),
                                         H5P_DEFAULT, creation.get(), H5P_DEFAULT),
                              H5Dclose),
              path, where, "cannot create the dataset");
  std::vector<const char*> texts;
  texts.reserve(column.texts.size());
  for (const std::string& t : column.texts) texts.push_back(t.c_str());
  if (rows > 0)
    RequireOk(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, texts.data()),
              path, where, "cannot write the dataset");
  if (!dataset.Close()) Fail(path, where, "cannot write the dataset");
}

// The file of `info` built in memory by `content` (the core driver, no backing store), then
// written by WriteText: HDF5 1.10 writing to a full disk itself crashes or loops at exit; a
// failed POSIX write is a clean errno ("No space left on device").
void WriteHdf5Image(const fs::path& path, const ChannelsHdf5Info& info,
                    const std::function<void(hid_t file)>& content) {
  std::string image;
  {
    const std::lock_guard<std::mutex> lock(Hdf5Lock());  // declared first: released last
    const QuietHdf5Errors quiet;
    const Hdf5WriteHandle creation = OrderedCreation(H5P_FILE_CREATE);
    const Hdf5WriteHandle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    RequireOk(H5Pset_fapl_core(access.get(), kCoreIncrementBytes, false), path, "",
              "cannot set up the file in memory");
    Hdf5WriteHandle file =
        Require(Hdf5WriteHandle(
                    H5Fcreate(path.c_str(), H5F_ACC_TRUNC, creation.get(), access.get()), H5Fclose),
                path, "", "cannot create the file");
    WriteStringAttribute(file.get(), "wheeltrack_version", info.wheeltrack_version, path, "/");
    WriteStringAttribute(file.get(), "case_name", info.case_name, path, "/");
    WriteIntAttribute(file.get(), "format_version", info.format_version, path);
    content(file.get());
    RequireOk(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), path, "", "cannot complete the file");
    const ssize_t size = H5Fget_file_image(file.get(), nullptr, 0);
    if (size < 0) Fail(path, "", "cannot complete the file");
    image.resize(static_cast<size_t>(size));
    if (H5Fget_file_image(file.get(), image.data(), image.size()) != size)
      Fail(path, "", "cannot complete the file");
    if (!file.Close()) Fail(path, "", "cannot complete the file");
  }
  WriteText(path, image);
}

}  // namespace

void WriteChannelsHdf5(const fs::path& path, const ChannelsHdf5Info& info,
                       std::span<const ChannelsHdf5GroupView> groups) {
  WriteHdf5Image(path, info, [&](hid_t file) {
    for (const ChannelsHdf5GroupView& group : groups) WriteGroup(file, group, path);
  });
}

void WriteTableHdf5(const fs::path& path, const ChannelsHdf5Info& info, const std::string& group,
                    std::span<const Hdf5TableColumn> columns) {
  CheckLinkName(group);
  WriteHdf5Image(path, info, [&](hid_t file) {
    const Hdf5WriteHandle creation = OrderedCreation(H5P_GROUP_CREATE);
    const Hdf5WriteHandle table = Require(
        Hdf5WriteHandle(H5Gcreate2(file, group.c_str(), H5P_DEFAULT, creation.get(), H5P_DEFAULT),
                        H5Gclose),
        path, "/" + group, "cannot create the group");
    const size_t rows =
        columns.empty() ? 0 : std::max(columns[0].numbers.size(), columns[0].texts.size());
    for (const Hdf5TableColumn& column : columns) {
      CheckLinkName(column.name);
      const std::string where = "/" + group + "/" + column.name;
      const bool text = column.numbers.empty() && !column.texts.empty();
      WT_CHECK((text ? column.texts.size() : column.numbers.size()) == rows,
               "column " + column.name + " is not as long as the table");
      if (text)
        WriteTextDataset(table.get(), column, path, where);
      else
        WriteDataset(table.get(), column.name, column.numbers, column.unit, path, where);
    }
  });
}

// --- Reading ------------------------------------------------------------------------------

namespace {

std::string ReadStringAttribute(hid_t object, const char* name, const fs::path& path,
                                const std::string& where) {
  const Hdf5WriteHandle attribute =
      Require(Hdf5WriteHandle(H5Aopen(object, name, H5P_DEFAULT), H5Aclose), path, where,
              std::string("no attribute ") + name);
  const Hdf5WriteHandle stored(H5Aget_type(attribute.get()), H5Tclose);
  if (H5Tget_class(stored.get()) != H5T_STRING)
    throw InputError(path.string(), where,
                     std::string("the attribute ") + name + " is not a string");
  if (H5Tis_variable_str(stored.get()) > 0) {
    const Hdf5WriteHandle type = StringType();
    char* text = nullptr;
    RequireOk(H5Aread(attribute.get(), type.get(), &text), path, where,
              std::string("cannot read the attribute ") + name);
    std::string value = text ? text : "";
    H5free_memory(text);
    return value;
  }
  const size_t size = H5Tget_size(stored.get());
  std::string value(size, '\0');
  RequireOk(H5Aread(attribute.get(), stored.get(), value.data()), path, where,
            std::string("cannot read the attribute ") + name);
  value.resize(std::min(value.find('\0'), value.size()));
  return value;
}

// The names of the links of `group`, in creation order when it is tracked, else by name.
std::vector<std::string> LinkNames(hid_t group, const fs::path& path, const std::string& where) {
  H5G_info_t info;
  RequireOk(H5Gget_info(group, &info), path, where, "cannot list the group");
  std::vector<std::string> names;
  for (H5_index_t index : {H5_INDEX_CRT_ORDER, H5_INDEX_NAME}) {
    names.clear();
    for (hsize_t i = 0; i < info.nlinks; ++i) {
      const ssize_t size =
          H5Lget_name_by_idx(group, ".", index, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
      if (size < 0) break;
      std::string name(static_cast<size_t>(size) + 1, '\0');
      H5Lget_name_by_idx(group, ".", index, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT);
      name.resize(static_cast<size_t>(size));
      names.push_back(std::move(name));
    }
    if (names.size() == info.nlinks) break;
    H5Eclear2(H5E_DEFAULT);  // no creation order: by name
  }
  if (names.size() != info.nlinks) Fail(path, where, "cannot list the group");
  return names;
}

// A 1-D floating-point dataset as doubles, with its unit attribute.
std::vector<double> ReadDataset(hid_t group, const std::string& name, std::string* unit,
                                const fs::path& path, const std::string& where) {
  const Hdf5WriteHandle dataset =
      Require(Hdf5WriteHandle(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose), path, where,
              "cannot open the dataset");
  const Hdf5WriteHandle type(H5Dget_type(dataset.get()), H5Tclose);
  const Hdf5WriteHandle space(H5Dget_space(dataset.get()), H5Sclose);
  if (H5Tget_class(type.get()) != H5T_FLOAT || H5Sget_simple_extent_ndims(space.get()) != 1)
    throw InputError(path.string(), where, "not a 1-D floating-point dataset");
  hsize_t rows = 0;
  H5Sget_simple_extent_dims(space.get(), &rows, nullptr);
  std::vector<double> values(rows);
  if (rows > 0)
    RequireOk(
        H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
        path, where, "cannot read the dataset");
  *unit = ReadStringAttribute(dataset.get(), "unit", path, where);
  return values;
}

ChannelsHdf5Group ReadGroup(hid_t file, const std::string& name, const fs::path& path) {
  const std::string where = "/" + name;
  const Hdf5WriteHandle group =
      Require(Hdf5WriteHandle(H5Gopen2(file, name.c_str(), H5P_DEFAULT), H5Gclose), path, where,
              "not a group");
  ChannelsHdf5Group out;
  out.name = name;
  out.time = ReadDataset(group.get(), "time", &out.time_unit, path, where + "/time");
  for (const std::string& channel : LinkNames(group.get(), path, where)) {
    if (channel == "time") continue;
    Channel c;
    c.name = channel;
    c.values = ReadDataset(group.get(), channel, &c.unit, path, where + "/" + channel);
    if (c.values.size() != out.time.size())
      throw InputError(path.string(), where + "/" + channel,
                       std::to_string(c.values.size()) + " values for " +
                           std::to_string(out.time.size()) + " times");
    out.channels.push_back(std::move(c));
  }
  return out;
}

}  // namespace

const ChannelsHdf5Group* ChannelsHdf5Content::Find(const std::string& name) const {
  for (const ChannelsHdf5Group& group : groups)
    if (group.name == name) return &group;
  return nullptr;
}

ChannelsHdf5Content ReadChannelsHdf5(const fs::path& path) {
  const std::lock_guard<std::mutex> lock(Hdf5Lock());  // declared first: released last
  const QuietHdf5Errors quiet;
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw InputError(path.string(), "", "not an HDF5 file (or it cannot be read)");
  }
  const Hdf5WriteHandle file =
      Require(Hdf5WriteHandle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose), path,
              "", "cannot open the file");
  ChannelsHdf5Content content;
  content.info.wheeltrack_version =
      ReadStringAttribute(file.get(), "wheeltrack_version", path, "/");
  content.info.case_name = ReadStringAttribute(file.get(), "case_name", path, "/");
  const Hdf5WriteHandle version =
      Require(Hdf5WriteHandle(H5Aopen(file.get(), "format_version", H5P_DEFAULT), H5Aclose), path,
              "/", "no attribute format_version");
  RequireOk(H5Aread(version.get(), H5T_NATIVE_INT, &content.info.format_version), path, "/",
            "cannot read the attribute format_version");
  if (content.info.format_version != kChannelsHdf5FormatVersion)
    throw InputError(path.string(), "/format_version",
                     "format_version " + std::to_string(content.info.format_version) +
                         " is not the supported " + std::to_string(kChannelsHdf5FormatVersion));
  for (const std::string& name : LinkNames(file.get(), path, "/"))
    content.groups.push_back(ReadGroup(file.get(), name, path));
  return content;
}

}  // namespace wt
