// Slopes of Allan curves (slopes.hpp) against closed forms written here from docs/design.md §2/§3, independently
// of models.hpp, and against simulated white noise with a statistical bound.

#include <allan/simulate.hpp>
#include <allan/slopes.hpp>
#include <allan/variance.hpp>

#include "support/matchers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <vector>

namespace {

using allan::Curve;
using allan::RegionKind;

// Closed-form Allan variances (docs/design.md §2, §3).
double white_avar(double N, double tau) { return N * N / tau; }
double rw_avar(double K, double tau) { return K * K * tau / 3; }
double quant_avar(double Q, double tau) { return 3 * Q * Q / (tau * tau); }
double ramp_avar(double R, double tau) { return R * R * tau * tau / 2; }
double gm_avar(double tc, double sigma, double T) {
    const double q2 = 2 * sigma * sigma / tc, u = T / tc;
    return q2 * tc * tc / T * (1 - (3 - 4 * std::exp(-u) + std::exp(-2 * u)) / (2 * u));
}

// Octave curve m = 1, 2, 4, … 2^(octaves−1) at τ0, with edf 10⁴/m (any positive edf will do for exact data).
Curve make_curve(double tau0, int octaves, const std::function<double(double)>& avar) {
    Curve c;
    c.tau0 = tau0;
    for (int j = 0; j < octaves; ++j) {
        allan::CurvePoint p;
        p.m = std::int64_t{1} << j;
        p.tau = tau0 * static_cast<double>(p.m);
        p.avar = avar(p.tau);
        p.edf = 1e4 / static_cast<double>(p.m);
        c.points.push_back(p);
    }
    return c;
}

struct PowerLaw {
    RegionKind kind;
    double slope, coefficient, dev_at_1s;
    std::function<double(double)> avar;
};

std::vector<PowerLaw> power_laws() {
    const double N = 3.9e-3, K = 2.5e-4, Q = 0.02, R = 1e-5;
    return {
        {RegionKind::white, -0.5, N, N, [=](double t) { return white_avar(N, t); }},
        {RegionKind::random_walk, 0.5, K, K * std::sqrt(1.0 / 3), [=](double t) { return rw_avar(K, t); }},
        {RegionKind::quantization, -1.0, Q, Q * std::sqrt(3.0), [=](double t) { return quant_avar(Q, t); }},
        {RegionKind::ramp, 1.0, R, R / std::sqrt(2.0), [=](double t) { return ramp_avar(R, t); }},
    };
}

TEST(Slopes, PowerLawsHaveTheirSlopeEverywhere) {
    for (const PowerLaw& law : power_laws()) {
        SCOPED_TRACE(allan::to_string(law.kind));
        const Curve c = make_curve(0.02, 18, law.avar);
        const std::vector<double> s = allan::local_slopes(c);
        ASSERT_EQ(s.size(), c.size());
        for (double v : s) EXPECT_NEAR(v, law.slope, 1e-12);
    }
}

TEST(Slopes, FitLineRecoversThePowerLawAtOneSecond) {
    for (const PowerLaw& law : power_laws()) {
        SCOPED_TRACE(allan::to_string(law.kind));
        const Curve c = make_curve(0.02, 18, law.avar);
        const allan::LineFit f = allan::fit_line(c, 0.1, 1000);
        EXPECT_NEAR(f.slope, law.slope, 1e-12);
        EXPECT_REL_NEAR(f.intercept_at_1s, law.dev_at_1s, 1e-12);
        EXPECT_EQ(f.points, 13);  // τ = 0.16 … 655.36 s
        EXPECT_DOUBLE_EQ(f.tau_from, 0.16);
        EXPECT_DOUBLE_EQ(f.tau_to, 655.36);
        EXPECT_NEAR(f.chi2, 0, 1e-18);
        EXPECT_GT(f.slope_sd_independent, 0);
        EXPECT_GE(f.slope_sd, f.slope_sd_independent);
        EXPECT_GE(f.intercept_sd, f.intercept_sd_independent);
    }
}

TEST(Slopes, FitLineStandardErrorsOfIndependentPointsAreTheTextbookOnes) {
    // Two points, equal weights 1/var, var = 1/(2 edf): sd(b) = √(2 var)/Δx.
    const Curve c = make_curve(1.0, 2, [](double t) { return white_avar(1.0, t); });
    const allan::LineFit f = allan::fit_line(c, 1, 2);
    const double var = 1 / (2 * 1e4) /* m = 1 */, var2 = 1 / (2 * 0.5e4) /* m = 2 */;
    // Weighted: b = (y2 − y1)/Δx regardless of weights, var(b) = (var + var2)/Δx².
    EXPECT_REL_NEAR(f.slope_sd_independent, std::sqrt(var + var2) / std::log(2.0), 1e-12);
    // Intercept at x = 0 is y1 itself (x1 = ln 1 = 0): sd = σ(1)·√var.
    EXPECT_REL_NEAR(f.intercept_sd_independent, 1.0 * std::sqrt(var), 1e-12);
}

TEST(Slopes, FitLineWeightsFromIntervalsWithoutEdf) {
    Curve c = make_curve(1.0, 8, [](double t) { return white_avar(2.0, t); });
    c.confidence = 0.683;
    for (auto& p : c.points) {
        p.edf = std::numeric_limits<double>::quiet_NaN();
        p.ci_lo = p.dev() * 0.9;
        p.ci_hi = p.dev() * 1.1;
    }
    const allan::LineFit f = allan::fit_line(c, 1, 1000);
    EXPECT_NEAR(f.slope, -0.5, 1e-12);
    EXPECT_REL_NEAR(f.intercept_at_1s, 2.0, 1e-12);
    EXPECT_GT(f.slope_sd_independent, 0);
}

TEST(Slopes, FitLineErrors) {
    const Curve c = make_curve(1.0, 10, [](double t) { return white_avar(1.0, t); });
    EXPECT_THROW(allan::fit_line(c, 3, 3.5), allan::invalid_argument);    // no point
    EXPECT_THROW(allan::fit_line(c, 3, 5), allan::invalid_argument);      // one point (4 s)
    EXPECT_THROW(allan::fit_line(c, 10, 5), allan::invalid_argument);     // reversed
    EXPECT_THROW(allan::fit_line(c, 0, 5), allan::invalid_argument);      // τ = 0
    EXPECT_THROW(allan::fit_line(c, 1, INFINITY), allan::invalid_argument);
    EXPECT_THROW(allan::fit_line(c, NAN, 5), allan::invalid_argument);
    Curve bare = c;
    bare.points[3].edf = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(allan::fit_line(bare, 1, 100), allan::invalid_argument);
    EXPECT_NO_THROW(allan::fit_line(bare, 16, 100));  // the point without edf is out of range
    Curve bad = c;
    bad.points[2].avar = 0;
    EXPECT_THROW(allan::fit_line(bad, 1, 100), allan::invalid_argument);
    EXPECT_THROW(allan::local_slopes(bad), allan::invalid_argument);
    Curve one = c;
    one.points.resize(1);
    EXPECT_THROW(allan::local_slopes(one), allan::invalid_argument);
    EXPECT_THROW(allan::dominant_regions(c, 0.3), allan::invalid_argument);
    EXPECT_THROW(allan::dominant_regions(c, 0), allan::invalid_argument);
}

TEST(Slopes, EachPowerLawIsOneRegion) {
    for (const PowerLaw& law : power_laws()) {
        SCOPED_TRACE(allan::to_string(law.kind));
        const Curve c = make_curve(0.02, 18, law.avar);
        const auto r = allan::dominant_regions(c);
        ASSERT_EQ(r.size(), 1u);
        EXPECT_EQ(r[0].kind, law.kind);
        EXPECT_EQ(r[0].tau_from, c[0].tau);
        EXPECT_EQ(r[0].tau_to, c[c.size() - 1].tau);
        EXPECT_NEAR(r[0].slope, law.slope, 1e-12);
    }
}

TEST(Slopes, GaussMarkovIsOneHumpAroundItsPeak) {
    const double tc = 30, sigma = 0.01;
    const Curve c = make_curve(0.1, 18, [=](double t) { return gm_avar(tc, sigma, t); });
    const auto r = allan::dominant_regions(c);
    int humps = 0;
    for (const auto& g : r) {
        if (g.kind != RegionKind::gauss_markov_hump) continue;
        ++humps;
        EXPECT_LE(g.tau_from, 1.8926 * tc);
        EXPECT_GE(g.tau_to, 1.8926 * tc);
        // The highest octave point is one of the two that bracket the peak.
        EXPECT_GT(g.tau_peak, 1.8926 * tc / 2);
        EXPECT_LT(g.tau_peak, 1.8926 * tc * 2);
        // The hump takes the rise and the fall: slopes beyond ±0.25 on both sides of the peak.
        EXPECT_LE(g.tau_from, 0.79 * tc);
        EXPECT_GE(g.tau_to, 4.4 * tc);
    }
    EXPECT_EQ(humps, 1);
    for (const auto& g : r) EXPECT_NE(g.kind, RegionKind::random_walk) << "the rise belongs to the hump";
}

TEST(Slopes, FlatTopLongerThanADecadeIsNoHump) {
    // Rise as a random walk, a flicker plateau over 3 decades, fall as white noise: σ² pieces joined by
    // min() make a flat top; the plateau is flicker, not a hump.
    const Curve c = make_curve(1.0, 20, [](double t) {
        return std::min({rw_avar(1.0, t), 1e2 / 3, white_avar(std::sqrt(1e7 / 3), t)});  // plateau 1e2…1e5 s
    });
    for (const auto& g : allan::dominant_regions(c)) EXPECT_NE(g.kind, RegionKind::gauss_markov_hump);
}

TEST(Slopes, WhitePlusRandomWalkCrossesWhereTheCurvesCross) {
    const double N = 3.9e-3, K = 1e-5;
    const double tau_cross = std::sqrt(3.0) * N / K;  // N²/τ = K²τ/3
    const Curve c = make_curve(1.0, 22, [=](double t) { return white_avar(N, t) + rw_avar(K, t); });
    const auto r = allan::dominant_regions(c);
    ASSERT_EQ(r.size(), 2u);
    EXPECT_EQ(r[0].kind, RegionKind::white);
    EXPECT_EQ(r[1].kind, RegionKind::random_walk);
    EXPECT_LT(r[0].tau_to, tau_cross);
    EXPECT_GT(r[1].tau_from, tau_cross);
    EXPECT_EQ(r[0].tau_from, 1.0);
    EXPECT_EQ(r[1].tau_to, c[c.size() - 1].tau);
}

// White noise of unit density over τ = 1…1000 s: the fitted slope against −1/2 and its reported sd.
TEST(Slopes, SimulatedWhiteNoiseSlopeAndItsStandardError) {
    const int seeds = 24;
    const std::int64_t samples = 1 << 15;
    const auto model = allan::WhiteNoise::from_density(1.0);
    int covered_1 = 0, covered_2 = 0, covered_1_indep = 0;
    double sum = 0, sum2 = 0, sum_sd = 0, sum_sd_indep = 0;
    for (int seed = 0; seed < seeds; ++seed) {
        const Eigen::VectorXd y = allan::simulate(model, 1.0, samples, static_cast<std::uint64_t>(1000 + seed));
        const Curve c = allan::overlapping_avar(y, 1.0, allan::TauGrid::octave());
        const allan::LineFit f = allan::fit_line(c, 1, 1000);
        ASSERT_EQ(f.points, 10);
        const double z = (f.slope + 0.5) / f.slope_sd;
        covered_1 += std::abs(z) <= 1;
        covered_2 += std::abs(z) <= 2;
        covered_1_indep += std::abs(f.slope + 0.5) <= f.slope_sd_independent;
        sum += f.slope;
        sum2 += f.slope * f.slope;
        sum_sd += f.slope_sd;
        sum_sd_indep += f.slope_sd_independent;
    }
    const double mean = sum / seeds, sd = std::sqrt((sum2 - seeds * mean * mean) / (seeds - 1));
    std::printf("white slope over %d seeds: mean %.5f, scatter sd %.5f, mean reported sd %.5f (independent %.5f);"
                " coverage |z|<=1 %d/%d (independent %d/%d), |z|<=2 %d/%d\n",
                seeds, mean, sd, sum_sd / seeds, sum_sd_indep / seeds, covered_1, seeds, covered_1_indep, seeds,
                covered_2, seeds);
    // If the sd is honest, |z| <= 2 holds with probability ≈ 0.95; at least 3/4 of the seeds
    // (18 of 24) fails with binomial probability < 1e-3 then, yet catches an sd too small by 2×
    // (coverage ≈ 0.68, P(>= 18) ≈ 0.3 — so this only guards against gross understatement).
    EXPECT_GE(covered_2, 18);
    // Mean over seeds: −1/2 within 3 standard errors of the mean (from the scatter itself).
    EXPECT_NEAR(mean, -0.5, 3 * sd / std::sqrt(seeds));
    // The reported sd against the scatter: within a factor 1.5 (the scatter sd of 24 seeds is itself
    // uncertain by ≈ 1/√(2·23) ≈ 15 %).
    EXPECT_GT(sum_sd / seeds, sd / 1.5);
    EXPECT_LT(sum_sd / seeds, sd * 1.5);
}

}  // namespace
