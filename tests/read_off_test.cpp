// Read-off rules (Niu et al. 2013, Table 1; IEEE 952 Annex C) on exact Allan curves whose closed forms are
// written here from docs/design.md §2/§3, independently of models.hpp: single terms must be read back exactly,
// overlapping terms within bounds derived below.

#include <allan/read_off.hpp>

#include "support/matchers.hpp"

#include <gtest/gtest.h>

#include <boost/math/tools/minima.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <cstdio>
#include <functional>
#include <string>

namespace {

using allan::Curve;

constexpr double kPi = 3.141592653589793;

// Closed-form Allan variances (docs/design.md §2, §3).
double white_avar(double N, double tau) { return N * N / tau; }
double rw_avar(double K, double tau) { return K * K * tau / 3; }
double flicker_avar(double B) { return 2 * B * B * std::log(2.0) / kPi; }
double gm_avar(double tc, double sigma, double T) {
    const double q2 = 2 * sigma * sigma / tc, u = T / tc;
    const double bracket = 1 - (3 - 4 * std::exp(-u) + std::exp(-2 * u)) / (2 * u);
    return q2 * tc * tc / T * bracket;
}

// Points τ_j = tau_first·10^(j/per_decade) up to tau_last, avar from `avar`.
Curve make_curve(double tau_first, double tau_last, int per_decade, const std::function<double(double)>& avar) {
    Curve c;
    c.tau0 = tau_first;
    for (int j = 0;; ++j) {
        const double tau = tau_first * std::pow(10.0, static_cast<double>(j) / per_decade);
        if (tau > tau_last * (1 + 1e-12)) break;
        allan::CurvePoint p;
        p.m = j + 1;
        p.tau = tau;
        p.avar = avar(tau);
        c.points.push_back(p);
    }
    return c;
}

// u* = T_max/Tc solves d/du[(1/u)(1 − (3 − 4e^−u + e^−2u)/(2u))] = 0, i.e. (times u³/2)
// h(u) = 3 − u − (4 + 2u)e^−u + (1 + u)e^−2u = 0; h(1) > 0 > h(3). Bisection to the last bit.
double gm_peak_u() {
    auto h = [](double u) { return 3 - u - (4 + 2 * u) * std::exp(-u) + (1 + u) * std::exp(-2 * u); };
    double lo = 1, hi = 3;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (h(mid) > 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}
double gm_peak_dev_ratio() { return std::sqrt(gm_avar(1.0, 1.0, gm_peak_u())); }

// Expect a read-off rule to throw invalid_argument whose message contains `text`.
template <class F>
void expect_invalid(F f, const std::string& text) {
    try {
        f();
        ADD_FAILURE() << "no exception, expected one saying: " << text;
    } catch (const allan::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
}

TEST(ReadOff, ConstantsAgainstTheirDefinitions) {
    EXPECT_REL_NEAR(allan::flicker_dev_over_B, std::sqrt(2 * std::log(2.0) / kPi), 1e-15);
    EXPECT_REL_NEAR(allan::gauss_markov_peak_tau_over_tc, gm_peak_u(), 1e-12);
    EXPECT_REL_NEAR(allan::gauss_markov_peak_dev_over_sigma, gm_peak_dev_ratio(), 1e-12);
    // Table 1's rounded constants are within their last digit: 9.4e-6 and 5.9e-5 relative.
    EXPECT_REL_NEAR(1.8926, gm_peak_u(), 1e-5);
    EXPECT_REL_NEAR(0.6174, gm_peak_dev_ratio(), 6e-5);
    EXPECT_REL_NEAR(0.6643, allan::flicker_dev_over_B, 3e-5);
}

// The gm2 (ζ = 1/√2) peak from the first-order form continued to the complex rate λ = ζω₀ − iω_d, written
// here: σ²(τ)/σ² = Re[(1 − ic)·s(λτ)], s(x) = (2x − 3 + 4e^−x − e^−2x)/x², c = ζ/√(1−ζ²); its τ-derivative
// is (2/τ)·Re[(1 − ic)·h(λτ)/(λτ)²] with h as in gm_peak_u. Bisection on u = ω₀τ ∈ [2, 4] to the last bit.
// The constants themselves came from a different route (mpmath quadrature of the autocovariance).
std::complex<double> gm2_lambda() { return {std::sqrt(0.5), -std::sqrt(0.5)}; }  // ω₀ = 1, ζ = 1/√2
std::complex<double> gm2_weight() { return {1.0, -1.0}; }                       // 1 − ic, c = 1
double gm2_peak_u() {
    auto h = [](std::complex<double> x) { return 3.0 - x - (4.0 + 2.0 * x) * std::exp(-x) + (1.0 + x) * std::exp(-2.0 * x); };
    auto slope = [&](double u) {
        const std::complex<double> x = gm2_lambda() * u;
        return (gm2_weight() * h(x) / (x * x)).real();
    };
    double lo = 2, hi = 4;  // rising at 2, falling at 4
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (slope(mid) > 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}
double gm2_dev_ratio(double u) {
    const std::complex<double> x = gm2_lambda() * u;
    return std::sqrt((gm2_weight() * (2.0 * x - 3.0 + 4.0 * std::exp(-x) - std::exp(-2.0 * x)) / (x * x)).real());
}

TEST(ReadOff, SecondOrderGaussMarkovConstants) {
    EXPECT_REL_NEAR(allan::gm2_peak_tau_times_w0, gm2_peak_u(), 1e-13);
    EXPECT_REL_NEAR(allan::gm2_peak_dev_over_sigma, gm2_dev_ratio(gm2_peak_u()), 1e-14);
    // The library's curve (models.hpp) peaks there: Brent's maximum of its ADEV, located to √ε, and one
    // interior maximum only between ω₀τ = 0.01 and 1000.
    const allan::SecondOrderGaussMarkov g = allan::SecondOrderGaussMarkov::from_sigma(30.0, 0.012);
    const auto minus_adev = [&](double tau) { return -std::sqrt(allan::avar(g, tau)); };
    const auto peak = boost::math::tools::brent_find_minima(minus_adev, 1.0 / g.w0, 10.0 / g.w0, std::numeric_limits<double>::digits);
    EXPECT_REL_NEAR(peak.first * g.w0, allan::gm2_peak_tau_times_w0, 1e-7);
    EXPECT_REL_NEAR(-peak.second / g.sigma, allan::gm2_peak_dev_over_sigma, 1e-14);
    int maxima = 0;
    double previous = 0, before = 0;
    for (int j = 0; j <= 600; ++j) {
        const double dev = -minus_adev(std::pow(10.0, -2.0 + j / 100.0) / g.w0);
        if (j >= 2 && previous > before && previous > dev) ++maxima;
        before = previous;
        previous = dev;
    }
    EXPECT_EQ(maxima, 1);
    // The inverse read-off recovers the term from its peak.
    const allan::SecondOrderGaussMarkov r = allan::read_gm2_from_peak(peak.first, -peak.second);
    EXPECT_REL_NEAR(r.w0, g.w0, 1e-7);
    EXPECT_REL_NEAR(r.sigma, g.sigma, 1e-14);
    EXPECT_EQ(r.zeta, g.zeta);
    expect_invalid([] { allan::read_gm2_from_peak(0.0, 1.0); }, "finite and > 0");
    expect_invalid([] { allan::read_gm2_from_peak(1.0, std::nan("")); }, "finite and > 0");
}

TEST(ReadOff, SingleTermsAreReadExactly) {
    for (double N : {3.9e-3, 1.0, 250.0}) {
        SCOPED_TRACE("N = " + std::to_string(N));
        EXPECT_REL_NEAR(allan::read_white_N(make_curve(1e-2, 1e4, 10, [N](double t) { return white_avar(N, t); })), N, 1e-9);
        EXPECT_REL_NEAR(allan::read_white_N(make_curve(0.02, 2, 1, [N](double t) { return white_avar(N, t); })), N, 1e-9);
    }
    for (double K : {1e-5, 0.3, 40.0}) {
        SCOPED_TRACE("K = " + std::to_string(K));
        EXPECT_REL_NEAR(allan::read_random_walk_K(make_curve(1e-2, 1e4, 10, [K](double t) { return rw_avar(K, t); })), K, 1e-9);
        EXPECT_REL_NEAR(allan::read_random_walk_K(make_curve(10, 1e5, 3, [K](double t) { return rw_avar(K, t); })), K, 1e-9);
    }
    for (double B : {2e-4, 1.0, 7.5e3}) {
        SCOPED_TRACE("B = " + std::to_string(B));
        EXPECT_REL_NEAR(allan::read_flicker_B(make_curve(1, 1e3, 10, [B](double) { return flicker_avar(B); })), B, 1e-9);
    }
}

// Gauss–Markov: the read-off puts the exact GM shape through the top three points, so a pure GM curve is
// read to rounding on any grid (a parabola in log-log through the same points would be off by up to
// 1.6e-3 in Tc at 10 points per decade, 1.9e-2 at 3). Tc is swept so the peak crosses a grid spacing;
// the worst error is printed. The tolerance 1e-9 is rounding with margin; Table 1's rounded constants
// would instead give 9.4e-6 (Tc) and 5.9e-5 (σ), see ConstantsAgainstTheirDefinitions.
TEST(ReadOff, GaussMarkovHumpIsReadExactly) {
    for (int per_decade : {10, 3, 1}) {
        double worst_tc = 0, worst_sigma = 0;
        for (int k = 0; k < 25; ++k) {
            const double tc = 175.4 * std::pow(10.0, k / (25.0 * per_decade)), sigma = 9.1e-3;
            const Curve c = make_curve(1, 1e5, per_decade, [&](double t) { return gm_avar(tc, sigma, t); });
            const allan::GaussMarkov gm = allan::read_gauss_markov(c);
            worst_tc = std::max(worst_tc, std::abs(gm.tc / tc - 1));
            worst_sigma = std::max(worst_sigma, std::abs(gm.sigma / sigma - 1));
            EXPECT_REL_NEAR(gm.tc, tc, 1e-9);
            EXPECT_REL_NEAR(gm.sigma, sigma, 1e-9);
        }
        std::printf("GM read-off, %d points/decade: worst |dTc/Tc| = %.3g, |dsigma/sigma| = %.3g\n", per_decade,
                    worst_tc, worst_sigma);
    }
    // Sub-second correlation times (the paper's 50 Hz GM has Tc = 0.042 s) and a tiny σ.
    const Curve c = make_curve(0.02, 100, 10, [](double t) { return gm_avar(0.042, 1e-6, t); });
    EXPECT_REL_NEAR(allan::read_gauss_markov(c).tc, 0.042, 1e-9);
    EXPECT_REL_NEAR(allan::read_gauss_markov(c).sigma, 1e-6, 1e-9);
}

// White + random walk, crossing at τ_c = √3·N/K. Variances add, so both readings are high. Let r be the
// ratio of the other term's variance to the read term's at a point; on a grid of ratio ρ, a segment ending
// (for N; starting, for K) at a point of ratio r has slope ∓1/2 ± ln((1+r)/(1+r/ρ²))/(2 ln ρ), so the
// band ±δ admits points with r ≤ r_max = (ρ^{2δ} − 1)/(1 − ρ^{2δ−2}), and every point of the region reads
// high by at most √(1 + r_max) − 1 (6.7 % for ρ = 10^0.1, δ = 0.1). The mean over the region is lower.
TEST(ReadOff, WhitePlusRandomWalkWithinDerivedBound) {
    const double rho = std::pow(10.0, 0.1), delta = allan::read_off_slope_tolerance;
    const double r_max = (std::pow(rho, 2 * delta) - 1) / (1 - std::pow(rho, 2 * delta - 2));
    const double bound = std::sqrt(1 + r_max) - 1;
    EXPECT_NEAR(bound, 0.067, 1e-3);
    for (double tau_c : {1.0, 30.0, 1000.0}) {
        const double N = 2e-3, K = std::sqrt(3.0) * N / tau_c;
        const Curve c = make_curve(tau_c / 1e3, tau_c * 1e3, 10, [&](double t) { return white_avar(N, t) + rw_avar(K, t); });
        const double n_read = allan::read_white_N(c), k_read = allan::read_random_walk_K(c);
        std::printf("white+RW, tau_c %g s: N reads %+.3g, K reads %+.3g (bound %.3g)\n", tau_c, n_read / N - 1,
                    k_read / K - 1, bound);
        EXPECT_GE(n_read / N - 1, -1e-12);
        EXPECT_LE(n_read / N - 1, bound);
        EXPECT_GE(k_read / K - 1, -1e-12);
        EXPECT_LE(k_read / K - 1, bound);
    }
}

// Flicker between white and random walk: the lowest point of the flat bottom reads high by the white and
// random-walk variance there, at most √(1 + min_grid(N²/τ + K²τ/3)/plateau) − 1 (the parabola can only
// lower the reading, and not below the true curve's minimum, which is above the plateau).
TEST(ReadOff, FlickerBetweenWhiteAndRandomWalk) {
    const double N = 1e-3, B = 1e-3, K = 1e-7;
    const Curve c = make_curve(1e-2, 1e8, 10, [&](double t) { return white_avar(N, t) + flicker_avar(B) + rw_avar(K, t); });
    double excess = 1e300;
    for (const auto& p : c) excess = std::min(excess, white_avar(N, p.tau) + rw_avar(K, p.tau));
    const double bound = std::sqrt(1 + excess / flicker_avar(B)) - 1;
    const double b_read = allan::read_flicker_B(c);
    std::printf("white+flicker+RW: B reads %+.3g (bound %.3g)\n", b_read / B - 1, bound);
    EXPECT_GE(b_read / B - 1, 0.0);
    EXPECT_LE(b_read / B - 1, bound + 1e-12);
    EXPECT_LT(bound, 0.05);
}

// The paper's U axis, white + GM1 (Table 3): the white reading takes the first −1/2 region (the GM's
// −1/2 tail beyond the hump reads σ√(2Tc), 20 times larger). Below Tc the GM rises like a random walk of
// K = q, so the white + random-walk bound (6.7 %) holds for N. The hump is read with the white
// variance at T_max ≈ 332 s added: N²/T_max over the GM peak variance is 1.5e-3, which moves σ by
// < 0.1 % and the peak by a similar fraction of the grid spacing; 1 % bounds both.
TEST(ReadOff, PaperUpAxisWhitePlusGaussMarkov) {
    const double N = 3.9e-3, tc = 175.4, sigma = 9.1e-3;
    const Curve c = make_curve(1, 1e5, 10, [&](double t) { return white_avar(N, t) + gm_avar(tc, sigma, t); });
    const double n_read = allan::read_white_N(c);
    const allan::GaussMarkov gm = allan::read_gauss_markov(c);
    std::printf("white+GM: N reads %+.3g, Tc %+.3g, sigma %+.3g\n", n_read / N - 1, gm.tc / tc - 1, gm.sigma / sigma - 1);
    EXPECT_GE(n_read / N - 1, 0.0);
    EXPECT_LE(n_read / N - 1, 0.067);
    EXPECT_REL_NEAR(gm.tc, tc, 1e-2);
    EXPECT_REL_NEAR(gm.sigma, sigma, 1e-2);
}

TEST(ReadOff, ErrorsSayWhatIsMissing) {
    const Curve white = make_curve(1, 1e4, 10, [](double t) { return white_avar(1, t); });
    const Curve rw = make_curve(1, 1e4, 10, [](double t) { return rw_avar(1, t); });
    const Curve flat = make_curve(1, 1e4, 10, [](double) { return flicker_avar(1); });
    expect_invalid([&] { allan::read_white_N(rw); }, "read_white_N: the curve has no region of slope -1/2");
    expect_invalid([&] { allan::read_random_walk_K(white); }, "read_random_walk_K: the curve has no region of slope +1/2");
    expect_invalid([&] { allan::read_flicker_B(white); }, "read_flicker_B: the curve has no region of slope 0");
    expect_invalid([&] { allan::read_gauss_markov(white); }, "read_gauss_markov: the curve has no hump");
    expect_invalid([&] { allan::read_gauss_markov(flat); }, "read_gauss_markov: the curve has no hump");
    expect_invalid([&] { allan::read_white_N(rw); }, "segment slopes range from 0.5");

    const Curve one = make_curve(1, 1, 10, [](double t) { return white_avar(1, t); });
    const Curve two = make_curve(1, 1.3, 10, [](double t) { return white_avar(1, t); });
    ASSERT_EQ(one.size(), 1u);
    ASSERT_EQ(two.size(), 2u);
    expect_invalid([&] { allan::read_white_N(one); }, "read_white_N needs a curve of at least 2 points, got 1");
    expect_invalid([&] { allan::read_flicker_B(Curve{}); }, "at least 2 points, got 0");
    expect_invalid([&] { allan::read_gauss_markov(two); }, "read_gauss_markov needs a curve of at least 3 points, got 2");

    Curve bad = white;
    bad.points[3].avar = 0;
    expect_invalid([&] { allan::read_white_N(bad); }, "point 3");
    bad = white;
    bad.points[4].avar = std::nan("");
    expect_invalid([&] { allan::read_random_walk_K(bad); }, "point 4");
    bad = white;
    bad.points[5].tau = bad.points[4].tau;
    expect_invalid([&] { allan::read_white_N(bad); }, "tau must increase strictly, point 5");
    bad = white;
    bad.points[0].tau = 0;
    expect_invalid([&] { allan::read_white_N(bad); }, "point 0");
    expect_invalid([&] { allan::read_white_N(white, 0.0); }, "slope tolerance must be finite and > 0");
}

}  // namespace
