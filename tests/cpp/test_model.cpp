// The hand-derived kernel against the templated field, and the dual-number
// derivatives against finite differences (the only place FD is used).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <memory>
#include <omp.h>
#include <set>

#include "helpers.hpp"
#include "swarmc/model/kernel_point.hpp"
#include "swarmc/base/dual.hpp"
#include "swarmc/model/model.hpp"

using namespace swarmc;
using D = Dual<double>;

namespace {

std::vector<double> field_at(const Field& f, const std::vector<double>& x, double t) {
  std::vector<double> v(x.size());
  velocity_field<double>(f, x.size() / 3, x.data(), t, v.data());
  return v;
}

// Exact directional derivative along (dx, dt) by dual numbers.
std::vector<double> dual_derivative(const Field& f, const std::vector<double>& x, double t,
                                    const std::vector<double>& dx, double dt) {
  std::vector<D> xd(x.size()), vd(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) xd[k] = D(x[k], dx[k]);
  velocity_field<D>(f, x.size() / 3, xd.data(), D(t, dt), vd.data());
  std::vector<double> out(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) out[k] = vd[k].deriv;
  return out;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t k = 0; k < a.size(); ++k) m = std::max(m, std::fabs(a[k] - b[k]));
  return m;
}

}  // namespace

TEST_CASE("dual-number acceleration equals a central finite difference", "[model]") {
  const Field f = busy_field();
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const std::size_t n = 7;
    const auto x = random_positions(n, seed);
    const double t = 0.37 * seed;
    const auto v = field_at(f, x, t);
    const auto a = dual_derivative(f, x, t, v, 1.0);
    // Central difference along the flow direction (v, 1) in (x, t).
    const double h = 1e-5;
    std::vector<double> xp(x), xm(x);
    for (std::size_t k = 0; k < x.size(); ++k) {
      xp[k] += h * v[k];
      xm[k] -= h * v[k];
    }
    const auto vp = field_at(f, xp, t + h), vm = field_at(f, xm, t - h);
    std::vector<double> fd(x.size());
    for (std::size_t k = 0; k < x.size(); ++k) fd[k] = (vp[k] - vm[k]) / (2 * h);
    INFO("seed " << seed);
    CHECK(max_diff(a, fd) <= 1e-7 * max_abs(a));
  }
}

TEST_CASE("hand-derived kernel equals the templated field and its dual derivatives", "[model]") {
  Field f = busy_field();
  SECTION("ring formation") {}
  SECTION("sphere formation (k = 0)") { f.potential.a = f.potential.b = f.potential.c = 0.0; }
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const std::size_t n = 9;
    const auto x = random_positions(n, seed);
    const double t = 1.7 * seed;
    FieldKernel kernel(f, n);
    std::vector<double> v(3 * n), a(3 * n), jw(3 * n);
    kernel.velocity(t, x.data(), v.data());
    const auto v_ref = field_at(f, x, t);
    CHECK(max_diff(v, v_ref) <= 1e-13 * max_abs(v_ref));

    kernel.derivative(v.data(), 1.0, a.data());
    const auto a_ref = dual_derivative(f, x, t, v, 1.0);
    CHECK(max_diff(a, a_ref) <= 1e-12 * max_abs(a_ref));

    const auto w = random_positions(n, seed + 100, 1.0);
    kernel.derivative(w.data(), 0.0, jw.data());
    const auto jw_ref = dual_derivative(f, x, t, w, 0.0);
    CHECK(max_diff(jw, jw_ref) <= 1e-12 * max_abs(jw_ref));

    // Dense Jacobian: column c is the derivative along the unit vector e_c.
    std::vector<double> J(9 * n * n);
    kernel.jacobian(J.data(), 3 * n);
    double worst = 0, scale = 0;
    for (std::size_t c = 0; c < 3 * n; ++c) {
      std::vector<double> e(3 * n, 0.0);
      e[c] = 1.0;
      const auto col = dual_derivative(f, x, t, e, 0.0);
      for (std::size_t r = 0; r < 3 * n; ++r) {
        worst = std::max(worst, std::fabs(J[c * 3 * n + r] - col[r]));
        scale = std::max(scale, std::fabs(col[r]));
      }
    }
    CHECK(worst <= 1e-12 * scale);
  }
}

TEST_CASE("several directions at once: each its own derivative", "[model]") {
  // Counts on both sides of the lanes' width (8), cutoff pairs and obstacles included.
  const Field f = busy_field();
  const std::size_t n = 11;
  const auto x = random_positions(n, 4);
  for (const double cutoff : {double(INFINITY), 2.0}) {
    FieldKernel kernel(f, n, cutoff);
    std::vector<double> v(3 * n);
    kernel.velocity(0.9, x.data(), v.data());
    for (const std::size_t count : {1, 3, 8, 11, 17}) {
      std::vector<std::vector<double>> dx, out(count, std::vector<double>(3 * n));
      std::vector<const double*> dx_rows;
      std::vector<double*> out_rows;
      for (std::size_t k = 0; k < count; ++k) dx.push_back(random_positions(n, 200 + static_cast<unsigned>(k), 1.0));
      for (std::size_t k = 0; k < count; ++k) dx_rows.push_back(dx[k].data()), out_rows.push_back(out[k].data());
      kernel.derivatives(dx_rows.data(), count, out_rows.data());
      for (std::size_t k = 0; k < count; ++k) {
        // The same terms as derivative() (the cutoff's pairs), and all of them the dual field's.
        std::vector<double> one(3 * n);
        kernel.derivative(dx[k].data(), 0.0, one.data());
        CHECK(max_diff(out[k], one) <= 1e-13 * max_abs(one));
        if (std::isinf(cutoff)) CHECK(max_diff(out[k], dual_derivative(f, x, 0.9, dx[k], 0.0)) <= 1e-12 * max_abs(one));
      }
    }
  }
}

TEST_CASE("several directions at once after the kernel moved; the Jacobian where pairs are left out", "[model]") {
  // Each craft's kept block must follow the kernel's point: a far move (the
  // neighbour list rebuilt), and velocity_only() in between.
  const Field f = busy_field();
  const std::size_t n = 11, dim = 3 * n;
  auto agree = [&](FieldKernel& kernel, unsigned seed) {
    std::vector<std::vector<double>> dx, out(9, std::vector<double>(dim));
    std::vector<const double*> dx_rows;
    std::vector<double*> out_rows;
    for (unsigned k = 0; k < 9; ++k) dx.push_back(random_positions(n, seed + k, 1.0));
    for (std::size_t k = 0; k < 9; ++k) dx_rows.push_back(dx[k].data()), out_rows.push_back(out[k].data());
    kernel.derivatives(dx_rows.data(), 9, out_rows.data());
    for (std::size_t k = 0; k < 9; ++k) {
      std::vector<double> one(dim);
      kernel.derivative(dx[k].data(), 0.0, one.data());
      CHECK(max_diff(out[k], one) <= 1e-13 * max_abs(one));
    }
  };
  FieldKernel kernel(f, n, 2.0);
  std::vector<double> v(dim);
  const auto x = random_positions(n, 4), far = random_positions(n, 5), other = random_positions(n, 6);
  kernel.velocity(0.9, x.data(), v.data());
  agree(kernel, 300);
  kernel.velocity(1.7, far.data(), v.data());
  agree(kernel, 400);
  kernel.velocity_only(2.1, other.data(), v.data());
  kernel.velocity(2.3, x.data(), v.data());
  agree(kernel, 500);
  // The cutoff leaves pairs out: their blocks are 0 whatever the buffer held.
  std::vector<double> J(dim * dim, std::nan(""));
  kernel.jacobian(J.data(), dim);
  for (std::size_t c = 0; c < dim; ++c) {
    std::vector<double> e(dim, 0.0), col(dim), jc(J.begin() + static_cast<std::ptrdiff_t>(c * dim),
                                                  J.begin() + static_cast<std::ptrdiff_t>((c + 1) * dim));
    e[c] = 1.0;
    kernel.derivative(e.data(), 0.0, col.data());
    CHECK(std::all_of(jc.begin(), jc.end(), [](double d) { return std::isfinite(d); }));  // max_diff skips NaN
    CHECK(max_diff(jc, col) <= 1e-13 * std::max(1.0, max_abs(col)));
  }
}

TEST_CASE("a kernel point: evaluated once per point, its acceleration with it", "[model]") {
  const Field f = busy_field();
  const std::size_t n = 5;
  FieldKernel kernel(f, n);
  KernelPoint point(kernel);
  CHECK_THROWS_AS(point.acceleration(), std::logic_error);
  const auto x = random_positions(n, 7), y = random_positions(n, 8);
  const double* v = point.velocity(0.5, x.data());
  const unsigned long first = point.generation();
  CHECK(point.velocity(0.5, x.data()) == v);  // the same point: no new evaluation
  CHECK(point.generation() == first);
  std::vector<double> a(point.acceleration(), point.acceleration() + 3 * n);
  CHECK(max_diff(a, dual_derivative(f, x, 0.5, std::vector<double>(v, v + 3 * n), 1.0)) <= 1e-12 * max_abs(a));
  point.velocity(0.5, y.data());
  CHECK(point.generation() != first);
  point.forget();  // the kernel moved elsewhere: the next velocity() evaluates again
  const unsigned long forgotten = point.generation();
  CHECK_THROWS_AS(point.acceleration(), std::logic_error);
  point.velocity(0.5, y.data());
  CHECK(point.generation() != forgotten);
}

TEST_CASE("the kernel's values do not depend on where its buffers lie", "[model]") {
  // Vectorised loops treat the elements before the first aligned one apart:
  // kernels built among allocations of every size must agree to the bit.
  const Field f = busy_field();
  const std::size_t n = 37;  // pair and obstacle counts that are no multiple of a packet
  const auto x = random_positions(n, 3);
  std::vector<std::vector<double>> results;
  std::vector<std::unique_ptr<std::vector<char>>> clutter;
  std::vector<std::unique_ptr<FieldKernel>> kernels;  // all alive: each has buffers of its own
  for (std::size_t shift = 1; shift <= 24; ++shift) {
    clutter.push_back(std::make_unique<std::vector<char>>(8 * shift + 3));
    kernels.push_back(std::make_unique<FieldKernel>(f, n));
    FieldKernel& kernel = *kernels.back();
    std::vector<double> v(3 * n), a(3 * n);
    kernel.velocity(2.5, x.data(), v.data());
    kernel.derivative(v.data(), 1.0, a.data());
    v.insert(v.end(), a.begin(), a.end());
    std::vector<double> only(3 * n);
    kernel.velocity_only(2.5, x.data(), only.data());
    v.insert(v.end(), only.begin(), only.end());
    results.push_back(v);
  }
  for (const auto& r : results) REQUIRE(r == results.front());
}

TEST_CASE("a large swarm's field has the same bits on 1 and 2 threads", "[model][neighbors]") {
  // From kParallelCraft craft the kernel's passes run over OpenMP threads;
  // each pair's term has its own slot and each craft gathers its own pairs in
  // list order, so no sum may depend on the thread count.
  const Field f = busy_field();
  const std::size_t n = kParallelCraft + 37;
  const auto x = random_positions(n, 11, 30.0);
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    FieldKernel kernel(f, n, 4.0);
    std::vector<double> v(3 * n), a(3 * n), only(3 * n);
    kernel.velocity(1.5, x.data(), v.data());
    kernel.derivative(v.data(), 1.0, a.data());
    kernel.velocity_only(1.5, x.data(), only.data());
    v.insert(v.end(), a.begin(), a.end());
    v.insert(v.end(), only.begin(), only.end());
    return std::make_pair(v, kernel.pairs());
  };
  const auto one = run(1), two = run(2);
  omp_set_num_threads(omp_get_num_procs());
  CHECK(one.second > n);  // the cutoff leaves pairs to compute
  REQUIRE(one.first == two.first);
}

TEST_CASE("a craft at the frame centre or on the axis gives finite values", "[model]") {
  const Field f = busy_field();
  // Craft 0 at c(t): y = 0, so both unit vectors are 0 by convention.
  const double t = 2.0;
  const Vec3 c = f.center_at(t);
  std::vector<double> x = {c.x(), c.y(), c.z(), 1.0, 2.0, 3.0};
  FieldKernel kernel(f, 2);
  std::vector<double> v(6), a(6);
  kernel.velocity(t, x.data(), v.data());
  kernel.derivative(v.data(), 1.0, a.data());
  for (int k = 0; k < 6; ++k) {
    CHECK(std::isfinite(v[k]));
    CHECK(std::isfinite(a[k]));
  }
  const auto v_ref = field_at(f, x, t);
  CHECK(max_diff(v, v_ref) <= 1e-14 * max_abs(v_ref));
}

TEST_CASE("an isolated craft on its ring moves with the leader", "[model]") {
  // On the ring (sigma = 0, |yn| = r, |y| = r) the formation terms vanish and,
  // with no neighbours or obstacles, v = u_c exactly.
  Field f;
  f.potential.r = 10.0;
  const double t = 3.0;
  const Vec3 c = f.center_at(t);
  std::vector<double> x = {c.x(), c.y() + 10.0, c.z()}, v(3);
  FieldKernel kernel(f, 1);
  kernel.velocity(t, x.data(), v.data());
  CHECK(v[0] == Approx(1.0).epsilon(0).margin(1e-15));
  CHECK(v[1] == Approx(0.0).epsilon(0).margin(1e-15));
  CHECK(v[2] == Approx(0.0).epsilon(0).margin(1e-15));
}

TEST_CASE("the cell list finds exactly the pairs within the radius", "[model][neighbors]") {
  for (std::size_t n : {5u, 60u, 700u}) {
    const std::vector<double> x = random_positions(n, 17 + static_cast<unsigned>(n), 20.0);
    for (double radius : {0.5, 3.0, 12.0}) {
      std::set<std::pair<std::uint32_t, std::uint32_t>> expected, found;
      for (std::uint32_t i = 0; i < n; ++i)
        for (std::uint32_t j = i + 1; j < n; ++j) {
          const double d = std::sqrt(std::pow(x[3 * i] - x[3 * j], 2) + std::pow(x[3 * i + 1] - x[3 * j + 1], 2) +
                                     std::pow(x[3 * i + 2] - x[3 * j + 2], 2));
          if (d < radius) expected.insert({i, j});
        }
      swarmc::CellList cells;
      cells.for_pairs_within(x.data(), n, radius, [&](std::uint32_t i, std::uint32_t j, double) {
        CHECK(i < j);
        CHECK(found.insert({i, j}).second);  // each pair once
      });
      INFO("n " << n << " radius " << radius);
      CHECK(found == expected);
    }
  }
}

TEST_CASE("the repulsion cutoff keeps every craft's velocity within the stated bound", "[model][neighbors]") {
  // 400 craft spread over 60 m: most pairs are beyond the cutoff.
  const std::size_t n = 400;
  swarmc::Field f = busy_field();
  const std::vector<double> x = random_positions(n, 5, 30.0);
  swarmc::FieldKernel all(f, n);
  std::vector<double> v_all(3 * n), v_cut(3 * n), a_all(3 * n), a_cut(3 * n);
  all.velocity(0.7, x.data(), v_all.data());
  all.derivative(v_all.data(), 1.0, a_all.data());
  for (double bound : {1e-3, 1e-6, 1e-10}) {
    const double cutoff = swarmc::repulsion_cutoff(f.potential, bound / static_cast<double>(n - 1));
    // The dropped pair term at the cutoff is the per-pair share of the bound.
    CHECK(f.potential.C_r / f.potential.L_r * std::exp(-cutoff / f.potential.L_r) ==
          Approx(bound / static_cast<double>(n - 1)).epsilon(1e-12));
    swarmc::FieldKernel cut(f, n, cutoff);
    cut.velocity(0.7, x.data(), v_cut.data());
    CHECK(cut.pairs() < all.pairs());
    double worst = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = std::sqrt(std::pow(v_cut[3 * i] - v_all[3 * i], 2) + std::pow(v_cut[3 * i + 1] - v_all[3 * i + 1], 2) +
                                 std::pow(v_cut[3 * i + 2] - v_all[3 * i + 2], 2));
      worst = std::max(worst, d);
    }
    INFO("bound " << bound << " worst " << worst);
    CHECK(worst <= bound);
    CHECK(worst > 0.0);  // something was dropped
  }
}

TEST_CASE("the neighbour list gives the pairs a fresh search gives, as the craft move", "[model][neighbors]") {
  const std::size_t n = 300;
  swarmc::Field f = busy_field();
  std::vector<double> x = random_positions(n, 9, 25.0);
  const double cutoff = 6.0;
  swarmc::FieldKernel moving(f, n, cutoff);
  std::vector<double> v(3 * n), v_fresh(3 * n);
  std::mt19937 rng(4);
  std::normal_distribution<double> step(0.0, 1.0);
  // Small moves (inside the skin: the list is reused), then large ones (rebuilt),
  // and a common drift, which never forces a rebuild.
  for (double size : {0.01, 0.05, 0.2, 1.0, 3.0}) {
    const double drift = 2.0 * size;
    for (std::size_t k = 0; k < 3 * n; ++k) x[k] += size * step(rng) + (k % 3 == 0 ? drift : 0.0);
    moving.velocity(0.3, x.data(), v.data());
    swarmc::FieldKernel fresh(f, n, cutoff);
    fresh.velocity(0.3, x.data(), v_fresh.data());
    INFO("move " << size);
    CHECK(moving.pairs() == fresh.pairs());
    for (std::size_t k = 0; k < 3 * n; ++k) CHECK(v[k] == Approx(v_fresh[k]).epsilon(0).margin(1e-13));
  }
}
