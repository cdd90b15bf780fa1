// The swarm as CVODES sees it: the callback context, the SUNDIALS objects of
// one integration and their set-up.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

#include "swarmc/model/kernel_point.hpp"
#include "swarmc/model/model.hpp"
#include "swarmc/scenario/run_settings.hpp"
#include "swarmc/simulate/simulation_errors.hpp"
#include "swarmc/simulate/simulation_result.hpp"

namespace swarmc {

// Only pointed to: the contact watch sits above this system and plugs its
// roots in (watch_contacts, contact_watch.hpp).
class ContactWatch;

// Everything the CVODES callbacks need. The rhs kernel serves the right-hand
// side, the quadrature and the outputs (its point: rhs_point, through which
// every velocity() of it goes); the Jacobian kernel keeps its point between
// the Jacobian-times-vector setup and the products.
struct OdeSystem {
  OdeSystem(const Field& field, std::size_t craft, double cutoff, double craft_mass, SolverStats& solver_stats,
            const std::vector<double>& obstacle_cutoffs = {});
  OdeSystem(const OdeSystem&) = delete;  // rhs_point refers to rhs
  OdeSystem& operator=(const OdeSystem&) = delete;

  FieldKernel rhs, jac;
  KernelPoint rhs_point;
  // The right-hand side through rhs_point too (a sensitivity run: the state's
  // value at a step's converged point then serves the quadrature and the
  // sensitivities); otherwise the cheaper velocity_only().
  bool rhs_through_point = false;
  // v = f(x, t) through rhs_point, as a copy (3n).
  std::vector<double> velocity_at(double t, const double* x) {
    const double* v = rhs_point.velocity(t, x);
    return std::vector<double>(v, v + 3 * n);
  }
  std::size_t n;
  double mass;
  std::vector<double> v;  // scratch: the Jacobian kernel's velocity
  SolverStats* stats;
  ContactWatch* watch = nullptr;  // collisions model "lose": the contacts as CVODES roots
  std::string error;  // the last CVODES error message
  void* hooks_data = nullptr;  // the context of callbacks that IntegrationHooks add (sensitivity.cpp)
};

// Throws SimulationError for a negative CVODES flag, with CVODES's last message.
void check(int flag, const char* what, const OdeSystem& system);

// The SUNDIALS objects of one integration, freed together.
struct Sundials {
  SUNContext ctx = nullptr;
  void* cvode = nullptr;
  // The state, the fuel quadratures, and scratch for interpolated states and velocities.
  N_Vector y = nullptr, q = nullptr, dky = nullptr, dky1 = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr;

  Sundials() = default;
  Sundials(const Sundials&) = delete;
  Sundials& operator=(const Sundials&) = delete;
  ~Sundials();
};

// Where an integration starts: time t, positions x (system.n x 3) and the
// fuel quadratures q (n works, then n delta-vs).
struct StartState {
  double t;
  const double* x;
  const double* q;
};

// CVODES ready to integrate the system from `start` to t_final, the fuel
// integrals as quadratures (the contacts as its roots: watch_contacts,
// contact_watch.hpp).
void set_up_cvodes(Sundials& sun, OdeSystem& system, const RunSettings& settings, double t_final,
                   const StartState& start);

// CVODES's counters added to stats (the linear solver's for BDF only).
void add_counters(const Sundials& sun, Integrator integrator, SolverStats& stats);

}  // namespace swarmc
