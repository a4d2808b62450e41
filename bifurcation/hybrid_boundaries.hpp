/// The boundary quantities (poincare_map.hpp) of a recorded hybrid run, from HybridSystem's
/// public calls alone, for any model whose Poincare map is a section of its runs:
///  - in every segment that ends within events 0..last, each guard's interior extremum on its
///    armed side (a minimum of a Falling guard, a maximum of a Rising one) nearest 0: there the
///    guard and its rate are both 0 when the quantity vanishes, a grazing at which a new event
///    appears (value = guard / GuardSpec::scale, or the guard itself where scale is 0; +inf if
///    the guard has no such extremum in the segment; Tangency::ExtremumTouch);
///  - at every segment start, each guard of the mode (signed and scaled the same way): a border
///    collision at which the segment starts on that guard's surface (identically 0 where the
///    model starts it there by construction; such quantities are never located);
///  - at every guard event, each other guard of the mode (signed positive on its armed side,
///    scaled the same way): a border collision at which two events coincide and swap order;
///  - at every guard event, the squared rate h_y . F of the firing guard (in units of
///    (scale / T)^2): a grazing at which the event becomes tangent and disappears (squared
///    because the rate goes as the square root of the distance to that point;
///    Tangency::EventTangent).
/// The extrema are found on `samples` equal sub-intervals and refined by Brent's minimisation
/// on the guard evaluated along the mode's flow (exact flow, the frozen state of a
/// zero-dimensional mode, or the backend re-integrating the segment from the nearest sample).
#pragma once
#include <cstddef>
#include <vector>

#include "bifurcation/poincare_map.hpp"
#include "hybrid/backend.hpp"
#include "hybrid/event_log.hpp"

namespace vibrocoat::bifurcation {

std::vector<BoundaryQuantity> guard_boundaries(const hybrid::HybridSystem& sys,
                                               hybrid::Backend& backend,
                                               const hybrid::Trajectory& traj, std::size_t last,
                                               int samples = 64);

}  // namespace vibrocoat::bifurcation
