#include "liggghts/run_manifest.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace vibrocoat::liggghts {

std::string manifest_json(const RunManifest& m) {
  nlohmann::ordered_json j;
  j["engine"] = m.engine;
  j["method"] = m.method;
  j["settle_steps"] = m.settle_steps;
  j["total_steps"] = m.total_steps;
  j["frame_every"] = m.frame_every;
  j["frame_dir"] = m.frame_dir;
  j["bed_frame"] = m.bed_frame;
  j["schedule"] = {{"start", m.schedule.start},
                   {"sample_every", m.schedule.sample_every},
                   {"centroid_every", m.schedule.centroid_every},
                   {"lag_samples", m.schedule.lag_samples}};
  j["clump_spheres"] = m.clump_spheres;
  j["missing_volume_fraction"] = m.missing_volume_fraction;
  return j.dump(2) + "\n";
}

RunManifest read_manifest(const std::filesystem::path& dir) {
  const auto path = dir / kManifestName;
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(path.string() + ": no run manifest (a run directory is an exported "
                             "LIGGGHTS deck or a dem run with --dump-frames)");
  try {
    const auto j = nlohmann::json::parse(in);
    RunManifest m;
    m.engine = j.at("engine").get<std::string>();
    m.method = j.at("method").get<std::string>();
    m.settle_steps = j.at("settle_steps").get<std::int64_t>();
    m.total_steps = j.at("total_steps").get<std::int64_t>();
    m.frame_every = j.at("frame_every").get<std::int64_t>();
    m.frame_dir = j.at("frame_dir").get<std::string>();
    m.bed_frame = j.at("bed_frame").get<std::string>();
    const auto& s = j.at("schedule");
    m.schedule.start = s.at("start").get<std::int64_t>();
    m.schedule.sample_every = s.at("sample_every").get<std::int64_t>();
    m.schedule.centroid_every = s.at("centroid_every").get<std::int64_t>();
    m.schedule.lag_samples = s.at("lag_samples").get<int>();
    m.clump_spheres = j.at("clump_spheres").get<int>();
    m.missing_volume_fraction = j.at("missing_volume_fraction").get<double>();
    if (m.schedule.sample_every < 1 || m.schedule.centroid_every < 1 || m.schedule.lag_samples < 1)
      throw std::runtime_error("schedule intervals must be >= 1");
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": malformed run manifest: " + e.what());
  }
}

EngineRunCost engine_run_cost(const std::filesystem::path& dir, const RunManifest& m) {
  EngineRunCost c;
  if (m.engine == "liggghts") {
    std::ifstream in(dir / "log.liggghts");
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string log = ss.str();
    // "Loop time of T on P procs for S steps ..."
    const std::string head = "Loop time of ";
    for (size_t at = log.find(head); at != std::string::npos; at = log.find(head, at + 1)) {
      std::istringstream line(log.substr(at + head.size(), log.find('\n', at) - at - head.size()));
      double seconds = 0;
      int procs = 0;
      std::int64_t steps = 0;
      std::string on, procs_word, for_word, steps_word;
      if (line >> seconds >> on >> procs >> procs_word >> for_word >> steps >> steps_word &&
          on == "on" && procs_word == "procs" && for_word == "for" && steps_word == "steps") {
        c.wall_seconds += seconds;
        c.threads = procs;
        c.steps += steps;
      }
    }
    return c;
  }
  std::ifstream in(dir / "summary.json");
  if (!in) return c;
  try {
    const auto j = nlohmann::json::parse(in);
    c.wall_seconds = j.value("wall_seconds", 0.0);
    c.threads = j.value("threads", 1);
    c.steps = j.value("steps_this_run", std::int64_t{0});
  } catch (const nlohmann::json::exception&) {
  }
  return c;
}

}  // namespace vibrocoat::liggghts
