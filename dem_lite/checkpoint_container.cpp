#include "dem_lite/checkpoint_container.hpp"

#include <cstdio>
#include <stdexcept>

#include "dem_lite/binary_io.hpp"

namespace vibrocoat::dem {
namespace {
constexpr char kMagic[8] = {'V', 'C', 'D', 'E', 'M', 'C', 'K', 'P'};
std::string n(std::uint64_t v) { return std::to_string(v); }
std::string hex(std::uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}
}  // namespace

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string wrap_checkpoint(const std::string& payload, std::uint32_t version) {
  std::string out(kMagic, sizeof kMagic);
  bin::put(out, version);
  bin::put(out, static_cast<std::uint64_t>(payload.size()));
  bin::put(out, fnv1a64(payload));
  out.reserve(out.size() + payload.size());
  out += payload;
  return out;
}

std::string unwrap_checkpoint(const std::string& data, std::uint32_t version) {
  if (data.size() < sizeof kMagic || data.compare(0, sizeof kMagic, kMagic, sizeof kMagic) != 0)
    throw std::runtime_error("not a dem_lite checkpoint (no VCDEMCKP magic)");
  if (data.size() < kContainerHeaderBytes)
    throw std::runtime_error("checkpoint is truncated: " + n(data.size()) +
                             " bytes, shorter than its " + n(kContainerHeaderBytes) + "-byte header");
  size_t pos = sizeof kMagic;
  const auto v = bin::get<std::uint32_t>(data, pos);
  if (v != version)
    throw std::runtime_error("checkpoint format version " + n(v) + " is not the supported version " +
                             n(version));
  const auto length = bin::get<std::uint64_t>(data, pos);
  const auto checksum = bin::get<std::uint64_t>(data, pos);
  const std::uint64_t have = data.size() - kContainerHeaderBytes;
  if (have < length)
    throw std::runtime_error("checkpoint is truncated: payload has " + n(have) + " of " + n(length) +
                             " bytes");
  if (have > length)
    throw std::runtime_error("checkpoint has " + n(have - length) + " bytes after its " + n(length) +
                             "-byte payload");
  std::string payload = data.substr(kContainerHeaderBytes);
  const std::uint64_t actual = fnv1a64(payload);
  if (actual != checksum)
    throw std::runtime_error("checkpoint is corrupted: FNV-1a checksum " + hex(actual) +
                             " of the payload, header says " + hex(checksum));
  return payload;
}

}  // namespace vibrocoat::dem
