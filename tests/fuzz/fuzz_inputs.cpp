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
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "app/pose.hpp"
#include "coating/coating_observer.hpp"
#include "dem_lite/checkpoint_container.hpp"
#include "dem_lite/simulation.hpp"
#include "dem_lite/wall_impacts.hpp"
#include "params/dem_keys.hpp"
#include "params/input_error.hpp"
#include "params/param_set.hpp"
#include "params/tablet_keys.hpp"
#include "runs/dem_job_series.hpp"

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
/// A run the payload is restored into: the simulation of a scene, with the sinks and observers
/// the CLI attaches (streamed series, wall-impact record, coating spray) as the variant has them.
struct Run {
  std::unique_ptr<vibrocoat::dem::Simulation> sim;
  std::unique_ptr<vibrocoat::runs::SeriesFiles> series;
  std::unique_ptr<vibrocoat::dem::WallImpacts> impacts;
  std::unique_ptr<vibrocoat::coating::CoatingObserver> coat;
};

Run make_run(const std::vector<std::pair<std::string, std::string>>& keys, bool streamed,
             bool impacts) {
  ParamSet p(vibrocoat::params::dem_schema());
  for (const auto& [k, v] : keys) p.set_text(k, v, "fuzz");
  Run r;
  r.sim = std::make_unique<vibrocoat::dem::Simulation>(vibrocoat::params::dem_config(p));
  if (p.flag("spray")) {
    r.coat = std::make_unique<vibrocoat::coating::CoatingObserver>(
        vibrocoat::params::spray_config(p), r.sim->world());
    r.sim->attach(r.coat.get());
  }
  if (impacts) {
    r.impacts = std::make_unique<vibrocoat::dem::WallImpacts>(r.sim->world());
    r.sim->attach(r.impacts.get());
  }
  if (streamed) {
    // Series files long enough for any offset a payload names (sparse: no disk used).
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() /
                         ("vibrocoat_fuzz_series_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    static const fs::path made = dir;  // removed at exit (the fuzzer ends with exit())
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(made, ec);
    });
    for (const char* name : {vibrocoat::runs::kOmegaSamplesName, vibrocoat::runs::kCentroidName}) {
      std::ofstream(dir / name, std::ios::binary | std::ios::app).flush();
      fs::resize_file(dir / name, std::uintmax_t{1} << 30);
    }
    r.series = std::make_unique<vibrocoat::runs::SeriesFiles>(dir);
    r.sim->stream_series(r.series.get());
  }
  return r;
}

void fuzz(const std::string& bytes) {
  // The scenes of the seeds in tests/fuzz/corpus/checkpoint/ (their physics keys, so that
  // restore reads on; tests/fuzz/make_checkpoint_seeds.sh writes them): 8 spheres, kept in memory
  // (container_v4, payload_v4) and streamed with the wall-impact record; 8 biconvex tablets kept
  // in memory, and streamed with the coating spray.
  using Keys = std::vector<std::pair<std::string, std::string>>;
  const Keys spheres{{"particles", "8"}, {"threads", "1"}, {"t_end", "0.002"}, {"settle", "0.001"},
                     {"skip", "0"}};
  Keys biconvex = spheres;
  biconvex.insert(biconvex.end(), {{"shape", "biconvex"}, {"t_end", "0.004"}});
  Keys sprayed = biconvex;
  sprayed.insert(sprayed.end(), {{"spray", "true"}, {"spray_start", "0"}, {"spray_interval", "0.0005"}, {"spray_rays", "50"}});
  static std::vector<Run> runs = [&] {
    std::vector<Run> v;
    v.push_back(make_run(spheres, false, false));
    v.push_back(make_run(spheres, true, true));
    v.push_back(make_run(biconvex, false, false));
    v.push_back(make_run(sprayed, true, false));
    return v;
  }();
  try {
    vibrocoat::dem::unwrap_checkpoint(bytes, vibrocoat::dem::kCheckpointVersion);
  } catch (const std::runtime_error&) {
  }
  const std::string file = vibrocoat::dem::wrap_checkpoint(bytes, vibrocoat::dem::kCheckpointVersion);
  static const bool verbose = std::getenv("VIBROCOAT_FUZZ_VERBOSE") != nullptr;  // seed checks
  for (Run& r : runs) {
    try {
      r.sim->restore(file);
      if (verbose) std::fprintf(stderr, "run %td: restored\n", &r - runs.data());
    } catch (const std::runtime_error& e) {
      if (verbose) std::fprintf(stderr, "run %td: %s\n", &r - runs.data(), e.what());
      continue;
    }
    // What a resumed run computes from the restored state at its end.
    const vibrocoat::dem::RunSummary s = r.sim->summarize();
    if (s.samples < 0) __builtin_trap();
    if (r.impacts) (void)vibrocoat::dem::wall_impact_stats(r.impacts->impacts(), 0.3);
    if (r.coat) (void)r.coat->passes().passes(true);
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
