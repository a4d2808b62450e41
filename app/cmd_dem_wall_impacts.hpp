/// `dem --record-wall-impacts`: wall_impacts.csv (one line per wall impact, the columns of
/// dem::WallImpact) and the wall_impacts entry of summary.json (dem::WallImpactStats).
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dem_lite/wall_impacts.hpp"

namespace vibrocoat::app {

/// Writes dir/wall_impacts.csv atomically and returns the summary entry (mu_wall: the wall's
/// friction, against which the point-mass coulomb reset is scored).
nlohmann::ordered_json write_wall_impacts(const std::filesystem::path& dir,
                                          const dem::WallImpacts& record, double mu_wall);

}  // namespace vibrocoat::app
