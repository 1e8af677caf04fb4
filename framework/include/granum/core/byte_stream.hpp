#pragma once
// Binary state streams for checkpoints: the engine, observers and inserters append their state to a ByteWriter and
// read it back from a ByteReader in the same order. Values are stored as their in-memory bytes (a checkpoint is
// read by the same Granum build on the same kind of machine; the file header checks version and byte order), so a
// double comes back bit for bit. Every read is bounds-checked: a truncated or garbled payload throws
// CheckpointError instead of producing garbage.
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace granum {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Types stored as raw bytes: trivially copyable ones, plus Eigen's fixed-size vectors and quaternions of doubles
// (plain arrays of doubles with user-written copy constructors, so the standard trait says no).
template <class T>
struct raw_bytes : std::is_trivially_copyable<T> {};
template <int R, int C, int O>
struct raw_bytes<Eigen::Matrix<double, R, C, O, R, C>> : std::bool_constant<(R > 0 && C > 0)> {};
template <>
struct raw_bytes<Eigen::Quaternion<double>> : std::true_type {};
template <class T>
inline constexpr bool raw_bytes_v = raw_bytes<T>::value;

class ByteWriter {
 public:
  template <class T>
    requires raw_bytes_v<T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    buf_.insert(buf_.end(), p, p + sizeof(T));
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    buf_.insert(buf_.end(), s.begin(), s.end());
  }
  template <class T>
    requires raw_bytes_v<T>
  void put(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    const auto* p = reinterpret_cast<const char*>(v.data());
    buf_.insert(buf_.end(), p, p + v.size() * sizeof(T));
  }
  void put(const std::vector<std::string>& v) {
    put<std::uint64_t>(v.size());
    for (const auto& s : v) put(s);
  }
  void put(const std::map<std::string, double>& m) {
    put<std::uint64_t>(m.size());
    for (const auto& [k, v] : m) {
      put(k);
      put(v);
    }
  }
  // A tag before each section turns a reader/writer mismatch (e.g. an observer that changed its state layout) into a
  // clear error at the section instead of a misread further on.
  void section(std::string_view tag) { put(std::string(tag)); }
  const std::string& bytes() const { return buf_; }
  std::string take() { return std::move(buf_); }

 private:
  std::string buf_;
};

class ByteReader {
 public:
  explicit ByteReader(std::string_view data) : d_(data) {}
  template <class T>
    requires raw_bytes_v<T>
  T get() {
    need(sizeof(T), "value");
    T v{};
    std::memcpy(static_cast<void*>(&v), d_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
    requires raw_bytes_v<T>
  void get(T& v) { v = get<T>(); }
  void get(std::string& s) {
    const auto n = count(1);
    s.assign(d_.data() + pos_, n);
    pos_ += n;
  }
  template <class T>
    requires raw_bytes_v<T>
  void get(std::vector<T>& v) {
    const auto n = count(sizeof(T));
    v.resize(n);
    if (n) std::memcpy(static_cast<void*>(v.data()), d_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  void get(std::vector<std::string>& v) {
    const auto n = count(sizeof(std::uint64_t));
    v.resize(n);
    for (auto& s : v) get(s);
  }
  void get(std::map<std::string, double>& m) {
    const auto n = count(sizeof(std::uint64_t) + sizeof(double));
    m.clear();
    for (std::size_t k = 0; k < n; ++k) {
      std::string key;
      get(key);
      m[key] = get<double>();
    }
  }
  void section(std::string_view tag) {
    std::string s;
    get(s);
    if (s != tag)
      throw CheckpointError("checkpoint payload out of step: expected section '" + std::string(tag) + "', found '" +
                            s.substr(0, 40) + "'");
  }
  bool at_end() const { return pos_ == d_.size(); }
  std::size_t remaining() const { return d_.size() - pos_; }

 private:
  void need(std::size_t n, const char* what) const {
    if (n > d_.size() - pos_)
      throw CheckpointError(std::string("checkpoint payload ends inside a ") + what + " (truncated or corrupt)");
  }
  std::size_t count(std::size_t elem) {
    const auto n = get<std::uint64_t>();
    if (elem && n > (d_.size() - pos_) / elem)
      throw CheckpointError("checkpoint payload announces " + std::to_string(n) +
                            " elements but is shorter (truncated or corrupt)");
    return static_cast<std::size_t>(n);
  }
  std::string_view d_;
  std::size_t pos_ = 0;
};

}  // namespace granum
