/// The CVODE backend: each mode of dimension > 0 is integrated by CVODE (SUNDIALS 6) one step at
/// a time (CV_ONE_STEP, a fresh CVodeReInit at every segment start); each step's interval is
/// handed with CVODE's dense output (CVodeGetDky) to the event-isolation layer
/// (hybrid/event_isolation.hpp), which samples the guards at the mode's sample_step (or later
/// where the model proves a sign kept) and finds dips between samples, so the steps are as long as the tolerance allows (CVODE's own
/// rootfinding sees guard signs at step ends only, which needed a step cap). Zero-dimensional
/// modes integrate nothing: their guards are functions of time, located by the same layer.
/// CVODE's vectors carry short-vector operations (hybrid/cvode/short_vector_ops.hpp), which give
/// the serial vector's results bit for bit at a fraction of its per-call cost.
#pragma once
#include <map>
#include <memory>

#include "hybrid/backend.hpp"
#include "hybrid/event_isolation.hpp"
#include "hybrid/cvode/cvode_handles.hpp"

namespace vibrocoat::hybrid {

enum class CvodeMethod { Adams, BDF };

struct CvodeOptions {
  double rtol = 1e-10;
  double atol = 1e-12;
  CvodeMethod method = CvodeMethod::Adams;
  long max_steps = 100000;  // per segment
};

class CvodeBackend : public Backend {
 public:
  explicit CvodeBackend(CvodeOptions options = {});
  ~CvodeBackend() override;
  std::string name() const override { return "cvode"; }
  std::string description() const override;
  SegmentResult advance(const HybridSystem& sys, int mode, double t0, const Vec& x0,
                        const Vec& p, double t_stop, const SampleGrid& grid,
                        const SampleSink& sink) override;
  const CvodeOptions& options() const { return options_; }

 private:
  struct Solver;  // one CVODE instance per state dimension, reused across segments
  Solver& solver_for(int dim);

  CvodeOptions options_;
  cvode::ContextHandle context_;  // first member constructed, last destroyed
  std::map<int, std::unique_ptr<Solver>> solvers_;
  GuardWatch watch_;
};

}  // namespace vibrocoat::hybrid
