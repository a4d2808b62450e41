#include "runs/tablet_tables.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace vibrocoat::runs {

using hybrid::models::DrumTablet;

namespace {

double phase_of(const DrumTablet& model, const hybrid::TimePoint& t) {
  const double ph = model.kinematics().omega() * t.tau;
  const double two_pi = 2 * std::numbers::pi;
  double r = std::fmod(ph, two_pi);
  if (r < 0) r += two_pi;
  if (r >= two_pi) r = 0;
  return r;
}

}  // namespace

EventRow event_row(const DrumTablet& model, const hybrid::EventRecord& e) {
  const auto pos = model.position(e.mode_after, e.t.tau, e.x_after, e.p_after);
  return {e.t.seconds(model.period()), pos.psi, phase_of(model, e.t), pos.drum.x, pos.drum.y,
          e.name, model.mode_name(e.mode_after), e.ambiguous ? 1 : 0, e.t.cycles};
}

PathRow path_row(const DrumTablet& model, const hybrid::TimePoint& t, int mode,
                 const hybrid::Vec& x, const hybrid::Vec& p) {
  const auto pos = model.position(mode, t.tau, x, p);
  return {t.seconds(model.period()), pos.psi, pos.drum.x, pos.drum.y, phase_of(model, t),
          model.mode_name(mode)};
}

std::string csv_line(const EventRow& r) {
  return fmt::format("{:.17g},{},{},{:.17g},{:.17g},{:.17g},{:.17g},{},{}\n", r.t, r.event, r.mode,
                     r.psi, r.phase, r.xd, r.yd, r.ambiguous, r.cycle);
}

std::string csv_line(const PathRow& r) {
  return fmt::format("{:.17g},{},{:.17g},{:.17g},{:.17g},{:.17g}\n", r.t, r.mode, r.psi, r.xd, r.yd,
                     r.phase);
}

std::vector<EventRow> event_table(const DrumTablet& model, const hybrid::Trajectory& traj) {
  std::vector<EventRow> rows;
  rows.reserve(traj.events.size());
  for (const auto& e : traj.events) rows.push_back(event_row(model, e));
  return rows;
}

std::vector<PathRow> path_table(const DrumTablet& model, const hybrid::Trajectory& traj) {
  std::vector<PathRow> rows;
  rows.reserve(traj.samples.size() + traj.events.size());
  const double T = model.period();
  auto event = [&](const hybrid::EventRecord& e) {
    rows.push_back(path_row(model, e.t, e.mode_after, e.x_after, e.p_after));
  };
  size_t k = 0;
  for (const auto& s : traj.samples) {
    while (k < traj.events.size() && traj.events[k].t.seconds(T) <= s.t.seconds(T))
      event(traj.events[k++]);
    const auto& seg = traj.segments[s.segment];
    rows.push_back(path_row(model, s.t, seg.mode, s.x, seg.p));
  }
  for (; k < traj.events.size(); ++k) event(traj.events[k]);
  return rows;
}

std::string events_csv(const std::vector<EventRow>& table) {
  std::string out = kEventsCsvHeader;
  for (const auto& r : table) out += csv_line(r);
  return out;
}

std::string path_csv(const std::vector<PathRow>& table) {
  std::string out = kPathCsvHeader;
  for (const auto& r : table) out += csv_line(r);
  return out;
}

}  // namespace vibrocoat::runs
