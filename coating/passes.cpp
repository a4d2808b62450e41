#include "coating/passes.hpp"

#include <algorithm>

#include "dem_lite/binary_io.hpp"

namespace vibrocoat::coating {

namespace bin = dem::bin;

PassTracker::PassTracker(int tablets, double interval, double gap)
    : interval_(interval), gap_(gap), open_(tablets, 0), enter_(tablets, 0),
      last_end_(tablets, 0), mass_(tablets, 0) {}

void PassTracker::record(double t, const std::vector<char>& exposed,
                         const std::vector<double>& mass) {
  if (first_t_ < 0) first_t_ = t;
  const int n = tablets();
  // A small tolerance so that an exact multiple of the interval counts as within the gap.
  const double tol = 1e-9 * interval_;
  for (int i = 0; i < n; ++i) {
    if (exposed[i]) {
      if (!open_[i]) {
        open_[i] = 1;
        enter_[i] = t - interval_;
        mass_[i] = 0;
      }
      last_end_[i] = t;
      mass_[i] += mass[i];
    } else if (open_[i] && t - last_end_[i] > gap_ + tol) {
      Pass p;
      p.tablet = i;
      p.enter = enter_[i];
      p.leave = last_end_[i];
      p.mass = mass_[i];
      p.complete = enter_[i] > first_t_ - interval_ + tol;
      closed_.push_back(p);
      open_[i] = 0;
    }
  }
}

std::vector<Pass> PassTracker::passes(bool with_open) const {
  std::vector<Pass> out = closed_;
  if (with_open)
    for (int i = 0; i < tablets(); ++i)
      if (open_[i]) out.push_back({enter_[i], last_end_[i], mass_[i], i, 0});
  std::stable_sort(out.begin(), out.end(), [](const Pass& a, const Pass& b) {
    return a.tablet != b.tablet ? a.tablet < b.tablet : a.enter < b.enter;
  });
  return out;
}

void PassTracker::save(std::string& out) const {
  bin::put(out, interval_);
  bin::put(out, gap_);
  bin::put(out, first_t_);
  bin::put_vec(out, open_);
  bin::put_vec(out, enter_);
  bin::put_vec(out, last_end_);
  bin::put_vec(out, mass_);
  bin::put_vec(out, closed_);
}

void PassTracker::load(const std::string& in, size_t& pos) {
  interval_ = bin::get<double>(in, pos);
  gap_ = bin::get<double>(in, pos);
  first_t_ = bin::get<double>(in, pos);
  open_ = bin::get_vec<char>(in, pos);
  enter_ = bin::get_vec<double>(in, pos);
  last_end_ = bin::get_vec<double>(in, pos);
  mass_ = bin::get_vec<double>(in, pos);
  closed_ = bin::get_vec<Pass>(in, pos);
}

}  // namespace vibrocoat::coating
