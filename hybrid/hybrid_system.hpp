/// A hybrid automaton: modes with their own state dimension (zero allowed), vector fields,
/// guard (witness) functions with a crossing direction, and resets that choose the next mode.
///
/// Conventions, stated once:
///  - A guard fires on (t0, t1] of a segment only if it was non-zero at the segment start t0 and
///    crosses zero in its direction; a guard that starts at exactly zero is armed once it leaves
///    zero. This is what stops a guard from re-firing right after its own reset.
///  - Guards of a mode are listed in priority order: when several fire at the same instant the
///    first listed wins (e.g. lift-off before slip).
///  - A guard value that only touches zero (an extremum at 0) does not fire. A guard must pass
///    zero by more than 16 ulps of its `scale` (the size of the terms it is the sum of): below
///    that its sign is round-off (hybrid/event_isolation.hpp applies this in every backend).
///  - A guard carries an event id (`GuardSpec::event`, the model's enum) on which the model's
///    reset dispatches; its index is only its place in the priority order.
///  - A reset is a map (t, x-, p-) -> (mode+, x+, p+) with a list of named events (one impact can
///    be followed at once by a relaunch); it may depend on t only through T-periodic functions.
///  - `p` are segment constants: frozen along a segment, set by the reset that starts it (the
///    fixed wall position of a resting body, the launch point of a flight). Times stored in p are
///    local times of that segment.
///  - Jacobians (for the monodromy of hybrid orbits, hybrid/variational.hpp) are taken with
///    respect to the extended state y = (t, x, p) of a mode: time first, then x, then p (p is
///    constant along the flow, t grows at rate 1). Time-dependent fields, guards and resets then
///    need no separate terms, and a zero-dimensional mode is just y = (t, p). Constants that are
///    labels (a direction sign, a flag: is_label) are never differenced; their derivative is 0.
#pragma once
#include <Eigen/Core>

#include <functional>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace vibrocoat::hybrid {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

enum class Crossing { Falling, Rising, Either };

struct GuardSpec {
  std::string name;
  Crossing direction = Crossing::Falling;
  double scale = 0.0;  // magnitude of the guard's terms; 0: exact sign only
  int event = -1;      // the model's id of this guard (its enum), on which its reset dispatches
};

/// Event kinds every run has; a model numbers its own events (its enum) from 0 up.
inline constexpr int kStartEvent = -1;
inline constexpr int kEndEvent = -2;

/// One event produced by a reset, with the mode entered after it. Decisions read `kind`; `name`
/// is what outputs print.
struct EventTag {
  std::string name;
  int mode_after = 0;
  bool ambiguous = false;  // a singular case resolved by a documented convention
  int kind = 0;            // the model's id of this event (its enum)
};

struct Transition {
  std::vector<EventTag> events;
  int mode = 0;
  Vec x, p;
  bool stop = false;  // the run ends here (e.g. the system decided the motion is over)
};

class HybridSystem {
 public:
  virtual ~HybridSystem() = default;

  virtual int mode_count() const = 0;
  virtual std::string mode_name(int mode) const = 0;
  virtual int dimension(int mode) const = 0;

  /// dx/dt = f(t, x; p) of a mode with dimension > 0.
  virtual void vector_field(int mode, double t, const double* x, const Vec& p,
                            double* dxdt) const = 0;

  /// The guards active in `mode` (priority order).
  virtual const std::vector<GuardSpec>& guards(int mode, const Vec& p) const = 0;
  virtual void guard_values(int mode, double t, const double* x, const Vec& p,
                            double* g) const = 0;
  /// d/dt of each guard along the mode's flow, where has_guard_rates(mode): the event-isolation
  /// layer (hybrid/event_isolation.hpp) then finds roots that come in pairs between two samples
  /// (a dip through zero and back) at the guard's extremum. Without rates only sign changes
  /// between samples are seen.
  virtual void guard_rates(int mode, double t, const double* x, const Vec& p, double* dg) const;
  virtual bool has_guard_rates(int /*mode*/) const { return false; }
  /// Both at once (the isolation layer samples both); a model overrides it to share the work.
  virtual void guard_values_and_rates(int mode, double t, const double* x, const Vec& p,
                                      double* g, double* dg) const {
    guard_values(mode, t, x, p, g);
    guard_rates(mode, t, x, p, dg);
  }

  /// A rigorous look-ahead, where the model has one: the values and rates as above and, for each
  /// guard i, a span[i] >= 0 such that on the mode's exact flow from (t, x) the guard raised by
  /// level[i] (the event layer's touching shift) keeps on [t, t + span[i]) the sign it has at t
  /// (0: no claim; a value at 0 has none). The event layer then samples no sooner than it must
  /// and skips the dip test where the span covers the interval. On an ODE backend's dense output
  /// the span is the exact flow's through the numerical state (the drum's rest and flight states
  /// are exact for every method; on a slide a claim that the dense output contradicts within
  /// the integration error is caught at the span's end, as round-off is). With the spans, a
  /// monotone[i] >= 0 such that on [t, t + monotone[i]) guard i (raised by level[i]) is a positive
  /// multiple of a monotone function (0: no claim), so it crosses zero at most once there: a root
  /// found within it needs no search for an earlier one. Returns false where the mode has no
  /// spans (default: values and rates only).
  virtual bool guard_values_rates_spans(int mode, double t, const double* x, const Vec& p,
                                        const double* /*level*/, double* g, double* dg,
                                        double* /*span*/, double* /*monotone*/) const {
    guard_values_and_rates(mode, t, x, p, g, dg);
    return false;
  }

  virtual Transition reset(int mode, int guard, double t, const Vec& x, const Vec& p) const = 0;

  /// Makes a requested start state consistent (a body placed at rest where it cannot rest
  /// slides or leaves at once). Default: the state as given, no events.
  virtual Transition admit(int mode, double t, const Vec& x, const Vec& p) const;

  /// Forcing period T (> 0 if the system is T-periodic in t; 0 otherwise).
  virtual double period() const { return 0.0; }
  /// Longest step an ODE backend may take in `mode` (an accuracy cap; guards do not need it).
  virtual double max_step(int /*mode*/) const { return std::numeric_limits<double>::infinity(); }
  /// Guards are sampled at least this often on the flow or a backend's dense output, whatever
  /// the step, unless guard_values_rates_spans proves a longer span free of sign changes
  /// (hybrid/event_isolation.hpp). With guard rates, a dip through zero and back
  /// between two samples is found at the guard's extremum; only two extrema of one guard
  /// between two samples can hide a pair of roots.
  virtual double sample_step(int mode) const { return max_step(mode); }

  /// Closed-form flow of a mode, where one exists (a parabola, a frozen state).
  virtual bool has_exact_flow(int /*mode*/) const { return false; }
  virtual void exact_flow(int mode, double t0, const Vec& x0, const Vec& p, double t,
                          Vec& x) const;

  // Jacobians in the extended state y = (t, x, p). Defaults: fourth-order central differences
  // (difference_step); a model overrides them where it has them cheaply.
  /// d f / d y, dimension(mode) x (1 + n + np).
  virtual Mat vector_field_jacobian(int mode, double t, const Vec& x, const Vec& p) const;
  /// d h_guard / d y, length 1 + n + np.
  virtual Vec guard_gradient(int mode, int guard, double t, const Vec& x, const Vec& p) const;
  /// d y+ / d y- of reset(mode, guard, ...) (first row: t+ = t). Where a difference would
  /// change the reset's outcome (mode or event names) a far smaller central step is used, then
  /// the one-sided difference that keeps it; if neither side keeps it the reset is not
  /// differentiable there (NumericalError).
  virtual Mat reset_jacobian(int mode, int guard, double t, const Vec& x, const Vec& p) const;
  /// d y+ / d y of admit(mode, ...), the same way.
  virtual Mat admit_jacobian(int mode, double t, const Vec& x, const Vec& p) const;
  /// Whether segment constant p[index] of `mode` is a discrete label.
  virtual bool is_label(int /*mode*/, int /*index*/) const { return false; }
};

/// y = (t, x, p) as one vector, and its size.
Vec extended_state(double t, const Vec& x, const Vec& p);
/// (1, f, 0): the extended vector field (f empty in a zero-dimensional mode).
Vec extended_field(const HybridSystem& sys, int mode, double t, const Vec& x, const Vec& p);

/// Difference step of component j of y = (t, x, p) of `mode` (x of size n): 2e-4 of
/// max(|y_j|, 1e-2), of T for t; 0 for labels.
double difference_step(const HybridSystem& sys, int mode, const Vec& y, int j, int n);

/// Differenced Jacobian of an instantaneous transition y -> y+ (a reset or admission,
/// evaluated by `apply` at (t, x, p)) with the outcome-keeping rule of reset_jacobian. Columns
/// of label constants are 0. Used by the defaults above.
Mat transition_jacobian(const HybridSystem& sys, int mode, double t, const Vec& x, const Vec& p,
                        const std::function<Transition(double, const Vec&, const Vec&)>& apply);

/// A numerical failure (solver error, Zeno without a policy): says what failed and when.
class NumericalError : public std::runtime_error {
 public:
  NumericalError(const std::string& what, double t) : std::runtime_error(what), t_(t) {}
  double time() const { return t_; }

 private:
  double t_;
};

}  // namespace vibrocoat::hybrid
