/// Raw little-endian (host) binary encoding of trivially copyable values and vectors for the
/// checkpoint files; reading past the end throws. The readers' field checks live here too: a
/// payload is hostile input (fuzzed: tests/fuzz/), so every count is checked against the bytes
/// left and against what the scene expects before anything is allocated or indexed, every flag
/// is 0 or 1 and every real that must be finite is; each refusal is a std::runtime_error.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace vibrocoat::dem::bin {

template <class T>
void put(std::string& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void put_vec(std::string& out, const std::vector<T>& v) {
  put(out, static_cast<std::uint64_t>(v.size()));
  if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
}
inline void put_str(std::string& out, const std::string& s) {
  put(out, static_cast<std::uint64_t>(s.size()));
  out += s;
}

inline void need(const std::string& in, size_t pos, size_t bytes) {
  if (pos > in.size() || bytes > in.size() - pos) throw std::runtime_error("checkpoint is truncated");
}
template <class T>
T get(const std::string& in, size_t& pos) {
  need(in, pos, sizeof(T));
  T v;
  std::memcpy(&v, in.data() + pos, sizeof(T));
  pos += sizeof(T);
  return v;
}
template <class T>
std::vector<T> get_vec(const std::string& in, size_t& pos) {
  const auto n = get<std::uint64_t>(in, pos);
  if (n > (in.size() - pos) / sizeof(T))  // also a count whose byte size would overflow
    throw std::runtime_error("checkpoint is truncated");
  std::vector<T> v(n);
  if (n) std::memcpy(v.data(), in.data() + pos, n * sizeof(T));
  pos += n * sizeof(T);
  return v;
}
/// A vector whose count must be `n` (refused before anything is allocated).
template <class T>
std::vector<T> get_vec_n(const std::string& in, size_t& pos, size_t n, const char* what) {
  size_t at = pos;
  const auto count = get<std::uint64_t>(in, at);
  if (count != n)
    throw std::runtime_error("checkpoint is inconsistent: " + std::string(what) + " holds " +
                             std::to_string(count) + " values, the scene needs " +
                             std::to_string(n));
  return get_vec<T>(in, pos);
}
inline std::string get_str(const std::string& in, size_t& pos) {
  const auto n = get<std::uint64_t>(in, pos);
  need(in, pos, n);
  std::string s = in.substr(pos, n);
  pos += n;
  return s;
}

[[noreturn]] inline void inconsistent(const std::string& what) {
  throw std::runtime_error("checkpoint is inconsistent: " + what);
}
/// A flag stored as T: 0 or 1.
template <class T>
bool get_flag(const std::string& in, size_t& pos, const char* what) {
  const T v = get<T>(in, pos);
  if (v != T{0} && v != T{1})
    inconsistent(std::string(what) + " flag is " + std::to_string(v) + ", not 0 or 1");
  return v != T{0};
}
/// `v`, refused unless finite.
inline double finite(double v, const char* what) {
  if (!std::isfinite(v)) inconsistent(std::string(what) + " is " + std::to_string(v));
  return v;
}
/// `v`, refused outside [lo, hi].
inline std::int64_t in_range(std::int64_t v, std::int64_t lo, std::int64_t hi, const char* what) {
  if (v < lo || v > hi)
    inconsistent(std::string(what) + " is " + std::to_string(v) + ", outside [" +
                 std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

}  // namespace vibrocoat::dem::bin
