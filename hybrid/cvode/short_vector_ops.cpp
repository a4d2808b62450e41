#include "hybrid/cvode/short_vector_ops.hpp"

#include <cmath>

namespace vibrocoat::hybrid::cvode {
namespace {

sunindextype size_of(N_Vector v) { return NV_LENGTH_S(v); }
double* data_of(N_Vector v) { return NV_DATA_S(v); }

void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  const sunindextype n = size_of(z);
  const double *xd = data_of(x), *yd = data_of(y);
  double* zd = data_of(z);
  // With a or b = +-1 the library's special forms (x + b y, b y - x, ...) equal a x + b y exactly.
  const bool unit = a == 1 || b == 1 || a == -1 || b == -1;
  if (!unit && a == b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
  } else if (!unit && a == -b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
}

void scale(double c, N_Vector x, N_Vector z) {
  const sunindextype n = size_of(z);
  const double* xd = data_of(x);
  double* zd = data_of(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];  // c = +-1: copy and negation, exactly
}

void constant(double c, N_Vector z) {
  const sunindextype n = size_of(z);
  double* zd = data_of(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c;
}

void absolute(N_Vector x, N_Vector z) {
  const sunindextype n = size_of(z);
  const double* xd = data_of(x);
  double* zd = data_of(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::fabs(xd[i]);
}

void inverse(N_Vector x, N_Vector z) {
  const sunindextype n = size_of(z);
  const double* xd = data_of(x);
  double* zd = data_of(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_constant(N_Vector x, double b, N_Vector z) {
  const sunindextype n = size_of(z);
  const double* xd = data_of(x);
  double* zd = data_of(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

double weighted_square_sum(N_Vector x, N_Vector w) {
  const sunindextype n = size_of(x);
  const double *xd = data_of(x), *wd = data_of(w);
  double sum = 0;
  for (sunindextype i = 0; i < n; ++i) {
    const double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

double weighted_rms_norm(N_Vector x, N_Vector w) {
  const double mean = weighted_square_sum(x, w) / static_cast<double>(size_of(x));
  return mean <= 0 ? 0.0 : std::sqrt(mean);
}

// z = sum c[i] X[i]: the generic fallback's order (z = c0 X0, then z += c_i X_i).
int linear_combination(int count, double* c, N_Vector* X, N_Vector z) {
  scale(c[0], X[0], z);
  for (int i = 1; i < count; ++i) linear_sum(c[i], X[i], 1.0, z, z);
  return 0;
}

// Z[i] = a[i] x + Y[i], as the generic fallback's linear sums.
int scale_add_multi(int count, double* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  for (int i = 0; i < count; ++i) linear_sum(a[i], x, 1.0, Y[i], Z[i]);
  return 0;
}

}  // namespace

void use_short_vector_ops(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = linear_sum;
  ops->nvscale = scale;
  ops->nvconst = constant;
  ops->nvabs = absolute;
  ops->nvinv = inverse;
  ops->nvaddconst = add_constant;
  ops->nvwsqrsumlocal = weighted_square_sum;
  ops->nvwrmsnorm = weighted_rms_norm;
  ops->nvlinearcombination = linear_combination;
  ops->nvscaleaddmulti = scale_add_multi;
}

}  // namespace vibrocoat::hybrid::cvode
