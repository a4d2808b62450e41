/// The coating spray as an observer of a DEM run (dem::Observer): every interval it looks at the
/// bed in the drum frame, casts the interval's rays (or applies the zone), credits each tablet
/// with the mass that reaches it (cap and band apart for biconvex tablets), tracks the passes and
/// records the direct CoV_inter against coating time. Its whole state goes into the DEM
/// checkpoint, so a resumed run equals an uninterrupted one bit for bit.
///
/// Coating time t = vibration time - spray.start; evaluation k happens at the DEM step
/// s0 + (k + 1) m (m = round(interval / dt) steps, s0 the spray's opening step) and covers the
/// interval that ends there, with the mass rate * m dt.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "coating/passes.hpp"
#include "coating/ray_cast.hpp"
#include "coating/spray.hpp"
#include "dem_lite/simulation.hpp"

namespace vibrocoat::coating {

/// The bed in the drum frame: positions turned by -theta about the pivot and, for biconvex
/// tablets, orientations q_drum = rot_z(-theta) q (the arrays hold the storage of the view).
struct DrumFrameBed {
  std::vector<double> x, y, z, qw, qx, qy, qz;
  BedView view;
};
/// Fills `bed` from inertial arrays; the q* pointers are read (and the view is biconvex) only when
/// shape == Biconvex. The DEM of spheres passes nullptr; a DEM of biconvex tablets its qw..qz.
void to_drum_frame(const dem::DrumState& drum, int n, const double* x, const double* y,
                   const double* z, const double* qw, const double* qx, const double* qy,
                   const double* qz, Shape shape, double radius,
                   const dem::BiconvexGeometry& geometry, double length, DrumFrameBed& bed);

struct CovPoint {
  double t = 0, cov = 0;
};
inline constexpr std::int64_t kCovSeriesPoints = 4096;

class CoatingObserver final : public dem::Observer {
 public:
  /// `spray` must be valid (SprayConfig::validate); the nozzle's z < 0 means length / 2.
  CoatingObserver(const SprayConfig& spray, const dem::World& world);

  std::int64_t steps_to_next_sample(std::int64_t step) const override;
  void observe(const dem::World& world) override;
  std::string key() const override { return spray_.key(); }
  void save(std::string& out) const override;
  void load(const std::string& in, size_t& pos, std::int64_t step) override;

  /// One evaluation on a bed given in the drum frame, ending at coating time t (tests call it
  /// directly on hand-built beds).
  void evaluate(const BedView& bed, double t);

  const SprayConfig& spray() const { return spray_; }
  double interval() const { return interval_; }  // m dt, the interval actually used
  std::int64_t evaluations() const { return evaluations_; }
  double coating_time() const { return static_cast<double>(evaluations_) * interval_; }
  const std::vector<double>& mass() const { return mass_; }
  const std::vector<double>& mass_cap() const { return cap_; }
  const std::vector<double>& mass_band() const { return band_; }
  const std::vector<double>& exposure_time() const { return exposure_; }
  double sprayed_mass() const { return sprayed_; }
  double deposited_mass() const { return deposited_; }
  double missed_mass() const { return missed_; }
  const PassTracker& passes() const { return tracker_; }
  /// CoV_inter after every cov_stride()-th evaluation (evaluations cov_stride() - 1, 2 cov_stride()
  /// - 1, ...): every one until kCovSeriesPoints are kept, then the stride doubles and every other
  /// point goes, so a run of any length keeps fewer than kCovSeriesPoints.
  const std::vector<CovPoint>& cov_series() const { return cov_series_; }
  std::int64_t cov_stride() const { return cov_stride_; }
  /// Wall-clock seconds spent in evaluate() in this process (not checkpointed).
  double cast_seconds() const { return cast_seconds_; }

 private:
  SprayConfig spray_;
  const dem::World* world_;  // its step count bounds a restored state
  Vec3 nozzle_, axis_;
  double R_ = 0, length_ = 0, interval_ = 0, dt_ = 0;
  std::int64_t s0_ = 0, every_ = 1;
  int n_ = 0;
  // State (checkpointed).
  std::int64_t evaluations_ = 0;
  double sprayed_ = 0, deposited_ = 0, missed_ = 0;
  std::vector<double> mass_, cap_, band_, exposure_;
  PassTracker tracker_;
  std::vector<CovPoint> cov_series_;
  std::int64_t cov_stride_ = 1;
  // Scratch.
  DrumFrameBed bed_;
  std::vector<double> received_;
  std::vector<char> exposed_;
  double cast_seconds_ = 0;
};

}  // namespace vibrocoat::coating
