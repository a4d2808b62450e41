/// Passes of tablets through the spray, from a sequence of evaluations at a fixed interval.
///
/// Evaluation k (coating time t_k = (k + 1) interval) covers [t_k - interval, t_k) and says which
/// tablets were exposed and what mass each received. A pass starts at the start of the first
/// exposed interval and ends at the end of the last exposed one; an unexposed stretch of at most
/// `gap` seconds inside a pass is a flicker (a neighbour briefly in front, no ray drawn on it), not
/// the end of the pass (the hysteresis). Residence time = leave - enter; cycle time = the time
/// between the entries of consecutive passes of one tablet.
///
/// Censoring: a pass that was open at the first evaluation (the tablet sat in the spray when it
/// opened) or is still open at the end has an unknown length; it is kept (its mass is real) but
/// marked incomplete, and neither its residence time nor a cycle starting from it is used.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace vibrocoat::coating {

struct Pass {  // no padding: checkpoints hold it byte for byte
  double enter = 0, leave = 0;  // coating time (s)
  double mass = 0;              // kg received during the pass
  std::int32_t tablet = 0;
  std::int32_t complete = 1;    // neither left- nor right-censored
  double residence() const { return leave - enter; }
};

/// Each of `tablets` tablets' mass at coating time t from its passes: the passes ended by t, and
/// the share (t - enter) / residence of a pass open at t (a uniform flux within a pass). At the
/// time of the passes' last evaluation (with the open ones) it is the mass the tablets received.
std::vector<double> masses_at(const std::vector<Pass>& passes, int tablets, double t);

/// The visits to the spray among `passes`: those delivering at least `share` of the mean pass
/// mass, in the same order. The rest are glimpses, a ray or a few reaching a tablet below the
/// surface through the bed's gaps (most of a sphere bed's passes with the ray spray): each is a
/// pass with its own residence and cycle, which the visits' statistics leave out. Their mass
/// still belongs to the tablets (masses_at and the direct CoV count it).
std::vector<Pass> visits(const std::vector<Pass>& passes, double share);

class PassTracker {
 public:
  PassTracker() = default;
  PassTracker(int tablets, double interval, double gap);

  /// Evaluation at coating time t (the end of its interval): exposed[i] != 0 when tablet i was in
  /// the spray, mass[i] what it received.
  void record(double t, const std::vector<char>& exposed, const std::vector<double>& mass);
  /// Closed passes, plus (if `with_open`) the open ones as incomplete passes ending at their last
  /// exposure; sorted by tablet, then entry.
  std::vector<Pass> passes(bool with_open) const;
  int tablets() const { return static_cast<int>(open_.size()); }

  void save(std::string& out) const;
  /// What a restored tracker must match: the run's tablets, interval and gap, and the coating
  /// time its evaluations cannot pass (s).
  struct Expected {
    int tablets = 0;
    double interval = 0, gap = 0, horizon = 0;
  };
  /// The state save() wrote; refused (std::runtime_error, saying what) unless it is of
  /// `expected`'s tablets, interval and gap, its flags 0 or 1, its passes of those tablets and
  /// every time and mass finite.
  void load(const std::string& in, size_t& pos, const Expected& expected);

 private:
  double interval_ = 0, gap_ = 0;
  double first_t_ = -1;  // coating time of the first evaluation
  std::vector<char> open_;
  std::vector<double> enter_, last_end_, mass_;
  std::vector<Pass> closed_;
};

}  // namespace vibrocoat::coating
