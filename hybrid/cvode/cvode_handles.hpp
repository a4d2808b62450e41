/// RAII handles for the SUNDIALS 6 objects CVODE needs, and the error check that turns a
/// SUNDIALS return code into a NumericalError naming the call, the code and the time.
/// The SUNContext is created first and destroyed last (member order in CvodeBackend).
#pragma once
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <memory>
#include <string>

namespace vibrocoat::hybrid::cvode {

/// Throws NumericalError("CVodeInit failed: CV_ILL_INPUT (-22) at t = ...") when flag < 0.
void check(int flag, const char* call, double t);

struct ContextDeleter { void operator()(SUNContext c) const { SUNContext_Free(&c); } };
struct NVectorDeleter { void operator()(N_Vector v) const { N_VDestroy(v); } };
struct MatrixDeleter { void operator()(SUNMatrix m) const { SUNMatDestroy(m); } };
struct LinearSolverDeleter { void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); } };
struct NonlinearSolverDeleter { void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); } };
struct CvodeMemDeleter { void operator()(void* m) const { CVodeFree(&m); } };

using ContextHandle = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using NVectorHandle = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorDeleter>;
using MatrixHandle = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolverHandle =
    std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using NonlinearSolverHandle =
    std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverDeleter>;
using CvodeMemHandle = std::unique_ptr<void, CvodeMemDeleter>;

ContextHandle make_context();

}  // namespace vibrocoat::hybrid::cvode
