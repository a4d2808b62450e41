#include "runs/dem_wall_impacts.hpp"

#include <fmt/format.h>

#include <cmath>

#include "runs/atomic_file.hpp"
#include "runs/json.hpp"

namespace vibrocoat::runs {

void write_wall_impacts_csv(const std::filesystem::path& dir,
                            const std::vector<dem::WallImpact>& impacts, const std::string& shape) {
  AtomicFileStream csv(dir / kWallImpactsName);
  csv.write(kWallImpactsHeader);
  for (const auto& r : impacts)
    csv.write(fmt::format(
        "{:.9g},{},{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},"
        "{:.6g},{:.9g},{:.9g},{},{},{}\n",
        r.t, r.particle, shape, r.steps, r.psi, r.vn_before, r.vt_before, r.vn_after,
        r.vt_after, r.vt_cross_after, r.slip_before, r.slip_t_before, r.slip_after,
        r.slip_t_after, r.slip_min, r.impulse_n, r.impulse_t,
        std::isnan(r.axis_angle) ? std::string() : fmt::format("{:.6g}", r.axis_angle), r.sticks,
        r.timed_out));
  csv.commit();
}

nlohmann::ordered_json wall_impacts_summary(const std::vector<dem::WallImpact>& impacts,
                                            const std::string& shape, double mu_wall) {
  const dem::WallImpactStats s = dem::wall_impact_stats(impacts, mu_wall);
  nlohmann::ordered_json j;
  j["method"] =
      "an impact starts at a wall contact after >= 1 ms without one and ends when the centre's "
      "relative normal velocity points out of the wall and the wall pushes no more, or after two "
      "elastic Hertz contact times at the impact speed; "
      "velocities relative to the drum's material point at the centre (centre) and at the "
      "contact point (slip); P = the wall's measured normal impulse per unit mass; sticks: the "
      "contact point's slip along its initial direction reached zero; impacts starting at "
      "vibration time >= skip";
  j["file"] = kWallImpactsName;
  j["shape"] = shape;
  j["impacts"] = s.impacts;
  j["sticking"] = s.sticking;
  j["slipping"] = s.slipping;
  j["stick_share"] = json_value(s.stick_share);
  j["stick_share_se"] = json_value(s.stick_share_se);
  j["mu_eff"] = json_value(s.mu_eff);
  j["mu_eff_se"] = json_value(s.mu_eff_se);
  j["mu_eff_fit"] = "slipping impacts: vt_after - vt_before = -mu_eff P, least squares through 0";
  j["stick_keep"] = json_value(s.stick_keep);
  j["stick_keep_se"] = json_value(s.stick_keep_se);
  j["restitution"] = json_value(s.restitution);
  j["restitution_impacts"] = s.restitution_impacts;
  j["mu_wall"] = json_value(mu_wall);
  j["coulomb_rms"] = json_value(s.coulomb_rms);
  j["fitted_rms"] = json_value(s.fitted_rms);
  j["vt_before_rms"] = json_value(s.vt_before_rms);
  j["mu_coulomb"] = json_value(s.mu_coulomb);
  j["mu_coulomb_rms"] = json_value(s.mu_coulomb_rms);
  j["mu_coulomb_vn"] = json_value(s.mu_coulomb_vn);
  j["mu_coulomb_vn_rms"] = json_value(s.mu_coulomb_vn_rms);
  j["rms_resets"] =
      "coulomb_rms: measured vt_after minus max(0, vt_before - mu_wall P); fitted_rms: minus "
      "max(vt_before - mu_eff P, stick_keep vt_before); vt_before_rms for scale (m/s); mu_coulomb: "
      "the mu of least RMS for max(0, vt_before - mu P) over all impacts; mu_coulomb_vn: the same "
      "with P = vn_before (a point mass with e = 0)";
  return j;
}

}  // namespace vibrocoat::runs
