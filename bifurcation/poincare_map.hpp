/// A one-parameter family of Poincare maps x' = P(x; lambda), the object that the periodic-orbit,
/// continuation and orbit-diagram machinery of this module works on (STYLE.md: bifurcation uses
/// the hybrid model only through its Poincare map).
///
/// Conventions, stated once:
///  - Components flagged by is_angle() are phases (rad, period 2 pi). A map accepts any real value
///    there and returns its image reduced to [0, 2 pi); differences of angle components are taken
///    modulo 2 pi (angle_difference), so a branch may be followed with an unwrapped lift.
///  - `signature` names the event sequence of one return (e.g. "F0R": a flight with no near miss
///    that ends in an immediate relaunch). Along a branch, a change of signature is a non-smooth
///    (border-collision or grazing) bifurcation; the map itself says which (classify_change).
///  - Maps may hold mutable solver state: one instance per thread (MapFactory).
#pragma once
#include <Eigen/Core>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace vibrocoat::bifurcation {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

enum class SectionKind { Strobe, Liftoff, Impact };

/// What a special point of a branch is. Decisions compare these; outputs print point_type_name.
/// Smooth: the multipliers pass the unit circle; non-smooth: an event appears or disappears.
enum class PointType { None, PeriodDoubling, Fold, BranchPoint, BorderCollision, Grazing };

inline const char* point_type_name(PointType t) {
  switch (t) {
    case PointType::None: return "none";
    case PointType::PeriodDoubling: return "period_doubling";
    case PointType::Fold: return "fold";
    case PointType::BranchPoint: return "branch_point";
    case PointType::BorderCollision: return "border_collision";
    case PointType::Grazing: return "grazing";
  }
  return "none";
}

inline bool is_smooth(PointType t) {
  return t == PointType::PeriodDoubling || t == PointType::Fold || t == PointType::BranchPoint;
}

/// One crossing of a section recorded during a return (for orbit diagrams): the forcing phase
/// omega t mod 2 pi of the crossing and one value that describes the state there (see the map).
struct SectionRecord {
  SectionKind kind = SectionKind::Liftoff;
  double phase = 0;
  double value = 0;
};

struct MapRequest {
  bool jacobian = false;  // fill MapStep::jacobian and MapStep::dparam
  bool records = false;   // fill MapStep::records
  bool boundaries = false;  // fill MapStep::boundaries (maps where they cost extra work)
};

/// A quantity of one return that vanishes where the map is non-smooth (MODEL.md: grazing and
/// border collisions): along a branch of one signature it is smooth and keeps its sign, and a
/// branch that ends (or changes its signature) where one of them reaches 0 is located as that
/// tangency (continuation.hpp). Each is scaled by the map to order 1 and listed in the same
/// order for every return of one signature.
/// Which side of a grazing a quantity sees (continuation decides by this, never by `event`).
enum class Tangency {
  None,           // not the two sides of one grazing (e.g. a border collision)
  EventTangent,   // the squared rate of an event that happens: 0 where it becomes tangent and
                  // disappears (seen from the impacting side, where the map is singular)
  ExtremumTouch,  // a guard's extremum on its armed side: 0 where it touches and an event
                  // appears (seen from the near-miss side, where the map is smooth)
};

struct BoundaryQuantity {
  PointType kind = PointType::BorderCollision;  // Grazing: a guard and its rate both 0
  std::string event;  // what appears or disappears there, e.g. "impact at a gap minimum"
  double value = 0;   // +inf: no such point in this return (e.g. a flight without a gap minimum)
  Tangency tangency = Tangency::None;
};

struct MapStep {
  Vec x;              // P(x), angle components in [0, 2 pi)
  Mat jacobian;       // dP/dx (when requested)
  Vec dparam;         // dP/dlambda (when requested; empty: the caller differences in lambda)
  std::string signature;
  double drift = 0;   // Delta psi of the return (rad), 0 where the model has none
  double cycles = 0;  // forcing periods elapsed during the return
  std::vector<SectionRecord> records;
  std::vector<BoundaryQuantity> boundaries;  // of this return (filled by maps that know them)
  /// The border-collision quantities of the model's own decisions in this return (e.g. a
  /// landing's N_slide: slide or relaunch), always filled by maps that have them (they cost no
  /// integration; also listed in `boundaries`). Where one changes sign the event sequence may
  /// keep its signature while the Jacobian jumps (a continuous border collision):
  /// continuation compares their signs between branch points. +inf: no such decision here.
  std::vector<BoundaryQuantity> decisions;
};

/// The map cannot be evaluated there (no lift-off, no landing within the search horizon, solver
/// failure). Continuation treats it as a failed step; orbit diagrams mark the column failed.
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class PoincareMap {
 public:
  virtual ~PoincareMap() = default;
  virtual int dimension() const = 0;
  virtual bool is_angle(int /*component*/) const { return false; }
  /// The continuation parameter, e.g. "Fr".
  virtual std::string parameter_name() const = 0;
  /// Method and tolerances, recorded with every result.
  virtual std::string description() const = 0;
  virtual MapStep step(const Vec& x, double lambda, const MapRequest& request) const = 0;
  /// The non-smooth bifurcation at which the signature changes from a to b.
  virtual PointType classify_change(const std::string& /*a*/, const std::string& /*b*/) const {
    return PointType::BorderCollision;
  }
};

using MapFactory = std::function<std::unique_ptr<PoincareMap>()>;

/// a - b with angle components reduced to (-pi, pi].
Vec angle_difference(const PoincareMap& map, const Vec& a, const Vec& b);
/// x with angle components reduced to [0, 2 pi).
Vec reduce_angles(const PoincareMap& map, const Vec& x);
double wrap_2pi(double phase);
double wrap_pi(double phase);

}  // namespace vibrocoat::bifurcation
