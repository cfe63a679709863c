// The firmware's elementary functions (firmware/math/elementary.hpp) against a high-precision
// reference, per function and domain, and their edges (NaN, +-0, +-inf, subnormals, large
// arguments).
//
// Reference: x86-64's long double functions of glibc (64-bit significand, 11 bits more than
// double, accurate to about one long double ulp = 2^-11 double ulp), so an error is measured to
// within about 0.001 ulp of double; for the float versions 40 bits more than float. The test
// prints the table of docs/floating-point.md ("Accuracy").
#include "firmware/math/elementary.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace m = windhover::math;

namespace {

static_assert(LDBL_MANT_DIG >= 64, "the reference needs x86's 80-bit long double");

/// |y - ref| in units of the last place of T at ref (the subnormal spacing below the normals).
template <class T>
double ulp_error(T y, long double ref) {
  constexpr double kInfinite = std::numeric_limits<double>::infinity();
  if (std::isnan(ref)) return std::isnan(y) ? 0.0 : kInfinite;
  if (std::isinf(ref)) return (static_cast<long double>(y) == ref) ? 0.0 : kInfinite;
  const long double a = std::fabs(ref);
  int e = 0;
  std::frexp(a, &e);  // a in [2^(e-1), 2^e)
  const int digits = std::numeric_limits<T>::digits;
  const int min_exp = std::numeric_limits<T>::min_exponent;  // -1021 / -125
  const int ue = (e < min_exp ? min_exp : e) - digits;
  // The largest finite T: a result that rounds past it is judged in its binade.
  return static_cast<double>(std::fabs(static_cast<long double>(y) - ref) / std::ldexp(1.0L, ue));
}

struct Domain {
  const char* name;
  double lo;
  double hi;
  bool log_uniform;  ///< magnitudes log-uniform in [lo, hi], both signs
};

template <class T>
std::vector<T> sample(const Domain& d, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<T> xs;
  xs.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    double x;
    if (d.log_uniform) {
      std::uniform_real_distribution<double> u(std::log(d.lo), std::log(d.hi));
      x = std::exp(u(rng)) * ((rng() & 1U) != 0 ? -1.0 : 1.0);
    } else {
      std::uniform_real_distribution<double> u(d.lo, d.hi);
      x = u(rng);
    }
    xs.push_back(static_cast<T>(x));
  }
  return xs;
}

template <class T>
double max_error(const std::function<T(T)>& f, const std::function<long double(long double)>& ref,
                 const std::vector<T>& xs, T* worst_x) {
  double worst = 0.0;
  for (T x : xs) {
    const double e = ulp_error<T>(f(x), ref(static_cast<long double>(x)));
    if (e > worst || std::isnan(e)) {
      worst = e;
      *worst_x = x;
    }
  }
  return worst;
}

struct Case {
  const char* function;
  std::function<double(double)> f;
  std::function<float(float)> ff;
  std::function<long double(long double)> ref;
  std::vector<Domain> domains;
  double bound_ulp;  ///< double version
};

std::vector<Case> cases() {
  return {
      {"exp", [](double x) { return m::exp(x); }, [](float x) { return m::exp(x); },
       [](long double x) { return expl(x); },
       {{"[-1, 1]", -1, 1, false}, {"[-745, 709.7]", -745, 709.7, false}, {"|x| in [1e-300, 1]", 1e-300, 1, true}},
       1.0},
      {"expm1", [](double x) { return m::expm1(x); }, [](float x) { return m::expm1(x); },
       [](long double x) { return expm1l(x); },
       {{"[-1, 1]", -1, 1, false}, {"[-40, 700]", -40, 700, false}, {"|x| in [1e-300, 1]", 1e-300, 1, true}},
       1.0},
      {"tanh", [](double x) { return m::tanh(x); }, [](float x) { return m::tanh(x); },
       [](long double x) { return tanhl(x); },
       {{"[-1, 1]", -1, 1, false}, {"[-8, 8]", -8, 8, false}, {"[-30, 30]", -30, 30, false},
        {"|x| in [1e-300, 1]", 1e-300, 1, true}},
       2.1},  // fdlibm's tanh: -t / (t + 2) or 1 - 2 / (t + 2) on t = expm1(+-2x), three roundings
      {"sin", [](double x) { return m::sin(x); }, [](float x) { return m::sin(x); },
       [](long double x) { return sinl(x); },
       {{"[-pi/4, pi/4]", -0.785, 0.785, false}, {"[-8, 8]", -8, 8, false}, {"[-1e3, 1e3]", -1e3, 1e3, false},
        {"[-1.6e6, 1.6e6]", -1.6e6, 1.6e6, false}, {"|x| in [1e-300, 1]", 1e-300, 1, true}},
       1.0},
      {"cos", [](double x) { return m::cos(x); }, [](float x) { return m::cos(x); },
       [](long double x) { return cosl(x); },
       {{"[-pi/4, pi/4]", -0.785, 0.785, false}, {"[-8, 8]", -8, 8, false}, {"[-1e3, 1e3]", -1e3, 1e3, false},
        {"[-1.6e6, 1.6e6]", -1.6e6, 1.6e6, false}, {"|x| in [1e-300, 1]", 1e-300, 1, true}},
       1.0},
      {"asin", [](double x) { return m::asin(x); }, [](float x) { return m::asin(x); },
       [](long double x) { return asinl(x); },
       {{"[-0.5, 0.5]", -0.5, 0.5, false}, {"[-1, 1]", -1, 1, false}, {"[0.97, 1]", 0.97, 1, false},
        {"|x| in [1e-300, 1]", 1e-300, 1, true}},
       1.0},
      {"acos", [](double x) { return m::acos(x); }, [](float x) { return m::acos(x); },
       [](long double x) { return acosl(x); },
       {{"[-0.5, 0.5]", -0.5, 0.5, false}, {"[-1, 1]", -1, 1, false}, {"[0.97, 1]", 0.97, 1, false},
        {"[-1, -0.97]", -1, -0.97, false}},
       1.0},
  };
}

constexpr std::size_t kSamples = 200'000;

TEST(Elementary, DoubleWithinItsBoundOverEveryDomain) {
  std::printf("| function | domain | arguments | max error [ulp] | at x | bound |\n|---|---|---:|---:|---|---:|\n");
  std::uint64_t seed = 1;
  for (const Case& c : cases()) {
    for (const Domain& d : c.domains) {
      const std::vector<double> xs = sample<double>(d, kSamples, seed++);
      double at = 0.0;
      const double e = max_error<double>(c.f, c.ref, xs, &at);
      std::printf("| %s | %s | %zu | %.3f | %.17g | %.1f |\n", c.function, d.name, xs.size(), e, at, c.bound_ulp);
      EXPECT_LE(e, c.bound_ulp) << c.function << " on " << d.name << " at x = " << at;
    }
  }
}

TEST(Elementary, FloatWithinOneUlpOverEveryDomain) {
  std::printf("| function (float) | domain | arguments | max error [ulp of float] | at x |\n|---|---|---:|---:|---|\n");
  std::uint64_t seed = 1001;
  for (const Case& c : cases()) {
    for (const Domain& d : c.domains) {
      if (d.lo < -1e5 || d.hi > 88 || (d.log_uniform && d.lo < 1e-40)) continue;  // float's range
      const std::vector<float> xs = sample<float>(d, kSamples, seed++);
      float at = 0.0F;
      const double e = max_error<float>(c.ff, c.ref, xs, &at);
      std::printf("| %s | %s | %zu | %.3f | %.9g |\n", c.function, d.name, xs.size(), e, static_cast<double>(at));
      EXPECT_LE(e, 1.0) << c.function << " (float) on " << d.name << " at x = " << at;
      EXPECT_LE(e, 0.501) << "the float versions round the double result once";
    }
  }
}

TEST(Elementary, RootOfTheNetworksScale) {
  // Nguyen-Widrow's Hidden^(1/In) for the networks' sizes, and a spread of others.
  double worst = 0.0;
  for (int n = 1; n <= 8; ++n) {
    for (double x : {2.0, 3.0, 10.0, 20.0, 32.0, 0.1, 1e-300, 1e300, 5e-324, 1.0}) {
      const long double ref = powl(static_cast<long double>(x), 1.0L / n);
      worst = std::max(worst, ulp_error<double>(m::root(x, n), ref));
    }
  }
  EXPECT_LE(worst, 1.0);
  EXPECT_EQ(m::root(16.0, 4), 2.0);
  EXPECT_EQ(m::root(27.0, 3), 3.0);
  EXPECT_EQ(m::root(0.0, 3), 0.0);
  EXPECT_TRUE(std::isnan(m::root(-1.0, 3)));
  EXPECT_TRUE(std::isnan(m::root(2.0, 0)));
}

template <class T>
bool same_bits(T a, T b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(Elementary, EdgesNanZeroInfinity) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double inf = std::numeric_limits<double>::infinity();
  constexpr double sub = std::numeric_limits<double>::denorm_min();
  for (double (*f)(double) : {+[](double x) { return m::exp(x); }, +[](double x) { return m::expm1(x); },
                              +[](double x) { return m::tanh(x); }, +[](double x) { return m::sin(x); },
                              +[](double x) { return m::cos(x); }, +[](double x) { return m::asin(x); },
                              +[](double x) { return m::acos(x); }}) {
    EXPECT_TRUE(std::isnan(f(nan)));
  }
  // Odd functions keep the sign of zero and are the identity on subnormals.
  for (double (*f)(double) : {+[](double x) { return m::expm1(x); }, +[](double x) { return m::tanh(x); },
                              +[](double x) { return m::sin(x); }, +[](double x) { return m::asin(x); }}) {
    EXPECT_TRUE(same_bits(f(0.0), 0.0));
    EXPECT_TRUE(same_bits(f(-0.0), -0.0));
    EXPECT_EQ(f(sub), sub);
    EXPECT_EQ(f(-sub), -sub);
    EXPECT_EQ(f(0x1p-1000), 0x1p-1000);
  }
  EXPECT_EQ(m::exp(0.0), 1.0);
  EXPECT_EQ(m::exp(-0.0), 1.0);
  EXPECT_EQ(m::exp(sub), 1.0);
  EXPECT_EQ(m::exp(inf), inf);
  EXPECT_EQ(m::exp(-inf), 0.0);
  EXPECT_EQ(m::exp(710.0), inf);
  EXPECT_EQ(m::exp(-746.0), 0.0);
  EXPECT_EQ(m::exp(-745.1), sub);  // the last step above 0
  EXPECT_GT(m::exp(-740.0), 0.0);
  EXPECT_LT(m::exp(-740.0), std::numeric_limits<double>::min());  // subnormal
  EXPECT_LE(ulp_error<double>(m::exp(-740.0), expl(-740.0L)), 1.0);
  EXPECT_LE(ulp_error<double>(m::exp(709.78), expl(static_cast<long double>(709.78))), 1.0);
  EXPECT_EQ(m::expm1(inf), inf);
  EXPECT_EQ(m::expm1(-inf), -1.0);
  EXPECT_EQ(m::expm1(-50.0), -1.0);
  EXPECT_EQ(m::tanh(inf), 1.0);
  EXPECT_EQ(m::tanh(-inf), -1.0);
  EXPECT_EQ(m::tanh(25.0), 1.0);
  EXPECT_EQ(m::tanh(-1e300), -1.0);
  EXPECT_EQ(m::cos(0.0), 1.0);
  EXPECT_EQ(m::cos(-0.0), 1.0);
  EXPECT_EQ(m::cos(sub), 1.0);
  for (double x : {inf, -inf}) {
    EXPECT_TRUE(std::isnan(m::sin(x)));
    EXPECT_TRUE(std::isnan(m::cos(x)));
  }
  EXPECT_TRUE(std::isnan(m::sin(0x1p52)));  // beyond the reduction: NaN by policy
  EXPECT_TRUE(std::isnan(m::cos(-1e300)));
  // Near multiples of pi/2 the reduction must keep its bits (cancellation).
  for (double x : {3.141592653589793, 1.5707963267948966, 6.283185307179586, 4.71238898038469,
                   355.0, 103993.0, 1.6e6}) {
    EXPECT_LE(ulp_error<double>(m::sin(x), sinl(x)), 1.0) << x;
    EXPECT_LE(ulp_error<double>(m::cos(x), cosl(x)), 1.0) << x;
  }
  EXPECT_EQ(m::asin(1.0), 1.5707963267948966);
  EXPECT_EQ(m::asin(-1.0), -1.5707963267948966);
  EXPECT_TRUE(std::isnan(m::asin(1.0000000000000002)));
  EXPECT_TRUE(std::isnan(m::asin(-2.0)));
  EXPECT_TRUE(same_bits(m::acos(1.0), 0.0));
  EXPECT_EQ(m::acos(-1.0), 3.141592653589793);
  EXPECT_EQ(m::acos(0.0), 1.5707963267948966);
  EXPECT_TRUE(std::isnan(m::acos(inf)));
  // Float: the same policies.
  constexpr float fnan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(std::isnan(m::tanh(fnan)));
  EXPECT_TRUE(same_bits(m::tanh(-0.0F), -0.0F));
  EXPECT_EQ(m::tanh(std::numeric_limits<float>::denorm_min()), std::numeric_limits<float>::denorm_min());
  EXPECT_EQ(m::exp(89.0F), std::numeric_limits<float>::infinity());
  EXPECT_EQ(m::exp(-110.0F), 0.0F);
  EXPECT_EQ(m::sin(-0.0F), -0.0F);
  EXPECT_TRUE(std::isnan(m::asin(1.5F)));
}

}  // namespace
