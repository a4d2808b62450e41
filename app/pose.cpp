#include "app/pose.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "dem_lite/contact_query.hpp"
#include "params/input_error.hpp"

namespace vibrocoat::app {

using params::InputError;

dem::Pose parse_pose(const std::string& flag, const std::string& text) {
  const std::string rule = "POSE = x,y,z,qw,qx,qy,qz (centroid in m, unit quaternion body -> world, w first)";
  std::vector<double> v;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0')
      throw InputError(fmt::format("{}: value '{}': '{}' is not a number; {}", flag, text, item, rule));
    if (!std::isfinite(x))
      throw InputError(fmt::format("{}: value '{}': '{}' is not finite; {}", flag, text, item, rule));
    v.push_back(x);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (v.size() != 7)
    throw InputError(fmt::format("{}: value '{}': {} numbers, expected 7; {}", flag, text, v.size(), rule));
  const dem::Quat q{v[3], v[4], v[5], v[6]};
  const double n = dem::norm(q);
  if (!(std::abs(n - 1.0) <= dem::kPoseUnitTolerance))
    throw InputError(fmt::format("{}: value '{}': quaternion norm {:.17g} is not 1 within 1e-9; {}",
                                 flag, text, n, rule));
  return {{v[0], v[1], v[2]}, dem::normalized(q)};
}

}  // namespace vibrocoat::app
