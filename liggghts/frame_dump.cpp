#include "liggghts/frame_dump.hpp"

#include <algorithm>
#include <cmath>

#include "liggghts/dump_format.hpp"

namespace vibrocoat::liggghts {

FrameDump::FrameDump(const dem::DemConfig& cfg, Sink sink)
    : schedule_(dem::SampleSchedule::of(cfg)), sink_(std::move(sink)) {
  manifest_.engine = "dem_lite";
  manifest_.method = cfg.method();
  manifest_.schedule = schedule_;
  manifest_.settle_steps = std::llround(cfg.settle / cfg.dt);
  manifest_.total_steps = manifest_.settle_steps + std::llround(cfg.t_end / cfg.dt);
  manifest_.frame_every = 0;
  // dem measures the bed at the vibration start only after settling (settle > 0).
  manifest_.bed_frame = manifest_.settle_steps > 0 ? frame_path(manifest_.settle_steps) : "";
}

std::string FrameDump::frame_path(std::int64_t step) {
  return "dump/frame_" + std::to_string(step) + ".txt";
}

std::int64_t FrameDump::steps_to_next_sample(std::int64_t step) const {
  const std::int64_t settle = manifest_.settle_steps;
  std::int64_t next;
  if (step + 1 <= schedule_.start) {
    next = schedule_.start;
  } else {
    const std::int64_t r = step - schedule_.start;  // >= 0
    next = schedule_.start + std::min((r / schedule_.sample_every + 1) * schedule_.sample_every,
                                      (r / schedule_.centroid_every + 1) * schedule_.centroid_every);
  }
  if (settle > 0 && step < settle) next = std::min(next, settle);
  return std::max<std::int64_t>(1, next - step);
}

void FrameDump::observe(const dem::World& world) {
  const std::int64_t step = world.step_count();
  const bool bed = manifest_.settle_steps > 0 && step == manifest_.settle_steps;
  if (bed || schedule_.due(step)) sink_(frame_path(step), dem_frame_text(world));
}

}  // namespace vibrocoat::liggghts
