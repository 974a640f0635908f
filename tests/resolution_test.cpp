// resolution.hpp: no step found in continuous noise of any scale (white, Gauss–Markov, random walk, with
// long static stretches or sample-and-hold), and the rounding step found within 1 % in the same noise
// rounded to 0.1, 0.5, 1 and 2 sd, under an ECEF-sized offset, in few-level RTK heights, in float; and
// the step, given to fit_auto (FitOptions::quantum), makes it try quantization where the curve alone would not.

#include "support/matchers.hpp"
#include "support/random.hpp"

#include <allan/fit.hpp>
#include <allan/model_spec.hpp>
#include <allan/parallel.hpp>
#include <allan/variance.hpp>
#include <allan/resolution.hpp>
#include <allan/simulate.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace {

using allan::detect_resolution;
using allan::test::gaussian_white;

// x rounded to the nearest multiple of `step`, as a receiver prints it.
Eigen::VectorXd rounded(const Eigen::VectorXd& x, double step) {
    return x.unaryExpr([step](double v) { return std::round(v / step) * step; });
}

Eigen::VectorXd simulated(const std::string& spec, std::int64_t n, std::uint64_t seed) {
    return allan::simulate(allan::parse_model(spec), 1.0, n, seed);
}

constexpr int kSeeds = 40;

TEST(Resolution, NoneInContinuousNoiseOfAnyScale) {
    for (const double scale : {1e-100, 1e-6, 1.0, 1e6, 1e100})
        for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
            SCOPED_TRACE("scale " + std::to_string(scale) + ", seed " + std::to_string(seed));
            const Eigen::VectorXd white = scale * gaussian_white(4096, seed);
            const Eigen::VectorXd gm = scale * simulated("gm(tc=200, sigma=1)", 4096, seed);
            const Eigen::VectorXd rw = scale * simulated("white(N=1) + rw(K=0.1)", 4096, seed);
            EXPECT_FALSE(detect_resolution(white).detected()) << detect_resolution(white).quantum;
            EXPECT_FALSE(detect_resolution(gm).detected()) << detect_resolution(gm).quantum;
            EXPECT_FALSE(detect_resolution(rw).detected()) << detect_resolution(rw).quantum;
        }
}

TEST(Resolution, NoneInShortNoise) {
    // Ten continuous values: the smallest gap can be a tenth of the sd, the lattice still refuses them.
    for (std::uint64_t seed = 1; seed <= 200; ++seed) EXPECT_FALSE(detect_resolution(gaussian_white(10, seed)).detected()) << seed;
}

TEST(Resolution, NoneWhereALongStaticStretchRepeatsOneValue) {
    // A receiver holding its position for half the run: thousands of repeats of one value, the rest continuous.
    for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
        Eigen::VectorXd x = simulated("gm(tc=50, sigma=0.02)", 6000, seed);
        x.segment(1000, 3000).setConstant(x(999));
        EXPECT_FALSE(detect_resolution(x).detected()) << seed << ": " << detect_resolution(x).quantum;
    }
}

TEST(Resolution, NoneWhereEachValueIsHeldForManySamples) {
    // Sample-and-hold: a 1 Hz solution logged at 50 Hz, each value repeated 50 times.
    for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
        const Eigen::VectorXd slow = gaussian_white(200, seed, 0.3);
        Eigen::VectorXd x(200 * 50);
        for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = slow(i / 50);
        EXPECT_FALSE(detect_resolution(x).detected()) << seed;
    }
}

TEST(Resolution, NoneForAConstantOrTooShortSeries) {
    EXPECT_FALSE(detect_resolution(Eigen::VectorXd::Constant(1000, 0.1)).detected());
    const Eigen::VectorXd nine = rounded(gaussian_white(9, 3), 1.0);
    EXPECT_FALSE(detect_resolution(nine).detected());
    EXPECT_EQ(detect_resolution(nine).samples, 9);
}

TEST(Resolution, RoundedNoiseGivesItsStep) {
    for (const double step : {0.1, 0.5, 1.0, 2.0})
        for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
            SCOPED_TRACE("step " + std::to_string(step) + " sd, seed " + std::to_string(seed));
            const allan::Resolution white = detect_resolution(rounded(gaussian_white(4096, seed, 0.7), step * 0.7));
            ASSERT_TRUE(white.detected());
            EXPECT_REL_NEAR(white.quantum, step * 0.7, 0.01);
            const allan::Resolution gm = detect_resolution(rounded(simulated("gm(tc=30, sigma=1)", 4096, seed), step));
            ASSERT_TRUE(gm.detected());
            EXPECT_REL_NEAR(gm.quantum, step, 0.01);
        }
}

TEST(Resolution, RoundedNoiseUnderAnEcefOffset) {
    // An ECEF coordinate: 6.4e6 m plus noise printed to its step; the step still within 1 %.
    for (const double sd : {1.0, 0.01})
        for (const double step : {0.1, 0.5, 1.0, 2.0})
            for (std::uint64_t seed = 1; seed <= 10; ++seed) {
                SCOPED_TRACE("sd " + std::to_string(sd) + ", step " + std::to_string(step) + " sd, seed " + std::to_string(seed));
                const Eigen::VectorXd x = (6.4e6 + rounded(gaussian_white(4096, seed, sd), step * sd).array()).matrix();
                const allan::Resolution r = detect_resolution(x);
                ASSERT_TRUE(r.detected());
                EXPECT_REL_NEAR(r.quantum, step * sd, 0.01);
                EXPECT_FALSE(detect_resolution((6.4e6 + gaussian_white(4096, seed, sd).array()).matrix()).detected());
            }
}

TEST(Resolution, FewLevelsOfAnRtkHeight) {
    // 1110 of 1121 epochs at one height, the others 0.1 m above or below (sd ≈ 0.01 m, step 10 sd).
    Eigen::VectorXd h = Eigen::VectorXd::Constant(1121, 0.0);
    for (int i = 0; i < 11; ++i) h(100 * i + 7) = i % 3 == 0 ? -0.1 : 0.1;
    const allan::Resolution r = detect_resolution(h);
    ASSERT_TRUE(r.detected());
    EXPECT_EQ(r.levels, 3);
    EXPECT_REL_NEAR(r.quantum, 0.1, 1e-9);
    // Two levels only: a step however few samples sit on the second.
    for (int i = 0; i < 11; ++i) h(100 * i + 7) = 0.1;
    EXPECT_REL_NEAR(detect_resolution(h).quantum, 0.1, 1e-9);
}

TEST(Resolution, ScalesWithTheDataAndIgnoresGaps) {
    Eigen::VectorXd x = rounded(gaussian_white(2000, 11), 0.5);
    for (Eigen::Index i = 0; i < x.size(); i += 37) x(i) = std::nan("");
    const allan::Resolution one = detect_resolution(x);
    ASSERT_TRUE(one.detected());
    EXPECT_LT(one.samples, 2000);
    for (const double k : {1e-100, -3.0, 1e100}) {
        const allan::Resolution r = detect_resolution(k * x);
        EXPECT_EQ(r.levels, one.levels);
        EXPECT_REL_NEAR(r.quantum, std::abs(k) * one.quantum, 1e-12);
    }
}

TEST(Resolution, FloatSeries) {
    const Eigen::VectorXf x = rounded(gaussian_white(4096, 5, 0.02), 0.01).cast<float>();
    ASSERT_TRUE(detect_resolution(x).detected());
    EXPECT_REL_NEAR(detect_resolution(x).quantum, 0.01, 0.01);
    EXPECT_FALSE(detect_resolution(gaussian_white(4096, 5, 0.02).cast<float>()).detected());
}

// Whether fit_auto tried a structure with quantization (FitResult::selection lists every one it tried).
bool tried_quant(const allan::FitResult& r) {
    return std::any_of(r.selection.begin(), r.selection.end(), [](const std::string& s) { return s.find("quant(") != std::string::npos; });
}

TEST(Resolution, AQuantisedSeriesMakesTheAutomaticFitTryQuantization) {
    // White plus random walk rounded to about its white sd: the curve falls at -1/2 only, so the gate alone
    // never admits quant (slope -1); the detected step does.
    const Eigen::VectorXd x = rounded(simulated("white(N=1) + rw(K=0.003)", 20000, 8), 1.0);
    const allan::Resolution r = detect_resolution(x);
    ASSERT_TRUE(r.detected());
    EXPECT_REL_NEAR(r.quantum, 1.0, 0.01);
    const allan::Curve curve = allan::overlapping_avar(x, 1.0, allan::TauGrid::per_decade(10));
    allan::FitOptions options;
    options.tau0 = 1.0;
    EXPECT_FALSE(tried_quant(allan::fit_auto(curve, options)));
    options.quantum = r.quantum;
    EXPECT_TRUE(tried_quant(allan::fit_auto(curve, options)));
}

// The levels found without sorting (buckets of half the merge distance) are exactly those of the sorted
// rule, for continuous, quantised-with-jitter and long-constant series, each dense enough for buckets.
TEST(Resolution, BucketedLevelsEqualTheSortedRule) {
    const Eigen::VectorXd noise = allan::test::gaussian_white(400000, 11);
    Eigen::VectorXd rounded = (noise * 10).array().round() / 10;
    rounded += 1e-11 * allan::test::gaussian_white(400000, 12);
    Eigen::VectorXd stretches = noise;
    for (Eigen::Index i = 0; i < stretches.size(); ++i) stretches(i) = std::floor(noise(i / 50) * 300) / 300;
    for (const Eigen::VectorXd* x : std::vector<const Eigen::VectorXd*>{&noise, &rounded, &stretches}) {
        const double low = x->minCoeff(), high = x->maxCoeff();
        const double merge = 1e-3 * (high - low);
        const std::vector<double> bucketed = allan::detail::resolution::bucketed_levels(*x, x->size(), low, high, merge);
        ASSERT_FALSE(bucketed.empty());
        std::vector<double> sorted(x->data(), x->data() + x->size());
        std::sort(sorted.begin(), sorted.end());
        EXPECT_EQ(bucketed, allan::detail::resolution::levels(sorted, merge));
    }
}

// Gaps at and around the merge distance and the bucket edges (a third of it), each level repeated so that
// the buckets are used, shuffled: the bucketed levels are the sorted rule's, at one thread and at three.
TEST(Resolution, BucketedLevelsEqualTheSortedRuleAtTheMergeDistance) {
    const double merge = 0.01;
    const double gaps[] = {merge,
                           std::nextafter(merge, 0.0),
                           std::nextafter(merge, 1.0),
                           merge * (1 - 1e-12),
                           merge * (1 + 1e-12),
                           merge / 3,
                           2 * merge / 3,
                           4 * merge / 3,
                           5 * merge / 3,
                           merge / 2,
                           1.5 * merge,
                           0.999 * merge,
                           1.001 * merge,
                           1e-9 * merge};
    std::mt19937_64 random(17);
    for (int trial = 0; trial < 20; ++trial) {
        std::vector<double> values{-3.7 + 0.001 * trial};
        std::uniform_int_distribution<std::size_t> pick(0, std::size(gaps) - 1);
        while (values.size() < 3000) values.push_back(values.back() + gaps[pick(random)]);
        const double span = values.back() - values.front();
        // Enough copies for the buckets; in the first trials enough samples for a set of buckets per thread.
        std::size_t copies = static_cast<std::size_t>(2 * span / (merge / 2) / static_cast<double>(values.size())) + 2;
        if (trial < 3) copies = std::max(copies, (std::size_t(1) << 20) / values.size() + 1);
        std::vector<double> samples;
        for (std::size_t c = 0; c < copies; ++c) samples.insert(samples.end(), values.begin(), values.end());
        std::shuffle(samples.begin(), samples.end(), random);
        const Eigen::Map<const Eigen::VectorXd> x(samples.data(), static_cast<Eigen::Index>(samples.size()));
        std::vector<double> sorted = samples;
        std::sort(sorted.begin(), sorted.end());
        const std::vector<double> expected = allan::detail::resolution::levels(sorted, merge);
        for (int threads : {1, 3}) {
            allan::ScopedThreads scoped(threads);
            const std::vector<double> bucketed =
                allan::detail::resolution::bucketed_levels(x, x.size(), sorted.front(), sorted.back(), merge);
            ASSERT_FALSE(bucketed.empty());
            EXPECT_EQ(bucketed, expected) << "trial " << trial << ", threads " << threads;
        }
    }
}

}  // namespace
