// The simulator (simulate.hpp) against the exact Allan variances of the sampled processes (written here
// from DESIGN §3, independently of models.hpp), with the library's own EDF bands, over several seeds.

#include <allan/simulate.hpp>
#include <allan/variance.hpp>

#include "support/matchers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace {

using allan::Curve;
using allan::DataKind;
using allan::IntervalOptions;
using allan::Model;
using allan::TauGrid;
using allan::Term;

constexpr double kPi = 3.141592653589793;

// Every point of the simulated OADEV must hold the exact value inside its 99.9 % interval (the interval
// is the library's, from the identified noise type and the Greenhall EDF).
void expect_within_bands(const Term& term, double tau0, std::int64_t count,
                         const std::function<double(std::int64_t m)>& exact_avar, const std::string& name) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
        const Eigen::VectorXd y = allan::simulate(term, tau0, count, seed);
        const Curve c = allan::overlapping_avar(y, tau0, TauGrid::octave(), DataKind::rate, IntervalOptions::at(0.999));
        for (const allan::CurvePoint& p : c) {
            const double truth = std::sqrt(exact_avar(p.m));
            EXPECT_TRUE(p.ci_lo <= truth && truth <= p.ci_hi)
                << name << ", seed " << seed << ", m = " << p.m << ": exact " << truth << " not in [" << p.ci_lo << ", "
                << p.ci_hi << "], dev " << p.dev();
        }
    }
}

TEST(Simulate, WhiteNoiseMatchesItsExactCurve) {
    const double N = 0.02, tau0 = 0.5;  // N²/(m·τ0)
    expect_within_bands(allan::WhiteNoise::from_density(N), tau0, 20000,
                        [&](std::int64_t m) { return N * N / (static_cast<double>(m) * tau0); }, "white");
}

TEST(Simulate, RandomWalkMatchesItsExactDiscreteCurve) {
    const double K = 3e-3, tau0 = 2.0;  // K²τ0(2m² + 1)/(6m), DESIGN §3
    expect_within_bands(allan::RandomWalk::from_density(K), tau0, 20000,
                        [&](std::int64_t m) {
                            const double md = static_cast<double>(m);
                            return K * K * tau0 * (2 * md * md + 1) / (6 * md);
                        },
                        "rw");
}

TEST(Simulate, GaussMarkovMatchesTheExactAr1Curve) {
    // The paper's 50 Hz case has Tc of two samples: the discrete form is what a sampled series follows.
    for (double tc : {0.042, 5.0}) {
        const double sigma = 1.5, tau0 = 0.02, phi = std::exp(-tau0 / tc);
        expect_within_bands(allan::GaussMarkov::from_sigma(tc, sigma), tau0, 20000,
                            [&](std::int64_t m) {
                                // σ²(1−φ²)(m − 3φ − mφ² + 4φ^{m+1} − φ^{2m+1}) / (m²(1−φ)²(1−φ²)), DESIGN §3
                                const double md = static_cast<double>(m);
                                return sigma * sigma *
                                       (md - 3 * phi - md * phi * phi + 4 * std::pow(phi, md + 1) - std::pow(phi, 2 * md + 1)) /
                                       (md * md * (1 - phi) * (1 - phi));
                            },
                            "gm tc = " + std::to_string(tc));
    }
}

TEST(Simulate, QuantizationMatchesThreeQSquaredOverTauSquared) {
    const double Q = 0.1, tau0 = 1.0;  // exact for the sampled form at every m: 3Q²/τ²
    expect_within_bands(allan::Quantization::from_coefficient(Q), tau0, 20000,
                        [&](std::int64_t m) {
                            const double tau = static_cast<double>(m) * tau0;
                            return 3 * Q * Q / (tau * tau);
                        },
                        "quant");
}

TEST(Simulate, FlickerPlateauIsFlatOverTwoDecades) {
    // The mean OADEV of 5 series of 1e5 samples stays within 10 % of √(2 ln2/π)·B for τ from 10 to 1000 τ0.
    const double B = 0.7, plateau = B * std::sqrt(2 * std::log(2.0) / kPi);
    Eigen::VectorXd mean_dev;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        const Eigen::VectorXd y = allan::simulate(allan::FlickerNoise::from_coefficient(B), 1.0, 100000, seed);
        const Curve c = allan::overlapping_avar(y, 1.0, TauGrid::explicit_list({10, 30, 100, 300, 1000}),
                                                DataKind::rate, IntervalOptions::none());
        Eigen::VectorXd dev(static_cast<Eigen::Index>(c.size()));
        for (std::size_t i = 0; i < c.size(); ++i) dev(static_cast<Eigen::Index>(i)) = c[i].dev() / 5;
        mean_dev = seed == 1 ? dev : Eigen::VectorXd(mean_dev + dev);
    }
    for (Eigen::Index i = 0; i < mean_dev.size(); ++i) EXPECT_NEAR(mean_dev(i) / plateau, 1.0, 0.10) << "point " << i;
}

TEST(Simulate, RampIsExact) {
    const double R = -2.5e-3, tau0 = 0.1;
    const Curve c = allan::overlapping_avar(allan::simulate(allan::RateRamp::from_slope(R), tau0, 1000, 1), tau0,
                                            TauGrid::octave(), DataKind::rate, IntervalOptions::none());
    for (const allan::CurvePoint& p : c) EXPECT_REL_NEAR(p.avar, R * R * p.tau * p.tau / 2, 1e-9);
}

TEST(Simulate, SinusoidFollowsItsAllanCurve) {
    // f0 ≪ 1/τ0: the sampled curve is the continuous A²·sin⁴(πf0τ)/(πf0τ)² to within the sampling and
    // the finite record (100 periods): 3 % at the first hump.
    const double A = 2.0, f0 = 1e-3;
    const Curve c = allan::overlapping_avar(allan::simulate(allan::Sinusoid::from_amplitude(A, f0), 1.0, 100000, 4), 1.0,
                                            TauGrid::explicit_list({100, 250, 500}), DataKind::rate, IntervalOptions::none());
    for (const allan::CurvePoint& p : c) {
        const double x = kPi * f0 * p.tau, s = std::sin(x);
        EXPECT_REL_NEAR(p.avar, A * A * s * s * s * s / (x * x), 0.03) << "tau " << p.tau;
    }
}

// The second-order Gauss–Markov process, against its exact sampled curve written here from DESIGN §3's sum
// over R(k) = σ²e^{−ζu k}(cos(√(1−ζ²)uk) + ζ/√(1−ζ²)·sin(√(1−ζ²)uk)), u = ω₀τ0 (Brown & Hwang 2012, ch. 2).
double gm2_exact_avar(double sigma, double u, double zeta, std::int64_t m) {
    const double c = std::sqrt(1 - zeta * zeta);
    const auto R = [&](std::int64_t k) {
        const double x = u * static_cast<double>(k < 0 ? -k : k);
        return sigma * sigma * std::exp(-zeta * x) * (std::cos(c * x) + zeta / c * std::sin(c * x));
    };
    double sum = 0;
    for (std::int64_t k = -(m - 1); k <= m - 1; ++k) sum += static_cast<double>(m - (k < 0 ? -k : k)) * (R(k) - R(m + k));
    return sum / static_cast<double>(m * m);
}

TEST(Simulate, SecondOrderGaussMarkovMatchesItsExactCurve) {
    // Mean of the overlapping AVAR over S seeds against the exact value: |mean − exact| <= 4.5·sd/√S, sd the
    // sample standard deviation over the seeds (a t bound with S − 1 = 23 degrees of freedom; P ≈ 2e-4 per
    // point). Both a sampling of a few per period (ω₀τ0 = 1.5) and a smooth one (ω₀τ0 = 0.05).
    constexpr int S = 24;
    for (const auto& [u, zeta] : {std::pair<double, double>{0.05, 1 / std::sqrt(2.0)}, {1.5, 0.2}, {0.05, 0.95}}) {
        const double sigma = 30.0, w0 = 0.012, tau0 = u / w0;
        const allan::SecondOrderGaussMarkov g = allan::SecondOrderGaussMarkov::from_sigma(sigma, w0, zeta);
        const std::vector<std::int64_t> ms = {1, 2, 4, 8, 16, 32, 64, 256};
        std::vector<double> sum(ms.size(), 0.0), sum2(ms.size(), 0.0);
        for (int seed = 1; seed <= S; ++seed) {
            const Curve c = allan::overlapping_avar(allan::simulate(g, tau0, 20000, 700 + seed), tau0, TauGrid::explicit_list(ms),
                                                    DataKind::rate, IntervalOptions::none());
            ASSERT_EQ(c.size(), ms.size());
            for (std::size_t i = 0; i < ms.size(); ++i) {
                sum[i] += c[i].avar;
                sum2[i] += c[i].avar * c[i].avar;
            }
        }
        for (std::size_t i = 0; i < ms.size(); ++i) {
            const double mean = sum[i] / S, sd = std::sqrt((sum2[i] - S * mean * mean) / (S - 1));
            const double exact = gm2_exact_avar(sigma, u, zeta, ms[i]);
            EXPECT_LE(std::abs(mean - exact), 4.5 * sd / std::sqrt(static_cast<double>(S)))
                << "w0 tau0 = " << u << ", zeta = " << zeta << ", m = " << ms[i] << ": mean " << mean << ", exact " << exact << ", sd " << sd;
            EXPECT_REL_NEAR(mean, exact, 0.2) << "m = " << ms[i];  // and the bound is not vacuous
        }
    }
}

TEST(Simulate, SecondOrderGaussMarkovStartsStationary) {
    // Over S seeds: E[y0²] = E[y1²] = σ², E[y0·y1] = R(τ0), each within 4.5 standard errors (Var(y²) = 2σ⁴,
    // Var(y0·y1) = σ⁴ + R(τ0)², Gaussian).
    constexpr int S = 4000;
    const double sigma = 2.0, w0 = 3.0, zeta = 0.3, tau0 = 0.4;
    const allan::SecondOrderGaussMarkov g = allan::SecondOrderGaussMarkov::from_sigma(sigma, w0, zeta);
    const double c = std::sqrt(1 - zeta * zeta), x = w0 * tau0;
    const double r1 = sigma * sigma * std::exp(-zeta * x) * (std::cos(c * x) + zeta / c * std::sin(c * x));
    double s00 = 0, s11 = 0, s01 = 0;
    for (int seed = 0; seed < S; ++seed) {
        const Eigen::VectorXd y = allan::simulate(g, tau0, 2, 90000 + static_cast<std::uint64_t>(seed));
        s00 += y(0) * y(0) / S;
        s11 += y(1) * y(1) / S;
        s01 += y(0) * y(1) / S;
    }
    const double s4 = std::pow(sigma, 4);
    EXPECT_NEAR(s00, sigma * sigma, 4.5 * std::sqrt(2 * s4 / S));
    EXPECT_NEAR(s11, sigma * sigma, 4.5 * std::sqrt(2 * s4 / S));
    EXPECT_NEAR(s01, r1, 4.5 * std::sqrt((s4 + r1 * r1) / S));
    EXPECT_THROW(allan::simulate(allan::SecondOrderGaussMarkov::from_sigma(1.0, 1.0, 1.0), 1.0, 10, 1), allan::invalid_argument);
}

TEST(Simulate, SeedsReproduceAndDiffer) {
    const Model m{{allan::WhiteNoise::from_density(1), allan::FlickerNoise::from_coefficient(1),
                   allan::GaussMarkov::from_sigma(10, 1)}};
    const Eigen::VectorXd a = allan::simulate(m, 1.0, 5000, 42), b = allan::simulate(m, 1.0, 5000, 42);
    const Eigen::VectorXd c = allan::simulate(m, 1.0, 5000, 43);
    EXPECT_EQ(a, b);
    EXPECT_GT((a - c).norm(), 10.0);
    // Terms draw from their own streams: adding a term leaves the others' samples unchanged.
    const Model first_two{{m.terms[0], m.terms[1]}};
    const Eigen::VectorXd gm_alone = a - allan::simulate(first_two, 1.0, 5000, 42);
    const Model other_two{{allan::RandomWalk::from_density(5), allan::Quantization::from_coefficient(2), m.terms[2]}};
    const Model other_first{{other_two.terms[0], other_two.terms[1]}};
    EXPECT_LT((gm_alone - (allan::simulate(other_two, 1.0, 5000, 42) - allan::simulate(other_first, 1.0, 5000, 42))).norm(),
              1e-9);
}

TEST(Simulate, FirstSamplesOfAFixedSeedArePinned) {
    // The transform from raw mt19937_64 words is ours (DESIGN §2): these are the first deviates of seed 1
    // computed by hand from std::mt19937_64(1)'s first words with the polar method.
    std::mt19937_64 bits(1);
    auto uniform = [&] { return (static_cast<double>(bits() >> 11) + 0.5) * 0x1.0p-53; };
    double u, v, s;
    do {
        u = 2 * uniform() - 1;
        v = 2 * uniform() - 1;
        s = u * u + v * v;
    } while (s >= 1 || s == 0);
    const double scale = std::sqrt(-2 * std::log(s) / s);
    allan::detail::NormalGenerator g(1);
    EXPECT_EQ(g(), u * scale);
    EXPECT_EQ(g(), v * scale);
}

TEST(Simulate, BadArgumentsThrow) {
    const Term white = allan::WhiteNoise::from_density(1);
    EXPECT_THROW(allan::simulate(white, 0.0, 10, 1), allan::invalid_argument);
    EXPECT_THROW(allan::simulate(white, 1.0, 0, 1), allan::invalid_argument);
    // Refused before anything is allocated (8·2^40 bytes would end in std::bad_alloc, not a message).
    EXPECT_THROW(allan::simulate(white, 1.0, allan::max_simulation_count + 1, 1), allan::invalid_argument);
    EXPECT_EQ(allan::simulation_bytes(allan::Model{{white}}, 1000), 8000.0);
    EXPECT_THROW(allan::simulate(allan::WhiteNoise::from_density(-1), 1.0, 10, 1), allan::invalid_argument);
    EXPECT_THROW(allan::simulate(allan::GaussMarkov::from_sigma(0, 1), 1.0, 10, 1), allan::invalid_argument);
}

}  // namespace
