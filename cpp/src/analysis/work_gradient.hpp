// The work's exact gradient without integrating a jump (docs/model.md#model-sensitivities),
// from the identity W_i = m * (total variation of E_i = |v_i|^2 / 2 over [0, t_f]).
//
// Why it holds: g_i = a_i . v_i = dE_i/dt, so between consecutive zeros
// 0 = t_0 < t_1 < ... < t_M = t_f of g_i (sign sigma_j on (t_j, t_j+1))
//   W_i = m sum_j sigma_j (E_i(t_j+1) - E_i(t_j)).
// By p, each E_i(t_j(p); p) changes by D_i(t_j) + g_i(t_j) dt_j/dp with
// D_i = v_i . dv_i/dp (dv/dp = (df/dx) s + df/dp, s = dx/dp); g_i(t_j) = 0 at an
// interior zero and dt_j/dp = 0 at t = 0 and t_f, so the zeros' motion drops out:
//   dW_i/dp = m [sigma_last D_i(t_f) - sigma_first D_i(0) + sum_interior 2 sigma_before D_i(t_j)].
// A zero where g_i touches 0 without changing sign adds nothing. So the
// gradient needs first derivatives at the zeros alone, located on CVODES's
// interpolant of each step by the exact g_i, instead of the quadrature of
// m sign(g_i) dg_i/dp, which jumps at every zero (and whose error control
// shrinks the steps there).
// A zero is seen where g_i's sign differs at a step's two ends: two zeros
// inside one step (g_i dipping through 0 and back within it) would be missed,
// which the state's error control makes rare (the steps resolve g_i's shape).
#pragma once

#include <cstddef>
#include <vector>

#include "swarmc/simulate/cvodes_system.hpp"
#include "field_sensitivity.hpp"
#include "swarmc/model/kernel_point.hpp"

namespace swarmc {

inline double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

class WorkGradient {
 public:
  // point and field are shared with the sensitivity right-hand sides; any call
  // here may move the kernel's point (they set theirs before use).
  // like: a state-sized vector to clone the scratch from.
  WorkGradient(KernelPoint& point, FieldSensitivity& field, std::size_t craft, double mass, N_Vector like);
  ~WorkGradient();
  WorkGradient(const WorkGradient&) = delete;
  WorkGradient& operator=(const WorkGradient&) = delete;

  // At launch (t = 0, positions x0, s = 0).
  void start(const double* x0);
  // The step [t_begin, t] is taken: the zeros of each g_i inside it, then the
  // signs at t. scratch: a state-sized vector; sens: one per parameter.
  void after_step(void* cvode, const OdeSystem& system, N_Vector scratch, N_Vector* sens, double t_begin, double t);
  // At t_f, the state x and sensitivities sens there: d W / d p_k, summed over the craft.
  std::vector<double> finish(double t_f, const double* x, N_Vector* sens);

  // Zeros located so far (sign changes of some g_i).
  std::size_t zeros() const { return zeros_; }

 private:
  // g = a . v of every craft at (t, x), into g_out.
  void flow_power(double t, const double* x, std::vector<double>& g_out);
  // d_[i * K + k] = D_i(t) for every craft i and parameter k (x, s_k at t; s = null: 0).
  void endpoint_terms(double t, const double* x, N_Vector* s);
  // gradient_[k] += weight * d_[i * K + k].
  void add_terms(std::size_t i, double weight, const std::vector<double>& d);
  // The zero of g_i in (lo, hi), where its sign changes, on the exact g_i.
  double zero_of(std::size_t i, double lo, double g_lo, double hi, double g_hi, void* cvode, const OdeSystem& system,
                 N_Vector scratch);
  // A first guess of that zero and g_i's slope there, from the step's
  // interpolating polynomial alone (x_i'' . x_i'); false where it has no
  // second derivative or no sign change in (lo, hi).
  bool interpolated_guess(std::size_t i, double lo, double hi, void* cvode, double& t, double& slope);

  KernelPoint& point_;
  FieldSensitivity& field_;
  std::size_t n_;
  double mass_;
  std::vector<double> sign_;        // sigma_i of the current piece (0 before g_i left 0)
  std::vector<double> g_, g_step_;  // g at the last step's end, at this one's
  std::vector<double> g_end_;       // g at a trial point of zero_of()
  std::vector<double> dv_;          // scratch, dv/dp_k for every k (K x 3N)
  std::vector<const double*> s_rows_;
  std::vector<double*> dv_rows_;    // dv_'s rows
  std::vector<double> d_, d0_;      // D_i by p_k: scratch, at launch
  std::vector<double> gradient_;    // per parameter, summed over craft
  std::size_t zeros_ = 0;
  N_Vector rate_ = nullptr, rate_change_ = nullptr;  // scratch: the polynomial's first and second derivatives
};

}  // namespace swarmc
