#include "liggghts/run_analysis.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <stdexcept>

#include "liggghts/dump_format.hpp"

namespace vibrocoat::liggghts {

namespace fs = std::filesystem;

namespace {

/// frame_<step>.txt files of a directory by step.
std::map<std::int64_t, fs::path> frame_files(const fs::path& dir) {
  std::map<std::int64_t, fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("frame_", 0) != 0 || e.path().extension() != ".txt") continue;
    const std::string digits = name.substr(6, name.size() - 10);
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    out[std::stoll(digits)] = e.path();
  }
  return out;
}

BodyFrame one_frame(const fs::path& path, int expected) {
  const auto frames = read_dump(path);
  if (frames.size() != 1)
    throw std::runtime_error(path.string() + ": holds " + std::to_string(frames.size()) +
                             " frames (one per file expected)");
  BodyFrame b = bodies(frames.front());
  if (b.size() != expected)
    throw std::runtime_error(path.string() + ": " + std::to_string(b.size()) + " bodies, the scene has " +
                             std::to_string(expected) + " (tablets lost or not all inserted)");
  return b;
}

dem::BedFrame view(const BodyFrame& b, const dem::DemConfig& cfg, const dem::Wall& wall,
                   std::int64_t settle_steps) {
  dem::BedFrame f;
  f.step = b.step;
  f.tau = static_cast<double>(b.step - settle_steps) * cfg.dt;
  f.drum = dem::drum_state(cfg, f.tau);
  f.wall = &wall;
  f.n = b.size();
  f.x = b.x.data();
  f.y = b.y.data();
  f.z = b.z.data();
  if (b.oriented()) {
    f.qw = b.qw.data();
    f.qx = b.qx.data();
    f.qy = b.qy.data();
    f.qz = b.qz.data();
  }
  return f;
}

}  // namespace

RunAnalysis analyze_run(const dem::DemConfig& cfg, const fs::path& dir,
                        const std::function<void(const dem::BedFrame&)>& on_frame) {
  RunAnalysis a;
  a.manifest = read_manifest(dir);
  const RunManifest& m = a.manifest;
  const auto wall = dem::make_wall(cfg);
  a.bodies = cfg.particles;
  a.measurements = dem::Measurements(cfg, cfg.particles, m.schedule);
  dem::BedPacking bed;
  const fs::path bed_path = dir / m.bed_frame;
  if (!m.bed_frame.empty() && fs::exists(bed_path)) {
    const BodyFrame b = one_frame(bed_path, cfg.particles);
    bed = dem::bed_packing(cfg, view(b, cfg, *wall, m.settle_steps));
  }
  const auto files = frame_files(dir / m.frame_dir);
  if (files.empty()) throw std::runtime_error((dir / m.frame_dir).string() + ": no frame_<step>.txt dumps");
  a.last_step = files.rbegin()->first;
  // Every step the schedule samples up to the last frame must be there.
  const auto& s = m.schedule;
  const auto next_due = [&](std::int64_t k) {
    const std::int64_t r = k - s.start;
    return s.start + std::min((r / s.sample_every + 1) * s.sample_every,
                              (r / s.centroid_every + 1) * s.centroid_every);
  };
  for (std::int64_t k = s.start; k <= a.last_step; k = next_due(k)) {
    const auto it = files.find(k);
    if (it == files.end())
      throw std::runtime_error((dir / m.frame_dir).string() + ": no frame for step " +
                               std::to_string(k) + ", which the schedule samples");
    const BodyFrame b = one_frame(it->second, cfg.particles);
    const dem::BedFrame f = view(b, cfg, *wall, m.settle_steps);
    a.measurements.observe(f);
    if (on_frame) on_frame(f);
    ++a.frames;
  }
  a.summary = dem::summarize_measurements(cfg, a.measurements, bed);
  return a;
}

}  // namespace vibrocoat::liggghts
