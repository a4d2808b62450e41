#include "hybrid/cvode/cvode_backend.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>
#include <vector>

#include "hybrid/cvode/short_vector_ops.hpp"
#include "hybrid/event_isolation.hpp"

namespace vibrocoat::hybrid {
namespace {

// What the C callbacks need; exceptions are caught here and rethrown after CVode returns,
// because they must not cross C frames.
struct CallbackData {
  const HybridSystem* sys = nullptr;
  int mode = 0;
  const Vec* p = nullptr;
  std::exception_ptr error;
};

int rhs_trampoline(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<CallbackData*>(user);
  try {
    d->sys->vector_field(d->mode, t, N_VGetArrayPointer(y), *d->p, N_VGetArrayPointer(ydot));
    return 0;
  } catch (...) {
    d->error = std::current_exception();
    return -1;  // unrecoverable
  }
}

void silent_error_handler(int, const char*, const char*, char*, void*) {}

}  // namespace

struct CvodeBackend::Solver {
  cvode::NVectorHandle y, dense;  // the state, and the dense output at a probed time
  cvode::MatrixHandle A;
  cvode::LinearSolverHandle LS;
  cvode::NonlinearSolverHandle NLS;
  cvode::CvodeMemHandle mem;
  CallbackData data;
};

CvodeBackend::CvodeBackend(CvodeOptions options)
    : options_(options), context_(cvode::make_context()) {}

CvodeBackend::~CvodeBackend() = default;

std::string CvodeBackend::description() const {
  return fmt::format("CVODE {} (SUNDIALS 6), one step at a time, guards sampled and refined (bracketed Newton) on its "
                     "dense output (CVodeGetDky), rtol={:g}, atol={:g}",
                     options_.method == CvodeMethod::Adams ? "Adams, fixed-point iteration"
                                                           : "BDF, Newton with dense LU",
                     options_.rtol,
                     options_.atol);
}

CvodeBackend::Solver& CvodeBackend::solver_for(int dim) {
  auto& slot = solvers_[dim];
  if (slot) return *slot;
  auto s = std::make_unique<Solver>();
  SUNContext ctx = context_.get();
  s->y.reset(N_VNew_Serial(dim, ctx));
  s->dense.reset(N_VNew_Serial(dim, ctx));
  if (!s->y || !s->dense) throw NumericalError("CVODE allocation failed", 0.0);
  // Before CVodeInit and the nonlinear solver clone y: every vector CVODE makes inherits them.
  cvode::use_short_vector_ops(s->y.get());
  cvode::use_short_vector_ops(s->dense.get());
  N_VConst(0.0, s->y.get());
  const bool adams = options_.method == CvodeMethod::Adams;
  s->mem.reset(CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx));
  if (!s->mem) throw NumericalError("CVODE allocation failed", 0.0);
  void* mem = s->mem.get();
  cvode::check(CVodeInit(mem, rhs_trampoline, 0.0, s->y.get()), "CVodeInit", 0.0);
  cvode::check(CVodeSStolerances(mem, options_.rtol, options_.atol), "CVodeSStolerances", 0.0);
  if (adams) {
    // Non-stiff: Adams with fixed-point iteration needs no Jacobian or linear solves.
    s->NLS.reset(SUNNonlinSol_FixedPoint(s->y.get(), 0, ctx));
    if (!s->NLS) throw NumericalError("SUNNonlinSol_FixedPoint allocation failed", 0.0);
    cvode::check(CVodeSetNonlinearSolver(mem, s->NLS.get()), "CVodeSetNonlinearSolver", 0.0);
  } else {
    s->A.reset(SUNDenseMatrix(dim, dim, ctx));
    s->LS.reset(SUNLinSol_Dense(s->y.get(), s->A.get(), ctx));
    if (!s->A || !s->LS) throw NumericalError("SUNDIALS dense solver allocation failed", 0.0);
    cvode::check(CVodeSetLinearSolver(mem, s->LS.get(), s->A.get()), "CVodeSetLinearSolver", 0.0);
  }
  cvode::check(CVodeSetUserData(mem, &s->data), "CVodeSetUserData", 0.0);
  cvode::check(CVodeSetErrHandlerFn(mem, silent_error_handler, nullptr), "CVodeSetErrHandlerFn", 0.0);
  cvode::check(CVodeSetMaxNumSteps(mem, options_.max_steps), "CVodeSetMaxNumSteps", 0.0);
  slot = std::move(s);
  return *slot;
}

SegmentResult CvodeBackend::advance(const HybridSystem& sys, int mode, double t0, const Vec& x0,
                                    const Vec& p, double t_stop, const SampleGrid& grid,
                                    const SampleSink& sink) {
  const int dim = sys.dimension(mode);
  if (dim == 0) {
    // Nothing to integrate: the guards are functions of time.
    return locate_first_guard(watch_, sys, mode, p, t0, t_stop, [](double, Vec& x) { x.resize(0); },
                              grid, sink, stats_);
  }
  Solver& s = solver_for(dim);
  void* mem = s.mem.get();
  s.data = CallbackData{&sys, mode, &p, nullptr};
  std::copy(x0.data(), x0.data() + dim, N_VGetArrayPointer(s.y.get()));

  cvode::check(CVodeReInit(mem, t0, s.y.get()), "CVodeReInit", t0);
  // First step: the order-1 step whose local error h^2 / 2 |x''| meets rtol on the mode's guard
  // time scale, h0 = sample_step sqrt(rtol). CVODE's own estimate starts a slide from w = 0
  // (tiny error weights) far smaller, and then needs ~20 % more steps; a too large h0 is only a
  // rejected first step.
  const double h0 = sys.sample_step(mode) * std::sqrt(options_.rtol);
  if (std::isfinite(h0) && h0 > 0)
    cvode::check(CVodeSetInitStep(mem, std::min(h0, t_stop - t0)), "CVodeSetInitStep", t0);
  const double hmax = sys.max_step(mode);
  cvode::check(CVodeSetMaxStep(mem, std::isfinite(hmax) ? hmax : 0.0), "CVodeSetMaxStep", t0);
  cvode::check(CVodeSetStopTime(mem, t_stop), "CVodeSetStopTime", t0);
  ++stats_.segments;

  auto rethrow = [&] {
    if (s.data.error) std::rethrow_exception(std::exchange(s.data.error, nullptr));
  };
  auto count = [&] {
    long v = 0;
    CVodeGetNumSteps(mem, &v);
    stats_.steps += v;
    CVodeGetNumRhsEvals(mem, &v);
    stats_.rhs_evals += v;
  };
  // The dense output of the last step (valid on [t_previous, t_current]); at the step end it is
  // the step's own solution (what CVodeGetDky would return there, without its sum).
  sunrealtype tret = t0;
  // Made a std::function once per segment, not at every step's watch() call.
  const StateOfTime dense_at = [&](double t, Vec& x) {
    const double* y = N_VGetArrayPointer(s.y.get());
    if (t != tret) {
      cvode::check(CVodeGetDky(mem, t, 0, s.dense.get()), "CVodeGetDky", t);
      y = N_VGetArrayPointer(s.dense.get());
    }
    x.resize(dim);
    std::copy(y, y + dim, x.data());
  };

  watch_.begin(sys, mode, p, t0, x0, stats_);
  SegmentResult out;
  double next_sample = grid.next_after(t0);
  for (;;) {
    const int flag = CVode(mem, t_stop, s.y.get(), &tret, CV_ONE_STEP);
    rethrow();
    cvode::check(flag, "CVode", tret);
    const GuardHit hit = watch_.watch(tret, dense_at);
    const double end = hit.guard >= 0 ? hit.t : tret;
    for (; next_sample <= end; next_sample = grid.next_after(next_sample)) {
      dense_at(next_sample, out.x);
      sink(next_sample, out.x);
    }
    if (hit.guard >= 0 || tret >= t_stop) {
      out.guard = hit.guard;
      out.t = hit.guard >= 0 ? hit.t : t_stop;
      if (hit.guard >= 0) dense_at(hit.t, out.x);
      else {
        const double* y = N_VGetArrayPointer(s.y.get());
        out.x = Eigen::Map<const Vec>(y, dim);
      }
      count();
      return out;
    }
  }
}

}  // namespace vibrocoat::hybrid
