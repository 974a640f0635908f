// The simulator (simulate.hpp) against the exact Allan variances of the sampled processes (written here
// from docs/design.md §3, independently of models.hpp), with the library's own EDF bands, over several seeds.

#include <allan/detail/simulation_terms.hpp>
#include <allan/parallel.hpp>
#include <allan/simulate.hpp>
#include <allan/variance.hpp>

#include "support/matchers.hpp"

#include <boost/random/normal_distribution.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <functional>
#include <random>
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
    const double K = 3e-3, tau0 = 2.0;  // K²τ0(2m² + 1)/(6m), docs/design.md §3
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
                                // σ²(1−φ²)(m − 3φ − mφ² + 4φ^{m+1} − φ^{2m+1}) / (m²(1−φ)²(1−φ²)), docs/design.md §3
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

// The second-order Gauss–Markov process, against its exact sampled curve written here from docs/design.md §3's sum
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

TEST(Simulate, NormalsAreBoostsZigguratOnMt19937_64) {
    // docs/design.md §2 (raw words of std::mt19937_64, transformed by the library): the deviates are
    // Boost.Random's ziggurat driven by std::mt19937_64's words, so any platform with both reproduces them;
    // uniform() takes one word, 53 bits of it.
    std::mt19937_64 bits(1);
    boost::random::normal_distribution<double> ziggurat;
    allan::NormalGenerator g(1);
    for (int k = 0; k < 10000; ++k) ASSERT_EQ(g(), ziggurat(bits)) << "draw " << k;
    EXPECT_EQ(g.uniform(), (static_cast<double>(bits() >> 11) + 0.5) * 0x1.0p-53);
    EXPECT_EQ(g(), ziggurat(bits));
}

// Φ(x), the standard normal distribution function.
double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(Simulate, NormalsHaveTheFirstFourMomentsOfAStandardNormal) {
    // n = 4e6 draws of seed 2024: the sample mean, variance, skewness and excess kurtosis within 5 of their
    // standard errors under normality, √(1/n), √(2/n), √(6/n) and √(24/n) (Kendall & Stuart, vol. 1, §10.5).
    constexpr std::int64_t n = 4000000;
    allan::NormalGenerator g(2024);
    double s1 = 0, s2 = 0, s3 = 0, s4 = 0;
    for (std::int64_t k = 0; k < n; ++k) {
        const double x = g(), x2 = x * x;
        s1 += x, s2 += x2, s3 += x2 * x, s4 += x2 * x2;
    }
    const double nd = static_cast<double>(n), mean = s1 / nd;
    const double m2 = s2 / nd - mean * mean, m3 = s3 / nd - 3 * mean * s2 / nd + 2 * mean * mean * mean;
    const double m4 = s4 / nd - 4 * mean * s3 / nd + 6 * mean * mean * s2 / nd - 3 * mean * mean * mean * mean;
    EXPECT_NEAR(mean, 0.0, 5 * std::sqrt(1 / nd));
    EXPECT_NEAR(m2, 1.0, 5 * std::sqrt(2 / nd));
    EXPECT_NEAR(m3 / std::pow(m2, 1.5), 0.0, 5 * std::sqrt(6 / nd));
    EXPECT_NEAR(m4 / (m2 * m2) - 3, 0.0, 5 * std::sqrt(24 / nd));
}

TEST(Simulate, NormalsPassKolmogorovSmirnovAndTheirTailsHaveTheNormalFrequencies) {
    // Kolmogorov–Smirnov against Φ over n = 4e6 draws: √n·D below 1.95, the 0.1 % point of Kolmogorov's
    // distribution (1.949). Then the counts beyond ±3σ and ±4σ (the ziggurat's tail algorithm starts at
    // 3.44σ) and in each tail alone: binomial, within 5 standard deviations of n·p.
    constexpr std::int64_t n = 4000000;
    allan::NormalGenerator g(77);
    std::vector<double> x(static_cast<std::size_t>(n));
    for (double& v : x) v = g();
    std::sort(x.begin(), x.end());
    const double nd = static_cast<double>(n);
    double d = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const double f = normal_cdf(x[i]);
        d = std::max({d, static_cast<double>(i + 1) / nd - f, f - static_cast<double>(i) / nd});
    }
    EXPECT_LT(std::sqrt(nd) * d, 1.95);
    for (double t : {3.0, 4.0}) {
        const auto below = static_cast<double>(std::lower_bound(x.begin(), x.end(), -t) - x.begin());
        const auto above = static_cast<double>(x.end() - std::upper_bound(x.begin(), x.end(), t));
        const double p = normal_cdf(-t);  // each tail
        EXPECT_NEAR(below, nd * p, 5 * std::sqrt(nd * p * (1 - p))) << "below -" << t;
        EXPECT_NEAR(above, nd * p, 5 * std::sqrt(nd * p * (1 - p))) << "above " << t;
        EXPECT_NEAR(below + above, 2 * nd * p, 5 * std::sqrt(2 * nd * p * (1 - 2 * p))) << "beyond " << t;
    }
}

TEST(Simulate, FftSizeIsTheSmallestMultipleOfFourWithFactorsTwoThreeFive) {
    // Against a direct search: the first L >= n divisible by 4 whose other prime factors are 2, 3 and 5.
    const auto smooth = [](std::int64_t L) {
        if (L % 4 != 0) return false;
        for (std::int64_t p : {2, 3, 5})
            while (L % p == 0) L /= p;
        return L == 1;
    };
    for (std::int64_t n = 1; n <= 5000; ++n) {
        std::int64_t L = n;
        while (!smooth(L)) ++L;
        ASSERT_EQ(allan::detail::fft_size(n), L) << "n = " << n;
    }
    EXPECT_EQ(allan::detail::fft_size(1000000), 1000000);
    EXPECT_EQ(allan::detail::fft_size(1000001), 1012500);
}

TEST(Simulate, FlickerTransferIsKasdinsFilterAtTheDftFrequencies) {
    // (1 − e^{−iω})^{−1/2} evaluated with std::pow's principal branch, bin by bin.
    const std::int64_t L = 360;
    const std::vector<std::complex<double>> h = allan::detail::flicker_transfer(L);
    ASSERT_EQ(h.size(), static_cast<std::size_t>(L / 2 + 1));
    EXPECT_EQ(h[0], std::complex<double>(0.0));
    for (std::int64_t k = 1; k <= L / 2; ++k) {
        const double omega = 2 * kPi * static_cast<double>(k) / static_cast<double>(L);
        const std::complex<double> expected = std::pow(1.0 - std::exp(std::complex<double>(0, -omega)), -0.5);
        EXPECT_NEAR(std::abs(h[static_cast<std::size_t>(k)] - expected), 0.0, 1e-13 * std::abs(expected)) << "k = " << k;
    }
}

TEST(Simulate, FourStepInverseFftIsTheRealInverseDft) {
    // The flicker's real inverse FFT (four-step from 8192 points on) against Eigen's kissfft as one
    // transform, and at 12 points against the DFT sum itself: max error within 1e-14 of the largest value.
    for (std::int64_t L : {std::int64_t(12), std::int64_t(120), std::int64_t(8192), std::int64_t(9000), std::int64_t(1036800)}) {
        std::vector<std::complex<double>> X(static_cast<std::size_t>(L / 2 + 1));
        allan::NormalGenerator g(static_cast<std::uint64_t>(L));
        for (std::complex<double>& x : X) x = {g(), g()};
        X.front() = X.front().real(), X.back() = X.back().real();  // a real series' DC and Nyquist bins
        std::vector<double> four_step(static_cast<std::size_t>(L)), eigen(static_cast<std::size_t>(L));
        const allan::detail::FourStepTables tables(L);
        std::vector<std::complex<double>> packed = X;  // inverse() packs the spectrum in place
        allan::detail::FlickerFft(tables).inverse(packed.data(), four_step.data());
        Eigen::FFT<double> fft;
        fft.SetFlag(Eigen::FFT<double>::Unscaled);
        fft.inv(eigen.data(), X.data(), static_cast<Eigen::Index>(L));
        double largest = 0, error = 0;
        for (std::size_t i = 0; i < eigen.size(); ++i)
            largest = std::max(largest, std::abs(eigen[i])), error = std::max(error, std::abs(four_step[i] - eigen[i]));
        EXPECT_LE(error, 1e-14 * largest) << "L = " << L;
        if (L == 12)
            for (std::int64_t n = 0; n < L; ++n) {  // y_n = X_0 + X_{L/2}(−1)^n + 2 Re Σ_{0<k<L/2} X_k e^{2πink/L}
                double y = X.front().real() + X.back().real() * (n % 2 ? -1 : 1);
                for (std::int64_t k = 1; k < L / 2; ++k)
                    y += 2 * std::real(X[static_cast<std::size_t>(k)] * std::exp(std::complex<double>(0, 2 * kPi * static_cast<double>(n * k) / 12.0)));
                EXPECT_NEAR(four_step[static_cast<std::size_t>(n)], y, 1e-13) << "n = " << n;
            }
    }
}

TEST(Simulate, ACacheChangesNoBitWhateverTheThreadsAndLengths) {
    // One cache shared by 3 threads over series of two lengths (and a model with two flicker terms): each
    // series bitwise the one simulate() makes with a cache of its own.
    const Model m{{allan::WhiteNoise::from_density(1), allan::FlickerNoise::from_coefficient(2),
                   allan::GaussMarkov::from_sigma(10, 1), allan::FlickerNoise::from_coefficient(0.5)}};
    const std::int64_t lengths[] = {30000, 4097};
    allan::SimulationCache cache;
    std::vector<Eigen::VectorXd> shared(12);
    {
        const allan::ScopedThreads three(3);
        allan::parallel_for(12, [&](std::int64_t i) {
            shared[static_cast<std::size_t>(i)] = allan::simulate(m, 1.0, lengths[i % 2], 100 + static_cast<std::uint64_t>(i), cache);
        });
    }
    for (std::int64_t i = 0; i < 12; ++i)
        EXPECT_EQ(shared[static_cast<std::size_t>(i)], allan::simulate(m, 1.0, lengths[i % 2], 100 + static_cast<std::uint64_t>(i)))
            << "series " << i;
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
    // Eigen's FFT takes an int length: a flicker term is refused beyond 2^30 samples, before any allocation.
    EXPECT_THROW(allan::simulate(allan::FlickerNoise::from_coefficient(1), 1.0, (std::int64_t(1) << 30) + 1, 1), allan::invalid_argument);
}

}  // namespace
