/// dem's measurements (dem_lite/measurements.hpp) of a run directory's dumped frames
/// (liggghts/run_manifest.hpp): every frame the manifest's schedule samples is replayed, in step
/// order, through the same Measurements object `vibrocoat dem` uses, with the drum's pose from
/// the scene's theta(tau) and dem_lite's wall of the scene for the near-wall rule; the bed's
/// packing from the frame at the vibration start. A dem_lite run's own frames (written at its
/// schedule's steps, round-trip precision) therefore give dem's numbers to the last bit.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "dem_lite/simulation.hpp"
#include "liggghts/run_manifest.hpp"

namespace vibrocoat::liggghts {

struct RunAnalysis {
  RunManifest manifest;
  dem::RunSummary summary;  // the measurement part (summarize_measurements)
  dem::Measurements measurements;
  long frames = 0;          // frames replayed
  std::int64_t last_step = 0;  // the last frame's step
  int bodies = 0;
};

/// Throws std::runtime_error naming the file for a missing frame the schedule needs, a frame
/// whose body count is not cfg.particles, or a malformed dump. `on_frame`, when given, sees every
/// replayed frame after the measurements (e.g. the coating spray of `analyze --spray`).
RunAnalysis analyze_run(const dem::DemConfig& cfg, const std::filesystem::path& dir,
                        const std::function<void(const dem::BedFrame&)>& on_frame = {});

}  // namespace vibrocoat::liggghts
