/// `vibrocoat dem --spray` and `vibrocoat analyze --spray`: the coating results' line on stdout
/// and the plots of scripts/plot_coating.py (the files are written by runs/dem_coating.hpp).
#pragma once
#include <filesystem>

#include "runs/dem_coating.hpp"

namespace vibrocoat::app {

/// Prints the coating line (CoV_inter now and extrapolated, passes per tablet) and, with `plot`,
/// draws the figures of the coating files in dir.
void report_coating(const std::filesystem::path& dir, const runs::CoatingResult& result,
                    bool plot);

}  // namespace vibrocoat::app
