// A measurement-series sink that drops every sample, for benchmark drivers: a simulation that
// streams its series here restores the CLI's checkpoints (which carry the sink's state, the two
// byte counts of the series files) and writes checkpoints the CLI can resume.
#pragma once
#include <cstdint>
#include <string>

#include "dem_lite/binary_io.hpp"
#include "dem_lite/measurements.hpp"

namespace vibrocoat::bench {

class DiscardSeries final : public dem::SeriesSink {
 public:
  void omega(const dem::OmegaSample&) override {}
  void centroid(const dem::CentroidSample&) override {}
  void save(std::string& out) const override {
    for (int k = 0; k < 2; ++k) dem::bin::put(out, std::uint64_t{0});
  }
  void load(const std::string& in, size_t& pos) override {
    for (int k = 0; k < 2; ++k) dem::bin::get<std::uint64_t>(in, pos);
  }
  void commit_load() override {}
};

}  // namespace vibrocoat::bench
