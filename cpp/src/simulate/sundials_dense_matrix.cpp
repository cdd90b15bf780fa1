// SUNDIALS's dense matrix arithmetic compiled here (sundials_kernels.hpp):
// zero, copy, scale-add and matrix-vector product as SUNDIALS 6.4's
// sunmatrix_dense.c does them, in the same order per element.
// Compiled with -ffp-contract=off (CMake target swarmc_sundials_kernels): no
// multiply-add is fused, so the bits are SUNDIALS's (tests/cpp/test_sundials_kernels.cpp
// holds every operation against SUNDIALS's own and fails if the flag is lost).
#include "sundials_content.hpp"
#include "swarmc/simulate/sundials_kernels.hpp"

namespace swarmc {
namespace {

using sundials_content::columns;
using sundials_content::data;
using sundials_content::entries;
using sundials_content::entry_count;
using sundials_content::rows;
using sundials_content::size;

void use_compiled_matrix_ops(SUNMatrix A);

SUNMatrix clone_matrix(SUNMatrix A) {
  SUNMatrix B = SUNMatClone_Dense(A);
  if (B) use_compiled_matrix_ops(B);
  return B;
}

int zero_matrix(SUNMatrix A) {
  double* a = entries(A);
  for (sunindextype k = 0, m = entry_count(A); k < m; ++k) a[k] = 0.0;
  return 0;
}

// B = A.
int copy_matrix(SUNMatrix A, SUNMatrix B) {
  if (rows(A) != rows(B) || columns(A) != columns(B)) return SUNMAT_ILL_INPUT;
  const double* a = entries(A);
  double* b = entries(B);
  for (sunindextype k = 0, m = entry_count(A); k < m; ++k) b[k] = a[k];
  return 0;
}

// A = c A + B.
int scale_add_matrix(double c, SUNMatrix A, SUNMatrix B) {
  if (rows(A) != rows(B) || columns(A) != columns(B)) return SUNMAT_ILL_INPUT;
  double* a = entries(A);
  const double* b = entries(B);
  for (sunindextype k = 0, m = entry_count(A); k < m; ++k) a[k] = c * a[k] + b[k];
  return 0;
}

// A = c A + I.
int scale_add_identity(double c, SUNMatrix A) {
  const sunindextype m = rows(A), n = columns(A);
  double* a = entries(A);
  for (sunindextype j = 0; j < n; ++j)
    for (sunindextype i = 0; i < m; ++i) {
      double& e = a[j * m + i];
      e = c * e;
      if (i == j) e += 1.0;
    }
  return 0;
}

// y = A x.
int matrix_vector(SUNMatrix A, N_Vector x, N_Vector y) {
  const sunindextype m = rows(A), n = columns(A);
  if (size(x) != n || size(y) != m) return SUNMAT_ILL_INPUT;
  const double* a = entries(A);
  const double* xd = data(x);
  double* yd = data(y);
  for (sunindextype i = 0; i < m; ++i) yd[i] = 0.0;
  for (sunindextype j = 0; j < n; ++j)
    for (sunindextype i = 0; i < m; ++i) yd[i] += a[j * m + i] * xd[j];
  return 0;
}

void use_compiled_matrix_ops(SUNMatrix A) {
  A->ops->clone = clone_matrix;
  A->ops->zero = zero_matrix;
  A->ops->copy = copy_matrix;
  A->ops->scaleadd = scale_add_matrix;
  A->ops->scaleaddi = scale_add_identity;
  A->ops->matvec = matrix_vector;
}

}  // namespace

SUNMatrix new_dense_matrix(sunindextype rows, sunindextype columns, SUNContext ctx) {
  SUNMatrix A = SUNDenseMatrix(rows, columns, ctx);
  if (A) use_compiled_matrix_ops(A);
  return A;
}

}  // namespace swarmc
