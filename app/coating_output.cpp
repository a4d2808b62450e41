#include "app/coating_output.hpp"

#include <fmt/format.h>

#include <iostream>

#include "app/output.hpp"

namespace vibrocoat::app {

void report_coating(const std::filesystem::path& dir, const runs::CoatingResult& r, bool plot) {
  const coating::Estimate& direct = r.cov_direct;
  const coating::Estimate& renewal = r.cov_renewal;
  const coating::Estimate& memory = r.cov_renewal_memory;
  const size_t n = r.tablets.size();
  std::cout << fmt::format(
      "coating: {:.3g} s, CoV_inter direct {:.3g} [{:.3g}, {:.3g}], renewal {:.3g} [{:.3g}, "
      "{:.3g}], with the cycles' memory {:.3g} [{:.3g}, {:.3g}]; at {:.0f} s: {:.3g} / {:.3g} / "
      "{:.3g}; {:.3g} passes per tablet; after the start the CoV falls as t^{:.2f} [{:.2f}, "
      "{:.2f}] (the extrapolation assumes t^-0.5)\n",
      r.coating_time, direct.value, direct.lo, direct.hi, renewal.value, renewal.lo, renewal.hi,
      memory.value, memory.lo, memory.hi, r.production_time, direct.value * r.to_production,
      renewal.value * r.to_production, memory.value * r.to_production,
      n ? static_cast<double>(r.passes.size()) / static_cast<double>(n) : 0.0,
      r.window_decay.exponent.value, r.window_decay.exponent.lo, r.window_decay.exponent.hi);
  if (plot) run_plot_script("plot_coating.py", {dir.string()});
}

}  // namespace vibrocoat::app
