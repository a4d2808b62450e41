/// Raw little-endian (host) binary encoding of trivially copyable values and vectors for the
/// checkpoint files; reading past the end throws.
#pragma once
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
inline std::string get_str(const std::string& in, size_t& pos) {
  const auto n = get<std::uint64_t>(in, pos);
  need(in, pos, n);
  std::string s = in.substr(pos, n);
  pos += n;
  return s;
}

}  // namespace vibrocoat::dem::bin
