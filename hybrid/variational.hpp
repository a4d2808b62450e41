/// Sensitivities of hybrid trajectories: the monodromy of a hybrid orbit composed from the
/// model's own Jacobians (HybridSystem, extended state y = (t, x, p)), the way COCO's hybrid
/// toolbox composes it: flow Jacobians along segments, joined at every event by the saltation
/// matrix
///   S = R_y + (F+ - R_y F-) h_y^T / (h_y . F-),
/// where F = (1, f, 0) is the extended field before (-) and after (+) the reset R and h the
/// guard. With time a state, h_t and R_t terms are the first columns of h_y and R_y, and a
/// zero-dimensional mode (state frozen in p, guards functions of t) has F = (1, 0) and an
/// identity flow. Perturbations are compared at equal elapsed time; at a section event the
/// projection P = I - F- h_y^T / (h_y . F-) moves a perturbation onto the guard surface, where
/// its first component is the shift of the event time.
#pragma once
#include <cstddef>

#include "hybrid/event_log.hpp"
#include "hybrid/hybrid_system.hpp"

namespace vibrocoat::hybrid {

struct VariationalOptions {
  double rtol = 1e-11, atol = 1e-13;  // of the variational equations (Dormand-Prince 5(4))
};

/// d y(t0 + s) / d y(t0) along one segment of `mode` with constants p: the identity for a
/// zero-dimensional mode, central differences of exact_flow where the mode has one, and the
/// variational equations dPhi/ds = (d f / d y) Phi integrated with the state elsewhere.
Mat flow_jacobian(const HybridSystem& sys, int mode, double t0, const Vec& x0, const Vec& p,
                  double s, const VariationalOptions& options = {});

/// The event's pieces: the guard-surface projection P and the reset Jacobian R_y, at the
/// state (x, p) of `mode` just before the event at t; `mode_after`, x+, p+ are the reset's.
struct EventJacobian {
  Mat projection;  // P
  Mat reset;       // R_y
  Mat saltation;   // S = R_y P + F+ h_y^T / (h_y . F-)
};
EventJacobian event_jacobian(const HybridSystem& sys, int mode, int guard, double t, const Vec& x,
                             const Vec& p, int mode_after, const Vec& x_after, const Vec& p_after);

/// The perturbation carried by a recorded trajectory (SimulatorOptions::keep_states) from its
/// start, where d y0 = `d_start` (one column per input of the caller), to the event `last` (an
/// index into traj.events; a further event of the same reset names that reset).
struct EventSensitivity {
  Mat before;   // d y on the guard surface, before the reset (row 0: d t of the event)
  Mat after;    // d y just after the reset
  int mode_before = 0, mode_after = 0;
};
EventSensitivity trajectory_sensitivity(const HybridSystem& sys, const Trajectory& traj,
                                        const Mat& d_start, std::size_t last,
                                        const VariationalOptions& options = {});

}  // namespace vibrocoat::hybrid
