#include "coating/passes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <string>

#include "dem_lite/binary_io.hpp"

namespace vibrocoat::coating {

namespace bin = dem::bin;

std::vector<double> masses_at(const std::vector<Pass>& passes, int tablets, double t) {
  std::vector<double> m(tablets, 0.0);
  for (const Pass& p : passes) {
    if (p.enter >= t) continue;
    const double span = p.leave - p.enter;
    m[p.tablet] += p.leave <= t || span <= 0 ? p.mass : p.mass * (t - p.enter) / span;
  }
  return m;
}

std::vector<Pass> visits(const std::vector<Pass>& passes, double share) {
  double total = 0;
  for (const Pass& p : passes) total += p.mass;
  const double floor = passes.empty() ? 0 : share * total / static_cast<double>(passes.size());
  std::vector<Pass> out;
  std::copy_if(passes.begin(), passes.end(), std::back_inserter(out),
               [floor](const Pass& p) { return p.mass >= floor; });
  return out;
}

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

void PassTracker::load(const std::string& in, size_t& pos, const Expected& e) {
  const auto count = static_cast<size_t>(e.tablets);
  const double interval = bin::get<double>(in, pos), gap = bin::get<double>(in, pos);
  if (interval != e.interval || gap != e.gap)
    bin::inconsistent("the spray passes were tracked with interval " + std::to_string(interval) +
                      " s and gap " + std::to_string(gap) + " s, this run's are " +
                      std::to_string(e.interval) + " s and " + std::to_string(e.gap) + " s");
  auto time = [&](double t, const char* what) {
    if (!(std::fabs(bin::finite(t, what)) <= e.horizon + interval))
      bin::inconsistent(std::string(what) + " " + std::to_string(t) + " s lies after the run");
    return t;
  };
  const double first = bin::get<double>(in, pos);
  if (first != -1) time(first, "the first evaluation's time");
  auto open = bin::get_vec_n<char>(in, pos, count, "the open-pass flags");
  for (char f : open)
    if (f != 0 && f != 1) bin::inconsistent("an open-pass flag is not 0 or 1");
  std::array<std::vector<double>, 3> fields;  // enter, last_end, mass
  for (auto& v : fields) {
    v = bin::get_vec_n<double>(in, pos, count, "a per-tablet pass field");
    for (double x : v) bin::finite(x, "a per-tablet pass figure");
  }
  auto closed = bin::get_vec<Pass>(in, pos);
  for (const Pass& p : closed) {
    bin::in_range(p.tablet, 0, e.tablets - 1, "a pass's tablet");
    bin::in_range(p.complete, 0, 1, "a pass's complete flag");
    time(p.enter, "a pass's entry");
    time(p.leave, "a pass's exit");
    bin::finite(p.mass, "a pass's mass");
  }
  interval_ = interval;
  gap_ = gap;
  first_t_ = first;
  open_ = std::move(open);
  enter_ = std::move(fields[0]);
  last_end_ = std::move(fields[1]);
  mass_ = std::move(fields[2]);
  closed_ = std::move(closed);
}

}  // namespace vibrocoat::coating
