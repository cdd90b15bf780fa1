#include "work_gradient.hpp"

#include <cvodes/cvodes.h>

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "swarmc/simulate/step_geometry.hpp"

namespace swarmc {

WorkGradient::WorkGradient(KernelPoint& point, FieldSensitivity& field, std::size_t craft, double mass,
                           N_Vector like)
    : point_(point),
      field_(field),
      n_(craft),
      mass_(mass),
      sign_(craft, 0.0),
      g_(craft),
      g_step_(craft),
      g_end_(craft),
      dv_(field.parameters() * 3 * craft),
      s_rows_(field.parameters()),
      dv_rows_(field.parameters()),
      d_(craft * field.parameters()),
      gradient_(field.parameters(), 0.0) {
  for (std::size_t k = 0; k < field.parameters(); ++k) dv_rows_[k] = &dv_[k * 3 * craft];
  rate_ = N_VClone(like);
  rate_change_ = N_VClone(like);
  if (!rate_ || !rate_change_) {
    if (rate_) N_VDestroy(rate_);
    if (rate_change_) N_VDestroy(rate_change_);
    throw SimulationError("work gradient vectors: allocation failed");
  }
}

WorkGradient::~WorkGradient() {
  if (rate_) N_VDestroy(rate_);
  if (rate_change_) N_VDestroy(rate_change_);
}

void WorkGradient::flow_power(double t, const double* x, std::vector<double>& g_out) {
  const double* v = point_.velocity(t, x);
  const double* a = point_.acceleration();
  for (std::size_t i = 0; i < n_; ++i) g_out[i] = dot3(&a[3 * i], &v[3 * i]);
}

void WorkGradient::endpoint_terms(double t, const double* x, N_Vector* s) {
  const std::size_t ns = field_.parameters();
  for (std::size_t k = 0; k < ns; ++k) s_rows_[k] = s ? N_VGetArrayPointer(s[k]) : nullptr;
  const double* v = field_.velocity_derivatives(point_, t, x, s ? s_rows_.data() : nullptr, dv_rows_.data());
  for (std::size_t k = 0; k < ns; ++k)
    for (std::size_t i = 0; i < n_; ++i) d_[i * ns + k] = dot3(&v[3 * i], &dv_rows_[k][3 * i]);
}

void WorkGradient::add_terms(std::size_t i, double weight, const std::vector<double>& d) {
  const std::size_t ns = field_.parameters();
  for (std::size_t k = 0; k < ns; ++k) gradient_[k] += weight * d[i * ns + k];
}

void WorkGradient::start(const double* x0) {
  endpoint_terms(0.0, x0, nullptr);
  d0_ = d_;
  flow_power(0.0, x0, g_);
  for (std::size_t i = 0; i < n_; ++i) {
    sign_[i] = sign_of(g_[i]);
    add_terms(i, -mass_ * sign_[i], d0_);
  }
}

bool WorkGradient::interpolated_guess(std::size_t i, double lo, double hi, void* cvode, double& t, double& slope) {
  // g_i ~ x_i'' . x_i' on the step's polynomial, asked only within the step
  // and for a second derivative it has (so CVODES reports no error).
  int order = 0;
  if (CVodeGetLastOrder(cvode, &order) != CV_SUCCESS || order < 2) return false;
  auto power = [&](double s, double& out) {
    s = std::min(hi, std::max(lo, s));
    if (CVodeGetDky(cvode, s, 1, rate_) != CV_SUCCESS || CVodeGetDky(cvode, s, 2, rate_change_) != CV_SUCCESS)
      return false;
    out = dot3(&N_VGetArrayPointer(rate_)[3 * i], &N_VGetArrayPointer(rate_change_)[3 * i]);
    return std::isfinite(out);
  };
  double p_lo = 0.0, p_hi = 0.0;
  if (!power(lo, p_lo) || !power(hi, p_hi) || sign_of(p_lo) * sign_of(p_hi) >= 0.0) return false;
  const double width = 1e-6 * (hi - lo);  // its zero is itself only within about 1e-3 of the step of g_i's
  Bracket b{lo, p_lo, hi, p_hi};
  for (int iteration = 0; iteration < 60 && b.hi - b.lo > width; ++iteration) {
    const double s = b.falsi();
    double p = 0.0;
    if (!power(s, p)) return false;
    if (p == 0.0) {
      b.lo = b.hi = s;
    } else {
      b.narrow(s, p);
    }
  }
  t = 0.5 * (b.lo + b.hi);
  // The slope over a small interval about the guess (the bracket's ends carry Illinois's halved values).
  const double h = std::max(width, 1e-7 * std::fabs(t));
  double p_minus = 0.0, p_plus = 0.0;
  const double below = std::max(lo, t - h), above = std::min(hi, t + h);
  slope = above > below && power(below, p_minus) && power(above, p_plus) ? (p_plus - p_minus) / (above - below) : 0.0;
  return true;
}

double WorkGradient::zero_of(std::size_t i, double lo, double g_lo, double hi, double g_hi, void* cvode,
                             const OdeSystem& system, N_Vector scratch) {
  // Safeguarded secant on the exact g_i: the first trial point and slope from
  // the step's polynomial, then secant steps through the last two exact
  // values while they stay inside the bracket, Illinois (regula falsi,
  // halving the value kept twice in a row) where they would not.
  // Located to a 1e-10th of the step (or to rounding): below that g_i's
  // rounding noise moves the secant, and the gradient's terms move by
  // D_i' dt, ten orders below D_i.
  const double tolerance = std::max(4.0 * DBL_EPSILON * std::max(std::fabs(lo), std::fabs(hi)), 1e-10 * (hi - lo));
  double next = std::nan(""), slope = 0.0;  // both stay so without a guess
  interpolated_guess(i, lo, hi, cvode, next, slope);
  double t = std::nan(""), g = 0.0, t_before = std::nan(""), g_before = 0.0;
  Bracket b{lo, g_lo, hi, g_hi};
  for (int iteration = 0; iteration < 100 && b.hi - b.lo > tolerance; ++iteration) {
    if (!b.holds(next)) next = b.falsi();
    if (std::fabs(next - t) <= tolerance) return next;
    t_before = t, g_before = g;
    t = next;
    check(CVodeGetDky(cvode, t, 0, scratch), "CVodeGetDky", system);
    flow_power(t, N_VGetArrayPointer(scratch), g_end_);
    g = g_end_[i];
    if (g == 0.0) return t;
    b.narrow(t, g);
    if (std::isfinite(t_before) && g != g_before) next = t - g * (t - t_before) / (g - g_before);
    else next = slope != 0.0 ? t - g / slope : std::nan("");
  }
  return std::isfinite(t) ? t : 0.5 * (b.lo + b.hi);
}

void WorkGradient::after_step(void* cvode, const OdeSystem& system, N_Vector scratch, N_Vector* sens, double t_begin,
                              double t) {
  check(CVodeGetDky(cvode, t, 0, scratch), "CVodeGetDky", system);
  std::vector<double>& g_step = g_step_;
  flow_power(t, N_VGetArrayPointer(scratch), g_step);
  for (std::size_t i = 0; i < n_; ++i) {
    const double now = sign_of(g_step[i]);
    if (now == 0.0 || now == sign_[i]) continue;
    if (sign_[i] == 0.0) {  // g_i leaves 0 (it was 0 at launch): its first piece begins
      sign_[i] = now;
      add_terms(i, -mass_ * now, d0_);
      continue;
    }
    const double when = zero_of(i, t_begin, g_[i], t, g_step[i], cvode, system, scratch);
    check(CVodeGetDky(cvode, when, 0, scratch), "CVodeGetDky", system);
    check(CVodeGetSensDky(cvode, when, 0, sens), "CVodeGetSensDky", system);
    endpoint_terms(when, N_VGetArrayPointer(scratch), sens);
    add_terms(i, 2.0 * mass_ * sign_[i], d_);
    sign_[i] = now;
    ++zeros_;
  }
  g_ = g_step;
}

std::vector<double> WorkGradient::finish(double t_f, const double* x, N_Vector* sens) {
  endpoint_terms(t_f, x, sens);
  for (std::size_t i = 0; i < n_; ++i) add_terms(i, mass_ * sign_[i], d_);
  return gradient_;
}

}  // namespace swarmc
