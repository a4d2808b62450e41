/// The rocking drum (MODEL.md): pivot P at the origin, drum centre at rest at (R, 0), the drum
/// turning rigidly about P (axis z) by theta(t) = (a/R) sin(omega t) once the vibration starts.
/// A Wall answers, for a sphere at a point, its overlaps and inward normals (distance and
/// normal); its velocity at a point is the drum's rigid motion, theta_dot k x r.
/// Two walls: the exact cylinder and the article's N-plate polygon (plates tangent to the circle
/// of radius R, plate k centred at psi_k = 2 pi k / N, so plate 0 is the bottom).
#pragma once
#include <cmath>
#include <memory>
#include <vector>

#include "dem_lite/config.hpp"
#include "dem_lite/vec3.hpp"

namespace vibrocoat::dem {

/// The drum's pose at one instant.
struct DrumState {
  double theta = 0, theta_dot = 0, cos_t = 1, sin_t = 0;
  double R = 0;
  Vec3 centre() const { return {R * cos_t, R * sin_t, 0}; }
  /// Velocity of the drum's material point at r: theta_dot k x r.
  Vec3 velocity(const Vec3& r) const { return {-theta_dot * r.y, theta_dot * r.x, 0}; }
  /// Inertial -> drum frame (rotation by -theta about the pivot).
  Vec3 to_drum(const Vec3& r) const {
    return {cos_t * r.x + sin_t * r.y, -sin_t * r.x + cos_t * r.y, r.z};
  }
  Vec3 from_drum(const Vec3& r) const {
    return {cos_t * r.x - sin_t * r.y, sin_t * r.x + cos_t * r.y, r.z};
  }
};

/// theta(tau) = (a/R) sin(omega tau) for vibration time tau >= 0, 0 before.
DrumState drum_state(const DemConfig& cfg, double tau);

/// One wall contact: the contact id (plate index; 0 for the cylinder), overlap and the unit
/// normal pointing from the wall into the drum (toward the sphere), in the inertial frame.
struct WallHit {
  int id = 0;
  double overlap = 0;
  Vec3 normal;
};

class Wall {
 public:
  static constexpr int kMaxHits = 3;
  virtual ~Wall() = default;
  /// Writes the contacts of a sphere of `radius` at inertial `r` into hits; returns their count.
  virtual int contacts(const Vec3& r, double radius, const DrumState& drum,
                       WallHit* hits) const = 0;
  /// Signed distance from the sphere centre to the nearest wall surface (> 0 inside).
  virtual double distance(const Vec3& r, const DrumState& drum) const = 0;
  /// Effective radius of curvature R* of a sphere contact (concave cylinder: r R / (R - r)).
  virtual double contact_radius(double radius) const = 0;
  Vec3 velocity(const Vec3& point, const DrumState& drum) const { return drum.velocity(point); }
};

class CylinderWall final : public Wall {
 public:
  explicit CylinderWall(double R) : R_(R) {}
  int contacts(const Vec3& r, double radius, const DrumState& drum, WallHit* hits) const override;
  double distance(const Vec3& r, const DrumState& drum) const override;
  double contact_radius(double radius) const override { return radius * R_ / (R_ - radius); }

 private:
  double R_;
};

class PlateWall final : public Wall {
 public:
  PlateWall(double R, int plates);
  int contacts(const Vec3& r, double radius, const DrumState& drum, WallHit* hits) const override;
  double distance(const Vec3& r, const DrumState& drum) const override;
  double contact_radius(double radius) const override { return radius; }

 private:
  /// Height above plate k (any integer; taken mod N) of a drum-frame point; its inward normal.
  double height(const Vec3& d, long k, Vec3& normal) const;
  long nearest_plate(const Vec3& d) const;

  double R_;
  int n_;
  std::vector<double> sin_, cos_;  // of psi_k = 2 pi k / N
};

std::unique_ptr<Wall> make_wall(const DemConfig& cfg);

/// psi of a point in the drum frame: its polar angle about the drum centre (R, 0), from the
/// downward direction, counter-clockwise positive (MODEL.md).
inline double polar_angle(const Vec3& r_drum, double R) {
  return std::atan2(r_drum.x - R, -r_drum.y);
}

}  // namespace vibrocoat::dem
