#include "runs/dem_job_series.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "dem_lite/binary_io.hpp"

namespace vibrocoat::runs {

namespace fs = std::filesystem;

std::string omega_sample_row(const dem::OmegaSample& q) {
  return fmt::format("{:.9g},{},{:.9g}\n", q.t, q.particle, q.omega);
}

std::string centroid_row(const dem::CentroidSample& c) {
  return fmt::format("{:.9g},{:.12g},{:.12g}\n", c.t, c.y, c.y_drum);
}

SeriesFiles::SeriesFiles(const fs::path& dir)
    : dir_(dir),
      omega_(std::make_unique<AtomicFileStream>(dir / kOmegaSamplesName)),
      centroid_(std::make_unique<AtomicFileStream>(dir / kCentroidName)) {}

SeriesFiles::~SeriesFiles() {
  try {
    if (started_ && !omega_->committed()) commit();
  } catch (const std::exception&) {  // the error that ends the run is already on its way
  }
}

void SeriesFiles::start() const {
  if (started_) return;
  started_ = true;
  if (resume_.empty()) {
    omega_->write(kOmegaSamplesHeader);
    centroid_->write(kCentroidHeader);
    return;
  }
  omega_->continue_from(resume_[0].first, resume_[0].second);
  centroid_->continue_from(resume_[1].first, resume_[1].second);
}

void SeriesFiles::omega(const dem::OmegaSample& q) {
  start();
  omega_->write(omega_sample_row(q));
}

void SeriesFiles::centroid(const dem::CentroidSample& c) {
  start();
  centroid_->write(centroid_row(c));
}

void SeriesFiles::save(std::string& out) const {
  start();
  omega_->flush();
  centroid_->flush();
  dem::bin::put(out, omega_->bytes());
  dem::bin::put(out, centroid_->bytes());
}

void SeriesFiles::load(const std::string& in, size_t& pos) {
  // Only checked here; the files move at the first write after commit_load(), so a restore
  // that fails later leaves them as they were.
  loaded_.clear();
  for (const AtomicFileStream* stream : {omega_.get(), centroid_.get()}) {
    const auto bytes = dem::bin::get<std::uint64_t>(in, pos);
    // The file the stopped (or finished) run committed, else one an earlier error left behind.
    fs::path from = stream->path();
    const std::string tmp_prefix = fmt::format(".{}.tmp", stream->path().filename().string());
    if (!fs::exists(from) && fs::is_directory(dir_))
      for (const auto& e : fs::directory_iterator(dir_))
        if (e.path().filename().string().rfind(tmp_prefix, 0) == 0 &&
            e.path() != temporary_path(stream->path()))
          from = e.path();
    std::error_code ec;
    const std::uintmax_t have = fs::file_size(from, ec);
    if (ec || have < bytes)
      throw std::runtime_error(fmt::format(
          "the checkpoint continues {} from byte {}, but {}", stream->path().string(), bytes,
          ec ? std::string("it is missing") : fmt::format("it holds {} bytes", have)));
    loaded_.emplace_back(from, bytes);
  }
}

void SeriesFiles::commit() {
  start();
  omega_->commit();
  centroid_->commit();
}

}  // namespace vibrocoat::runs
