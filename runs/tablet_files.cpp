#include "runs/tablet_files.hpp"

#include "runs/json.hpp"
#include "runs/tablet_tables.hpp"

namespace vibrocoat::runs {

using hybrid::models::DrumTablet;

TabletCsvStream::TabletCsvStream(const std::filesystem::path& dir, const DrumTablet& model,
                                 bool dense)
    : model_(model), dense_(dense), events_(dir / "events.csv"), path_(dir / "trajectory.csv") {
  events_.write(kEventsCsvHeader);
  path_.write(kPathCsvHeader);
}

void TabletCsvStream::event(const hybrid::EventRecord& e) {
  events_.write(csv_line(event_row(model_, e)));
  const PathRow after = path_row(model_, e.t, e.mode_after, e.x_after, e.p_after);
  Row row{after.t, csv_line(after)};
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
  const PathRow now = path_row(model_, t, segment.mode, x, segment.p);
  waiting_sample_ = Row{now.t, csv_line(now)};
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

TimedTabletRun write_tablet_run(const std::filesystem::path& dir, const DrumTablet& model,
                                hybrid::Backend& backend, const params::ParamSet& p, int repeat,
                                std::function<int()> stop_requested) {
  TabletCsvStream csv(dir, model, p.integer("samples_per_period") > 0);
  TabletJobOptions opt;
  opt.repeat = repeat;
  opt.keep_trajectory = false;
  opt.sink = &csv;
  opt.stop_requested = std::move(stop_requested);
  const TimedTabletRun timed = run_tablet_job(model, backend, p, opt);
  csv.commit();
  write_file_atomic(dir / "summary.json", json_text(tablet_summary(model, backend, p, timed)) + "\n");
  return timed;
}

}  // namespace vibrocoat::runs
