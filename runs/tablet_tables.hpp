/// The rows of a single-tablet run's tables, column by column: events.csv (every event with the
/// state after it) and trajectory.csv (the dense samples with each event's after-state spliced in
/// at its time). One definition of the columns and their text, shared by the CLI's streamed
/// writer (app/tablet_scene.hpp, row by row as the run goes) and the Python package's `.events` /
/// `.samples` (whole tables from a kept trajectory).
/// Columns (INTERFACE.md):
///   events:     t, event, mode, psi, phase, xd, yd, ambiguous, cycle
///   trajectory: t, mode, psi, xd, yd, phase
/// t in s; psi the wall position (rad, 0 = bottom); phase = omega tau mod 2 pi; (xd, yd) the
/// tablet's centre in the drum frame (m); mode the mode entered (its name).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "hybrid/event_log.hpp"
#include "hybrid/models/drum_tablet.hpp"

namespace vibrocoat::runs {

struct EventRow {
  double t, psi, phase, xd, yd;
  std::string event, mode;
  int ambiguous;
  std::int64_t cycle;
};

struct PathRow {
  double t, psi, xd, yd, phase;
  std::string mode;
};

/// The row of an event (the state after it).
EventRow event_row(const hybrid::models::DrumTablet& model, const hybrid::EventRecord& e);
/// The trajectory.csv row of the state (mode, x, p) at `t`.
PathRow path_row(const hybrid::models::DrumTablet& model, const hybrid::TimePoint& t, int mode,
                 const hybrid::Vec& x, const hybrid::Vec& p);

/// The header lines of events.csv and trajectory.csv, and one row as its line (doubles to 17
/// significant digits: they read back exactly).
inline constexpr const char* kEventsCsvHeader = "t,event,mode,psi,phase,xd,yd,ambiguous,cycle\n";
inline constexpr const char* kPathCsvHeader = "t,mode,psi,xd,yd,phase\n";
std::string csv_line(const EventRow& row);
std::string csv_line(const PathRow& row);

/// The whole tables of a kept trajectory: events in order; the samples in order, each preceded by
/// the events at or before its time, then the events after the last sample.
std::vector<EventRow> event_table(const hybrid::models::DrumTablet& model,
                                  const hybrid::Trajectory& traj);
std::vector<PathRow> path_table(const hybrid::models::DrumTablet& model,
                                const hybrid::Trajectory& traj);

/// events.csv and trajectory.csv of whole tables.
std::string events_csv(const std::vector<EventRow>& table);
std::string path_csv(const std::vector<PathRow>& table);

}  // namespace vibrocoat::runs
