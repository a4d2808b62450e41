/// The output files of a single-tablet run (runs/tablet_job.hpp): events.csv and trajectory.csv,
/// streamed as the run goes, then summary.json and trajectory.png.
#pragma once
#include <deque>
#include <filesystem>
#include <functional>
#include <optional>

#include "app/output.hpp"
#include "app/schema_flags.hpp"
#include "hybrid/backend.hpp"
#include "params/tablet_keys.hpp"
#include "runs/atomic_file.hpp"
#include "runs/tablet_job.hpp"

namespace vibrocoat::app {

using runs::run_timed;
using runs::TimedTabletRun;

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
  runs::AtomicFileStream events_, path_;
  std::deque<Row> waiting_events_;
  std::optional<Row> waiting_sample_;
};

/// A streamed tablet run (runs::run_tablet_job with a TabletCsvStream, the trajectory not kept)
/// writing events.csv, trajectory.csv, summary.json into `dir` and, unless `plot` is false or the
/// run was stopped, trajectory.png. `stop_requested` as in runs::TabletJobOptions.
TimedTabletRun run_tablet_to_files(const std::filesystem::path& dir,
                                   const hybrid::models::DrumTablet& model,
                                   hybrid::Backend& backend, const ParamSet& params, int repeat,
                                   bool plot, std::function<int()> stop_requested = {});

}  // namespace vibrocoat::app
