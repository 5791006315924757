// Hostile-input property test of the sets API (issue 17): random shapes, sizes (0, 1, large),
// special values (NaN, ±inf, ±1e308, denormals, -0) and option values (in and out of their
// documented ranges). Every call must either answer correctly, checked against independent
// long double oracles (oracle.hpp: vertex enumeration, facets by cofactor expansion; support
// functions and box bounds in long double), or throw std::invalid_argument (SizeLimitError is
// one) exactly when the documented preconditions say so. Any other exception fails the test.
// Regression tests for each failure class of the issue follow the property test.

#include "oracle.hpp"

#include <switchyard/sets.hpp>

#include <doctest/doctest.h>

#include <Eigen/SVD>

#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <random>
#include <string>

using namespace switchyard;
using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using LD = long double;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// What a call did: returned, or threw std::invalid_argument (a SizeLimitError or not).
enum class Outcome { Returned, Invalid, SizeLimit };

template <class F>
Outcome run(F&& f, std::string& what) {
  try {
    f();
    return Outcome::Returned;
  } catch (const SizeLimitError& e) {
    what = e.what();
    return Outcome::SizeLimit;
  } catch (const std::invalid_argument& e) {
    what = e.what();
    return Outcome::Invalid;
  }
  // Any other exception (bad_alloc, length_error, out_of_range, ...) propagates and fails the case.
}

struct Gen {
  std::mt19937_64 rng;
  double special_rate = 0;  // probability that an entry is a special value
  explicit Gen(std::uint64_t seed) : rng(seed) {}

  double special() {
    static const double values[] = {kNaN, kInf, -kInf, 1e308, -1e308, 4.9406564584124654e-324, -4.9406564584124654e-324,
                                    -0.0, 0.0, 1e-300, 1e300, 2.2250738585072014e-308};
    return values[rng() % (sizeof(values) / sizeof(values[0]))];
  }
  double value() {
    if (special_rate > 0 && std::uniform_real_distribution<double>(0, 1)(rng) < special_rate) return special();
    std::uniform_real_distribution<double> u(-1, 1);
    return u(rng);
  }
  MatrixXd matrix(Index r, Index c) {
    MatrixXd m(r, c);
    for (Index i = 0; i < m.size(); ++i) m.data()[i] = value();
    return m;
  }
  VectorXd vector(Index n) { return matrix(n, 1).col(0); }
  Index dim() {  // mostly 1..4, sometimes 0 or 6
    const unsigned k = static_cast<unsigned>(rng() % 20);
    if (k == 0) return 0;
    if (k == 1) return 6;
    return 1 + static_cast<Index>(k % 4);
  }
  ContainmentOptions options() {
    ContainmentOptions o;
    static const long facets[] = {-1, 0, 1, 8, 4096, limits::kMaxFacets, limits::kMaxFacets + 1, LONG_MAX, LONG_MIN};
    static const int logs[] = {-1, 0, 3, 12, limits::kMaxVertexLog2, limits::kMaxVertexLog2 + 1, 63, 64, INT_MAX, INT_MIN};
    if (rng() % 2) o.max_facets = facets[rng() % (sizeof(facets) / sizeof(facets[0]))];
    if (rng() % 2) o.max_vertex_log2 = logs[rng() % (sizeof(logs) / sizeof(logs[0]))];
    return o;
  }
};

bool options_valid(const ContainmentOptions& o) {
  return o.max_facets >= 0 && o.max_facets <= limits::kMaxFacets && o.max_vertex_log2 >= 0 &&
         o.max_vertex_log2 <= limits::kMaxVertexLog2;
}

// --- long double oracles ------------------------------------------------------------------------

LD ld_support(const Zonotope& z, const VectorXd& d) {
  LD h = 0;
  for (Index i = 0; i < z.dim(); ++i) h += static_cast<LD>(d(i)) * z.center()(i);
  for (Index j = 0; j < z.num_generators(); ++j) {
    LD s = 0;
    for (Index i = 0; i < z.dim(); ++i) s += static_cast<LD>(d(i)) * z.generators()(i, j);
    h += std::fabs(s);
  }
  return h;
}
// Scale of the rounding errors of ld_support (sum of the magnitudes of its terms).
LD ld_scale(const Zonotope& z, const VectorXd& d) {
  LD h = 0;
  for (Index i = 0; i < z.dim(); ++i) h += std::fabs(static_cast<LD>(d(i)) * z.center()(i));
  for (Index j = 0; j < z.num_generators(); ++j)
    for (Index i = 0; i < z.dim(); ++i) h += std::fabs(static_cast<LD>(d(i)) * z.generators()(i, j));
  return h;
}

enum class Truth { In, Out, Tie };

// Compares the exact max of f over the inner set (value ± err) against the bound.
Truth compare(LD value, LD err, LD bound) {
  if (value + err < bound) return Truth::In;
  if (value - err > bound) return Truth::Out;
  return Truth::Tie;
}

// Verdict vs truth: a Contained verdict must not be Out, a NotContained not In.
void check_verdict(const ContainmentResult& r, Truth t, const std::string& what) {
  INFO(what, " method ", r.method);
  if (r.verdict == Verdict::Contained) CHECK(t != Truth::Out);
  if (r.verdict == Verdict::NotContained) CHECK(t != Truth::In);
}

Truth box_truth(const Box& b, const Zonotope& z) {
  Truth worst = Truth::In;
  for (Index i = 0; i < z.dim(); ++i)
    for (double s : {1.0, -1.0}) {
      VectorXd d = VectorXd::Zero(z.dim());
      d(i) = s;
      const LD bound = s > 0 ? static_cast<LD>(b.upper()(i)) : -static_cast<LD>(b.lower()(i));
      const Truth t = compare(ld_support(z, d), 1e-15L * ld_scale(z, d), bound);
      if (t == Truth::Out) return Truth::Out;
      if (t == Truth::Tie) worst = Truth::Tie;
    }
  return worst;
}

Truth hpoly_truth(const HPolytope& p, const Zonotope& z) {
  Truth worst = Truth::In;
  for (Index k = 0; k < p.num_constraints(); ++k) {
    if (p.b()(k) == kInf) continue;
    const VectorXd a = p.A().row(k).transpose();
    const Truth t = compare(ld_support(z, a), 1e-15L * (ld_scale(z, a) + std::fabs(static_cast<LD>(p.b()(k)))), p.b()(k));
    if (t == Truth::Out) return Truth::Out;
    if (t == Truth::Tie) worst = Truth::Tie;
  }
  return worst;
}

Truth ball_truth(const Ball& b, const Zonotope& z) {  // by all vertices (m <= 12)
  LD worst = 0, scale = 0;
  for (const VectorXd& v : oracle::vertices(z)) {
    LD d2 = 0, s2 = 0;
    for (Index i = 0; i < z.dim(); ++i) {
      const LD e = static_cast<LD>(v(i)) - b.center()(i);
      d2 += e * e;
      s2 += (std::fabs(static_cast<LD>(v(i))) + std::fabs(static_cast<LD>(b.center()(i)))) *
            (std::fabs(static_cast<LD>(v(i))) + std::fabs(static_cast<LD>(b.center()(i))));
    }
    worst = std::max(worst, d2);
    scale = std::max(scale, s2);
  }
  // The vertices are computed in double (c ± g sums): their rounding, relative 1e-15 per term.
  const LD r = b.radius();
  return compare(worst, 1e-13L * (scale + r * r), r * r);
}

bool full_dimensional(const Zonotope& z) {
  if (z.num_generators() < z.dim()) return false;
  const Eigen::JacobiSVD<MatrixXd> svd(z.generators());
  const auto& s = svd.singularValues();
  return s(s.size() - 1) > 1e-6 * s(0);
}

// --- the property test ---------------------------------------------------------------------------

struct Counts {
  long calls = 0, returned = 0, invalid = 0, size_limit = 0;
  void add(Outcome o) {
    ++calls;
    returned += o == Outcome::Returned;
    invalid += o == Outcome::Invalid;
    size_limit += o == Outcome::SizeLimit;
  }
};

bool finite(const MatrixXd& m) { return m.allFinite(); }

// One random instance: a zonotope built from random data (valid or not), then every operation
// on it with random arguments.
void instance(Gen& g, Counts& c) {
  const Index n = g.dim();
  const Index m = static_cast<Index>(g.rng() % 7);
  g.special_rate = g.rng() % 3 == 0 ? 0.05 : 0.0;
  const VectorXd center = g.vector(n);
  const MatrixXd gens = g.matrix(n, m);
  std::string what;

  // Constructor: valid iff n >= 1 and every entry finite.
  const bool z_valid = n >= 1 && finite(center) && finite(gens);
  std::optional<Zonotope> zo;
  Outcome o = run([&] { zo.emplace(center, gens); }, what);
  c.add(o);
  INFO("n = ", n, " m = ", m, " last message: ", what);
  REQUIRE((o == Outcome::Returned) == z_valid);
  // Box / Ball constructors with the same data.
  {
    const VectorXd lo = center, hi = center + g.vector(n).cwiseAbs();
    const bool box_valid = n >= 1 && !lo.hasNaN() && !hi.hasNaN() && (lo.array() <= hi.array()).all() &&
                           (lo.array() < kInf).all() && (hi.array() > -kInf).all();
    c.add(o = run([&] { Box b(lo, hi); }, what));
    CHECK((o == Outcome::Returned) == box_valid);
    const double r = g.value();
    const bool ball_valid = n >= 1 && finite(center) && std::isfinite(r) && r >= 0;
    c.add(o = run([&] { Ball b(center, r); }, what));
    CHECK((o == Outcome::Returned) == ball_valid);
  }
  if (!zo) return;
  const Zonotope& z = *zo;
  const bool tame = finite(z.generators()) && z.center().cwiseAbs().maxCoeff() < 1e6 &&
                    (z.num_generators() == 0 || z.generators().cwiseAbs().maxCoeff() < 1e6);

  // support functions: d finite required.
  {
    g.special_rate = g.rng() % 4 == 0 ? 0.2 : 0.0;
    const VectorXd d = g.vector(n);
    const bool d_ok = finite(d);
    double h = 0, hu = 0, hl = 0;
    c.add(o = run([&] { h = support(z, d); }, what));
    if (!d_ok) CHECK(o == Outcome::Invalid);
    c.add(o = run([&] { hu = support_upper(z, d); }, what));
    CHECK((o == Outcome::Returned) == d_ok);
    c.add(o = run([&] { hl = support_lower(z, d); }, what));
    CHECK((o == Outcome::Returned) == d_ok);
    c.add(o = run([&] { (void)support_point(z, d); }, what));
    CHECK((o == Outcome::Returned) == d_ok);
    if (d_ok) {
      const LD exact = ld_support(z, d), err = 1e-17L * ld_scale(z, d);
      CHECK(static_cast<LD>(hu) >= exact - err);
      CHECK(static_cast<LD>(hl) <= exact + err);
      (void)h;
    }
    VectorXd wrong(n + 1);
    wrong.setZero();
    c.add(o = run([&] { (void)support(z, wrong); }, what));
    CHECK(o == Outcome::Invalid);
  }
  // linear_map: k x n with k >= 1 and finite entries.
  {
    const Index k = static_cast<Index>(g.rng() % 4);
    const MatrixXd M = g.matrix(k, g.rng() % 8 == 0 ? n + 1 : n);
    c.add(o = run([&] { (void)linear_map(M, z); }, what));
    if (k == 0 || M.cols() != n || !finite(M)) CHECK(o == Outcome::Invalid);
    if (k >= 1 && M.cols() == n && finite(M) && tame && M.cwiseAbs().maxCoeff() < 1e6) CHECK(o == Outcome::Returned);
  }
  // reduce_order: order >= 1 (NaN rejected), a valid method.
  {
    static const double orders[] = {kNaN, -1, 0, 0.5, 1, 1.5, 2, 3, kInf};
    const double order = orders[g.rng() % 9];
    const int method = static_cast<int>(g.rng() % 4);  // 3 is not an enumerator
    Zonotope r = z;
    c.add(o = run([&] { r = reduce_order(z, order, static_cast<ReductionMethod>(method)); }, what));
    if (!(order >= 1 && method < 3))
      CHECK(o == Outcome::Invalid);
    else if (tame)
      CHECK(o == Outcome::Returned);  // (an overflowing enclosing box is documented bad input)
    if (o == Outcome::Returned && method < 2) {  // Girard / Combastel: r ⊇ z in exact arithmetic
      for (int t = 0; t < 4; ++t) {
        g.special_rate = 0;
        const VectorXd d = g.vector(n);
        CHECK(ld_support(r, d) >= ld_support(z, d) - 1e-15L * (ld_scale(z, d) + ld_scale(r, d)));
      }
    }
  }
  // sign_vertices: max_log2 in [0, kMaxVertexLog2]; m non-zero generators <= max_log2.
  {
    static const int logs[] = {-1, 0, 2, 6, limits::kMaxVertexLog2, limits::kMaxVertexLog2 + 1, 64, INT_MAX};
    const int ml = logs[g.rng() % 8];
    std::vector<VectorXd> v;
    c.add(o = run([&] { v = sign_vertices(z, ml); }, what));
    Index nz = 0;
    for (Index j = 0; j < z.num_generators(); ++j) nz += !z.generators().col(j).isZero(0);
    if (ml < 0 || ml > limits::kMaxVertexLog2)
      CHECK(o == Outcome::Invalid);
    else if (nz > ml)
      CHECK(o == Outcome::SizeLimit);
    else
      CHECK(v.size() == (std::size_t{1} << nz));
  }
  // Containment with random options: out-of-range options always throw; in range, the verdict
  // agrees with the oracle (for tame values) or the call throws only for documented reasons.
  g.special_rate = 0;
  const ContainmentOptions opt = g.options();
  const bool opt_ok = options_valid(opt);
  {  // Box ⊇ Z
    const VectorXd mid = z.center() + 0.3 * g.vector(n);
    const VectorXd rad = (g.vector(n).cwiseAbs().array() * (1.0 + static_cast<double>(m))).matrix();
    const Box b(mid - rad, mid + rad, g.rng() % 2 ? Boundary::Open : Boundary::Closed);
    ContainmentResult r;
    c.add(o = run([&] { r = contains(b, z); }, what));
    REQUIRE(o == Outcome::Returned);
    check_verdict(r, box_truth(b, z), "Box ⊇ Z");
  }
  {  // HPolytope ⊇ Z
    const Index rows = static_cast<Index>(g.rng() % 5);
    const MatrixXd A = g.matrix(rows, n);
    VectorXd b(rows);
    for (Index k = 0; k < rows; ++k) {
      b(k) = g.rng() % 7 == 0 ? kInf : A.row(k).dot(z.center()) + 2 * std::abs(g.value());
      if (!(b(k) > -kInf)) b(k) = kInf;  // an overflowing offset: make the row vacuous
    }
    const HPolytope p(A, b);
    ContainmentResult r;
    c.add(o = run([&] { r = contains(p, z); }, what));
    REQUIRE(o == Outcome::Returned);
    check_verdict(r, hpoly_truth(p, z), "HPolytope ⊇ Z");
  }
  {  // Ball ⊇ Z
    const Ball b(z.center() + 0.2 * g.vector(n), std::abs(g.value()) * 2.5);
    ContainmentResult r;
    c.add(o = run([&] { r = contains(b, z, opt); }, what));
    CHECK((o == Outcome::Invalid) == !opt_ok);
    if (o == Outcome::Returned) check_verdict(r, ball_truth(b, z), "Ball ⊇ Z");
    if (opt_ok) CHECK(o == Outcome::Returned);
  }
  {  // Zonotope ⊇ Z and Zonotope ⊇ point
    const Index mo = n + static_cast<Index>(g.rng() % 4);
    const Zonotope outer(z.center() + 0.2 * g.vector(n), 1.2 * g.matrix(n, mo));
    ContainmentResult r;
    c.add(o = run([&] { r = contains(outer, z, opt); }, what));
    CHECK((o == Outcome::Invalid) == !opt_ok);
    if (opt_ok) CHECK(o == Outcome::Returned);
    const bool oracle_ok = full_dimensional(outer) && n <= 4;
    if (o == Outcome::Returned && oracle_ok) {
      const oracle::HRep h(outer);
      const oracle::Truth t = h.contains(z, 1e-9L);
      check_verdict(r, t == oracle::Truth::In ? Truth::In : t == oracle::Truth::Out ? Truth::Out : Truth::Tie, "Z ⊇ Z");
    }
    const VectorXd x = oracle::random_point(g.rng, z) + 0.1 * g.vector(n);
    c.add(o = run([&] { r = contains(outer, x, opt); }, what));
    CHECK((o == Outcome::Invalid) == (!opt_ok || !finite(x)));  // x overflows when z is near 1e308
    if (o == Outcome::Returned && oracle_ok) {
      const oracle::HRep h(outer);
      const LD margin = h.margin(x), tol = 1e-9L * (h.scale + x.cwiseAbs().maxCoeff());
      check_verdict(r, margin < -tol ? Truth::In : margin > tol ? Truth::Out : Truth::Tie, "Z ⊇ x");
    }
  }
}

// Large sizes: the documented limits are reported before the work, fast.
void large_instance(Gen& g, Counts& c) {
  const Index n = 2 + static_cast<Index>(g.rng() % 5);
  const Index mo = 1000 + static_cast<Index>(g.rng() % 3000), mi = 500 + static_cast<Index>(g.rng() % 3000);
  g.special_rate = 0;
  const Zonotope outer(g.vector(n), g.matrix(n, mo)), inner(g.vector(n), 0.01 * g.matrix(n, mi));
  std::string what;
  const auto t0 = std::chrono::steady_clock::now();
  ContainmentResult r;
  const Outcome o = run([&] { r = contains(outer, inner); }, what);
  c.add(o);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO("n = ", n, " outer ", mo, " inner ", mi, ": ", what, " in ", s, " s");
  // 2-D outers may take the facet path (2 m facets, within its work limit); above 2-D the LP
  // is over its limit.
  if (n == 2) CHECK(o != Outcome::Invalid);
  if (n > 2) CHECK(o == Outcome::SizeLimit);
  CHECK(s < 2.0);
}

void property_run(int instances, int large, std::uint64_t seed) {
  Gen g(seed);
  Counts c;
  for (int i = 0; i < instances; ++i) instance(g, c);
  for (int i = 0; i < large; ++i) large_instance(g, c);
  std::printf("[sets hardening] %d instances, %ld calls: %ld returned, %ld invalid_argument, %ld SizeLimitError\n",
              instances + large, c.calls, c.returned, c.invalid, c.size_limit);
  CHECK(c.returned > 0);
  CHECK(c.invalid > 0);
  CHECK(c.size_limit > 0);
}

}  // namespace

TEST_CASE("sets API under hostile input: correct answers or the documented exception") { property_run(400, 4, 17); }

TEST_CASE("sets API under hostile input, 2 x 10^4 instances" * doctest::test_suite("long")) { property_run(20000, 40, 1717); }

// --- regressions: one test per failure class of issue 17, more cases than the examples -------

namespace {
// A zonotope with m generators of length len in R^n (deterministic directions).
Zonotope spiky(Index n, Index m, double len, std::uint64_t seed = 5) {
  Gen g(seed);
  MatrixXd G = g.matrix(n, m);
  for (Index j = 0; j < m; ++j) G.col(j) *= len / G.col(j).norm();
  return Zonotope(VectorXd::Zero(n), G);
}
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

TEST_CASE("regression: Ball ⊇ Zonotope with many generators never claims a wrong verdict") {
  // Issue 17: 64 generators and max_vertex_log2 = 64 gave "Contained, exact" (shift by 64).
  for (Index m : {20, 21, 30, 31, 32, 33, 63, 64, 65, 100}) {
    const Zonotope z = spiky(3, m, 0.5);
    // h_Z(e_0) > 1 proves some point of Z outside the unit ball: the truth is NotContained.
    VectorXd e = VectorXd::Zero(3);
    e(0) = 1;
    REQUIRE(ld_support(z, e) > 1.5L);
    const Ball b(VectorXd::Zero(3), 1.0);
    for (int ml : {0, 1, 12, 19, 20}) {
      ContainmentOptions o;
      o.max_vertex_log2 = ml;
      const auto r = contains(b, z, o);
      INFO("m = ", m, " max_vertex_log2 = ", ml, " method ", r.method);
      CHECK(r.verdict != Verdict::Contained);
    }
    for (int ml : {21, 31, 32, 63, 64, 65, 1000, -1, INT_MIN}) {
      ContainmentOptions o;
      o.max_vertex_log2 = ml;
      CHECK_THROWS_AS(contains(b, z, o), std::invalid_argument);
      CHECK_THROWS_AS(contains(ProductSet(3).add({0, 1, 2}, b), z, o), std::invalid_argument);
    }
    // Contained cases stay right too: a ball that holds the whole interval hull.
    const Ball big(VectorXd::Zero(3), 2.0 * static_cast<double>(m));
    CHECK(contains(big, z).verdict == Verdict::Contained);
  }
}

TEST_CASE("regression: every option value out of its range is rejected") {
  const Zonotope a = spiky(3, 5, 1.0), b = spiky(3, 4, 0.1, 9);
  for (long f : {-1L, limits::kMaxFacets + 1, LONG_MAX, LONG_MIN}) {
    ContainmentOptions o;
    o.max_facets = f;
    CHECK_THROWS_AS(contains(a, b, o), std::invalid_argument);
    CHECK_THROWS_AS(contains(a, VectorXd(VectorXd::Zero(3)), o), std::invalid_argument);
    CHECK_THROWS_AS(contains(a, Box(VectorXd::Zero(3), VectorXd::Ones(3)), o), std::invalid_argument);
    CHECK_THROWS_AS(halfspaces(a, f), std::invalid_argument);
  }
  for (int k : {-1, 0, 1, limits::kMaxPolygonGenerators + 1, INT_MAX}) {
    CHECK_THROWS_AS(outer_zonotope(Ball(VectorXd::Zero(2), 1.0), k), std::invalid_argument);
    CHECK_THROWS_AS(inner_zonotope(Ball(VectorXd::Zero(2), 1.0), k), std::invalid_argument);
  }
  for (int ml : {-1, limits::kMaxVertexLog2 + 1, 63, 64, INT_MAX}) CHECK_THROWS_AS(sign_vertices(a, ml), std::invalid_argument);
  CHECK_THROWS_AS(sign_vertices(spiky(3, 21, 1.0), limits::kMaxVertexLog2), SizeLimitError);
  CHECK_THROWS_AS(reduce_order(a, 2.0, static_cast<ReductionMethod>(7)), std::invalid_argument);
  CHECK_THROWS_AS(reduce_order(Zonotope(a), 2.0, static_cast<ReductionMethod>(-1)), std::invalid_argument);
  CHECK_THROWS_AS(reduce_order(a, kNaN), std::invalid_argument);
  CHECK(reduce_order(a, kInf).num_generators() == a.num_generators());
  // The largest accepted values run in bounded time.
  ContainmentOptions most;
  most.max_facets = limits::kMaxFacets;
  most.max_vertex_log2 = limits::kMaxVertexLog2;
  const auto t0 = std::chrono::steady_clock::now();
  (void)contains(spiky(6, 30, 1.0), spiky(6, 30, 0.05, 3), most);
  (void)contains(Ball(VectorXd::Zero(6), 1.0), spiky(6, 20, 0.05), most);
  (void)contains(Ball(VectorXd::Zero(60), 1.0), spiky(60, 20, 0.05), most);
  const double s = seconds_since(t0);
  MESSAGE("largest options on 6-D / 60-D sets: ", s, " s");
  CHECK(s < 30);
}

TEST_CASE("regression: zero dimensions and mismatched dimensions are rejected at the call") {
  const Zonotope z = spiky(3, 4, 1.0);
  const Box box(VectorXd::Zero(3), VectorXd::Ones(3));
  for (Index cols : {0, 2, 3, 4}) {
    const MatrixXd M = MatrixXd::Ones(0, cols);
    CHECK_THROWS_AS(linear_map(M, z), std::invalid_argument);
    CHECK_THROWS_AS(linear_map(M, box), std::invalid_argument);
    CHECK_THROWS_AS(affine_map(M, z, VectorXd(0)), std::invalid_argument);
  }
  CHECK_THROWS_AS(linear_map(MatrixXd::Ones(2, 2), z), std::invalid_argument);
  CHECK_THROWS_AS(affine_map(MatrixXd::Ones(2, 3), z, VectorXd::Zero(3)), std::invalid_argument);
  CHECK(linear_map(MatrixXd::Ones(1, 3), z).dim() == 1);
  CHECK_THROWS_AS(Zonotope(VectorXd(0)), std::invalid_argument);
  CHECK_THROWS_AS(Zonotope(VectorXd(0), MatrixXd(0, 3)), std::invalid_argument);
  CHECK_THROWS_AS(Zonotope(VectorXd::Zero(2), MatrixXd::Zero(3, 1)), std::invalid_argument);
  CHECK_THROWS_AS(Box(VectorXd(0), VectorXd(0)), std::invalid_argument);
  CHECK_THROWS_AS(Box::unbounded(0), std::invalid_argument);
  CHECK_THROWS_AS(Ball(VectorXd(0), 1.0), std::invalid_argument);
  CHECK_THROWS_AS(HPolytope(MatrixXd(2, 0), VectorXd::Zero(2)), std::invalid_argument);
  CHECK_THROWS_AS(ProductSet(0), std::invalid_argument);
  CHECK_THROWS_AS(project(z, {}), std::invalid_argument);
  CHECK_THROWS_AS(project(z, {3}), std::invalid_argument);
  CHECK_THROWS_AS(project(z, {-1}), std::invalid_argument);
  CHECK_THROWS_AS(minkowski_sum(z, spiky(2, 2, 1.0)), std::invalid_argument);
  CHECK_THROWS_AS(minkowski_sum(box, Box(VectorXd::Zero(2), VectorXd::Ones(2))), std::invalid_argument);
  CHECK_THROWS_AS(contains(box, spiky(2, 2, 1.0)), std::invalid_argument);
  CHECK_THROWS_AS(contains(z, spiky(2, 2, 1.0)), std::invalid_argument);
  CHECK_THROWS_AS(contains(Ball(VectorXd::Zero(2), 1.0), z), std::invalid_argument);
  CHECK_THROWS_AS(contains(box, VectorXd(VectorXd::Zero(2))), std::invalid_argument);
  CHECK_THROWS_AS(translate(z, VectorXd::Zero(2)), std::invalid_argument);
  CHECK_THROWS_AS(convex_hull_enclosure(z, spiky(2, 2, 1.0)), std::invalid_argument);
  CHECK_THROWS_AS(pontryagin_difference(box, spiky(2, 2, 1.0)), std::invalid_argument);
  MatrixXd out;
  const MatrixXd A = MatrixXd::Ones(2, 2);
  CHECK_THROWS_AS(small_product(A, MatrixXd::Ones(3, 2), out), std::invalid_argument);
  MatrixXd alias = MatrixXd::Ones(2, 2);
  CHECK_THROWS_AS(small_product(alias, A, alias), std::invalid_argument);
}

TEST_CASE("regression: NaN and infinite directions and points are rejected, overflow is not NaN") {
  const Zonotope z = spiky(3, 4, 1.0);
  const Box box(VectorXd::Zero(3), VectorXd::Ones(3));
  const Ball ball(VectorXd::Zero(3), 1.0);
  for (double bad : {kNaN, kInf, -kInf}) {
    for (Index at : {0, 2}) {
      VectorXd d = VectorXd::Ones(3);
      d(at) = bad;
      CHECK_THROWS_AS(support(z, d), std::invalid_argument);
      CHECK_THROWS_AS(support_upper(z, d), std::invalid_argument);
      CHECK_THROWS_AS(support_lower(z, d), std::invalid_argument);
      CHECK_THROWS_AS(support_point(z, d), std::invalid_argument);
      CHECK_THROWS_AS(support(box, d), std::invalid_argument);
      CHECK_THROWS_AS(support(ball, d), std::invalid_argument);
      CHECK_THROWS_AS(contains(z, d), std::invalid_argument);
      CHECK_THROWS_AS(contains(box, d), std::invalid_argument);
      CHECK_THROWS_AS(contains(ball, d), std::invalid_argument);
      CHECK_THROWS_AS(translate(z, d), std::invalid_argument);
      CHECK_THROWS_AS(translate(box, d), std::invalid_argument);
      CHECK_THROWS_AS(translate(ball, d), std::invalid_argument);
      VectorXd single = VectorXd::Zero(3);
      single(at) = bad;  // the one-entry fast path of support_upper
      CHECK_THROWS_AS(support_upper(z, single), std::invalid_argument);
      {
        RoundUpward up;
        CHECK_THROWS_AS(support_upper_unguarded(z, single), std::invalid_argument);
        CHECK_THROWS_AS(support_upper_unguarded(z, d), std::invalid_argument);
      }
    }
  }
  // Overflow: +inf and -inf terms would make NaN; documented as invalid_argument, the proven
  // bounds stay bounds (+inf upper, -inf lower).
  const Zonotope huge(VectorXd::Constant(2, -1e308), MatrixXd::Constant(2, 1, 1e308));
  const VectorXd d = VectorXd::Constant(2, 1e308);
  CHECK_THROWS_AS(support(huge, d), std::invalid_argument);
  CHECK(support_upper(huge, d) == kInf);
  CHECK(support_lower(huge, d) <= 0);
  const Ball hb(VectorXd::Constant(2, -1e308), 1e308);
  CHECK_THROWS_AS(support(hb, d), std::invalid_argument);
  // Pontryagin differences of huge sets: free coordinates stay free, no NaN, no wrong "empty".
  const Zonotope wide(VectorXd::Zero(2), MatrixXd::Constant(2, 3, 1e308));
  const auto pd = pontryagin_difference(Box::unbounded(2), wide);
  REQUIRE(pd.has_value());
  CHECK(pd->lower()(0) == -kInf);
  CHECK(pd->upper()(1) == kInf);
  const HPolytope half((MatrixXd(2, 2) << 1, 0, 0, 1).finished(), (VectorXd(2) << kInf, 1.0).finished());
  CHECK_THROWS_AS(pontryagin_difference(half, wide), std::invalid_argument);  // h overflows in row 1
  const HPolytope only_inf((MatrixXd(1, 2) << 1, 0).finished(), (VectorXd(1) << kInf).finished());
  CHECK(pontryagin_difference(only_inf, wide).b()(0) == kInf);
  // convex_hull_enclosure of far-apart huge sets: halves first, no spurious overflow.
  const Zonotope p1(VectorXd::Constant(2, 1e308)), p2(VectorXd::Constant(2, 1.5e308));
  CHECK(convex_hull_enclosure(p1, p2).center().allFinite());
}

TEST_CASE("regression: the LP and facet paths check their size before the work") {
  // Issue 17: two 6-D zonotopes with 5000 generators each ran 12 s to bad_alloc at 6 GB.
  for (Index n : {3, 6, 10}) {
    for (Index m : {1000, 5000}) {
      const Zonotope outer = spiky(n, m, 1.0, 11), inner = spiky(n, m, 0.01, 12);
      const auto t0 = std::chrono::steady_clock::now();
      CHECK_THROWS_AS(contains(outer, inner), SizeLimitError);
      ContainmentOptions lp;
      lp.max_facets = 0;
      CHECK_THROWS_AS(contains(outer, inner, lp), SizeLimitError);
      const Box b(VectorXd::Constant(n, -0.001), VectorXd::Constant(n, 0.001));
      ContainmentResult rb;
      // A box has n generators: within the LP limit for these sizes unless m n^2 is large.
      const double nnz = (2.0 * static_cast<double>(n) + 2) * static_cast<double>(m) * static_cast<double>(n + 1);
      if (nnz > limits::kMaxLpNonzeros)
        CHECK_THROWS_AS(contains(outer, b), SizeLimitError);
      ProductSet ps(n);
      std::vector<Index> all(static_cast<std::size_t>(n));
      for (Index i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = i;
      ps.add(all, outer);
      CHECK_THROWS_AS(contains(ps, inner), SizeLimitError);
      if (m == 5000) CHECK_THROWS_AS(contains(outer, VectorXd(VectorXd::Constant(n, 0.01))), SizeLimitError);
      CHECK(seconds_since(t0) < 2.0);
    }
  }
  // Facet enumeration with a huge dimension is skipped (work limit), not run for minutes.
  const Zonotope cube(VectorXd::Zero(120), MatrixXd::Identity(120, 121));
  CHECK_THROWS_AS(halfspaces(cube), SizeLimitError);
}
