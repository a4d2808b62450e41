#include "dem_lite/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <unistd.h>

#include "dem_lite/binary_io.hpp"
#include "dem_lite/checkpoint_container.hpp"

namespace vibrocoat::dem {

Simulation::Simulation(const DemConfig& cfg)
    : cfg_(cfg), world_(cfg), meas_(cfg, cfg.particles) {
  total_steps_ = world_.settle_steps() + std::llround(cfg.t_end / cfg.dt);
}

std::string Simulation::settled_cache_file(const std::string& settled_cache) const {
  char name[64];
  std::snprintf(name, sizeof name, "settled_%016llx.bin",
                static_cast<unsigned long long>(fnv1a64(cfg_.settling_key())));
  return (std::filesystem::path(settled_cache) / name).string();
}

bool Simulation::start(const std::string& settled_cache) {
  world_.insert();
  if (settled_cache.empty() || world_.settle_steps() == 0) return false;
  const std::string file = settled_cache_file(settled_cache);
  if (load_settled(file)) {
    after_chunk();  // what the run does when its settling chunk ends (resets the stage counts)
    return true;
  }
  settled_out_ = file;
  std::error_code ec;  // as an unwritable cache below: the run goes on without it
  std::filesystem::create_directories(settled_cache, ec);
  return false;
}

bool Simulation::load_settled(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    const std::string payload = unwrap_checkpoint(data, kSettledBedVersion);
    size_t pos = 0;
    if (bin::get_str(payload, pos) != cfg_.settling_key()) return false;  // another scene's
    WorldState bed = world_.read_state(payload, pos);
    if (pos != payload.size() || bed.step != world_.settle_steps()) return false;
    world_.adopt(std::move(bed));
    return true;
  } catch (const std::runtime_error&) {  // damaged, of another format or inconsistent
    return false;
  }
}

void Simulation::after_chunk() {
  meas_.observe(world_);
  if (world_.step_count() == world_.settle_steps() && !bed_.measured) {
    bed_ = bed_packing(world_);
    world_.reset_stage_counts();  // the detection stages count the vibration only
    if (!settled_out_.empty()) {
      std::string payload;
      bin::put_str(payload, cfg_.settling_key());
      world_.save(payload);
      const std::string tmp = settled_out_ + ".tmp" + std::to_string(::getpid());
      {
        std::ofstream out(tmp, std::ios::binary);
        const std::string data = wrap_checkpoint(payload, kSettledBedVersion);
        out.write(data.data(), static_cast<std::streamsize>(data.size()));
      }
      std::error_code ec;  // a cache that cannot be written only costs the next run its time
      std::filesystem::rename(tmp, settled_out_, ec);
      if (ec) std::filesystem::remove(tmp, ec);
      settled_out_.clear();
    }
  }
  for (Observer* o : observers_) o->observe(world_);
}

std::int64_t Simulation::advance(std::int64_t max_steps) {
  std::int64_t k = 0;
  while (k < max_steps && !done()) {
    // Run up to the next step the measurements sample (chunks do not change the result).
    const std::int64_t now = world_.step_count();
    std::int64_t chunk =
        std::min({max_steps - k, total_steps_ - now, meas_.steps_to_next_sample(now)});
    for (const Observer* o : observers_) chunk = std::min(chunk, o->steps_to_next_sample(now));
    if (now < world_.settle_steps()) chunk = std::min(chunk, world_.settle_steps() - now);
    world_.advance(chunk);
    after_chunk();
    k += chunk;
  }
  return k;
}

RunSummary summarize_measurements(const DemConfig& cfg, const Measurements& meas,
                                  const BedPacking& bed) {
  RunSummary s;
  const Moments m = meas.omega_moments().moments();
  s.omega_mean = m.mean;
  s.omega_std = m.std;
  s.samples = m.n;
  s.omega_normalized_mean = m.mean / std::sqrt(cfg.g / cfg.R);
  s.lag = meas.lag();
  s.bimodality = bimodality(meas.omega_sample().values());
  s.bimodality.sarle = sarle_coefficient(m);  // of every sample, not only the fitted ones
  s.subharmonic = meas.subharmonic();
  s.cycles = meas.cycle_alternation();
  s.bed = bed;
  s.face_share = meas.face_share();
  return s;
}

RunSummary Simulation::summarize() const {
  RunSummary s = summarize_measurements(cfg_, meas_, bed_);
  s.max_impact_speed = world_.max_impact_speed();
  const ContactLaw& tl = world_.tablet_law();
  if (s.max_impact_speed > 0) {
    s.contact_time_at_max =
        hertz_contact_time(tl.m_eff, tl.r_eff, effective_young(cfg_.young, cfg_.poisson),
                           s.max_impact_speed);
    s.steps_per_contact = s.contact_time_at_max / cfg_.dt;
    s.dt_too_coarse = s.steps_per_contact < kMinStepsPerContact;
  }
  s.restitution_check_tablet = integrate_collision(tl, cfg_.e_ref_speed).restitution;
  s.restitution_check_wall = integrate_collision(world_.wall_law(), cfg_.e_ref_speed).restitution;
  s.stages = world_.stage_counts();
  return s;
}

std::string Simulation::checkpoint() const {
  std::string out;
  bin::put_str(out, cfg_.physics_key());
  world_.save(out);
  meas_.save(out);
  bin::put(out, static_cast<std::int32_t>(bed_.measured));
  for (double v : {bed_.solid_fraction, bed_.fill_fraction, bed_.bed_packing, bed_.surface_height})
    bin::put(out, v);
  for (const Observer* o : observers_) {  // absent without observers: the plain format is unchanged
    bin::put_str(out, o->key());
    o->save(out);
  }
  return wrap_checkpoint(out, kCheckpointVersion);
}

void Simulation::restore(const std::string& file) {
  // Everything is read and checked into fresh state first; the run's own state is replaced only
  // when the whole file is accepted, so a refused file leaves the run as it was.
  const std::string data = unwrap_checkpoint(file, kCheckpointVersion);
  size_t pos = 0;
  const std::string key = bin::get_str(data, pos);
  if (key != cfg_.physics_key())
    throw std::runtime_error("checkpoint was written with other parameters: " + key);
  WorldState world = world_.read_state(data, pos);
  if (world.step > total_steps_)
    throw std::runtime_error("checkpoint is inconsistent: it is at step " +
                             std::to_string(world.step) + " of a run of " +
                             std::to_string(total_steps_) + " steps");
  Measurements meas = meas_;
  meas.load(data, pos, world.step);
  BedPacking bed;
  bed.measured = bin::get_flag<std::int32_t>(data, pos, "the settled-bed");
  for (double* v : {&bed.solid_fraction, &bed.fill_fraction, &bed.bed_packing, &bed.surface_height})
    *v = bin::finite(bin::get<double>(data, pos), "a settled-bed packing figure");
  // The observers are not the run's to copy: each loads in place (leaving itself as it was if it
  // refuses), and those already loaded take back their own state if a later part is refused.
  std::vector<std::string> before(observers_.size());
  size_t loaded = 0;
  try {
    for (Observer* o : observers_) {
      if (pos == data.size())
        throw std::runtime_error("checkpoint holds no state of the observer " + o->key());
      const std::string okey = bin::get_str(data, pos);
      if (okey != o->key())
        throw std::runtime_error("checkpoint's observer was " + okey + ", not " + o->key());
      o->save(before[loaded]);
      o->load(data, pos, world.step);
      ++loaded;
    }
    if (pos != data.size())
      throw std::runtime_error("checkpoint holds observer state (e.g. the coating spray) that this "
                               "run does not have");
  } catch (const std::runtime_error&) {
    for (size_t k = 0; k < loaded; ++k) {
      size_t at = 0;
      observers_[k]->load(before[k], at, world_.step_count());
    }
    throw;
  }
  world_.adopt(std::move(world));
  meas_ = std::move(meas);
  meas_.commit_load();
  bed_ = bed;
}

}  // namespace vibrocoat::dem
