/// The files of a single-tablet run, written as it goes (runs/tablet_tables.hpp's rows): shared
/// by the CLI's `trajectory`, `compare` and `sweep` points and the Python package's sweep.
///   events.csv, trajectory.csv  streamed under temporary names, renamed when the run ends
///   summary.json                runs::tablet_summary, after them
#pragma once
#include <deque>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "hybrid/backend.hpp"
#include "hybrid/models/drum_tablet.hpp"
#include "hybrid/simulator.hpp"
#include "params/param_set.hpp"
#include "runs/atomic_file.hpp"
#include "runs/tablet_job.hpp"

namespace vibrocoat::runs {

/// events.csv (one row per event) and trajectory.csv (the dense samples with each event's
/// after-state spliced in at its time; the events alone without dense output), written as the
/// run goes under their temporary names and renamed by commit(); destroyed uncommitted (an
/// error), they leave no file behind. Rows wait only as long as their order needs: the last
/// sample, and the events since it.
class TabletCsvStream final : public hybrid::TrajectorySink {
 public:
  TabletCsvStream(const std::filesystem::path& dir, const hybrid::models::DrumTablet& model,
                  bool dense);
  void event(const hybrid::EventRecord& e) override;
  void sample(const hybrid::TimePoint& t, const hybrid::Segment& segment,
              const hybrid::Vec& x) override;
  /// Writes the rows still waiting and renames both files into place.
  void commit();

 private:
  struct Row {
    double t;  // s: the order of events and samples in trajectory.csv
    std::string text;
  };
  /// Writes the waiting events at or before `t` (in order, stopping at the first later one).
  void release_events_until(double t);

  const hybrid::models::DrumTablet& model_;
  bool dense_;
  AtomicFileStream events_, path_;
  std::deque<Row> waiting_events_;
  std::optional<Row> waiting_sample_;
};

/// run_tablet_job with a TabletCsvStream (the trajectory not kept) writing events.csv,
/// trajectory.csv and summary.json into `dir`; `repeat` and `stop_requested` as in
/// TabletJobOptions (a stopped run's files hold the run so far, summary "interrupted": true).
TimedTabletRun write_tablet_run(const std::filesystem::path& dir,
                                const hybrid::models::DrumTablet& model, hybrid::Backend& backend,
                                const params::ParamSet& params, int repeat,
                                std::function<int()> stop_requested = {});

}  // namespace vibrocoat::runs
