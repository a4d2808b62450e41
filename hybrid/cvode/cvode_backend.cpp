#include "hybrid/cvode/cvode_backend.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>
#include <vector>

#include "hybrid/time_guard_locator.hpp"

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

int root_trampoline(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
  auto* d = static_cast<CallbackData*>(user);
  try {
    d->sys->guard_values(d->mode, t, N_VGetArrayPointer(y), *d->p, g);
    return 0;
  } catch (...) {
    d->error = std::current_exception();
    return -1;
  }
}

void silent_error_handler(int, const char*, const char*, char*, void*) {}

}  // namespace

struct CvodeBackend::Solver {
  cvode::NVectorHandle y;
  cvode::MatrixHandle A;
  cvode::LinearSolverHandle LS;
  cvode::NonlinearSolverHandle NLS;
  cvode::CvodeMemHandle mem;
  CallbackData data;
  std::vector<int> root_dir, roots_found;
};

CvodeBackend::CvodeBackend(CvodeOptions options)
    : options_(options), context_(cvode::make_context()) {}

CvodeBackend::~CvodeBackend() = default;

std::string CvodeBackend::description() const {
  return fmt::format("CVODE {} (SUNDIALS 6), rootfinding on guards, rtol={:g}, atol={:g}",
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
  N_VConst(0.0, s->y.get());
  const bool adams = options_.method == CvodeMethod::Adams;
  s->mem.reset(CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx));
  if (!s->y || !s->mem) throw NumericalError("CVODE allocation failed", 0.0);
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
  cvode::check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn", 0.0);
  slot = std::move(s);
  return *slot;
}

SegmentResult CvodeBackend::advance(const HybridSystem& sys, int mode, double t0, const Vec& x0,
                                    const Vec& p, double t_stop, const SampleGrid& grid,
                                    const SampleSink& sink) {
  const int dim = sys.dimension(mode);
  if (dim == 0) {
    // Nothing to integrate: the guards are functions of time.
    return locate_first_guard(sys, mode, p, t0, t_stop, [](double, Vec& x) { x.resize(0); },
                              grid, sink, stats_);
  }
  Solver& s = solver_for(dim);
  void* mem = s.mem.get();
  s.data = CallbackData{&sys, mode, &p, nullptr};
  std::copy(x0.data(), x0.data() + dim, N_VGetArrayPointer(s.y.get()));

  const auto& specs = sys.guards(mode, p);
  const int n = static_cast<int>(specs.size());
  cvode::check(CVodeReInit(mem, t0, s.y.get()), "CVodeReInit", t0);
  cvode::check(CVodeRootInit(mem, n, n ? root_trampoline : nullptr), "CVodeRootInit", t0);
  if (n) {
    s.root_dir.resize(n);
    s.roots_found.resize(n);
    for (int i = 0; i < n; ++i)
      s.root_dir[i] = specs[i].direction == Crossing::Falling  ? -1
                      : specs[i].direction == Crossing::Rising ? 1
                                                               : 0;
    cvode::check(CVodeSetRootDirection(mem, s.root_dir.data()), "CVodeSetRootDirection", t0);
  }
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
    CVodeGetNumGEvals(mem, &v);
    stats_.guard_evals += v;
  };

  SegmentResult out;
  out.x.resize(dim);
  double next_sample = grid.next_after(t0);
  for (;;) {
    const double tout = std::min(next_sample, t_stop);
    sunrealtype tret = t0;
    const int flag = CVode(mem, tout, s.y.get(), &tret, CV_NORMAL);
    rethrow();
    cvode::check(flag, "CVode", tret);
    const double* y = N_VGetArrayPointer(s.y.get());
    std::copy(y, y + dim, out.x.data());
    if (flag == CV_ROOT_RETURN) {
      cvode::check(CVodeGetRootInfo(mem, s.roots_found.data()), "CVodeGetRootInfo", tret);
      // All guards found at this instant are reported; the first listed wins.
      for (int i = 0; i < n && out.guard < 0; ++i)
        if (s.roots_found[i] != 0) out.guard = i;
      out.t = tret;
      count();
      return out;
    }
    if (tret >= next_sample && tret <= t_stop) {
      sink(tret, out.x);
      next_sample = grid.next_after(tret);
    }
    if (tret >= t_stop) {
      out.t = t_stop;
      count();
      return out;
    }
  }
}

}  // namespace vibrocoat::hybrid
