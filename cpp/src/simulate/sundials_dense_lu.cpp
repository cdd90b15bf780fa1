// A dense direct linear solver for CVODES on Eigen's LU with partial pivoting,
// in place of SUNLinSol_Dense (sundials_kernels.hpp). Built with the vector
// and matrix kernels' -ffp-contract=off (CMake target swarmc_sundials_kernels):
// its solutions enter every dense BDF step, and the recorded results were
// computed so.
#include <Eigen/LU>
#include <new>

#include "sundials_content.hpp"
#include "swarmc/simulate/sundials_kernels.hpp"

namespace swarmc {
namespace {

using sundials_content::columns;
using sundials_content::data;
using sundials_content::entries;
using sundials_content::rows;

// The dense LU solver's content: the factorisation of the last setup.
struct DenseLU {
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  Eigen::VectorXd rhs;
  sunindextype last_flag = 0;
};

DenseLU& content(SUNLinearSolver S) { return *static_cast<DenseLU*>(S->content); }

SUNLinearSolver_Type lu_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID lu_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int lu_initialize(SUNLinearSolver S) { return static_cast<int>(content(S).last_flag = 0); }

int lu_setup(SUNLinearSolver S, SUNMatrix A) {
  DenseLU& c = content(S);
  if (rows(A) != columns(A)) return static_cast<int>(c.last_flag = SUNLS_ILL_INPUT);
  const Eigen::Map<const Eigen::MatrixXd> a(entries(A), rows(A), columns(A));
  c.lu.compute(a);
  // A zero or non-finite pivot: singular to working precision.
  const auto pivots = c.lu.matrixLU().diagonal().array();
  const bool singular = (pivots == 0.0).any() || !pivots.isFinite().all();
  return static_cast<int>(c.last_flag = singular ? SUNLS_LUFACT_FAIL : 0);
}

int lu_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, double) {
  DenseLU& c = content(S);
  const sunindextype n = columns(A);
  c.rhs = Eigen::Map<const Eigen::VectorXd>(data(b), n);  // x and b may be one vector
  Eigen::Map<Eigen::VectorXd>(data(x), n) = c.lu.solve(c.rhs);
  return static_cast<int>(c.last_flag = 0);
}

sunindextype lu_last_flag(SUNLinearSolver S) { return content(S).last_flag; }

int lu_free(SUNLinearSolver S) {
  if (!S) return 0;
  delete static_cast<DenseLU*>(S->content);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return 0;
}

}  // namespace

SUNLinearSolver new_dense_lu_solver(SUNMatrix A, SUNContext ctx) {
  if (!A || SUNMatGetID(A) != SUNMATRIX_DENSE || rows(A) != columns(A)) return nullptr;
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  S->content = new (std::nothrow) DenseLU();
  if (!S->content) {
    SUNLinSolFreeEmpty(S);
    return nullptr;
  }
  S->ops->gettype = lu_type;
  S->ops->getid = lu_id;
  S->ops->initialize = lu_initialize;
  S->ops->setup = lu_setup;
  S->ops->solve = lu_solve;
  S->ops->lastflag = lu_last_flag;
  S->ops->free = lu_free;
  return S;
}

}  // namespace swarmc
