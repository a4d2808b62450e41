/// The wall-impact record of a DEM run (`record_wall_impacts`, dem_lite/wall_impacts.hpp) as
/// files, shared by `vibrocoat dem --record-wall-impacts` and the Python package's
/// `dem(record_wall_impacts=True)`:
///   wall_impacts.csv  one row per impact, the columns of dem::WallImpact (kWallImpactsHeader;
///                     axis_angle empty for spheres), written atomically
///   summary.json's wall_impacts entry: dem::WallImpactStats with the method text
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dem_lite/wall_impacts.hpp"

namespace vibrocoat::runs {

inline constexpr const char* kWallImpactsName = "wall_impacts.csv";
inline constexpr const char* kWallImpactsHeader =
    "t,particle,shape,steps,psi,vn_before,vt_before,vn_after,vt_after,vt_cross_after,"
    "slip_before,slip_t_before,slip_after,slip_t_after,slip_min,impulse_n,impulse_t,"
    "axis_angle,sticks,timed_out\n";

/// Writes dir/wall_impacts.csv of `impacts` (the tablets' `shape`, "sphere" or "biconvex").
void write_wall_impacts_csv(const std::filesystem::path& dir,
                            const std::vector<dem::WallImpact>& impacts, const std::string& shape);

/// The wall_impacts entry of summary.json (mu_wall: the wall's friction, against which the
/// point-mass coulomb reset is scored); doubles follow runs/json.hpp.
nlohmann::ordered_json wall_impacts_summary(const std::vector<dem::WallImpact>& impacts,
                                            const std::string& shape, double mu_wall);

}  // namespace vibrocoat::runs
