// SUNDIALS's serial vector arithmetic compiled here (sundials_kernels.hpp).
// Each operation does what SUNDIALS 6.4's nvector_serial.c does, in the same
// order per element, including the special cases of the linear sum.
// Compiled with -ffp-contract=off (CMake target swarmc_sundials_kernels): no
// multiply-add is fused, so the bits are SUNDIALS's (tests/cpp/test_sundials_kernels.cpp
// holds every operation against SUNDIALS's own and fails if the flag is lost).
#include <cmath>

#include "sundials_content.hpp"
#include "swarmc/simulate/sundials_kernels.hpp"

namespace swarmc {
namespace {

using Index = sunindextype;
using sundials_content::data;
using sundials_content::size;

// z = a x + b y, case by case as SUNDIALS: the cases differ in rounding
// (a (x + y) against a x + a y) and in the sign of zero (y - x against -(x - y)).
void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  const Index n = size(x);
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  auto each = [&](auto&& f) {
    for (Index i = 0; i < n; ++i) zd[i] = f(xd[i], yd[i]);
  };
  if (a == 1.0 && b == 1.0) each([](double u, double w) { return u + w; });
  else if (a == 1.0 && b == -1.0) each([](double u, double w) { return u - w; });
  else if (a == -1.0 && b == 1.0) each([](double u, double w) { return w - u; });
  else if (a == 1.0) each([b](double u, double w) { return b * w + u; });
  else if (b == 1.0) each([a](double u, double w) { return a * u + w; });
  else if (a == -1.0) each([b](double u, double w) { return b * w - u; });
  else if (b == -1.0) each([a](double u, double w) { return a * u - w; });
  else if (a == b) each([a](double u, double w) { return a * (u + w); });
  else if (a == -b) each([a](double u, double w) { return a * (u - w); });
  else each([a, b](double u, double w) { return a * u + b * w; });
}

void constant(double c, N_Vector z) {
  double* zd = data(z);
  for (Index i = 0, n = size(z); i < n; ++i) zd[i] = c;
}

void product(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  for (Index i = 0, n = size(x); i < n; ++i) zd[i] = xd[i] * yd[i];
}

void quotient(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  for (Index i = 0, n = size(x); i < n; ++i) zd[i] = xd[i] / yd[i];
}

void scale(double c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (Index i = 0, n = size(x); i < n; ++i) zd[i] = c * xd[i];
}

void absolute(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (Index i = 0, n = size(x); i < n; ++i) zd[i] = std::fabs(xd[i]);
}

void inverse(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (Index i = 0, n = size(x); i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_constant(N_Vector x, double b, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (Index i = 0, n = size(x); i < n; ++i) zd[i] = xd[i] + b;
}

double dot(N_Vector x, N_Vector y) {
  const double *xd = data(x), *yd = data(y);
  double sum = 0.0;
  for (Index i = 0, n = size(x); i < n; ++i) sum += xd[i] * yd[i];
  return sum;
}

double max_norm(N_Vector x) {
  const double* xd = data(x);
  double m = 0.0;
  for (Index i = 0, n = size(x); i < n; ++i)
    if (std::fabs(xd[i]) > m) m = std::fabs(xd[i]);
  return m;
}

double weighted_square_sum(N_Vector x, N_Vector w) {
  const double *xd = data(x), *wd = data(w);
  double sum = 0.0;
  for (Index i = 0, n = size(x); i < n; ++i) {
    const double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

double weighted_square_sum_masked(N_Vector x, N_Vector w, N_Vector id) {
  const double *xd = data(x), *wd = data(w), *idd = data(id);
  double sum = 0.0;
  for (Index i = 0, n = size(x); i < n; ++i)
    if (idd[i] > 0.0) {
      const double p = xd[i] * wd[i];
      sum += p * p;
    }
  return sum;
}

double wrms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(weighted_square_sum(x, w) / static_cast<double>(size(x)));
}

double wrms_norm_masked(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(weighted_square_sum_masked(x, w, id) / static_cast<double>(size(x)));
}

double minimum(N_Vector x) {
  const double* xd = data(x);
  double m = xd[0];
  for (Index i = 1, n = size(x); i < n; ++i)
    if (xd[i] < m) m = xd[i];
  return m;
}

double weighted_l2_norm(N_Vector x, N_Vector w) { return std::sqrt(weighted_square_sum(x, w)); }

double l1_norm(N_Vector x) {
  const double* xd = data(x);
  double sum = 0.0;
  for (Index i = 0, n = size(x); i < n; ++i) sum += std::fabs(xd[i]);
  return sum;
}

void compare(double c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (Index i = 0, n = size(x); i < n; ++i) zd[i] = std::fabs(xd[i]) >= c ? 1.0 : 0.0;
}

sunbooleantype inverse_test(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  sunbooleantype no_zero = SUNTRUE;
  for (Index i = 0, n = size(x); i < n; ++i) {
    if (xd[i] == 0.0)
      no_zero = SUNFALSE;
    else
      zd[i] = 1.0 / xd[i];
  }
  return no_zero;
}

// z = sum c_k X_k, pass by pass as SUNDIALS does (z may be X_0).
int linear_combination(int nvec, double* c, N_Vector* X, N_Vector z) {
  if (nvec == 1) return scale(c[0], X[0], z), 0;
  if (nvec == 2) return linear_sum(c[0], X[0], c[1], X[1], z), 0;
  const Index n = size(z);
  double* zd = data(z);
  if (X[0] != z || c[0] != 1.0) scale(c[0], X[0], z);
  for (int k = 1; k < nvec; ++k) {
    const double* xd = data(X[k]);
    const double ck = c[k];
    for (Index i = 0; i < n; ++i) zd[i] += ck * xd[i];
  }
  return 0;
}

// Z_k = a_k x + Y_k.
int scale_add_multi(int nvec, double* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  const Index n = size(x);
  const double* xd = data(x);
  for (int k = 0; k < nvec; ++k) {
    const double* yd = data(Y[k]);
    double* zd = data(Z[k]);
    const double ak = a[k];
    for (Index i = 0; i < n; ++i) zd[i] = ak * xd[i] + yd[i];
  }
  return 0;
}

int dot_multi(int nvec, N_Vector x, N_Vector* Y, double* dots) {
  for (int k = 0; k < nvec; ++k) dots[k] = dot(x, Y[k]);
  return 0;
}

int linear_sum_array(int nvec, double a, N_Vector* X, double b, N_Vector* Y, N_Vector* Z) {
  for (int k = 0; k < nvec; ++k) linear_sum(a, X[k], b, Y[k], Z[k]);
  return 0;
}

int scale_array(int nvec, double* c, N_Vector* X, N_Vector* Z) {
  for (int k = 0; k < nvec; ++k) scale(c[k], X[k], Z[k]);
  return 0;
}

int constant_array(int nvec, double c, N_Vector* Z) {
  for (int k = 0; k < nvec; ++k) constant(c, Z[k]);
  return 0;
}

int wrms_norm_array(int nvec, N_Vector* X, N_Vector* W, double* norms) {
  for (int k = 0; k < nvec; ++k) norms[k] = wrms_norm(X[k], W[k]);
  return 0;
}

int wrms_norm_masked_array(int nvec, N_Vector* X, N_Vector* W, N_Vector id, double* norms) {
  for (int k = 0; k < nvec; ++k) norms[k] = wrms_norm_masked(X[k], W[k], id);
  return 0;
}

// Z[j][k] = a_j X[k] + Y[j][k].
int scale_add_multi_array(int nvec, int nsum, double* a, N_Vector* X, N_Vector** Y, N_Vector** Z) {
  const Index n = size(X[0]);
  for (int k = 0; k < nvec; ++k) {
    const double* xd = data(X[k]);
    for (int j = 0; j < nsum; ++j) {
      const double* yd = data(Y[j][k]);
      double* zd = data(Z[j][k]);
      const double aj = a[j];
      for (Index i = 0; i < n; ++i) zd[i] = aj * xd[i] + yd[i];
    }
  }
  return 0;
}

// Z[k] = sum_j c_j X[j][k].
int linear_combination_array(int nvec, int nsum, double* c, N_Vector** X, N_Vector* Z) {
  if (nsum == 2) return linear_sum_array(nvec, c[0], X[0], c[1], X[1], Z);
  const Index n = size(Z[0]);
  for (int k = 0; k < nvec; ++k) {
    double* zd = data(Z[k]);
    if (X[0] != Z || c[0] != 1.0) scale(c[0], X[0][k], Z[k]);
    for (int j = 1; j < nsum; ++j) {
      const double* xd = data(X[j][k]);
      const double cj = c[j];
      for (Index i = 0; i < n; ++i) zd[i] += cj * xd[i];
    }
  }
  return 0;
}

void use_compiled_vector_ops(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = linear_sum;
  ops->nvconst = constant;
  ops->nvprod = product;
  ops->nvdiv = quotient;
  ops->nvscale = scale;
  ops->nvabs = absolute;
  ops->nvinv = inverse;
  ops->nvaddconst = add_constant;
  ops->nvdotprod = dot;
  ops->nvmaxnorm = max_norm;
  ops->nvwrmsnorm = wrms_norm;
  ops->nvwrmsnormmask = wrms_norm_masked;
  ops->nvmin = minimum;
  ops->nvwl2norm = weighted_l2_norm;
  ops->nvl1norm = l1_norm;
  ops->nvcompare = compare;
  ops->nvinvtest = inverse_test;
  // Fused and vector-array operations (CVODES uses them when present).
  ops->nvlinearcombination = linear_combination;
  ops->nvscaleaddmulti = scale_add_multi;
  ops->nvdotprodmulti = dot_multi;
  ops->nvlinearsumvectorarray = linear_sum_array;
  ops->nvscalevectorarray = scale_array;
  ops->nvconstvectorarray = constant_array;
  ops->nvwrmsnormvectorarray = wrms_norm_array;
  ops->nvwrmsnormmaskvectorarray = wrms_norm_masked_array;
  ops->nvscaleaddmultivectorarray = scale_add_multi_array;
  ops->nvlinearcombinationvectorarray = linear_combination_array;
  // Local reductions: one process, so the same as the global ones.
  ops->nvdotprodlocal = dot;
  ops->nvmaxnormlocal = max_norm;
  ops->nvminlocal = minimum;
  ops->nvl1normlocal = l1_norm;
  ops->nvinvtestlocal = inverse_test;
  ops->nvwsqrsumlocal = weighted_square_sum;
  ops->nvwsqrsummasklocal = weighted_square_sum_masked;
}

}  // namespace

N_Vector new_serial_vector(sunindextype length, SUNContext ctx) {
  N_Vector v = N_VNew_Serial(length, ctx);
  if (v) use_compiled_vector_ops(v);
  return v;
}

}  // namespace swarmc
