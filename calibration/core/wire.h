// Raw bytes of values for the requests and results of an executor's tasks (study/executor.h):
// doubles travel bit for bit. Both ends are the same binary, so no byte-order conversion.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace wt::calib {

template <typename T>
void Put(std::string& bytes, const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  bytes.append(reinterpret_cast<const char*>(&value), sizeof(T));
}
inline void PutText(std::string& bytes, const std::string& text) {
  Put(bytes, static_cast<uint64_t>(text.size()));
  bytes += text;
}
inline void PutDoubles(std::string& bytes, std::span<const double> values) {
  Put(bytes, static_cast<uint64_t>(values.size()));
  bytes.append(reinterpret_cast<const char*>(values.data()), values.size_bytes());
}

class WireReader {
 public:
  explicit WireReader(const std::string& bytes) : bytes_(bytes) {}
  template <typename T>
  T Get() {
    T value;
    std::memcpy(&value, Take(sizeof(T)), sizeof(T));
    return value;
  }
  std::string GetText() {
    const size_t size = Get<uint64_t>();
    return std::string(Take(size), size);
  }
  // Exactly out.size() doubles, no count (the receiver knows it).
  void GetRaw(std::span<double> out) {
    std::memcpy(out.data(), Take(out.size_bytes()), out.size_bytes());
  }
  std::vector<double> GetDoubles() {
    std::vector<double> values(Get<uint64_t>());
    GetRaw(values);
    return values;
  }

 private:
  const char* Take(size_t size) {
    if (bytes_.size() - position_ < size) throw std::logic_error("task message: truncated");
    const char* at = bytes_.data() + position_;
    position_ += size;
    return at;
  }
  const std::string& bytes_;
  size_t position_ = 0;
};

}  // namespace wt::calib
