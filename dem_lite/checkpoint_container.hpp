/// The checkpoint file's container: a fixed header around an opaque payload, so that a
/// truncated, corrupted (any byte changed), foreign or wrong-version file is refused before
/// a single field of the payload is read.
///
/// Layout (host byte order): 8-byte magic "VCDEMCKP", u32 format version, u64 payload length,
/// u64 FNV-1a-64 checksum of the payload, then the payload.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

namespace vibrocoat::dem {

inline constexpr size_t kContainerHeaderBytes = 8 + 4 + 8 + 8;

/// FNV-1a, 64 bit (offset basis 14695981039346656037, prime 1099511628211).
std::uint64_t fnv1a64(std::string_view bytes);

/// Header + payload.
std::string wrap_checkpoint(const std::string& payload, std::uint32_t version);

/// The payload of a container of `version`; throws std::runtime_error saying what is wrong
/// (not a checkpoint, wrong version, truncated or longer than its header says, checksum).
std::string unwrap_checkpoint(const std::string& data, std::uint32_t version);

}  // namespace vibrocoat::dem
