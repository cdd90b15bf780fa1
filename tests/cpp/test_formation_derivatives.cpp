// The hand-derived formation-term parameter derivatives (formation_derivatives.hpp)
// against dual numbers on the templated field (velocity_field<Dual>), an
// independent derivation: to rounding, at points on and off the formation
// shell, with the axis along a general k and at k = 0 (the sphere).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "analysis/field_sensitivity.hpp"
#include "swarmc/model/formation_derivatives.hpp"
#include "swarmc/base/dual.hpp"
#include "swarmc/scenario/scenario.hpp"

using namespace swarmc;

namespace {

// d f / d p by one parameter (a slot of differentiable_parameters()) on dual numbers.
std::vector<double> by_duals(const Field& field, std::size_t n, double t, const std::vector<double>& x, std::size_t slot) {
  using D = Dual<double>;
  FieldParameters<D> p(field);
  p[slot].deriv = 1.0;
  std::vector<D> xd(x.begin(), x.end()), v(x.size());
  velocity_field(field, p, n, xd.data(), D(t), v.data(), kFormationTerms);
  std::vector<double> d(x.size());
  for (std::size_t a = 0; a < x.size(); ++a) d[a] = v[a].deriv;
  return d;
}

void check_against_duals(const Field& field, double t) {
  const std::size_t n = 12;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-14.0, 14.0);
  std::vector<double> x(3 * n);
  for (double& c : x) c = coordinate(rng);
  x[0] = field.center_at(t).x(), x[1] = field.center_at(t).y(), x[2] = field.center_at(t).z();  // at the centre: |y| = 0
  std::vector<std::size_t> slots;
  for (std::size_t s = 0; s < differentiable_parameters().size(); ++s)
    if (is_formation_parameter(s)) slots.push_back(s);
  CHECK(slots.size() == 11);  // all but the pair terms' C_r, L_r
  std::vector<std::vector<double>> hand(slots.size(), std::vector<double>(3 * n, 0.0));
  std::vector<double*> rows;
  for (auto& h : hand) rows.push_back(h.data());
  add_formation_parameter_derivatives(field, n, t, x.data(), slots.data(), slots.size(), rows.data());
  for (std::size_t j = 0; j < slots.size(); ++j) {
    const std::vector<double> dual = by_duals(field, n, t, x, slots[j]);
    for (std::size_t a = 0; a < 3 * n; ++a) {
      INFO(differentiable_parameters()[slots[j]].name << ", component " << a);
      CHECK(hand[j][a] == Approx(dual[a]).epsilon(1e-12).margin(1e-13));
    }
  }
}

}  // namespace

TEST_CASE("formation parameter derivatives by hand match dual numbers", "[sensitivity]") {
  Field field = Scenario::paper().field;
  field.potential = {0.8, 0.3, -0.2, 1.2, 1.4, 1.1, 6.0, 0.15, 2.0, 1.2};
  field.velocity = Vec3(1.0, 0.2, -0.1);
  field.center = Vec3(0.5, -1.0, 2.0);
  check_against_duals(field, 3.7);
  field.potential.a = field.potential.b = field.potential.c = 0.0;  // the sphere: no axis
  check_against_duals(field, 0.0);
}
