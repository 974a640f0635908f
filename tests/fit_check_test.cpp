// The verdict on a fit (judge_fit) and the predictive check (fit_check.hpp): the log-domain residual
// against closed forms of ψ and ψ′ at integer ν/2, the symmetry of the objective, the two rules of the
// verdict and its warning, and, on series simulated from a known model (several seeds, statistics over
// the seeds with binomial bounds), what a true model and a wrong one get.

#include <allan/fit_check.hpp>
#include <allan/parallel.hpp>
#include <allan/variance.hpp>

#include "support/matchers.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace {

using allan::Curve;
using allan::CurvePoint;
using allan::FitVerdict;
using allan::Model;
using allan::TauGrid;

constexpr double kEuler = 0.57721566490153286;  // γ
constexpr double kPi = 3.14159265358979324;

// A curve of points at the given τ (τ0 = 1 s), all with deviation 1 and `edf` degrees of freedom.
Curve flat_curve(const std::vector<double>& taus, double edf) {
    Curve c;
    c.tau0 = 1;
    c.samples = 100000;
    for (double tau : taus) {
        CurvePoint p;
        p.m = static_cast<std::int64_t>(tau);
        p.tau = tau;
        p.avar = 1;
        p.edf = edf;
        c.points.push_back(p);
    }
    return c;
}

std::vector<double> taus_1_to(int count) {
    std::vector<double> t;
    for (int k = 1; k <= count; ++k) t.push_back(static_cast<double>(10 * k));
    return t;
}

// ψ(n) = −γ + Σ_{k<n} 1/k and ψ′(n) = π²/6 − Σ_{k<n} 1/k² for integer n (Abramowitz & Stegun 6.3.2, 6.4.2).
double digamma_int(int n) {
    double s = -kEuler;
    for (int k = 1; k < n; ++k) s += 1.0 / k;
    return s;
}
double trigamma_int(int n) {
    double s = kPi * kPi / 6;
    for (int k = 1; k < n; ++k) s -= 1.0 / (k * k);
    return s;
}

// E[ln(χ²_ν/ν)] = ψ(ν/2) − ln(ν/2) (ν even): the model variance at which a point's residual is zero.
double centre(double data_avar, int edf) { return data_avar / std::exp(digamma_int(edf / 2) - std::log(edf / 2.0)); }

TEST(LogResidual, MatchesTheClosedFormsOfTheLogChiSquareMoments) {
    // ν = 2: ψ(1) = −γ, ψ′(1) = π²/6, so â = a gives r = γ/(π/√6).
    EXPECT_REL_NEAR(allan::log_residual(1.0, 1.0, 2.0), kEuler / std::sqrt(kPi * kPi / 6), 1e-12);
    for (int nu : {4, 20, 1000}) {
        const double b = digamma_int(nu / 2) - std::log(nu / 2.0), s = std::sqrt(trigamma_int(nu / 2));
        EXPECT_REL_NEAR(allan::log_residual(3.0, 0.5, nu), (std::log(3.0 / 0.5) - b) / s, 1e-10) << "nu = " << nu;
    }
}

TEST(LogResidual, HasMeanZeroAndVarianceOneForChiSquareData) {
    // Deterministic quadrature instead of sampling: E[g(χ²_ν)] by the midpoint rule on quantiles.
    for (double nu : {1.0, 3.0, 10.0, 200.0}) {
        const boost::math::chi_squared law(nu);
        const int n = 20000;
        double mean = 0, mean2 = 0;
        for (int i = 0; i < n; ++i) {
            const double x = boost::math::quantile(law, (i + 0.5) / n);
            const double r = allan::log_residual(x / nu, 1.0, nu);
            mean += r / n;
            mean2 += r * r / n;
        }
        EXPECT_NEAR(mean, 0.0, 2e-3) << "nu = " << nu;
        EXPECT_NEAR(mean2, 1.0, 1e-2) << "nu = " << nu;
    }
}

TEST(JudgeFit, TwiceTooHighCostsAsMuchAsTwiceTooLow) {
    // 8 points with ν = 20; the model sits at each point's centre except at τ = 40 s, where it is 2× above
    // or 2× below in deviation (4× in variance). The contribution is (ln 4)²/ψ′(10) either way.
    const Curve c = flat_curve(taus_1_to(8), 20.0);
    std::vector<double> high(8, centre(1.0, 20)), low = high;
    high[3] *= 4;
    low[3] /= 4;
    const FitVerdict h = allan::judge_fit(c, high, 0), l = allan::judge_fit(c, low, 0);
    const double expected = std::log(4.0) * std::log(4.0) / trigamma_int(10);
    EXPECT_REL_NEAR(h.chi2, expected, 1e-9);
    EXPECT_REL_NEAR(l.chi2, expected, 1e-9);
    // The weights of the old objective, V = 2a²/ν from the model, would not: (1 − 1/4)²ν/2 vs (1 − 4)²ν/2.
    for (const FitVerdict* v : {&h, &l}) {
        EXPECT_FALSE(v->acceptable);
        EXPECT_EQ(v->outside, 1);  // 1 of 8 points: more than 10 %
        EXPECT_EQ(v->worst_tau, 40.0);
        EXPECT_EQ(v->dof, 8);
        EXPECT_REL_NEAR(v->chi2_per_dof, expected / 8, 1e-9);
    }
    EXPECT_REL_NEAR(h.worst_ratio, 2 * std::sqrt(centre(1.0, 20)), 1e-12);
    EXPECT_REL_NEAR(l.worst_ratio, 0.5 * std::sqrt(centre(1.0, 20)), 1e-12);
    EXPECT_NE(h.warning.find("x above"), std::string::npos) << h.warning;
    EXPECT_NE(l.warning.find("x below"), std::string::npos) << l.warning;
}

TEST(JudgeFit, IntervalIsTheChiSquareOneOfTheData) {
    // ν = 2: χ²_2 has quantiles −2 ln(1 − p), so the 95 % interval of a deviation d is
    // [d/√(ln 40), d/√(−ln 0.975)].
    Curve c = flat_curve({10.0}, 2.0);
    c.points[0].avar = 9;
    const FitVerdict v = allan::judge_fit(c, {9.0}, 0);
    ASSERT_EQ(v.points.size(), 1u);
    EXPECT_REL_NEAR(v.points[0].lo95, 3 / std::sqrt(std::log(40.0)), 1e-9);
    EXPECT_REL_NEAR(v.points[0].hi95, 3 / std::sqrt(-std::log(0.975)), 1e-9);
    EXPECT_EQ(v.points[0].data_dev, 3.0);
    EXPECT_EQ(v.points[0].model_dev, 3.0);
    EXPECT_EQ(v.points[0].ratio, 1.0);
    EXPECT_TRUE(v.points[0].inside);
}

TEST(JudgeFit, WarnsWithTheRangeCountAndFactorOfTheOutsidePoints) {
    // 40 points τ = 100 … 4000 s with ν = 50 (95 % interval ≈ ±20 % in deviation); the model 2.6× above
    // at τ = 300 s and at the last 8 points (3300 … 4000 s), at the centre elsewhere.
    const Curve c = flat_curve([] {
        std::vector<double> t;
        for (int k = 1; k <= 40; ++k) t.push_back(100.0 * k);
        return t;
    }(), 50.0);
    std::vector<double> a(40, centre(1.0, 50));
    a[2] = 2.6 * 2.6;
    for (int k = 32; k < 40; ++k) a[static_cast<std::size_t>(k)] = 1.3 * 1.3;
    const FitVerdict v = allan::judge_fit(c, a, 3);
    EXPECT_FALSE(v.acceptable);
    EXPECT_EQ(v.outside, 9);
    EXPECT_EQ(v.dof, 37);
    EXPECT_EQ(v.warning, "model outside the data's 95 % interval at tau = 300...4000 s (9 of 40 points), up to 2.6x above");
    EXPECT_REL_NEAR(v.worst_ratio, 2.6, 1e-12);
    EXPECT_EQ(v.worst_tau, 300.0);
}

TEST(JudgeFit, TenPercentOutsideIsAcceptableMoreIsNot) {
    const Curve c = flat_curve(taus_1_to(40), 50.0);
    std::vector<double> a(40, centre(1.0, 50));
    for (std::size_t k : {5u, 15u, 25u, 35u}) a[k] = 1.4 * 1.4;  // outside (ν = 50: hi95 ≈ 1.21), factor < 2
    FitVerdict v = allan::judge_fit(c, a, 0);
    EXPECT_EQ(v.outside, 4);
    EXPECT_TRUE(v.acceptable) << v.warning;
    EXPECT_EQ(v.warning, "");
    a[36] = 1 / (1.4 * 1.4);
    v = allan::judge_fit(c, a, 0);
    EXPECT_EQ(v.outside, 5);
    EXPECT_FALSE(v.acceptable);
    EXPECT_NE(v.warning.find("(5 of 40 points), up to 1.4x"), std::string::npos) << v.warning;
}

TEST(JudgeFit, OneOutsidePointBeyondAFactorTwoIsEnough) {
    const Curve c = flat_curve(taus_1_to(40), 50.0);
    std::vector<double> a(40, centre(1.0, 50));
    a[20] = 1 / (2.5 * 2.5);
    const FitVerdict v = allan::judge_fit(c, a, 0);
    EXPECT_EQ(v.outside, 1);
    EXPECT_FALSE(v.acceptable);
    EXPECT_EQ(v.warning, "model outside the data's 95 % interval at tau = 210 s (1 of 40 points), up to 2.5x below");
}

TEST(JudgeFit, AFactorTwoInsideAWideIntervalIsChanceNotMisfit) {
    // ν = 3: the 95 % interval of the deviation is 0.57 … 3.7× the data's; a model 2.5× above lies inside it.
    const Curve c = flat_curve({10.0, 20.0}, 3.0);
    const FitVerdict v = allan::judge_fit(c, {1.0, 2.5 * 2.5}, 0);
    EXPECT_EQ(v.outside, 0);
    EXPECT_TRUE(v.acceptable);
    EXPECT_REL_NEAR(v.worst_ratio, 2.5, 1e-12);
    EXPECT_EQ(v.worst_tau, 20.0);
}

TEST(JudgeFit, PointsWithoutEdfAreShownButNotJudged) {
    Curve c = flat_curve(taus_1_to(3), 20.0);
    c.points[2].edf = std::numeric_limits<double>::quiet_NaN();
    const FitVerdict v = allan::judge_fit(c, {centre(1.0, 20), centre(1.0, 20), 100.0}, 1);
    EXPECT_TRUE(std::isnan(v.points[2].lo95) && std::isnan(v.points[2].hi95));
    EXPECT_TRUE(v.points[2].inside);
    EXPECT_EQ(v.points[2].ratio, 10.0);
    EXPECT_EQ(v.outside, 0);
    EXPECT_EQ(v.dof, 1);
    EXPECT_NEAR(v.chi2, 0.0, 1e-20);
    EXPECT_TRUE(v.acceptable);
}

TEST(JudgeFit, RefusesMismatchedOrBadModelVariances) {
    const Curve c = flat_curve(taus_1_to(3), 20.0);
    EXPECT_THROW(allan::judge_fit(c, {1.0, 1.0}, 0), allan::invalid_argument);
    EXPECT_THROW(allan::judge_fit(c, {1.0, -1.0, 1.0}, 0), allan::invalid_argument);
    EXPECT_THROW(allan::judge_fit(c, {1.0, std::nan(""), 1.0}, 0), allan::invalid_argument);
}

// ---------------------------------------------------------------------------------------------------------
// A true model on simulated series. White + GM at τ0 = 1 s, 2^15 samples, octave grid (15 points).

const Model kModel{{allan::WhiteNoise::from_density(1.0), allan::GaussMarkov::from_sigma(100.0, 1.0)}};
constexpr std::int64_t kSamples = 1 << 15;
constexpr std::uint64_t kFirstSeed = 301;

std::vector<double> expected_avar(const Model& model, const Curve& c) {
    std::vector<double> a;
    for (const CurvePoint& p : c) a.push_back(allan::avar_discrete(model, p.m, c.tau0));
    return a;
}

TEST(JudgeFit, TheTrueModelIsAcceptableInMostSeeds) {
    // Per seed, a true model fails when more than 10 % of 15 points (2 or more) fall outside their 95 %
    // interval: 1 − P(Bin(15, 0.05) <= 1) = 17 % for independent points, somewhat more for correlated
    // ones. At a 25 % rate, 8 or more failures in 16 seeds has probability < 3 %.
    const int seeds = 16;
    int acceptable = 0;
    for (int s = 0; s < seeds; ++s) {
        const Curve c = allan::overlapping_avar(allan::simulate(kModel, 1.0, kSamples, kFirstSeed + static_cast<std::uint64_t>(s)), 1.0, TauGrid::octave());
        const FitVerdict v = allan::judge_fit(c, expected_avar(kModel, c), 0);
        acceptable += v.acceptable;
        EXPECT_EQ(v.acceptable, v.warning.empty());
    }
    EXPECT_GE(acceptable, 9) << "acceptable in " << acceptable << " of " << seeds;
}

TEST(JudgeFit, ChiSquarePerDofOfTheTrueModelIsNearOne) {
    // White noise with its α given (so the EDF is Greenhall's for the right noise, not a noise
    // identification's): each r² has mean 1, so E[χ²/dof] = 1. The points of one curve are correlated,
    // so χ²/dof scatters more than χ²_dof/dof; the seeds are independent, so the mean over seeds is 1
    // within 3 standard errors estimated from the seeds' own scatter (and that error is small).
    const Model white{{allan::WhiteNoise::from_density(0.3)}};
    const int seeds = 24;
    double sum = 0, sum2 = 0;
    for (int s = 0; s < seeds; ++s) {
        const Curve c = allan::overlapping_avar(allan::simulate(white, 1.0, kSamples, kFirstSeed + 100 + static_cast<std::uint64_t>(s)), 1.0,
                                                TauGrid::octave(), allan::DataKind::rate, allan::IntervalOptions::with_alpha(0));
        const FitVerdict v = allan::judge_fit(c, expected_avar(white, c), 0);
        ASSERT_EQ(v.dof, static_cast<int>(c.size()));
        sum += v.chi2_per_dof;
        sum2 += v.chi2_per_dof * v.chi2_per_dof;
    }
    const double mean = sum / seeds, sd = std::sqrt((sum2 - seeds * mean * mean) / (seeds - 1)), se = sd / std::sqrt(seeds);
    EXPECT_LT(se, 0.2);
    EXPECT_NEAR(mean, 1.0, 3 * se) << "sd over seeds " << sd;
}

// ---------------------------------------------------------------------------------------------------------
// The predictive check.

TEST(PredictiveCheck, QuantilesFollowHyndmanFanDefinitionSix) {
    // R: quantile(1:10, c(0.3, 0.025, 0.975), type = 6) = 3.3, 1, 10.
    std::vector<double> x;
    for (int k = 1; k <= 10; ++k) x.push_back(k);
    EXPECT_REL_NEAR(allan::detail::fit_check::quantile_type6(x, 0.3), 3.3, 1e-12);
    EXPECT_EQ(allan::detail::fit_check::quantile_type6(x, 0.025), 1.0);
    EXPECT_EQ(allan::detail::fit_check::quantile_type6(x, 0.975), 10.0);
}

TEST(PredictiveCheck, TheTrueModelHasFewPointsOutside) {
    // 39 replicas: the envelope is [min, max] of 39 curves, and a 40th curve of the same law falls outside
    // it at a point with probability exactly 2/40 = 5 % (exchangeability). Over 8 seeds × 15 points,
    // 6 are expected; more than 14 (12 %) has probability 0.1 % for independent points, and stays small
    // with the correlation of neighbouring τ.
    int outside = 0, points = 0;
    for (int s = 0; s < 8; ++s) {
        const Curve c = allan::overlapping_avar(allan::simulate(kModel, 1.0, kSamples, kFirstSeed + 200 + static_cast<std::uint64_t>(s)), 1.0, TauGrid::octave());
        const allan::PredictiveCheck check = allan::predictive_check(c, kModel, 39, 9000 + 100 * static_cast<std::uint64_t>(s));
        ASSERT_EQ(check.lo.size(), c.size());
        for (std::size_t k = 0; k < c.size(); ++k) {
            EXPECT_LE(check.lo[k], check.hi[k]);
            EXPECT_EQ(check.inside[k], check.lo[k] <= c[k].dev() && c[k].dev() <= check.hi[k]);
        }
        outside += check.outside;
        points += static_cast<int>(c.size());
    }
    EXPECT_LE(outside, 14) << "outside at " << outside << " of " << points;
}

TEST(PredictiveCheck, AModelThreeTimesOffHasMostPointsOutside) {
    const Model off{{allan::WhiteNoise::from_density(3.0), allan::GaussMarkov::from_sigma(100.0, 3.0)}};
    for (int s = 0; s < 4; ++s) {
        const Curve c = allan::overlapping_avar(allan::simulate(kModel, 1.0, kSamples, kFirstSeed + 300 + static_cast<std::uint64_t>(s)), 1.0, TauGrid::octave());
        const allan::PredictiveCheck check = allan::predictive_check(c, off, 20, 77 + static_cast<std::uint64_t>(s));
        EXPECT_GE(check.outside, static_cast<int>(c.size()) * 3 / 4) << "seed " << s;
    }
}

TEST(PredictiveCheck, IsDeterministicFromTheSeedAndReportsProgress) {
    const Curve c = allan::overlapping_avar(allan::simulate(kModel, 1.0, 4096, 5), 1.0, TauGrid::octave());
    int calls = 0, last = 0;
    const allan::PredictiveCheck a = allan::predictive_check(c, kModel, 20, 42, [&](int done, int all) {
        ++calls;
        last = done;
        EXPECT_EQ(all, 20);
    });
    const allan::PredictiveCheck b = allan::predictive_check(c, kModel, 20, 42);
    const allan::PredictiveCheck other = allan::predictive_check(c, kModel, 20, 43);
    EXPECT_EQ(calls, 20);
    EXPECT_EQ(last, 20);
    EXPECT_EQ(a.lo, b.lo);
    EXPECT_EQ(a.hi, b.hi);
    EXPECT_NE(a.hi, other.hi);
    EXPECT_EQ(a.replicas, 20);
    EXPECT_EQ(a.seed, 42u);
}

TEST(PredictiveCheck, IsBitwiseTheSameForAnyThreadCount) {
    // Replica b keeps seed + b and column b (parallel.hpp): 1, 2 and 3 threads give the same envelope to the
    // bit, and the progress hook, called under a lock from whichever thread, counts 1, 2, … K in order.
    const Curve c = allan::overlapping_avar(allan::simulate(kModel, 1.0, 4096, 8), 1.0, TauGrid::octave());
    std::vector<allan::PredictiveCheck> checks;
    for (unsigned threads : {1u, 2u, 3u}) {
        const allan::ScopedThreads scope(threads);
        std::vector<int> seen;
        checks.push_back(allan::predictive_check(c, kModel, 23, 314, [&](int done, int all) {
            EXPECT_EQ(all, 23);
            seen.push_back(done);
        }));
        ASSERT_EQ(seen.size(), 23u) << threads << " threads";
        for (int b = 0; b < 23; ++b) EXPECT_EQ(seen[static_cast<std::size_t>(b)], b + 1) << threads << " threads";
    }
    for (std::size_t t = 1; t < checks.size(); ++t) {
        EXPECT_EQ(checks[t].lo, checks[0].lo) << t + 1 << " threads";
        EXPECT_EQ(checks[t].hi, checks[0].hi) << t + 1 << " threads";
        EXPECT_EQ(checks[t].inside, checks[0].inside) << t + 1 << " threads";
    }
    // A replica's failure still reaches the caller from a worker thread.
    Curve too_long = c;
    too_long.samples = 100;
    const allan::ScopedThreads scope(3);
    EXPECT_THROW(allan::predictive_check(too_long, kModel, 20, 1), allan::invalid_argument);
}

TEST(PredictiveCheck, WorksOnAGappedCurveAndOnPhaseData) {
    // The simulated series are gap-free and as long as the data: every m of a gapped curve has a term.
    Eigen::VectorXd y = allan::simulate(kModel, 1.0, 4096, 6);
    for (Eigen::Index k = 1000; k < 1400; ++k) y(k) = std::nan("");
    const Curve gapped = allan::overlapping_avar(y, 1.0, TauGrid::octave());
    ASSERT_GT(gapped.gaps, 0);
    EXPECT_EQ(allan::predictive_check(gapped, kModel, 20, 1).lo.size(), gapped.size());
    // Phase data: curve.samples phase points are made from curve.samples − 1 rate samples.
    Eigen::VectorXd x(4097);
    x(0) = 0;
    const Eigen::VectorXd r = allan::simulate(kModel, 1.0, 4096, 7);
    for (Eigen::Index k = 0; k < 4096; ++k) x(k + 1) = x(k) + r(k);
    const Curve phase = allan::overlapping_avar(x, 1.0, TauGrid::all(), allan::DataKind::phase);
    const allan::PredictiveCheck check = allan::predictive_check(phase, kModel, 20, 1);
    EXPECT_EQ(check.lo.size(), phase.size());
    EXPECT_TRUE(std::isfinite(check.hi.back()));
}

TEST(PredictiveCheck, RefusesFewReplicasAndInconsistentCurves) {
    const Curve c = allan::overlapping_avar(allan::simulate(kModel, 1.0, 1024, 5), 1.0, TauGrid::octave());
    try {
        allan::predictive_check(c, kModel, 19, 1);
        ADD_FAILURE() << "19 replicas accepted";
    } catch (const allan::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("at least 20"), std::string::npos) << e.what();
    }
    Curve no_tau0 = c;
    no_tau0.tau0 = 0;
    EXPECT_THROW(allan::predictive_check(no_tau0, kModel, 20, 1), allan::invalid_argument);
    Curve too_short = c;
    too_short.samples = 100;  // its m = 512 has no term in 100 samples
    EXPECT_THROW(allan::predictive_check(too_short, kModel, 20, 1), allan::invalid_argument);
    Curve empty = c;
    empty.points.clear();
    EXPECT_THROW(allan::predictive_check(empty, kModel, 20, 1), allan::invalid_argument);
}

TEST(FitCheck, PointsTheFitLeavesOutAreListedButNotJudged) {
    // Two points: one with 100 EDF where the model is right, one with 1.3 EDF (a fit's min_edf = 3 leaves it
    // out) where the model is 30x above. With min_edf 3 the second is listed with its ratio and not judged.
    allan::Curve c;
    allan::CurvePoint good, thin;
    good.m = 1, good.tau = 1, good.avar = 1, good.edf = 100;
    thin.m = 1000, thin.tau = 1000, thin.avar = 1, thin.edf = 1.3;
    c.points = {good, thin};
    const allan::FitVerdict judged_all = allan::judge_fit(c, {1.0, 900.0}, 0);
    EXPECT_FALSE(judged_all.acceptable);
    const allan::FitVerdict used_only = allan::judge_fit(c, {1.0, 900.0}, 0, 3.0);
    EXPECT_TRUE(used_only.acceptable) << used_only.warning;
    EXPECT_EQ(used_only.outside, 0);
    EXPECT_NEAR(used_only.points[1].ratio, 30.0, 1e-12);
    EXPECT_NEAR(used_only.worst_ratio, 1.0, 1e-12);
}

}  // namespace
