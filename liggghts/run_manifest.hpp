/// A run directory that `vibrocoat analyze` reads: `vibrocoat_run.json` says which engine wrote
/// the frames, where they are and when the measurements sample them; the frames are dump files
/// (liggghts/dump_format.hpp) `dump/frame_<step>.txt` plus the bed when the vibration starts.
/// The scene itself is `scene.toml` beside it (written by the app: the dem keys of the run).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

#include "dem_lite/measurements.hpp"

namespace vibrocoat::liggghts {

inline constexpr const char* kManifestName = "vibrocoat_run.json";
inline constexpr const char* kSceneName = "scene.toml";

struct RunManifest {
  std::string engine;               // "liggghts" or "dem_lite"
  std::string method;               // the engine's method (laws, integrator, step)
  dem::SampleSchedule schedule;     // when the measurements sample the frames
  std::int64_t settle_steps = 0;    // the vibration starts at this step (tau = 0)
  std::int64_t total_steps = 0;     // the run's last step
  std::int64_t frame_every = 0;     // steps between frames (0: the schedule's own steps)
  std::string frame_dir = "dump";   // frames: frame_dir/frame_<step>.txt
  std::string bed_frame;            // the frame at settle_steps (relative path)
  int clump_spheres = 0;            // multisphere template spheres (0: one sphere per body)
  double missing_volume_fraction = 0;  // of the clump against the true tablet
};

std::string manifest_json(const RunManifest& m);
/// Throws std::runtime_error naming the file on a missing or malformed manifest.
RunManifest read_manifest(const std::filesystem::path& dir);

/// What the engine says about its own run: wall time, ranks or threads, steps.
struct EngineRunCost {
  double wall_seconds = 0;
  int threads = 1;  // LIGGGHTS: MPI ranks
  std::int64_t steps = 0;
};
/// LIGGGHTS: the sums over its log's "Loop time of T on P procs for S steps" lines (one per run
/// command; P of the last), in `dir`/log.liggghts. dem_lite: its summary.json's wall_seconds,
/// threads and steps_this_run. A missing or unreadable file leaves the zeros (the cost is not
/// part of the analysis).
EngineRunCost engine_run_cost(const std::filesystem::path& dir, const RunManifest& m);

}  // namespace vibrocoat::liggghts
