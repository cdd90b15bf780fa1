// Our compiled vector and matrix arithmetic against SUNDIALS's own, bit for bit,
// and the dense LU solver against SUNLinSol_Dense.
#include <catch2/catch.hpp>

#include <sunlinsol/sunlinsol_dense.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "swarmc/simulate/sundials_kernels.hpp"

using namespace swarmc;

namespace {

struct Context {
  SUNContext ctx = nullptr;
  Context() { SUNContext_Create(nullptr, &ctx); }
  ~Context() { SUNContext_Free(&ctx); }
};

// Pairs of vectors holding the same values: `ours` with our ops, `theirs` with SUNDIALS's.
struct Twin {
  N_Vector ours, theirs;
  Twin(sunindextype n, SUNContext ctx, std::mt19937_64& rng)
      : ours(new_serial_vector(n, ctx)), theirs(N_VNew_Serial(n, ctx)) {
    N_VEnableFusedOps_Serial(theirs, SUNTRUE);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    for (sunindextype i = 0; i < n; ++i) NV_Ith_S(ours, i) = NV_Ith_S(theirs, i) = u(rng);
    NV_Ith_S(ours, 0) = NV_Ith_S(theirs, 0) = 0.0;  // exercise the zero paths (inverse test)
  }
  ~Twin() {
    N_VDestroy(ours);
    N_VDestroy(theirs);
  }
  bool same() const {
    return std::memcmp(N_VGetArrayPointer(ours), N_VGetArrayPointer(theirs),
                       static_cast<std::size_t>(N_VGetLength(ours)) * sizeof(double)) == 0;
  }
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("compiled vector operations give SUNDIALS's bits", "[sundials]") {
  Context context;
  std::mt19937_64 rng(7);
  const sunindextype n = GENERATE(1, 7, 120);
  std::vector<std::unique_ptr<Twin>> v;
  for (int k = 0; k < 8; ++k) v.push_back(std::make_unique<Twin>(n, context.ctx, rng));
  auto O = [&](int k) { return v[static_cast<std::size_t>(k)]->ours; };
  auto S = [&](int k) { return v[static_cast<std::size_t>(k)]->theirs; };
  auto all_same = [&] {
    for (auto& t : v)
      if (!t->same()) return false;
    return true;
  };
  // The coefficient pairs that select each of SUNDIALS's special cases, and aliasing.
  const double coefs[][2] = {{1, 1}, {1, -1}, {-1, 1}, {-1, -1}, {1, 0.3}, {0.3, 1}, {-1, 0.3},
                             {0.3, -1}, {0.7, 0.7}, {0.7, -0.7}, {0.3, 0.9}, {0, 0}};
  for (const auto& ab : coefs) {
    const double a = ab[0], b = ab[1];
    N_VLinearSum(a, O(0), b, O(1), O(2));
    N_VLinearSum(a, S(0), b, S(1), S(2));
    N_VLinearSum(a, O(0), b, O(1), O(1));  // z = y
    N_VLinearSum(a, S(0), b, S(1), S(1));
    N_VLinearSum(a, O(3), b, O(4), O(3));  // z = x
    N_VLinearSum(a, S(3), b, S(4), S(3));
    REQUIRE(all_same());
  }
  for (double s : {1.0, -1.0, 0.37}) {
    N_VScale(s, O(0), O(5)), N_VScale(s, S(0), S(5));
    N_VScale(s, O(6), O(6)), N_VScale(s, S(6), S(6));
    N_VAddConst(O(1), s, O(2)), N_VAddConst(S(1), s, S(2));
    N_VCompare(0.5 * s, O(3), O(4)), N_VCompare(0.5 * s, S(3), S(4));
  }
  N_VProd(O(0), O(1), O(2)), N_VProd(S(0), S(1), S(2));
  N_VDiv(O(2), O(3), O(4)), N_VDiv(S(2), S(3), S(4));
  N_VAbs(O(4), O(5)), N_VAbs(S(4), S(5));
  N_VInv(O(5), O(6)), N_VInv(S(5), S(6));
  REQUIRE(N_VInvTest(O(0), O(7)) == N_VInvTest(S(0), S(7)));
  REQUIRE(all_same());
  N_VAbs(O(1), O(6)), N_VAbs(S(1), S(6));  // positive weights; O(7) is a 0/1 mask
  N_VCompare(0.8, O(2), O(7)), N_VCompare(0.8, S(2), S(7));
  REQUIRE(same_bits(N_VDotProd(O(0), O(1)), N_VDotProd(S(0), S(1))));
  REQUIRE(same_bits(N_VMaxNorm(O(0)), N_VMaxNorm(S(0))));
  REQUIRE(same_bits(N_VMin(O(1)), N_VMin(S(1))));
  REQUIRE(same_bits(N_VL1Norm(O(1)), N_VL1Norm(S(1))));
  REQUIRE(same_bits(N_VWrmsNorm(O(0), O(6)), N_VWrmsNorm(S(0), S(6))));
  REQUIRE(same_bits(N_VWL2Norm(O(0), O(6)), N_VWL2Norm(S(0), S(6))));
  REQUIRE(same_bits(N_VWrmsNormMask(O(0), O(6), O(7)), N_VWrmsNormMask(S(0), S(6), S(7))));
  REQUIRE(same_bits(N_VWSqrSumLocal(O(0), O(6)), N_VWSqrSumLocal(S(0), S(6))));
  REQUIRE(same_bits(N_VWSqrSumMaskLocal(O(0), O(6), O(7)), N_VWSqrSumMaskLocal(S(0), S(6), S(7))));

  // Fused operations with 1, 2 and more vectors, into a fresh vector and into X[0].
  double c[5] = {0.3, -1.1, 1.0, 0.25, -0.5};
  for (int nvec = 1; nvec <= 5; ++nvec) {
    for (double c0 : {1.0, 0.3}) {
      c[0] = c0;
      N_Vector Xo[5] = {O(0), O(1), O(2), O(3), O(4)}, Xs[5] = {S(0), S(1), S(2), S(3), S(4)};
      REQUIRE(N_VLinearCombination(nvec, c, Xo, O(5)) == 0);
      REQUIRE(N_VLinearCombination(nvec, c, Xs, S(5)) == 0);
      REQUIRE(all_same());
      REQUIRE(N_VLinearCombination(nvec, c, Xo, O(0)) == 0);
      REQUIRE(N_VLinearCombination(nvec, c, Xs, S(0)) == 0);
      REQUIRE(all_same());
    }
    N_Vector Yo[5] = {O(1), O(2), O(3), O(4), O(5)}, Ys[5] = {S(1), S(2), S(3), S(4), S(5)};
    N_Vector Zo[5] = {O(2), O(3), O(4), O(5), O(6)}, Zs[5] = {S(2), S(3), S(4), S(5), S(6)};
    REQUIRE(N_VScaleAddMulti(nvec, c, O(0), Yo, Zo) == 0);
    REQUIRE(N_VScaleAddMulti(nvec, c, S(0), Ys, Zs) == 0);
    REQUIRE(N_VScaleAddMulti(nvec, c, O(7), Yo, Yo) == 0);  // Z = Y
    REQUIRE(N_VScaleAddMulti(nvec, c, S(7), Ys, Ys) == 0);
    REQUIRE(all_same());
    double dots_o[5], dots_s[5];
    REQUIRE(N_VDotProdMulti(nvec, O(0), Yo, dots_o) == 0);
    REQUIRE(N_VDotProdMulti(nvec, S(0), Ys, dots_s) == 0);
    for (int k = 0; k < nvec; ++k) REQUIRE(same_bits(dots_o[k], dots_s[k]));
  }

  // Vector-array operations on two arrays of two vectors.
  N_Vector Ao[2] = {O(0), O(1)}, As[2] = {S(0), S(1)};
  N_Vector Bo[2] = {O(2), O(3)}, Bs[2] = {S(2), S(3)};
  N_Vector Co[2] = {O(4), O(5)}, Cs[2] = {S(4), S(5)};
  N_Vector Wo[2] = {O(6), O(6)}, Ws[2] = {S(6), S(6)};
  for (const auto& ab : coefs) {
    REQUIRE(N_VLinearSumVectorArray(2, ab[0], Ao, ab[1], Bo, Co) == 0);
    REQUIRE(N_VLinearSumVectorArray(2, ab[0], As, ab[1], Bs, Cs) == 0);
    REQUIRE(N_VLinearSumVectorArray(2, ab[0], Ao, ab[1], Bo, Bo) == 0);
    REQUIRE(N_VLinearSumVectorArray(2, ab[0], As, ab[1], Bs, Bs) == 0);
    REQUIRE(all_same());
  }
  double s2[2] = {0.5, -1.0};
  REQUIRE(N_VScaleVectorArray(2, s2, Ao, Co) == 0);
  REQUIRE(N_VScaleVectorArray(2, s2, As, Cs) == 0);
  REQUIRE(N_VScaleVectorArray(2, s2, Co, Co) == 0);
  REQUIRE(N_VScaleVectorArray(2, s2, Cs, Cs) == 0);
  REQUIRE(all_same());
  double no[2], ns[2];
  REQUIRE(N_VWrmsNormVectorArray(2, Ao, Wo, no) == 0);
  REQUIRE(N_VWrmsNormVectorArray(2, As, Ws, ns) == 0);
  REQUIRE((same_bits(no[0], ns[0]) && same_bits(no[1], ns[1])));
  REQUIRE(N_VWrmsNormMaskVectorArray(2, Ao, Wo, O(7), no) == 0);
  REQUIRE(N_VWrmsNormMaskVectorArray(2, As, Ws, S(7), ns) == 0);
  REQUIRE((same_bits(no[0], ns[0]) && same_bits(no[1], ns[1])));
  for (int nsum = 1; nsum <= 3; ++nsum) {
    double a3[3] = {0.4, 1.0, -1.0};
    N_Vector* Yo[3] = {Bo, Co, Ao};
    N_Vector* Ys[3] = {Bs, Cs, As};
    N_Vector Do[2] = {O(7), O(6)}, Ds[2] = {S(7), S(6)};
    N_Vector Eo[2] = {O(3), O(5)}, Es[2] = {S(3), S(5)};
    N_Vector* Zo[3] = {Do, Eo, Bo};
    N_Vector* Zs[3] = {Ds, Es, Bs};
    REQUIRE(N_VScaleAddMultiVectorArray(2, nsum, a3, Ao, Yo, Zo) == 0);
    REQUIRE(N_VScaleAddMultiVectorArray(2, nsum, a3, As, Ys, Zs) == 0);
    REQUIRE(all_same());
    for (double c0 : {1.0, 0.4}) {
      a3[0] = c0;
      N_Vector* Xo[3] = {Co, Ao, Bo};
      N_Vector* Xs[3] = {Cs, As, Bs};
      REQUIRE(N_VLinearCombinationVectorArray(2, nsum, a3, Xo, Do) == 0);
      REQUIRE(N_VLinearCombinationVectorArray(2, nsum, a3, Xs, Ds) == 0);
      REQUIRE(N_VLinearCombinationVectorArray(2, nsum, a3, Xo, Co) == 0);  // Z = X[0]
      REQUIRE(N_VLinearCombinationVectorArray(2, nsum, a3, Xs, Cs) == 0);
      REQUIRE(all_same());
    }
  }
  N_VConst(0.125, O(1)), N_VConst(0.125, S(1));
  REQUIRE(N_VConstVectorArray(2, -3.0, Co) == 0);
  REQUIRE(N_VConstVectorArray(2, -3.0, Cs) == 0);
  REQUIRE(all_same());
}

TEST_CASE("clones of a compiled vector keep its operations", "[sundials]") {
  Context context;
  N_Vector v = new_serial_vector(4, context.ctx);
  N_Vector w = N_VClone(v);
  REQUIRE(w->ops->nvlinearsum == v->ops->nvlinearsum);
  REQUIRE(w->ops->nvlinearcombination == v->ops->nvlinearcombination);
  N_Vector plain = N_VNew_Serial(4, context.ctx);
  REQUIRE(plain->ops->nvlinearsum != v->ops->nvlinearsum);
  N_VDestroy(plain);
  N_VDestroy(w);
  N_VDestroy(v);
}

TEST_CASE("compiled dense matrix operations give SUNDIALS's bits", "[sundials]") {
  Context context;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const sunindextype n = 9;
  SUNMatrix ours = new_dense_matrix(n, n, context.ctx), theirs = SUNDenseMatrix(n, n, context.ctx);
  SUNMatrix ours2 = SUNMatClone(ours), theirs2 = SUNMatClone(theirs);
  REQUIRE(ours2->ops->scaleaddi == ours->ops->scaleaddi);  // clones keep our arithmetic
  for (sunindextype k = 0; k < n * n; ++k) {
    SUNDenseMatrix_Data(ours)[k] = SUNDenseMatrix_Data(theirs)[k] = u(rng);
    SUNDenseMatrix_Data(ours2)[k] = SUNDenseMatrix_Data(theirs2)[k] = u(rng);
  }
  auto same = [&](SUNMatrix a, SUNMatrix b) {
    return std::memcmp(SUNDenseMatrix_Data(a), SUNDenseMatrix_Data(b),
                       static_cast<std::size_t>(n * n) * sizeof(double)) == 0;
  };
  REQUIRE(SUNMatScaleAddI(-0.37, ours) == 0);
  REQUIRE(SUNMatScaleAddI(-0.37, theirs) == 0);
  REQUIRE(same(ours, theirs));
  REQUIRE(SUNMatScaleAdd(1.3, ours, ours2) == 0);
  REQUIRE(SUNMatScaleAdd(1.3, theirs, theirs2) == 0);
  REQUIRE(same(ours, theirs));
  N_Vector x = N_VNew_Serial(n, context.ctx), yo = N_VNew_Serial(n, context.ctx), ys = N_VNew_Serial(n, context.ctx);
  for (sunindextype i = 0; i < n; ++i) NV_Ith_S(x, i) = u(rng);
  REQUIRE(SUNMatMatvec(ours, x, yo) == 0);
  REQUIRE(SUNMatMatvec(theirs, x, ys) == 0);
  REQUIRE(std::memcmp(N_VGetArrayPointer(yo), N_VGetArrayPointer(ys), n * sizeof(double)) == 0);
  REQUIRE(SUNMatCopy(ours, ours2) == 0);
  REQUIRE(SUNMatCopy(theirs, theirs2) == 0);
  REQUIRE(same(ours2, theirs2));
  REQUIRE(SUNMatZero(ours) == 0);
  REQUIRE(SUNMatZero(theirs) == 0);
  REQUIRE(same(ours, theirs));
  for (N_Vector v : {x, yo, ys}) N_VDestroy(v);
  for (SUNMatrix A : {ours, theirs, ours2, theirs2}) SUNMatDestroy(A);
}

TEST_CASE("the dense LU solver solves what SUNDIALS's dense solver solves", "[sundials]") {
  Context context;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const sunindextype n = 30;
  SUNMatrix A = new_dense_matrix(n, n, context.ctx), B = SUNDenseMatrix(n, n, context.ctx);
  for (sunindextype j = 0; j < n; ++j)
    for (sunindextype i = 0; i < n; ++i)  // I - gamma J with a random J: CVODES's iteration matrix
      SUNDenseMatrix_Data(A)[j * n + i] = SUNDenseMatrix_Data(B)[j * n + i] = (i == j) - 0.3 * u(rng);
  N_Vector b = N_VNew_Serial(n, context.ctx), x = N_VNew_Serial(n, context.ctx),
           xs = N_VNew_Serial(n, context.ctx), r = N_VNew_Serial(n, context.ctx);
  for (sunindextype i = 0; i < n; ++i) NV_Ith_S(b, i) = u(rng);
  SUNLinearSolver ours = new_dense_lu_solver(A, context.ctx);
  SUNLinearSolver theirs = SUNLinSol_Dense(b, B, context.ctx);
  REQUIRE(ours != nullptr);
  REQUIRE(SUNLinSolGetType(ours) == SUNLINEARSOLVER_DIRECT);
  REQUIRE(SUNLinSolInitialize(ours) == 0);
  REQUIRE(SUNLinSolInitialize(theirs) == 0);
  REQUIRE(SUNLinSolSetup(ours, A) == 0);
  REQUIRE(SUNLinSolSetup(theirs, B) == 0);  // factors B in place
  REQUIRE(SUNLinSolSolve(ours, A, x, b, 0.0) == 0);
  REQUIRE(SUNLinSolSolve(theirs, B, xs, b, 0.0) == 0);
  // Two backward-stable solutions of a well-conditioned system: agreement to
  // a few hundred ulps, and a residual at rounding level.
  REQUIRE(SUNMatMatvec(A, x, r) == 0);
  double diff = 0.0, residual = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    diff = std::max(diff, std::fabs(NV_Ith_S(x, i) - NV_Ith_S(xs, i)));
    residual = std::max(residual, std::fabs(NV_Ith_S(r, i) - NV_Ith_S(b, i)));
  }
  CHECK(diff < 1e-13 * N_VMaxNorm(xs));
  CHECK(residual < 1e-14 * n);
  // The right-hand side may be the solution vector.
  N_VScale(1.0, b, r);
  REQUIRE(SUNLinSolSolve(ours, A, r, r, 0.0) == 0);
  for (sunindextype i = 0; i < n; ++i) REQUIRE(NV_Ith_S(r, i) == NV_Ith_S(x, i));
  // A singular matrix: a recoverable failure, as SUNDIALS reports it.
  SUNMatZero(A);
  REQUIRE(SUNLinSolSetup(ours, A) == SUNLS_LUFACT_FAIL);
  SUNLinSolFree(ours);
  SUNLinSolFree(theirs);
  for (N_Vector v : {b, x, xs, r}) N_VDestroy(v);
  SUNMatDestroy(A);
  SUNMatDestroy(B);
}
