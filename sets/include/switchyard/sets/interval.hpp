#pragma once
// Outward-rounded interval arithmetic (Boost.Interval) and the rounding-mode guard used by the
// last inequality of every containment test.
//
// Soundness needs -frounding-math on every translation unit that includes this header (set
// PUBLIC on switchyard::sets), so that the compiler neither folds nor reorders floating-point
// operations across a change of the rounding mode.

#include <boost/numeric/interval.hpp>

#include <Eigen/Core>

#include <cfenv>
#include <cmath>

namespace switchyard {

/// Hides a value from the optimizer: the compiler must assume `v` changed here and that this
/// point is ordered with every call and memory access. GCC's -frounding-math does not stop it
/// from merging x + y computed under two rounding modes (GCC PR 34678), nor from moving
/// arithmetic across fesetround; these barriers do.
inline void opaque(double& v) noexcept { __asm__ __volatile__("" : "+x"(v) : : "memory"); }
/// Orders all memory accesses before and after this point.
inline void memory_barrier() noexcept { __asm__ __volatile__("" : : : "memory"); }

namespace interval_policies {
namespace bi = boost::numeric::interval_lib;

/// Boost's rounded_arith_std (switch the mode, then compute), with the operands and the result
/// of every operation passed through opaque() so that the down- and up-rounded versions of the
/// same expression are never merged and never leave the span of their rounding mode.
struct BarrierArith : bi::rounding_control<double> {
  using T = double;
  void init() {}
  static T dn(T (*f)(T, T), T x, T y) {
    bi::rounding_control<double>::downward();
    return apply(f, x, y);
  }
  static T up(T (*f)(T, T), T x, T y) {
    bi::rounding_control<double>::upward();
    return apply(f, x, y);
  }
  static T apply(T (*f)(T, T), T x, T y) {
    opaque(x);
    opaque(y);
    T r = f(x, y);
    opaque(r);
    return r;
  }
  static T add(T x, T y) { return x + y; }
  static T sub(T x, T y) { return x - y; }
  static T mul(T x, T y) { return x * y; }
  static T div(T x, T y) { return x / y; }
  static T sqr(T x, T) { return std::sqrt(x); }
  template <class U> T conv_down(const U& v) { return static_cast<T>(v); }  // exact for double
  template <class U> T conv_up(const U& v) { return static_cast<T>(v); }
  T add_down(const T& x, const T& y) { return dn(add, x, y); }
  T sub_down(const T& x, const T& y) { return dn(sub, x, y); }
  T mul_down(const T& x, const T& y) { return dn(mul, x, y); }
  T div_down(const T& x, const T& y) { return dn(div, x, y); }
  T add_up(const T& x, const T& y) { return up(add, x, y); }
  T sub_up(const T& x, const T& y) { return up(sub, x, y); }
  T mul_up(const T& x, const T& y) { return up(mul, x, y); }
  T div_up(const T& x, const T& y) { return up(div, x, y); }
  T median(const T& x, const T& y) {
    bi::rounding_control<double>::to_nearest();
    return apply([](T a, T b) { return (a + b) / 2; }, x, y);
  }
  T sqrt_down(const T& x) { return dn(sqr, x, 0.0); }
  T sqrt_up(const T& x) { return up(sqr, x, 0.0); }
  T int_down(const T& x) {
    bi::rounding_control<double>::downward();
    return bi::rounding_control<double>::to_int(x);
  }
  T int_up(const T& x) {
    bi::rounding_control<double>::upward();
    return bi::rounding_control<double>::to_int(x);
  }
};

// save_state: every operation saves the caller's rounding mode, rounds outward, restores it.
// checking_base: NaN bounds are reported by Boost's checking; empty intervals are not used.
// Transcendental functions (exp, log, ...) call the C library in the directed mode; glibc
// honours it for exp/log in practice but does not promise correctly rounded results.
using Policies = bi::policies<bi::save_state<bi::rounded_transc_std<double, BarrierArith>>, bi::checking_base<double>>;
}  // namespace interval_policies

/// A closed interval [lo, hi] of reals with outward-rounded arithmetic: the exact result of every
/// operation on members of the operands is a member of the result. Equivalent to
/// boost::numeric::interval<double, policies<save_state<rounded_transc_std<double>>,
/// checking_base<double>>> with optimization barriers (see BarrierArith).
using Interval = boost::numeric::interval<double, interval_policies::Policies>;

/// Smallest interval containing both.
inline Interval hull(const Interval& a, const Interval& b) { return boost::numeric::hull(a, b); }
inline double width(const Interval& a) { return boost::numeric::width(a); }
inline double mid(const Interval& a) { return boost::numeric::median(a); }

/// Sets the rounding mode to `Mode` (FE_UPWARD, FE_DOWNWARD) for the lifetime of the guard and
/// restores the caller's mode afterwards. Inside RoundUpward, a + b, a * b, a / b and sqrt(a)
/// computed in double are upper bounds of the exact results, and -((-a) - b) is a lower bound
/// of a + b. Hot containment kernels use it so that a whole test costs two mode switches
/// instead of two per operation.
///
/// On x86-64 the guard writes the SSE control register (MXCSR) directly, which costs a few
/// cycles instead of glibc's fesetround (which also rewrites the x87 control word): code inside
/// a guard must therefore do its double arithmetic in SSE/AVX (the x86-64 default), not in
/// long double.
template <int Mode>
class ScopedRounding {
 public:
#if defined(__x86_64__) && defined(__SSE2__)
  ScopedRounding() noexcept {
    unsigned csr;
    __asm__ __volatile__("stmxcsr %0" : "=m"(csr) : : "memory");
    saved_ = csr;
    csr = (csr & ~0x6000U) | (Mode == FE_UPWARD ? 0x4000U : Mode == FE_DOWNWARD ? 0x2000U : Mode == FE_TOWARDZERO ? 0x6000U : 0U);
    __asm__ __volatile__("ldmxcsr %0" : : "m"(csr) : "memory");
  }
  ~ScopedRounding() { __asm__ __volatile__("ldmxcsr %0" : : "m"(saved_) : "memory"); }
#else
  ScopedRounding() noexcept : saved_(static_cast<unsigned>(std::fegetround())) {
    std::fesetround(Mode);
    memory_barrier();  // loads below happen after the switch
  }
  ~ScopedRounding() {
    memory_barrier();  // stores above happen before the switch back
    std::fesetround(static_cast<int>(saved_));
  }
#endif
  ScopedRounding(const ScopedRounding&) = delete;
  ScopedRounding& operator=(const ScopedRounding&) = delete;

 private:
  unsigned saved_;
};
using RoundUpward = ScopedRounding<FE_UPWARD>;
using RoundDownward = ScopedRounding<FE_DOWNWARD>;

}  // namespace switchyard

// Eigen needs NumTraits to store Interval in a matrix. Only storage and the basic arithmetic
// (+, -, *) are meant to be used; comparisons of intervals throw when undecided.
namespace Eigen {
template <>
struct NumTraits<switchyard::Interval> : GenericNumTraits<switchyard::Interval> {
  using Real = switchyard::Interval;
  using NonInteger = switchyard::Interval;
  using Nested = switchyard::Interval;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 2,
    AddCost = 8,
    MulCost = 16
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline int digits10() { return std::numeric_limits<double>::digits10; }
};
}  // namespace Eigen

namespace switchyard {
using IntervalVector = Eigen::Matrix<Interval, Eigen::Dynamic, 1>;
using IntervalMatrix = Eigen::Matrix<Interval, Eigen::Dynamic, Eigen::Dynamic>;

/// Interval arithmetic that assumes the rounding mode is already upward and never changes it
/// (Boost's "opposite" trick: a lower bound of a + b is -((-a) - b), a different expression
/// from a + b, so the optimizer cannot merge the two). Only valid inside a RoundUpward guard,
/// on operands loaded after it; about ten times cheaper than Interval in inner loops.
using UpwardInterval = boost::numeric::interval<
    double, boost::numeric::interval_lib::policies<
                boost::numeric::interval_lib::save_state_nothing<
                    boost::numeric::interval_lib::rounded_transc_opp<double>>,
                boost::numeric::interval_lib::checking_base<double>>>;
}  // namespace switchyard
