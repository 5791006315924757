// Randomized property tests of the containment verdicts against the independent oracles of
// oracle.hpp. Over >= 10^4 random instances of each kind: no wrong Contained, no wrong
// NotContained; every Contained verdict is checked on the inner set's vertices and 10^4 random
// points; every NotContained witness must lie outside the outer set. The Unknown rate is
// printed. The default suite runs a few hundred instances of each; TEST_SUITE("long") 10^4.

#include "oracle.hpp"

#include <switchyard/sets.hpp>

#include <doctest/doctest.h>

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>

using namespace switchyard;
using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using oracle::Truth;

namespace {

constexpr long double kTol = 1e-9L;

// Largest margin over the columns of P (points), for the outer set of the current instance.
using BatchMargin = std::function<double(const MatrixXd&)>;

struct Tally {
  std::string name;
  BatchMargin batch;  // set per instance by the runner, when available
  long instances = 0, contained = 0, not_contained = 0, unknown = 0, ties = 0;
  long wrong_contained = 0, wrong_not = 0, bad_witness = 0, bad_points = 0;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  void print() const {
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("[sets properties] %-34s n=%6ld  Contained %6ld  NotContained %6ld  Unknown %5ld (%.2f%%)  ties %ld  wrong C %ld  wrong NC %ld  bad witness %ld  bad points %ld  (%.1f s)\n",
                name.c_str(), instances, contained, not_contained, unknown, 100.0 * static_cast<double>(unknown) / static_cast<double>(std::max(1L, instances)),
                ties, wrong_contained, wrong_not, bad_witness, bad_points, seconds);
    std::fflush(stdout);
  }
  void check() const {
    CHECK(wrong_contained == 0);
    CHECK(wrong_not == 0);
    CHECK(bad_witness == 0);
    CHECK(bad_points == 0);
    CHECK(contained > 0);
    CHECK(not_contained > 0);
  }
};

// max over the columns x of P of max_k (A x - b)_k, in blocks of points so that A P stays in
// cache (A may have hundreds of rows: the facets of a 6-D zonotope).
BatchMargin halfspace_margin(MatrixXd A, VectorXd b) {
  return [A = std::move(A), b = std::move(b)](const MatrixXd& P) {
    constexpr Index kBlock = 256;
    double worst = -std::numeric_limits<double>::infinity();
    MatrixXd M(A.rows(), kBlock);
    for (Index c0 = 0; c0 < P.cols(); c0 += kBlock) {
      const Index w = std::min(kBlock, P.cols() - c0);
      M.leftCols(w).noalias() = A * P.middleCols(c0, w);
      worst = std::max(worst, (M.leftCols(w).colwise() - b).maxCoeff());
    }
    return worst;
  };
}

// Outer set as an oracle: margin(x) <= 0 inside (tolerance applied by the caller).
using Margin = std::function<long double(const VectorXd&)>;

// Common bookkeeping for one instance.
void record(Tally& t, const ContainmentResult& r, Truth truth, const Zonotope& inner, const Margin& outer_margin,
            const Margin& inner_margin, std::mt19937_64& rng, long double scale, int points) {
  ++t.instances;
  if (truth == Truth::Tie) ++t.ties;
  switch (r.verdict) {
    case Verdict::Contained: {
      ++t.contained;
      if (truth == Truth::Out) ++t.wrong_contained;
      if (inner.num_generators() <= 12)
        for (const auto& v : oracle::vertices(inner))
          if (outer_margin(v) > kTol * scale) {
            ++t.bad_points;
            break;
          }
      if (points > 0) {
        // All random points at once: P = c 1^T + G Xi with Xi uniform in [-1, 1]^(m x points).
        std::uniform_real_distribution<double> u(-1, 1);
        MatrixXd Xi(inner.num_generators(), points);
        for (Index i = 0; i < Xi.size(); ++i) Xi.data()[i] = u(rng);
        MatrixXd P = inner.generators() * Xi;
        P.colwise() += inner.center();
        if (t.batch && t.batch(P) > kTol * scale) ++t.bad_points;
        if (!t.batch)
          for (Index k = 0; k < points; ++k)
            if (outer_margin(P.col(k)) > kTol * scale) {
              ++t.bad_points;
              break;
            }
      }
      break;
    }
    case Verdict::NotContained:
      ++t.not_contained;
      if (truth == Truth::In) ++t.wrong_not;
      if (!r.witness || outer_margin(*r.witness) < -kTol * scale || inner_margin(*r.witness) > kTol * scale) ++t.bad_witness;
      break;
    case Verdict::Unknown:
      ++t.unknown;
      break;
  }
}

Zonotope random_zonotope(std::mt19937_64& rng, Index n, Index m, double scale = 1.0) {
  return Zonotope(oracle::random_matrix(rng, n, 1) * 0.2, scale * oracle::random_matrix(rng, n, m));
}

long double scale_of(const Zonotope& z) {
  return 1 + z.center().cwiseAbs().maxCoeff() + (z.num_generators() ? z.generators().cwiseAbs().rowwise().sum().maxCoeff() : 0.0);
}

// Margin of x in a zonotope through the oracle's facets (full-dimensional) or, for a single
// point/segment, nothing better than the distance test is needed here.
Margin zonotope_margin(const Zonotope& z) {
  auto h = std::make_shared<oracle::HRep>(z);
  return [h](const VectorXd& x) { return h->margin(x); };
}

void run_zonotope_in_box(long count, int points) {
  Tally t{"Zonotope in Box", {}};
  std::mt19937_64 rng(101);
  std::uniform_real_distribution<double> g(0.97, 1.03), jitter(0.995, 1.005), shift(-0.05, 0.05);
  std::uniform_int_distribution<int> gens(0, 6), open(0, 1);
  for (long k = 0; k < count; ++k) {
    const Index n = 3;
    const Zonotope z = random_zonotope(rng, n, gens(rng));
    // Oracle hull from the vertices in long double.
    VectorXd lo(n), hi(n), l(n), u(n);
    const double f0 = g(rng);
    auto f = [&](std::mt19937_64& e) { return f0 * jitter(e); };
    for (Index i = 0; i < n; ++i) {
      long double s = 0;
      for (Index j = 0; j < z.num_generators(); ++j) s += std::fabs(static_cast<long double>(z.generators()(i, j)));
      const double c = z.center()(i);
      l(i) = c - static_cast<double>(s) * f(rng) + shift(rng) * 0.01;
      u(i) = c + static_cast<double>(s) * f(rng) + shift(rng) * 0.01;
      if (l(i) > u(i)) std::swap(l(i), u(i));
      lo(i) = l(i), hi(i) = u(i);
    }
    const Box box(l, u, open(rng) ? Boundary::Open : Boundary::Closed);
    auto margin = [&](const VectorXd& x) {
      long double w = -1e300L;
      for (Index i = 0; i < n; ++i) w = std::max({w, static_cast<long double>(x(i)) - u(i), static_cast<long double>(l(i)) - x(i)});
      return w;
    };
    long double worst = -1e300L;
    for (const auto& v : oracle::vertices(z)) worst = std::max(worst, margin(v));
    const long double sc = scale_of(z);
    const Truth truth = worst > kTol * sc ? Truth::Out : (worst < -kTol * sc ? Truth::In : Truth::Tie);
    t.batch = [&](const MatrixXd& P) { return std::max((P.colwise() - u).maxCoeff(), (-(P.colwise() - l)).maxCoeff()); };
    const auto r = contains(box, z);
    record(t, r, truth, z, margin, [](const VectorXd&) { return -1.0L; }, rng, sc, points);
  }
  t.print();
  t.check();
}

void run_zonotope_in_hpolytope(long count, int points) {
  Tally t{"Zonotope in HPolytope", {}};
  std::mt19937_64 rng(202);
  std::uniform_real_distribution<double> g(-0.03, 0.03), jitter(-0.003, 0.003);
  std::uniform_int_distribution<int> gens(1, 6);
  for (long k = 0; k < count; ++k) {
    const Index n = 3, rows = 6;
    const Zonotope z = random_zonotope(rng, n, gens(rng));
    const MatrixXd A = oracle::random_matrix(rng, rows, n);
    VectorXd b(rows);
    const double g0 = g(rng);
    for (Index r = 0; r < rows; ++r)
      b(r) = static_cast<double>(oracle::support(z, A.row(r).transpose().cast<long double>())) + g0 + jitter(rng);
    const HPolytope h(A, b);
    auto margin = [&](const VectorXd& x) {
      long double w = -1e300L;
      for (Index r = 0; r < rows; ++r) {
        long double s = -static_cast<long double>(b(r));
        for (Index i = 0; i < n; ++i) s += static_cast<long double>(A(r, i)) * x(i);
        w = std::max(w, s);
      }
      return w;
    };
    long double worst = -1e300L;
    for (const auto& v : oracle::vertices(z)) worst = std::max(worst, margin(v));
    const long double sc = scale_of(z) * 3;
    t.batch = halfspace_margin(A, b);
    const Truth truth = worst > kTol * sc ? Truth::Out : (worst < -kTol * sc ? Truth::In : Truth::Tie);
    record(t, contains(h, z), truth, z, margin, zonotope_margin(z), rng, sc, points);
  }
  t.print();
  t.check();
}

void run_zonotope_in_ball(long count, int points, Index n, int max_gens, const char* name) {
  Tally t{name, {}};
  std::mt19937_64 rng(303 + static_cast<unsigned>(n) * 7 + static_cast<unsigned>(max_gens));
  std::uniform_real_distribution<double> f(0.95, 1.05);
  std::uniform_int_distribution<int> gens(static_cast<int>(n), max_gens), open(0, 1);
  for (long k = 0; k < count; ++k) {
    const Zonotope z = random_zonotope(rng, n, gens(rng));
    const VectorXd p = oracle::random_matrix(rng, n, 1) * 0.1;
    long double far = 0;
    for (const auto& v : oracle::vertices(z)) far = std::max(far, (v - p).cast<long double>().norm());
    const double r = static_cast<double>(far) * f(rng);
    const Ball ball(p, r, open(rng) ? Boundary::Open : Boundary::Closed);
    auto margin = [&](const VectorXd& x) { return (x - p).cast<long double>().norm() - r; };
    const long double sc = scale_of(z);
    const long double worst = far - r;
    t.batch = [&](const MatrixXd& P) { return (P.colwise() - p).colwise().norm().maxCoeff() - r; };
    const Truth truth = worst > kTol * sc ? Truth::Out : (worst < -kTol * sc ? Truth::In : Truth::Tie);
    record(t, contains(ball, z), truth, z, margin, n <= 4 ? zonotope_margin(z) : Margin([](const VectorXd&) { return -1.0L; }), rng, sc, points);
  }
  t.print();
  t.check();
}

void run_zonotope_in_zonotope(long count, int points, Index n, const ContainmentOptions& opt, const char* name) {
  Tally t{name, {}};
  std::mt19937_64 rng(404 + static_cast<unsigned>(n) + static_cast<unsigned>(opt.max_facets));
  std::uniform_real_distribution<double> sc_in(0.1, 0.7), off(-0.4, 0.4);
  std::uniform_int_distribution<int> gout(static_cast<int>(n), static_cast<int>(n) + 4), gin(0, 4);
  for (long k = 0; k < count; ++k) {
    const Zonotope outer = random_zonotope(rng, n, gout(rng));
    Zonotope inner = random_zonotope(rng, n, gin(rng), sc_in(rng));
    inner = translate(inner, outer.center() - inner.center() + off(rng) * oracle::random_matrix(rng, n, 1));
    const oracle::HRep h(outer);
    if (h.a.empty()) continue;
    const long double sc = scale_of(outer) + scale_of(inner);
    const Truth truth = h.contains(inner, kTol);
    auto margin = [&](const VectorXd& x) { return h.margin(x); };
    const auto [HA, Hb] = h.as_double();
    t.batch = halfspace_margin(HA, Hb);
    const Margin inner_margin = inner.num_generators() >= n ? zonotope_margin(inner) : Margin([](const VectorXd&) { return -1.0L; });
    record(t, contains(outer, inner, opt), truth, inner, margin, inner_margin, rng, sc, points);
  }
  t.print();
  t.check();
}

void run_box_in_zonotope(long count, int points) {
  Tally t{"Box in Zonotope (3-D)", {}};
  std::mt19937_64 rng(505);
  std::uniform_real_distribution<double> w(0.05, 0.6), off(-0.5, 0.5);
  std::uniform_int_distribution<int> gout(3, 7);
  for (long k = 0; k < count; ++k) {
    const Zonotope outer = random_zonotope(rng, 3, gout(rng));
    VectorXd l(3), u(3);
    for (Index i = 0; i < 3; ++i) {
      const double c = outer.center()(i) + off(rng), r = w(rng);
      l(i) = c - r, u(i) = c + r;
    }
    const Box box(l, u);
    const oracle::HRep h(outer);
    const Zonotope bz = to_zonotope(box);
    const long double sc = scale_of(outer) + scale_of(bz);
    const auto [HA, Hb] = h.as_double();
    t.batch = halfspace_margin(HA, Hb);
    auto margin = [&](const VectorXd& x) { return h.margin(x); };
    auto in_box = [&](const VectorXd& x) {
      long double m = -1e300L;
      for (Index i = 0; i < 3; ++i) m = std::max({m, static_cast<long double>(x(i)) - u(i), static_cast<long double>(l(i)) - x(i)});
      return m;
    };
    record(t, contains(outer, box), h.contains(bz, kTol), bz, margin, in_box, rng, sc, points);
  }
  t.print();
  t.check();
}

void run_point_in_zonotope(long count, Index n, const ContainmentOptions& opt, const char* name) {
  Tally t{name, {}};
  std::mt19937_64 rng(606 + static_cast<unsigned>(n) + static_cast<unsigned>(opt.max_facets));
  std::uniform_int_distribution<int> gout(static_cast<int>(n), static_cast<int>(n) + 5);
  for (long k = 0; k < count; ++k) {
    const Zonotope outer = random_zonotope(rng, n, gout(rng));
    const VectorXd x = outer.center() + 1.5 * oracle::random_matrix(rng, n, 1);
    const oracle::HRep h(outer);
    const long double sc = scale_of(outer);
    auto margin = [&](const VectorXd& y) { return h.margin(y); };
    const Zonotope pz(x);
    record(t, contains(outer, x, opt), h.contains(pz, kTol), pz, margin, [&](const VectorXd& y) { return static_cast<long double>((y - x).norm()); }, rng, sc, 1);
  }
  t.print();
  t.check();
}

void run_all(long count, int points) {
  run_zonotope_in_box(count, points);
  run_zonotope_in_hpolytope(count, points);
  run_zonotope_in_ball(count, points, 2, 8, "Zonotope in Ball (2-D, exact)");
  run_zonotope_in_ball(count, points, 3, 6, "Zonotope in Ball (3-D, vertices)");
  run_zonotope_in_ball(count, points / 10, 3, 14, "Zonotope in Ball (3-D, sufficient)");
  const ContainmentOptions facets{};
  ContainmentOptions lp;
  lp.max_facets = 0;
  run_zonotope_in_zonotope(count, points, 2, facets, "Zonotope in Zonotope (2-D, facets)");
  run_zonotope_in_zonotope(count, points, 3, facets, "Zonotope in Zonotope (3-D, facets)");
  run_zonotope_in_zonotope(count, points, 4, facets, "Zonotope in Zonotope (4-D, facets)");
  run_zonotope_in_zonotope(count, points, 2, lp, "Zonotope in Zonotope (2-D, LP)");
  run_zonotope_in_zonotope(count, points, 3, lp, "Zonotope in Zonotope (3-D, LP)");
  run_zonotope_in_zonotope(count, points, 6, lp, "Zonotope in Zonotope (6-D, LP)");
  run_box_in_zonotope(count, points);
  run_point_in_zonotope(count, 3, facets, "point in Zonotope (3-D, facets)");
  run_point_in_zonotope(count, 4, lp, "point in Zonotope (4-D, LP)");
}

}  // namespace

TEST_CASE("containment verdicts agree with the oracles (a few hundred instances each)") { run_all(300, 200); }

TEST_SUITE("long") {
  TEST_CASE("containment verdicts agree with the oracles (10^4 instances each)") { run_all(10000, 10000); }
}
