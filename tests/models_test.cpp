// Tests of the noise-model catalogue (models.hpp). Each closed form is checked against something the code
// does not use: the Allan integral of its PSD by quadrature, the autocovariance sum of docs/design.md §3 in long
// double, a brute-force covariance of cluster means, the published GM peak, and the limits.

#include <allan/models.hpp>
#include <allan/simulate.hpp>
#include <allan/term_traits.hpp>
#include <allan/variance.hpp>

#include "support/matchers.hpp"

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/minima.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace {

using allan::FlickerNoise;
using allan::GaussMarkov;
using allan::Model;
using allan::Quantization;
using allan::RandomWalk;
using allan::RateRamp;
using allan::SecondOrderGaussMarkov;
using allan::Sinusoid;
using allan::WhiteNoise;

constexpr double pi = 3.141592653589793238;

// ---------------------------------------------------------------------------------------------------------
// σ²(τ) = 2∫₀^f_max G(f)·sin⁴(πfτ)/(πfτ)² df by quadrature, in u = πfτ:
//   σ²(τ) = (2/(πτ)) ∫ G(u/(πτ))·sin⁴u/u² du.
// [0, π] is split geometrically (so a corner of G at small u is resolved), then one Gauss–Kronrod
// integral per half-period [kπ, (k+1)π] up to U = 1000π. With no cut-off the rest is the mean part
// (3/8)∫_U^∞ h(u) du, h = G/u²: the oscillating parts of sin⁴u = 3/8 − cos2u/2 + cos4u/8 contribute
// O(h'(U)) ≈ 1/(4U³) of the total for a flat G, below 1e-11.
double avar_from_psd(const std::function<double(double)>& G, double tau, double f_max = std::numeric_limits<double>::infinity()) {
    using boost::math::quadrature::gauss_kronrod;
    const double scale = 2.0 / (pi * tau);
    const auto integrand = [&](double u) {
        if (u == 0) return 0.0;
        const double s = std::sin(u);
        return scale * G(u / (pi * tau)) * s * s * s * s / (u * u);
    };
    const double u_end = std::isfinite(f_max) ? pi * tau * f_max : 1000.0 * pi;
    const auto piece = [&](double a, double b) { return gauss_kronrod<double, 31>::integrate(integrand, a, b, 8, 1e-11); };
    double sum = 0;
    // Geometric pieces of [0, min(π, u_end)]; below π·2^-50 the integrand's share is negligible.
    const double first = std::min(pi, u_end);
    for (int j = 50; j >= 1; --j) sum += piece(first * std::ldexp(1.0, -j), first * std::ldexp(1.0, -j + 1));
    for (double a = pi; a < u_end; a += pi) sum += piece(a, std::min(a + pi, u_end));
    if (!std::isfinite(f_max)) {
        const auto mean_tail = [&](double u) { return scale * G(u / (pi * tau)) * 0.375 / (u * u); };
        sum += gauss_kronrod<double, 31>::integrate(mean_tail, u_end, std::numeric_limits<double>::infinity(), 10, 1e-11);
    }
    return sum;
}

// σ²(m) = m⁻² Σ_{|k|<m} (m − |k|)(R(k) − R(m + k)), docs/design.md §3, summed in long double.
double avar_from_autocovariance(const std::function<long double(std::int64_t)>& R, std::int64_t m) {
    long double sum = 0;
    for (std::int64_t k = -(m - 1); k <= m - 1; ++k)
        sum += static_cast<long double>(m - (k < 0 ? -k : k)) * (R(k < 0 ? -k : k) - R(m + k < 0 ? -(m + k) : m + k));
    const long double md = static_cast<long double>(m);
    return static_cast<double>(sum / (md * md));
}

// ½·E[(ȳ₂ − ȳ₁)²] from the covariance C(i, j) of the samples 1 … 2m, by brute force: ȳ₂ − ȳ₁ = Σ c_i x_i.
double avar_from_sample_covariance(const std::function<long double(std::int64_t, std::int64_t)>& C, std::int64_t m) {
    const long double w = 1.0L / static_cast<long double>(m);
    long double sum = 0;
    for (std::int64_t i = 1; i <= 2 * m; ++i)
        for (std::int64_t j = 1; j <= 2 * m; ++j) {
            const long double ci = i <= m ? -w : w, cj = j <= m ? -w : w;
            sum += ci * cj * C(i, j);
        }
    return static_cast<double>(sum / 2);
}

const std::vector<double> taus = {1e-3, 1e-2, 0.1, 1.0, 3.0, 10.0, 100.0, 1e3, 1e4, 1e5};

// ---------------------------------------------------------------------------------------------------------
// 1. Continuous closed forms against the Allan integral of their own PSD.

// format_number: nine significant digits, as the library's messages write numbers.
TEST(ModelsFormat, NumbersInMessagesHaveNineSignificantDigits) {
    EXPECT_EQ(allan::format_number(0.0153), "0.0153");
    EXPECT_EQ(allan::format_number(1.5e-9), "1.5e-09");
    EXPECT_EQ(allan::format_number(1.0 / 3.0), "0.333333333");
    EXPECT_EQ(allan::format_number(123456789012.0), "1.23456789e+11");
}

// format_tau: whole seconds from 1000 s on, else four significant digits.
TEST(ModelsFormat, TausInMessagesAreWholeSecondsFromOneThousand) {
    EXPECT_EQ(allan::format_tau(0.02), "0.02");
    EXPECT_EQ(allan::format_tau(512), "512");
    EXPECT_EQ(allan::format_tau(0.123456), "0.1235");
    EXPECT_EQ(allan::format_tau(999.94), "999.9");
    EXPECT_EQ(allan::format_tau(4000), "4000");
    EXPECT_EQ(allan::format_tau(12589.25), "12589");
}

TEST(ModelsPsdIntegral, WhiteNoise) {
    const WhiteNoise w = WhiteNoise::from_density(3.9e-3);
    for (double tau : taus)
        EXPECT_REL_NEAR(allan::avar(w, tau), avar_from_psd([&](double f) { return allan::psd(w, f); }, tau), 1e-6)
            << "tau = " << tau;
}

TEST(ModelsPsdIntegral, RandomWalk) {
    const RandomWalk k = RandomWalk::from_density(2.5e-4);
    for (double tau : taus)
        EXPECT_REL_NEAR(allan::avar(k, tau), avar_from_psd([&](double f) { return allan::psd(k, f); }, tau), 1e-6)
            << "tau = " << tau;
}

TEST(ModelsPsdIntegral, FlickerIsFlatAtEveryTau) {
    // B²/(πf) with no cut-off: the integral is (2B²/π)∫₀^∞ sin⁴u/u³ du = 2B²ln2/π at every τ.
    const FlickerNoise b = FlickerNoise::from_coefficient(7.0e-3);
    for (double tau : taus)
        EXPECT_REL_NEAR(allan::avar(b, tau), avar_from_psd([&](double f) { return allan::psd(b, f); }, tau), 1e-6)
            << "tau = " << tau;
}

TEST(ModelsPsdIntegral, GaussMarkovAcrossDecadesOfTauOverTc) {
    for (double tc : {0.042, 175.4, 1240.0}) {
        const GaussMarkov g = GaussMarkov::from_sigma(tc, 9.1e-3);
        for (double tau : taus)
            EXPECT_REL_NEAR(allan::avar(g, tau), avar_from_psd([&](double f) { return allan::psd(g, f); }, tau), 1e-6)
                << "tc = " << tc << ", tau = " << tau;
    }
}

TEST(ModelsPsdIntegral, SinusoidIsTheIntegralOfItsLine) {
    // G = P·δ(f − f0) with P = A²/2 (spectral_line) makes the integral 2P·sin⁴(πf0τ)/(πf0τ)²; psd() carries
    // no density besides the line.
    const Sinusoid s = Sinusoid::from_amplitude(2.0e-3, 1.0 / 600.0);
    const allan::SpectralLine line = allan::spectral_line(s);
    EXPECT_EQ(line.f, s.f0);
    EXPECT_REL_NEAR(line.power, 0.5 * s.A * s.A, 1e-15);
    for (double tau : {1.0, 37.0, 150.0, 300.0, 450.0, 1234.5, 1e4}) {
        const double x = pi * line.f * tau;
        EXPECT_REL_NEAR(allan::avar(s, tau), 2.0 * line.power * std::pow(std::sin(x), 4) / (x * x), 1e-12) << "tau = " << tau;
    }
    EXPECT_NEAR(allan::avar(s, 600.0), 0.0, 1e-30);  // whole periods average out
    EXPECT_EQ(allan::psd(s, s.f0), 0.0);
}

TEST(ModelsPsdIntegral, QuantizationWithItsCutOff) {
    // G = 2Q²τ0(2πf)² on [0, 1/(2τ0)] gives σ² = (16Q²τ0/τ²)∫₀^{1/(2τ0)} sin⁴(πfτ) df
    //    = (3Q²/τ²)·[1 − (4/(3π))(τ0/τ)·sin(πτ/τ0) + (1/(6π))(τ0/τ)·sin(2πτ/τ0)],
    // so the asymptote 3Q²/τ² holds within (3/(2π))·τ0/τ at any τ ≫ τ0, and exactly at τ = m·τ0.
    const Quantization q = Quantization::from_coefficient(0.01 / std::sqrt(12.0));
    const double tau0 = 0.02;
    const auto G = [&](double f) { return allan::psd(q, f, tau0); };
    for (std::int64_t m : {1, 2, 7, 64, 1000}) {
        const double tau = static_cast<double>(m) * tau0;
        EXPECT_REL_NEAR(avar_from_psd(G, tau, 0.5 / tau0), allan::avar(q, tau), 1e-6) << "m = " << m;
    }
    for (double ratio : {100.5, 250.25, 1000.5, 4000.75}) {
        const double tau = ratio * tau0;
        const double tolerance = 3.0 / (2.0 * pi) / ratio;
        const double integral = avar_from_psd(G, tau, 0.5 / tau0);
        EXPECT_REL_NEAR(integral, allan::avar(q, tau), tolerance) << "tau/tau0 = " << ratio;
        const double exact = 1.0 - 4.0 / (3.0 * pi) / ratio * std::sin(pi * ratio) + 1.0 / (6.0 * pi) / ratio * std::sin(2.0 * pi * ratio);
        EXPECT_REL_NEAR(integral, allan::avar(q, tau) * exact, 1e-6) << "tau/tau0 = " << ratio;
    }
    EXPECT_EQ(allan::psd(q, 0.5 / tau0 * 1.0001, tau0), 0.0);
    EXPECT_REL_NEAR(allan::psd(q, 1.0, tau0), 2.0 * q.Q * q.Q * tau0 * 4.0 * pi * pi, 1e-15);
}

TEST(ModelsPsdIntegral, RatesAtOneHertzFollowDesign) {
    // docs/design.md §2 levels at f = 1/(2π) Hz, where (2πf) = 1.
    const double f = 1.0 / (2.0 * pi);
    EXPECT_REL_NEAR(allan::psd(WhiteNoise{2.0}, f), 8.0, 1e-15);
    EXPECT_REL_NEAR(allan::psd(RandomWalk{2.0}, f), 8.0, 1e-15);
    EXPECT_REL_NEAR(allan::psd(FlickerNoise{2.0}, f), 8.0, 1e-15);
    EXPECT_REL_NEAR(allan::psd(GaussMarkov{1.0, 2.0}, f), 8.0, 1e-15);
}

// ---------------------------------------------------------------------------------------------------------
// 2. Discrete forms against the autocovariance sum (stationary terms) or brute force (RW, ramp).

const std::vector<std::int64_t> cluster_sizes = {1, 2, 3, 5, 10, 24, 64, 100, 333, 1000};

TEST(ModelsDiscrete, WhiteAgainstAutocovarianceSum) {
    const WhiteNoise w = WhiteNoise::from_density(1.5e-3);
    for (double tau0 : {0.02, 1.0, 30.0}) {
        const long double r0 = static_cast<long double>(w.N) * w.N / tau0;
        for (std::int64_t m : cluster_sizes)
            EXPECT_REL_NEAR(allan::avar_discrete(w, m, tau0),
                            avar_from_autocovariance([&](std::int64_t k) { return k == 0 ? r0 : 0.0L; }, m), 1e-10)
                << "tau0 = " << tau0 << ", m = " << m;
    }
}

TEST(ModelsDiscrete, GaussMarkovAgainstAutocovarianceSum) {
    // R(k) = σ²φ^k; the paper's 50 Hz GM (τ0/Tc = 0.48) down to τ0/Tc = 1e-4, where the closed form
    // would lose 12 digits without its series (the sum in long double loses at most ~5).
    for (double ratio : {1e-4, 1e-3, 0.02, 0.476, 1.0, 5.0, 40.0}) {
        const GaussMarkov g = GaussMarkov::from_sigma(1.0 / ratio, 9.1e-3);
        const long double phi = std::exp(-static_cast<long double>(ratio));
        const auto R = [&](std::int64_t k) { return static_cast<long double>(g.sigma) * g.sigma * std::pow(phi, static_cast<long double>(k)); };
        for (std::int64_t m : cluster_sizes)
            EXPECT_REL_NEAR(allan::avar_discrete(g, m, 1.0), avar_from_autocovariance(R, m), 1e-10)
                << "tau0/tc = " << ratio << ", m = " << m;
    }
}

TEST(ModelsDiscrete, QuantizationAgainstAutocovarianceSum) {
    // y_k = (θ_{k+1} − θ_k)/τ0, θ white of variance Q²: R(0) = 2Q²/τ0², R(±1) = −Q²/τ0².
    const Quantization q = Quantization::from_coefficient(2.0e-3);
    for (double tau0 : {0.02, 1.0}) {
        const long double unit = static_cast<long double>(q.Q) * q.Q / (static_cast<long double>(tau0) * tau0);
        const auto R = [&](std::int64_t k) { return k == 0 ? 2.0L * unit : k == 1 ? -unit : 0.0L; };
        for (std::int64_t m : cluster_sizes)
            EXPECT_REL_NEAR(allan::avar_discrete(q, m, tau0), avar_from_autocovariance(R, m), 1e-10)
                << "tau0 = " << tau0 << ", m = " << m;
    }
}

TEST(ModelsDiscrete, SinusoidAgainstAutocovarianceSum) {
    // Random phase: R(k) = (A²/2)·cos(2πf0kτ0); frequencies below and above Nyquist (aliased).
    const double tau0 = 1.0;
    for (double f0 : {1.0 / 600.0, 0.0123, 0.31, 0.77, 1.37}) {
        const Sinusoid s = Sinusoid::from_amplitude(3.0e-3, f0);
        const auto R = [&](std::int64_t k) {
            return 0.5L * s.A * s.A * std::cos(2.0L * 3.14159265358979323846264L * f0 * tau0 * static_cast<long double>(k));
        };
        for (std::int64_t m : cluster_sizes) {
            const double expected = avar_from_autocovariance(R, m);
            // Near a zero of sin(πf0mτ0) the sum itself cancels: compare at the scale of A².
            EXPECT_NEAR(allan::avar_discrete(s, m, tau0), expected, 1e-10 * std::max(std::abs(expected), 1e-6 * s.A * s.A))
                << "f0 = " << f0 << ", m = " << m;
        }
    }
    // f0·τ0 an integer: every sample is the same value, so the Allan variance is 0.
    EXPECT_EQ(allan::avar_discrete(Sinusoid{1.0, 2.0}, 7, 0.5), 0.0);
}

TEST(ModelsDiscrete, RandomWalkAgainstCovarianceOfClusterMeans) {
    // x_i = Σ_{j≤i} w_j, Var w = K²τ0: Cov(x_i, x_j) = K²τ0·min(i, j).
    const RandomWalk k = RandomWalk::from_density(2.5e-4);
    for (double tau0 : {0.02, 1.0}) {
        const long double step = static_cast<long double>(k.K) * k.K * tau0;
        const auto C = [&](std::int64_t i, std::int64_t j) { return step * static_cast<long double>(std::min(i, j)); };
        for (std::int64_t m : {1, 2, 3, 5, 10, 24, 64, 100, 200})
            EXPECT_REL_NEAR(allan::avar_discrete(k, m, tau0), avar_from_sample_covariance(C, m), 1e-10)
                << "tau0 = " << tau0 << ", m = " << m;
    }
}

TEST(ModelsDiscrete, GaussMarkovAgainstCovarianceOfClusterMeans) {
    // The same brute force for a stationary term, a second check independent of the autocovariance sum of
    // docs/design.md §3.
    const GaussMarkov g = GaussMarkov::from_sigma(0.042, 2.0);
    const long double phi = std::exp(-0.02L / 0.042L);
    const auto C = [&](std::int64_t i, std::int64_t j) { return 4.0L * std::pow(phi, static_cast<long double>(i > j ? i - j : j - i)); };
    for (std::int64_t m : {1, 2, 3, 10, 50})
        EXPECT_REL_NEAR(allan::avar_discrete(g, m, 0.02), avar_from_sample_covariance(C, m), 1e-10) << "m = " << m;
}

TEST(ModelsDiscrete, RampFromItsClusterMeans) {
    // y_k = R·τ0·k + c, evaluated directly: two adjacent cluster means, half their squared difference.
    const RateRamp r = RateRamp::from_slope(-3.0e-5);
    for (double tau0 : {0.02, 1.0}) {
        for (std::int64_t m : {1, 2, 5, 64, 1000}) {
            for (std::int64_t start : {0, 17, 12345}) {
                long double first = 0, second = 0;
                for (std::int64_t i = 0; i < m; ++i) {
                    first += 5.0L + static_cast<long double>(r.R) * tau0 * static_cast<long double>(start + i);
                    second += 5.0L + static_cast<long double>(r.R) * tau0 * static_cast<long double>(start + m + i);
                }
                const long double d = (second - first) / static_cast<long double>(m);
                EXPECT_REL_NEAR(allan::avar_discrete(r, m, tau0), static_cast<double>(d * d / 2), 1e-10)
                    << "tau0 = " << tau0 << ", m = " << m << ", start = " << start;
            }
        }
    }
}

TEST(ModelsDiscrete, FlickerIsTheKasdinWalterProcess) {
    // m = 1: ∫₀^{π/2} sin x dx = 1, so σ² = 2B²/π exactly; large m: the continuous plateau 2B²ln2/π.
    const double B = 0.7;
    EXPECT_REL_NEAR(allan::avar_discrete(FlickerNoise{B}, 1, 1.0), 2 * B * B / pi, 1e-9);
    EXPECT_REL_NEAR(allan::avar_discrete(FlickerNoise{B}, 200, 1.0), 2 * B * B * std::log(2.0) / pi, 1e-4);
    EXPECT_TRUE(allan::has_discrete_avar(FlickerNoise{B}));
    // Against the sampled-series Allan integral of Kasdin & Walter's PSD B²τ0/sin(πfτ0), written in f and
    // integrated adaptively (Gauss–Kronrod), at τ0 = 0.5 s.
    const double tau0 = 0.5;
    for (std::int64_t m : {2, 3, 17, 100}) {
        const double md = static_cast<double>(m);
        const auto integrand = [&](double f) {
            const double s1 = std::sin(pi * f * tau0), sm = std::sin(pi * f * md * tau0);
            return f > 0 ? B * B * tau0 / s1 * 2 * std::pow(sm, 4) / (md * md * s1 * s1) : 0.0;
        };
        const double expected = boost::math::quadrature::gauss_kronrod<double, 61>::integrate(integrand, 0.0, 0.5 / tau0, 20, 1e-13);
        EXPECT_REL_NEAR(allan::avar_discrete(FlickerNoise{B}, m, tau0), expected, 1e-7) << "m = " << m;
    }
    // Against the simulator: the mean OADEV² at m = 1, 2, 4 over 10 series of 1e5 samples, within 3 % (the
    // standard error of that mean is under 0.5 % at these m).
    for (std::int64_t m : {1, 2, 4}) {
        double mean = 0;
        for (std::uint64_t seed = 1; seed <= 10; ++seed)
            mean += allan::overlapping_avar(allan::simulate(FlickerNoise::from_coefficient(B), 1.0, 100000, 500 + seed), 1.0,
                                            allan::TauGrid::explicit_list({m}), allan::DataKind::rate, allan::IntervalOptions::none())[0]
                        .avar /
                    10;
        EXPECT_REL_NEAR(mean, allan::avar_discrete(FlickerNoise{B}, m, 1.0), 0.03) << "m = " << m;
    }
    // A model with flicker has its discrete sum too.
    const Model with_flicker{{WhiteNoise{1.0}, FlickerNoise{B}}};
    EXPECT_REL_NEAR(allan::avar_discrete(with_flicker, 4, 1.0), 0.25 + allan::avar_discrete(FlickerNoise{B}, 4, 1.0), 1e-15);
}

TEST(ModelsDiscrete, TendsToTheContinuousFormsForShortSamples) {
    // White, quantization and ramp are the same at τ = mτ0; RW differs by 1/(2m²); the sinusoid by
    // O((πf0τ0)²).
    EXPECT_REL_NEAR(allan::avar_discrete(WhiteNoise{2.0}, 8, 0.5), allan::avar(WhiteNoise{2.0}, 4.0), 1e-15);
    EXPECT_REL_NEAR(allan::avar_discrete(Quantization{2.0}, 8, 0.5), allan::avar(Quantization{2.0}, 4.0), 1e-15);
    EXPECT_REL_NEAR(allan::avar_discrete(RateRamp{2.0}, 8, 0.5), allan::avar(RateRamp{2.0}, 4.0), 1e-15);
    EXPECT_REL_NEAR(allan::avar_discrete(RandomWalk{2.0}, 1000, 0.01), allan::avar(RandomWalk{2.0}, 10.0), 1.0 / (2e6) * 1.0001);
    const Sinusoid s{1.0, 0.01};
    EXPECT_REL_NEAR(allan::avar_discrete(s, 3700, 0.01), allan::avar(s, 37.0), 2.0 * std::pow(pi * 0.01 * 0.01, 2));
}

// ---------------------------------------------------------------------------------------------------------
// 3. Gauss–Markov limits and the read-off constants of docs/design.md §3.

TEST(ModelsGaussMarkov, ShortTauIsARandomWalkWithKEqualToQ) {
    // σ²(T)/σ² = 2x/3 − x²/2 + …, x = T/Tc: relative distance from q²T/3 is 3x/4 + O(x²).
    const GaussMarkov g = GaussMarkov::from_sigma(175.4, 9.1e-3);
    const RandomWalk k = RandomWalk::from_density(g.q());
    for (double x : {1e-12, 1e-9, 1e-6, 1e-4, 1e-3}) {
        const double T = x * g.tc;
        EXPECT_REL_NEAR(allan::avar(g, T), allan::avar(k, T), 0.75 * x * 1.01 + 1e-15) << "T/Tc = " << x;
        EXPECT_REL_NEAR(allan::avar(g, T), allan::avar(k, T) * (1.0 - 0.75 * x), 0.36 * x * x + 1e-15) << "T/Tc = " << x;
    }
    // Across the switch from the series to the closed form the curve is continuous to rounding.
    EXPECT_REL_NEAR(allan::avar(g, 0.5 * g.tc * (1 - 1e-15)), allan::avar(g, 0.5 * g.tc), 1e-13);
}

TEST(ModelsGaussMarkov, LongTauIsWhiteWithNEqualToQTc) {
    // σ²(T) = (qTc)²/T·(1 − 3/(2x) + O(e^{−x}/x)).
    const GaussMarkov g = GaussMarkov::from_sigma(124.7, 2.8e-3);
    const WhiteNoise w = WhiteNoise::from_density(g.q() * g.tc);
    for (double x : {1e2, 1e3, 1e5, 1e8, 1e12}) {
        const double T = x * g.tc;
        EXPECT_REL_NEAR(allan::avar(g, T), allan::avar(w, T), 1.5 / x * 1.01) << "T/Tc = " << x;
        EXPECT_REL_NEAR(allan::avar(g, T), allan::avar(w, T) * (1.0 - 1.5 / x), 1e-13) << "T/Tc = " << x;
    }
}

TEST(ModelsGaussMarkov, AdevPeaksAt1Point8926TcWith0Point6174Sigma) {
    const GaussMarkov g = GaussMarkov::from_sigma(840.0, 3.3e-3);
    const auto minus_adev = [&](double T) { return -std::sqrt(allan::avar(g, T)); };
    const std::pair<double, double> peak = boost::math::tools::brent_find_minima(minus_adev, 0.1 * g.tc, 10.0 * g.tc, std::numeric_limits<double>::digits / 2);
    EXPECT_NEAR(peak.first / g.tc, 1.8926, 5e-5);
    EXPECT_NEAR(-peak.second / g.sigma, 0.6174, 5e-5);
    // The read-off rule of Table 1 / docs/design.md §3 recovers the term from the peak.
    EXPECT_NEAR(peak.first / 1.89, g.tc, 2e-3 * g.tc);
    EXPECT_NEAR(-peak.second / 0.6174, g.sigma, 1e-4 * g.sigma);
}

TEST(ModelsGaussMarkov, DiscreteTendsToContinuousForShortSamples) {
    // With x = τ0/Tc the sampled curve differs from the continuous one by ≈ 1/(2m²) + x²/12 relative.
    for (double x : {1e-2, 1e-3, 1e-4}) {
        const GaussMarkov g = GaussMarkov::from_sigma(100.0, 9.3e-3);
        const double tau0 = x * g.tc;
        for (std::int64_t m : {10, 100, 1000, 10000, 100000, 1000000}) {
            const double md = static_cast<double>(m);
            EXPECT_REL_NEAR(allan::avar_discrete(g, m, tau0), allan::avar(g, md * tau0), 1.0 / (md * md) + x * x / 6.0)
                << "tau0/tc = " << x << ", m = " << m;
        }
    }
}

TEST(ModelsGaussMarkov, DiscreteLimits) {
    // m = 1: ½E[(y₁ − y₀)²] = σ²(1 − φ). τ0 ≫ Tc: independent samples of variance σ².
    const GaussMarkov g = GaussMarkov::from_sigma(0.042, 1.0);
    EXPECT_REL_NEAR(allan::avar_discrete(g, 1, 0.02), -std::expm1(-0.02 / 0.042), 1e-14);
    EXPECT_REL_NEAR(allan::avar_discrete(g, 1, 1e-9), -std::expm1(-1e-9 / 0.042), 1e-14);
    EXPECT_REL_NEAR(allan::avar_discrete(g, 8, 100.0), 1.0 / 8.0, 1e-14);
}

// ---------------------------------------------------------------------------------------------------------
// 4. Conversions, models, names and bad parameters.

TEST(ModelsConversions, RoundTrips) {
    const GaussMarkov g = GaussMarkov::from_sigma(175.4, 9.1e-3);
    EXPECT_REL_NEAR(GaussMarkov::from_q(g.tc, g.q()).sigma, g.sigma, 1e-15);
    EXPECT_REL_NEAR(g.q(), g.sigma * std::sqrt(2.0 / g.tc), 1e-15);
    EXPECT_REL_NEAR(GaussMarkov::from_q(2.0, 3.0).sigma, 3.0, 1e-15);  // σ = q·√(Tc/2)
    EXPECT_REL_NEAR(GaussMarkov::from_q(2.0, 3.0).q(), 3.0, 1e-15);

    const WhiteNoise w = WhiteNoise::from_sample_std(0.004, 0.02);
    EXPECT_REL_NEAR(w.N, 0.004 * std::sqrt(0.02), 1e-15);
    EXPECT_REL_NEAR(w.sample_std(0.02), 0.004, 1e-15);
    EXPECT_REL_NEAR(WhiteNoise::from_sample_std(w.sample_std(1.0), 1.0).N, w.N, 1e-15);
    // A white series of sample std s: its discrete AVAR at m = 1 is s².
    EXPECT_REL_NEAR(allan::avar_discrete(w, 1, 0.02), 0.004 * 0.004, 1e-14);

    const RandomWalk k = RandomWalk::from_increment_std(1e-4, 0.02);
    EXPECT_REL_NEAR(k.K, 1e-4 / std::sqrt(0.02), 1e-15);
    EXPECT_REL_NEAR(k.increment_std(0.02), 1e-4, 1e-15);
    EXPECT_REL_NEAR(RandomWalk::from_increment_std(k.increment_std(5.0), 5.0).K, k.K, 1e-15);
}

TEST(ModelsConversions, BadParametersThrow) {
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    EXPECT_THROW(GaussMarkov::from_q(0.0, 1.0), allan::invalid_argument);
    EXPECT_THROW(GaussMarkov::from_q(-1.0, 1.0), allan::invalid_argument);
    EXPECT_THROW(GaussMarkov::from_q(1.0, -1.0), allan::invalid_argument);
    EXPECT_THROW(((void)GaussMarkov{0.0, 1.0}.q()), allan::invalid_argument);
    EXPECT_THROW(WhiteNoise::from_sample_std(1.0, 0.0), allan::invalid_argument);
    EXPECT_THROW(WhiteNoise::from_sample_std(-1.0, 1.0), allan::invalid_argument);
    EXPECT_THROW(((void)WhiteNoise{1.0}.sample_std(nan)), allan::invalid_argument);
    EXPECT_THROW(RandomWalk::from_increment_std(1.0, -2.0), allan::invalid_argument);
    EXPECT_THROW(((void)RandomWalk{1.0}.increment_std(0.0)), allan::invalid_argument);

    // Arguments.
    EXPECT_THROW(((void)allan::avar(WhiteNoise{1.0}, 0.0)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::avar(WhiteNoise{1.0}, -1.0)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::avar(FlickerNoise{1.0}, inf)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::avar_discrete(WhiteNoise{1.0}, 0, 1.0)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::avar_discrete(RandomWalk{1.0}, 4, 0.0)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::avar_discrete(Model{{WhiteNoise{1.0}}}, -3, 1.0)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::psd(WhiteNoise{1.0}, 0.0)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::psd(Quantization{1.0}, 1.0, -1.0)), allan::invalid_argument);
    // Term parameters (terms may be aggregate-initialised, so every function checks them).
    EXPECT_THROW(((void)allan::avar(GaussMarkov{0.0, 1.0}, 1.0)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::avar(GaussMarkov{1.0, -1.0}, 1.0)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::avar_discrete(GaussMarkov{-5.0, 1.0}, 2, 1.0)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::avar(WhiteNoise{-1.0}, 1.0)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::avar(RandomWalk{nan}, 1.0)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::avar(Quantization{-1.0}, 1.0)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::avar(RateRamp{inf}, 1.0)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::avar(Sinusoid{1.0, -1.0}, 1.0)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::psd(FlickerNoise{-1.0}, 1.0)), allan::invalid_argument);
    // No PSD: a ramp; quantization without tau0.
    EXPECT_THROW(((void)allan::psd(RateRamp{1.0}, 1.0)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::psd(Quantization{1.0}, 1.0)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::psd(Model{{WhiteNoise{1.0}, RateRamp{1.0}}}, 1.0)), allan::invalid_argument);
    EXPECT_THROW(((void)allan::psd(Model{{WhiteNoise{1.0}, Quantization{1.0}}}, 1.0)), allan::invalid_argument);
    try {
        (void)allan::avar(GaussMarkov{-2.0, 1.0}, 1.0);
    } catch (const allan::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("tc"), std::string::npos) << e.what();
    }
}

TEST(ModelsModel, SumsItsTerms) {
    // The paper's DGPS Up model (Table 3) plus one of every other term, against the formulas written out.
    const double N = 3.9e-3, tc1 = 175.4, s1 = 9.1e-3, tc2 = 1240.0, s2 = 9.3e-3;
    const double Q = 1e-4, B = 2e-3, K = 1e-5, R = 1e-7, A = 1e-3, f0 = 1.0 / 86.0;
    const Model model{{WhiteNoise{N}, GaussMarkov{tc1, s1}, GaussMarkov{tc2, s2}, Quantization{Q}, FlickerNoise{B},
                       RandomWalk{K}, RateRamp{R}, Sinusoid{A, f0}}};
    // Table 1 as printed, in long double: at T/Tc = 1/1240 it cancels to ~1e-10 (double would keep ~1e-7).
    const auto gm = [](double T, double tc, double s) {
        const long double Tl = T, tl = tc, q2 = 2.0L * s * s / tl;
        return static_cast<double>(q2 * tl * tl / Tl *
                                   (1.0L - tl / (2.0L * Tl) * (3.0L - 4.0L * std::exp(-Tl / tl) + std::exp(-2.0L * Tl / tl))));
    };
    for (double T : {1.0, 10.0, 100.0, 1000.0, 1e4}) {
        const double x = pi * f0 * T;
        const double expected = N * N / T + gm(T, tc1, s1) + gm(T, tc2, s2) + 3.0 * Q * Q / (T * T) +
                                2.0 * B * B * std::log(2.0) / pi + K * K * T / 3.0 + R * R * T * T / 2.0 +
                                A * A * std::pow(std::sin(x), 4) / (x * x);
        EXPECT_REL_NEAR(allan::avar(model, T), expected, 1e-9) << "T = " << T;
    }
    EXPECT_EQ(allan::avar(Model{}, 1.0), 0.0);

    const Model stationary{{WhiteNoise{N}, GaussMarkov{tc1, s1}, Sinusoid{A, f0}, Quantization{Q}}};
    for (double f : {1e-4, 1e-2, 0.4})
        EXPECT_REL_NEAR(allan::psd(stationary, f, 1.0),
                        2.0 * N * N + 4.0 * s1 * s1 * tc1 / (1.0 + std::pow(2.0 * pi * f * tc1, 2)) +
                            2.0 * Q * Q * 1.0 * std::pow(2.0 * pi * f, 2),
                        1e-14)
            << "f = " << f;
    const std::vector<allan::SpectralLine> lines = allan::spectral_lines(model);
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_EQ(lines[0].f, f0);
    EXPECT_REL_NEAR(lines[0].power, A * A / 2.0, 1e-15);

    const Model sampled{{WhiteNoise{N}, GaussMarkov{0.042, s1}, RandomWalk{K}, RateRamp{R}, Quantization{Q}, Sinusoid{A, f0}}};
    for (std::int64_t m : {1, 3, 50}) {
        double expected = 0;
        for (const allan::Term& t : sampled.terms) expected += allan::avar_discrete(t, m, 0.02);
        EXPECT_REL_NEAR(allan::avar_discrete(sampled, m, 0.02), expected, 1e-15);
    }
    EXPECT_REL_NEAR(allan::avar_discrete(allan::Term{WhiteNoise{N}}, 4, 0.5), N * N / 2.0, 1e-15);
}

TEST(ModelsModel, ScaledIsTheModelOfTheScaledSeries) {
    // AVAR and PSD are quadratic in the data: the model of k·y has k² times every curve (m → mm: k = 1000),
    // and its correlation time and frequency stay.
    const double k = 1000.0;
    const Model model{{WhiteNoise{1.5e-3}, GaussMarkov{124.7, 2.8e-3}, Quantization{1e-4}, FlickerNoise{2e-3},
                       RandomWalk{1e-5}, RateRamp{1e-7}, Sinusoid{1e-3, 1.0 / 86.0}}};
    const Model mm = allan::scaled(model, k);
    for (double T : {0.5, 3.0, 100.0, 5000.0}) EXPECT_REL_NEAR(allan::avar(mm, T), k * k * allan::avar(model, T), 1e-14);
    const Model stationary{{model.terms[0], model.terms[1], model.terms[2], model.terms[3]}};
    EXPECT_REL_NEAR(allan::psd(allan::scaled(stationary, -k), 0.01, 1.0), k * k * allan::psd(stationary, 0.01, 1.0), 1e-14);
    EXPECT_EQ(std::get<GaussMarkov>(mm.terms[1]).tc, 124.7);
    EXPECT_EQ(std::get<Sinusoid>(mm.terms[6]).f0, 1.0 / 86.0);
}

TEST(ModelsModel, ContinuousSpectrumLeavesOutRampsAndLines) {
    // A ramp has no PSD and a sinusoid is a line: what remains has psd() = the sum written out.
    const double N = 2e-3, tc = 50.0, s = 1e-2, K = 1e-5;
    const Model all{{WhiteNoise{N}, RateRamp{1e-6}, GaussMarkov{tc, s}, Sinusoid{1e-3, 0.01}, RandomWalk{K}}};
    const Model c = allan::continuous_spectrum(all);
    ASSERT_EQ(c.terms.size(), 3u);
    for (double f : {1e-3, 0.1})
        EXPECT_REL_NEAR(allan::psd(c, f),
                        2 * N * N + 4 * s * s * tc / (1 + std::pow(2 * pi * f * tc, 2)) + 2 * K * K / std::pow(2 * pi * f, 2), 1e-14);
}

TEST(ModelsModel, TermNamesAreTheSpecNames) {
    EXPECT_EQ(allan::term_name(WhiteNoise{}), "white");
    EXPECT_EQ(allan::term_name(FlickerNoise{}), "flicker");
    EXPECT_EQ(allan::term_name(RandomWalk{}), "rw");
    EXPECT_EQ(allan::term_name(GaussMarkov{}), "gm");
    EXPECT_EQ(allan::term_name(Quantization{}), "quant");
    EXPECT_EQ(allan::term_name(RateRamp{}), "ramp");
    EXPECT_EQ(allan::term_name(Sinusoid{}), "sine");
    EXPECT_EQ(allan::term_name(SecondOrderGaussMarkov{}), "gm2");
}

// ---------------------------------------------------------------------------------------------------------
// 5. The second-order Gauss–Markov term, against a reference written here from its definition: the
// autocovariance of the oscillator (Brown & Hwang 2012, ch. 2) in long double, and its PSD by quadrature.

const double inv_sqrt2 = std::sqrt(0.5);  // 1/√2 correctly rounded (1.0/std::sqrt(2.0) is an ulp below)

// R(t) = σ²e^{−ζω₀|t|}(cos ω_d t + ζ/√(1−ζ²)·sin ω_d|t|), in long double.
long double gm2_reference_R(const SecondOrderGaussMarkov& g, long double t) {
    const long double z = g.zeta, c = std::sqrt(1.0L - z * z), u = static_cast<long double>(g.w0) * std::abs(t);
    return static_cast<long double>(g.sigma) * g.sigma * std::exp(-z * u) * (std::cos(c * u) + z / c * std::sin(c * u));
}

TEST(ModelsGm2, ContinuousAgainstTheAllanIntegralOfItsPsd) {
    for (double zeta : {0.2, inv_sqrt2, 0.95}) {
        const SecondOrderGaussMarkov g = SecondOrderGaussMarkov::from_sigma(30.0, 0.012, zeta);
        for (double u : {0.01, 0.1, 0.5, 1.0, 2.0, 2.9395, 5.0, 10.0, 100.0, 1000.0}) {
            const double tau = u / g.w0;
            EXPECT_REL_NEAR(allan::avar(g, tau), avar_from_psd([&](double f) { return allan::psd(g, f); }, tau), 1e-6)
                << "zeta = " << zeta << ", w0 tau = " << u;
        }
    }
}

TEST(ModelsGm2, PsdIntegratesToTheVarianceAndIsTheFourierTransformOfR) {
    using boost::math::quadrature::gauss_kronrod;
    for (double zeta : {0.2, inv_sqrt2, 0.95}) {
        const SecondOrderGaussMarkov g = SecondOrderGaussMarkov::from_sigma(2.5, 3.0, zeta);
        const double f0 = g.w0 / (2 * pi);
        const auto G = [&](double f) { return f > 0 ? allan::psd(g, f) : allan::psd(g, 1e-300); };
        const double total = gauss_kronrod<double, 61>::integrate(G, 0.0, f0, 15, 1e-13) +
                             gauss_kronrod<double, 61>::integrate(G, f0, 10 * f0, 15, 1e-13) +
                             gauss_kronrod<double, 61>::integrate(G, 10 * f0, std::numeric_limits<double>::infinity(), 15, 1e-13);
        EXPECT_REL_NEAR(total, g.sigma * g.sigma, 1e-10) << "zeta = " << zeta;
        // G(0) = 8ζσ²/ω₀, i.e. the white level 2N² of the long-τ limit below.
        EXPECT_REL_NEAR(allan::psd(g, 1e-12 * f0), 8 * zeta * g.sigma * g.sigma / g.w0, 1e-12);
        // R(t) = ∫₀^∞ G(f)·cos(2πft) df (Wiener–Khinchin, one-sided G), up to F = 200 f0; the rest is below
        // ∫_F^∞ 8ζω₀³σ²/(2πf)⁴ df = (4ζ/(3π))(f0/F)³σ².
        const double tail = 4 * zeta / (3 * pi) * std::pow(1.0 / 200, 3) * g.sigma * g.sigma;
        for (double u : {0.5, 2.0, 7.0}) {
            const double t = u / g.w0;
            const auto integrand = [&](double f) { return G(f) * std::cos(2 * pi * f * t); };
            double r = 0;
            for (int k = 0; k < 800; ++k) r += gauss_kronrod<double, 61>::integrate(integrand, k * f0 / 4, (k + 1) * f0 / 4, 10, 1e-13);
            EXPECT_NEAR(allan::autocovariance(g, t), r, 1e-10 * g.sigma * g.sigma + tail) << "zeta = " << zeta << ", w0 t = " << u;
            EXPECT_REL_NEAR(allan::autocovariance(g, -t), static_cast<double>(gm2_reference_R(g, t)), 1e-14);
        }
    }
}

TEST(ModelsGm2, LimitsOfTheContinuousForm) {
    // ω₀τ ≪ 1: the process is smooth, ȳ₂ − ȳ₁ ≈ τ·x', so AVAR ≈ τ²E[x'²]/2 = σ²(ω₀τ)²/2, and the next terms of
    // R(t) = σ²(1 − u²/2 + ζu³/3 + …) give σ²·u²/2·(1 − (14/15)ζu + O(u²)). ω₀τ ≫ 1: white with 2N² = G(0) = 8ζσ²/ω₀.
    for (double zeta : {0.2, inv_sqrt2, 0.95}) {
        const SecondOrderGaussMarkov g = SecondOrderGaussMarkov::from_sigma(0.7, 0.05, zeta);
        const double s2 = g.sigma * g.sigma;
        for (double u : {1e-12, 1e-8, 1e-5, 1e-3}) {
            const double tau = u / g.w0, leading = s2 * u * u / 2;
            EXPECT_REL_NEAR(allan::avar(g, tau), leading * (1 - 14.0 / 15.0 * zeta * u), 0.5 * u * u + 1e-14)
                << "zeta = " << zeta << ", u = " << u;
        }
        for (double u : {1e4, 1e6, 1e9}) {
            // 4ζσ²/u + 3(1 − 4ζ²)σ²/u² + O(e^{−ζu}): the 1/T² term of Table 1's form with 1/Tc → λ.
            const double tau = u / g.w0, correction = 3 * (1 - 4 * zeta * zeta) / (4 * zeta * u);
            EXPECT_REL_NEAR(allan::avar(g, tau), allan::avar(WhiteNoise::from_density(std::sqrt(4 * zeta * s2 / g.w0)), tau),
                            1.01 * std::abs(correction) + 1e-14)
                << "zeta = " << zeta << ", u = " << u;
            EXPECT_REL_NEAR(allan::avar(g, tau), s2 * 4 * zeta / u * (1 + correction), 1e-12) << "zeta = " << zeta << ", u = " << u;
        }
        // Across the switch from the series to the complex closed form (ω₀τ = 1) the curve is continuous.
        EXPECT_REL_NEAR(allan::avar(g, (1 - 1e-15) / g.w0), allan::avar(g, 1 / g.w0), 1e-13);
    }
}

TEST(ModelsGm2, DiscreteAgainstAutocovarianceSum) {
    // docs/design.md §3's sum over the reference R(kτ0) in long double, from 1e-3 to 3 radians per sample.
    const std::vector<std::int64_t> ms = {1, 2, 3, 5, 10, 24, 25, 64, 100, 333, 1000, 4096};
    for (double zeta : {0.2, inv_sqrt2, 0.95})
        for (double u0 : {1e-3, 0.02, 0.3, 1.0, 3.0}) {
            const SecondOrderGaussMarkov g = SecondOrderGaussMarkov::from_sigma(30.0, 0.012, zeta);
            const double tau0 = u0 / g.w0;
            const auto R = [&](std::int64_t k) { return gm2_reference_R(g, static_cast<long double>(k) * tau0); };
            for (std::int64_t m : ms)
                EXPECT_REL_NEAR(allan::avar_discrete(g, m, tau0), avar_from_autocovariance(R, m), 1e-10)
                    << "zeta = " << zeta << ", w0 tau0 = " << u0 << ", m = " << m;
        }
}

TEST(ModelsGm2, DiscreteLimits) {
    // m = 1: ½E[(x₁ − x₀)²] = R(0) − R(τ0) = σ²(u²/2 − ζu³/3 + O(u⁴)), u = ω₀τ0 (from the expansion of R);
    // τ0 ≫ 1/ω₀: independent samples of variance σ², σ²/m.
    const SecondOrderGaussMarkov g = SecondOrderGaussMarkov::from_sigma(2.0, 0.5, inv_sqrt2);
    for (double u : {1e-9, 1e-6, 1e-4}) {
        const double expected = 4.0 * (u * u / 2 - inv_sqrt2 * u * u * u / 3);
        EXPECT_REL_NEAR(allan::avar_discrete(g, 1, u / g.w0), expected, u * u + 1e-14) << "u = " << u;
    }
    EXPECT_REL_NEAR(allan::avar_discrete(g, 8, 1e3), 4.0 / 8.0, 1e-12);
    // A long cluster of short samples: the continuous form, within the O(1/m²) of a Riemann sum.
    for (std::int64_t m : {100, 1000, 10000}) {
        const double tau0 = 3.0 / g.w0 / static_cast<double>(m);
        EXPECT_REL_NEAR(allan::avar_discrete(g, m, tau0), allan::avar(g, 3.0 / g.w0), 1.0 / static_cast<double>(m * m)) << "m = " << m;
    }
}

TEST(ModelsGm2, StructureFunctionWithoutCancellation) {
    for (double zeta : {0.2, inv_sqrt2, 0.95}) {
        const SecondOrderGaussMarkov g = SecondOrderGaussMarkov::from_sigma(3.0, 0.01, zeta);
        const double s2 = g.sigma * g.sigma;
        for (double u : {1e-12, 1e-7, 1e-4}) {  // 2σ²(u²/2 − ζu³/3 + O(u⁴)), where 2(R(0) − R(t)) would cancel
            const double t = u / g.w0;
            EXPECT_REL_NEAR(allan::structure_function(g, t), 2 * s2 * (u * u / 2 - zeta * u * u * u / 3), u * u + 1e-15) << "u = " << u;
            EXPECT_EQ(allan::structure_function(g, -t), allan::structure_function(g, t));
        }
        for (double u : {0.3, 0.999, 1.0, 4.0, 50.0})  // where R(0) − R(t) does not cancel, from the reference R
            EXPECT_REL_NEAR(allan::structure_function(g, u / g.w0), static_cast<double>(2 * (s2 - gm2_reference_R(g, u / g.w0))), 1e-12)
                << "u = " << u;
    }
}

TEST(ModelsGm2, ModelFunctionsAndBadParameters) {
    const SecondOrderGaussMarkov g = SecondOrderGaussMarkov::from_sigma(30.0, 0.012);
    EXPECT_EQ(g.zeta, inv_sqrt2);
    EXPECT_REL_NEAR(g.q(), 4 * inv_sqrt2 * std::pow(0.012, 3) * 900.0, 1e-15);
    EXPECT_TRUE(allan::has_discrete_avar(allan::Term{g}));
    const Model model{{WhiteNoise{0.3}, g, RateRamp{1e-4}}};
    // scaled(): σ by |k|, ω₀ and ζ kept.
    const Model mm = allan::scaled(model, -1000.0);
    const auto& h = std::get<SecondOrderGaussMarkov>(mm.terms[1]);
    EXPECT_EQ(h.sigma, 30000.0);
    EXPECT_EQ(h.w0, 0.012);
    EXPECT_EQ(h.zeta, g.zeta);
    for (double T : {1.0, 300.0}) EXPECT_REL_NEAR(allan::avar(mm, T), 1e6 * allan::avar(model, T), 1e-14);
    // continuous_spectrum() keeps it, psd(Term) is its density.
    const Model c = allan::continuous_spectrum(model);
    ASSERT_EQ(c.terms.size(), 2u);
    EXPECT_REL_NEAR(allan::psd(c, 0.002), 2 * 0.09 + allan::psd(allan::Term{g}, 0.002), 1e-15);
    const double w = 2 * pi * 0.002;
    EXPECT_REL_NEAR(allan::psd(allan::Term{g}, 0.002),
                    8 * inv_sqrt2 * std::pow(0.012, 3) * 900.0 / (std::pow(0.012 * 0.012 - w * w, 2) + 4 * 0.5 * 0.012 * 0.012 * w * w), 1e-13);

    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const SecondOrderGaussMarkov& bad : {SecondOrderGaussMarkov{1, 1, 1.0}, SecondOrderGaussMarkov{1, 1, 0.0},
                                              SecondOrderGaussMarkov{1, 1, 1.5}, SecondOrderGaussMarkov{1, 1, nan},
                                              SecondOrderGaussMarkov{1, 0, 0.5}, SecondOrderGaussMarkov{-1, 1, 0.5}}) {
        EXPECT_THROW(((void)allan::avar(bad, 1.0)), allan::invalid_argument);
        EXPECT_THROW(((void)allan::avar_discrete(bad, 2, 1.0)), allan::invalid_argument);
        EXPECT_THROW(((void)allan::psd(bad, 1.0)), allan::invalid_argument);
        EXPECT_THROW(((void)allan::autocovariance(bad, 1.0)), allan::invalid_argument);
    }
    try {
        (void)allan::avar(SecondOrderGaussMarkov{1, 1, 1.2}, 1.0);
        ADD_FAILURE() << "no exception";
    } catch (const allan::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("gm2: zeta must be finite and in (0, 1)"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("sum of first-order GMs"), std::string::npos) << e.what();
    }
}

// ---------------------------------------------------------------------------------------------------------
// 6. The traits: one table, read by every view.

TEST(ModelsTermTraits, RuntimeViewPointsIntoTheTerm) {
    allan::Term t = SecondOrderGaussMarkov::from_sigma(1.0, 2.0, 0.3);
    const std::vector<allan::ParameterRef> p = allan::parameters(t);
    ASSERT_EQ(p.size(), 3u);
    EXPECT_STREQ(p[0].name, "sigma");
    EXPECT_EQ(p[0].role, allan::ParameterRole::amplitude);
    EXPECT_STREQ(p[1].unit, "rad/s");
    EXPECT_EQ(p[1].role, allan::ParameterRole::angular_frequency);
    EXPECT_TRUE(p[1].fitted);
    EXPECT_FALSE(p[2].fitted);  // ζ is held
    EXPECT_TRUE(p[2].info->optional);
    *p[1].value = 5.0;
    EXPECT_EQ(std::get<SecondOrderGaussMarkov>(t).w0, 5.0);
    allan::Term gm = GaussMarkov::from_sigma(10.0, 2.0);
    const auto q = allan::parameters(gm);
    EXPECT_EQ(q[0].role, allan::ParameterRole::correlation_time);
    EXPECT_EQ(q[1].role, allan::ParameterRole::amplitude);
    allan::Term ramp = RateRamp{-3.0};
    EXPECT_TRUE(allan::parameters(ramp)[0].fitted);
    EXPECT_EQ(allan::parameters(ramp)[0].bound, allan::ParameterBound::any);
    allan::Term sine = Sinusoid{1.0, 2.0};
    for (const auto& r : allan::parameters(sine)) EXPECT_FALSE(r.fitted);
    // Every term type has exactly one amplitude, and the catalogue follows Term's order.
    ASSERT_EQ(allan::term_catalogue().size(), std::variant_size_v<allan::Term>);
    for (const allan::TermInfo& info : allan::term_catalogue()) {
        int amplitudes = 0;
        for (std::size_t k = 0; k < info.arity; ++k) amplitudes += info.params[k].role == allan::ParameterRole::amplitude;
        EXPECT_EQ(amplitudes, 1) << info.name;
    }
    EXPECT_EQ(allan::unit_text("u/sqrt(Hz)", "mm"), "mm/sqrt(Hz)");
    EXPECT_EQ(allan::unit_text("u", "m"), "m");
    EXPECT_EQ(allan::unit_text("rad/s", "m"), "rad/s");
}

}  // namespace
