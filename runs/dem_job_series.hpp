/// The DEM job's measurement series streamed to their CSV files as the run goes, so that a run
/// of any simulated length holds none of them in memory (the summary comes from the running
/// statistics, dem_lite/series_statistics.hpp):
///   omega_samples.csv  t,particle,omega_circ   one row per near-wall omega_circ sample
///   centroid.csv       t,y,y_drum              one row per bed-centroid sample
/// Each is written under its temporary name (runs/atomic_file.hpp) and renamed into place by
/// commit(), at the end of the run or at a stop. A checkpoint records both files' lengths;
/// restoring it continues the files found in the directory (committed by the stopped or finished
/// run, or left under a temporary name), cut back to those lengths, so a resumed run's files equal
/// the uninterrupted run's byte for byte.
#pragma once
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dem_lite/measurements.hpp"
#include "runs/atomic_file.hpp"

namespace vibrocoat::runs {

inline constexpr const char* kOmegaSamplesName = "omega_samples.csv";
inline constexpr const char* kCentroidName = "centroid.csv";
/// One row of each file (with its newline) and the header lines.
std::string omega_sample_row(const dem::OmegaSample& q);
std::string centroid_row(const dem::CentroidSample& c);
inline constexpr const char* kOmegaSamplesHeader = "t,particle,omega_circ\n";
inline constexpr const char* kCentroidHeader = "t,y,y_drum\n";

class SeriesFiles final : public dem::SeriesSink {
 public:
  /// The files in `dir` (created when missing); nothing is written before the first sample.
  explicit SeriesFiles(const std::filesystem::path& dir);
  /// Written to but not committed by then (an error ended the run): commits what was written, so
  /// that --resume from the last checkpoint finds it. Never written: leaves the directory as it was.
  ~SeriesFiles() override;

  void omega(const dem::OmegaSample& q) override;
  void centroid(const dem::CentroidSample& c) override;
  void save(std::string& out) const override;
  void load(const std::string& in, size_t& pos) override;
  void commit_load() override { resume_ = std::move(loaded_); }
  /// Renames both files into place (writing the headers of a series that got no sample).
  void commit();

 private:
  std::filesystem::path dir_;
  mutable std::unique_ptr<AtomicFileStream> omega_, centroid_;
  mutable bool started_ = false;
  std::vector<std::pair<std::filesystem::path, std::uint64_t>> resume_;  // files, lengths to keep
  std::vector<std::pair<std::filesystem::path, std::uint64_t>> loaded_;  // load()'s, not yet committed
  void start() const;  // the headers of a fresh run, or the restored files continued
};

}  // namespace vibrocoat::runs
