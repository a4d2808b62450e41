#include "app/tablet_scene.hpp"

#include <fmt/format.h>

#include "runs/json.hpp"
#include "runs/tablet_tables.hpp"

namespace vibrocoat::app {

using hybrid::models::DrumTablet;

TabletCsvStream::TabletCsvStream(const std::filesystem::path& dir, const DrumTablet& model,
                                 bool dense)
    : model_(model), dense_(dense), events_(dir / "events.csv"), path_(dir / "trajectory.csv") {
  events_.write(runs::kEventsCsvHeader);
  path_.write(runs::kPathCsvHeader);
}

void TabletCsvStream::event(const hybrid::EventRecord& e) {
  events_.write(runs::csv_line(runs::event_row(model_, e)));
  const runs::PathRow after = runs::path_row(model_, e.t, e.mode_after, e.x_after, e.p_after);
  Row row{after.t, runs::csv_line(after)};
  if (!dense_) {
    path_.write(row.text);
    return;
  }
  // A sample goes after every event at or before its time; one before this event goes now
  // (the events still to come are later still).
  if (waiting_sample_ && row.t > waiting_sample_->t) {
    release_events_until(waiting_sample_->t);
    path_.write(waiting_sample_->text);
    waiting_sample_.reset();
  }
  waiting_events_.push_back(std::move(row));
}

void TabletCsvStream::sample(const hybrid::TimePoint& t, const hybrid::Segment& segment,
                             const hybrid::Vec& x) {
  if (waiting_sample_) {
    release_events_until(waiting_sample_->t);
    path_.write(waiting_sample_->text);
  }
  const runs::PathRow now = runs::path_row(model_, t, segment.mode, x, segment.p);
  waiting_sample_ = Row{now.t, runs::csv_line(now)};
}

void TabletCsvStream::release_events_until(double t) {
  while (!waiting_events_.empty() && waiting_events_.front().t <= t) {
    path_.write(waiting_events_.front().text);
    waiting_events_.pop_front();
  }
}

void TabletCsvStream::commit() {
  if (waiting_sample_) {
    release_events_until(waiting_sample_->t);
    path_.write(waiting_sample_->text);
    waiting_sample_.reset();
  }
  for (const Row& r : waiting_events_) path_.write(r.text);
  waiting_events_.clear();
  events_.commit();
  path_.commit();
}

TimedTabletRun run_tablet_to_files(const std::filesystem::path& dir, const DrumTablet& model,
                                   hybrid::Backend& backend, const ParamSet& p, int repeat,
                                   bool plot, std::function<int()> stop_requested) {
  TabletCsvStream csv(dir, model, p.integer("samples_per_period") > 0);
  runs::TabletJobOptions opt;
  opt.repeat = repeat;
  opt.keep_trajectory = false;
  opt.sink = &csv;
  opt.stop_requested = std::move(stop_requested);
  const TimedTabletRun timed = runs::run_tablet_job(model, backend, p, opt);
  csv.commit();
  write_file_atomic(dir / "summary.json",
                    runs::json_text(runs::tablet_summary(model, backend, p, timed)) + "\n");
  if (plot && !timed.interrupted) {
    run_plot_script("plot_trajectory.py",
                    {(dir / "trajectory.csv").string(), (dir / "trajectory.png").string(),
                     fmt::format("{}", model.params().R),
                     fmt::format("a/R = {:g}, Fr = {:g}, mu = {:g}, t_end = {:g} s",
                                 model.params().a_over_R, model.params().Fr, model.params().mu,
                                 p.real("t_end"))});
  }
  return timed;
}

}  // namespace vibrocoat::app
