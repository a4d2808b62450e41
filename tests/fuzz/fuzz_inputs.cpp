// libFuzzer targets for the hostile-input parsers (one executable per parser, selected at
// compile time by VIBROCOAT_FUZZ_TARGET): the TOML scene parser, --set KEY=VALUE, the contact
// command's POSE strings and the DEM checkpoint container and payload. The contract they check:
// bad input throws the parser's documented error (params::InputError; std::runtime_error for a
// checkpoint) and nothing else: no crash, no sanitizer report, no other exception, no hang.
// Build: cmake --preset fuzz && cmake --build --preset fuzz; run: scripts/fuzz.sh.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "app/pose.hpp"
#include "dem_lite/checkpoint_container.hpp"
#include "dem_lite/simulation.hpp"
#include "params/dem_keys.hpp"
#include "params/input_error.hpp"
#include "params/param_set.hpp"
#include "params/tablet_keys.hpp"

namespace {

using vibrocoat::params::InputError;
using vibrocoat::params::ParamSet;

#if VIBROCOAT_FUZZ_TARGET == 1  // scene files
void fuzz(const std::string& text) {
  static const std::string path = "/tmp/vibrocoat_fuzz_scene_" + std::to_string(::getpid()) + ".toml";
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  for (auto schema : {vibrocoat::params::tablet_schema(), vibrocoat::params::dem_schema()}) {
    ParamSet p(schema);
    try {
      vibrocoat::params::load_scene(p, path);
    } catch (const InputError&) {
    }
  }
}
#elif VIBROCOAT_FUZZ_TARGET == 2  // --set KEY=VALUE (one per line)
void fuzz(const std::string& text) {
  std::vector<std::string> sets;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t nl = text.find('\n', start);
    sets.push_back(text.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  for (auto schema : {vibrocoat::params::tablet_schema(), vibrocoat::params::dem_schema()}) {
    ParamSet p(schema);
    try {
      vibrocoat::params::apply_overrides(p, sets);
      for (const auto& [k, v] : p.as_text()) (void)v;  // every value reads back
    } catch (const InputError&) {
    }
  }
}
#elif VIBROCOAT_FUZZ_TARGET == 3  // POSE
void fuzz(const std::string& text) {
  try {
    const auto pose = vibrocoat::app::parse_pose("--a", text);
    if (!(std::abs(vibrocoat::dem::norm(pose.q) - 1.0) <= 1e-12)) __builtin_trap();
  } catch (const InputError&) {
  }
}
#elif VIBROCOAT_FUZZ_TARGET == 4  // checkpoint: the container, then its payload in a valid one
void fuzz(const std::string& bytes) {
  static const std::unique_ptr<vibrocoat::dem::Simulation> sim = [] {
    // The run of the seeds container_v4 / payload_v4 (vibrocoat dem --particles 8 --threads 1
    // --t-end 0.002 --settle 0.001 --skip 0): its physics key, so that restore reads on.
    ParamSet p(vibrocoat::params::dem_schema());
    for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
             {"particles", "8"}, {"threads", "1"}, {"t_end", "0.002"}, {"settle", "0.001"},
             {"skip", "0"}})
      p.set_text(k, v, "fuzz");
    return std::make_unique<vibrocoat::dem::Simulation>(vibrocoat::params::dem_config(p));
  }();
  try {
    vibrocoat::dem::unwrap_checkpoint(bytes, vibrocoat::dem::kCheckpointVersion);
  } catch (const std::runtime_error&) {
  }
  try {
    sim->restore(vibrocoat::dem::wrap_checkpoint(bytes, vibrocoat::dem::kCheckpointVersion));
  } catch (const std::runtime_error&) {
  }
}
#else
#error "VIBROCOAT_FUZZ_TARGET must be 1 (scene), 2 (--set), 3 (POSE) or 4 (checkpoint)"
#endif

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
