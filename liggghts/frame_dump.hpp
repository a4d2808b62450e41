/// dem_lite's own frames for `vibrocoat analyze`: an observer (dem_lite/simulation.hpp) that hands
/// the world's state as a dump frame (liggghts/dump_format.hpp) to a sink at the vibration start
/// (the settled bed) and at every step the measurements sample, and the run manifest that says
/// so. It only reads the world: attaching it never changes the trajectory. Its checkpoint state is
/// empty, but a checkpoint of a run with it resumes only with it (the observer's key).
#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include "dem_lite/simulation.hpp"
#include "liggghts/run_manifest.hpp"

namespace vibrocoat::liggghts {

class FrameDump final : public dem::Observer {
 public:
  /// sink(path relative to the run directory, frame text).
  using Sink = std::function<void(const std::string&, const std::string&)>;
  FrameDump(const dem::DemConfig& cfg, Sink sink);

  std::int64_t steps_to_next_sample(std::int64_t step) const override;
  void observe(const dem::World& world) override;
  std::string key() const override { return "frame_dump v1"; }
  void save(std::string&) const override {}
  void load(const std::string&, size_t&, std::int64_t) override {}

  /// The manifest of the run's frames (engine dem_lite).
  const RunManifest& manifest() const { return manifest_; }
  static std::string frame_path(std::int64_t step);

 private:
  dem::SampleSchedule schedule_;
  RunManifest manifest_;
  Sink sink_;
};

}  // namespace vibrocoat::liggghts
