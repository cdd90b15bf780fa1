#pragma once
// SUNDIALS's serial vector and dense matrix with their arithmetic compiled by
// us, and a dense LU solver on Eigen.
//
// Debian's libsundials-dev 6.4.1 is built without optimisation (its object
// code keeps every local on the stack), and its vector kernels and dense LU
// were a large share of a simulation (BENCHMARKS.md#bench-sundials). CVODES reaches every
// vector and matrix operation through the object's ops table, so we keep
// SUNDIALS's objects (their content, clone and destroy) and point the
// arithmetic at our loops: cpp/src/sundials_serial_vector.cpp,
// sundials_dense_matrix.cpp and sundials_dense_lu.cpp. The vector and matrix
// operations do what SUNDIALS 6.4 does, in the same order, compiled without
// contraction: the same bits as SUNDIALS's own (the tests check it).

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace swarmc {

// A new serial vector of this length whose arithmetic is ours; its clones
// (CVODES's internal vectors) inherit the ops.
N_Vector new_serial_vector(sunindextype length, SUNContext ctx);

// A new dense matrix whose arithmetic (zero, copy, scale-add, matvec) is ours;
// so is its clones'.
SUNMatrix new_dense_matrix(sunindextype rows, sunindextype columns, SUNContext ctx);

// A direct linear solver for a square dense matrix: Eigen's LU with partial
// pivoting in place of SUNLinSol_Dense. A singular matrix makes setup return
// SUNLS_LUFACT_FAIL (recoverable: CVODES retries with a smaller step).
SUNLinearSolver new_dense_lu_solver(SUNMatrix A, SUNContext ctx);

}  // namespace swarmc
