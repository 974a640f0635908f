#pragma once
/// @file
/// Synthetic series of any noise model (models.hpp), to check a fitted model against the data it came
/// from (Niu et al. 2013, Fig. 5). Reproducible on every platform from the seed (DESIGN §2).
///
/// Each term of a model draws from its own stream, seeded from (seed, position of the term), so adding a
/// term to a model leaves the others' samples unchanged. How each term is made, per sample k at τ0:
///   white      y_k = (N/√τ0)·n_k
///   rw         y_k = y_{k−1} + K√τ0·n_k, y_0 = K√τ0·n_0
///   gm         exact AR(1): y_k = φ·y_{k−1} + σ√(1−φ²)·n_k, φ = e^{−τ0/Tc}, stationary start y_0 = σ·n_0
///   flicker    Kasdin & Walter (1992) fractional differencing, H(z) = (1 − z^{−1})^{−1/2}, applied to white
///              noise of std B by FFT (Eigen's FFT) over L >= N points, DC removed: one-sided PSD
///              B²/(πf)·(πfτ0/sin(πfτ0)), so the Allan plateau is 2B²ln2/π
///   quant      y_k = (θ_{k+1} − θ_k)/τ0 with θ white of std Q (AVAR 3Q²/τ²)
///   ramp       y_k = R·τ0·k (deterministic)
///   sine       y_k = A·sin(2πf0τ0k + φ), φ uniform from the stream
///   gm2        exact discrete state space of (x, x'): s_k = Φ·s_{k−1} + L·(n, n'), Φ = e^{F·τ0}, L·Lᵀ = Qd
///              (Cholesky), stationary start x_0 = σ·n, x'_0 = ω₀σ·n'; y_k = x_k
/// n_k are standard normal deviates (detail/normal_generator.hpp).

#include <allan/detail/normal_generator.hpp>
#include <allan/error.hpp>
#include <allan/models.hpp>

#include <Eigen/Core>
#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace allan {

namespace detail {

/// The smallest even L >= n whose prime factors are 2, 3 and 5 (fast sizes for Eigen's kissfft).
inline std::int64_t fft_size(std::int64_t n) {
    std::int64_t best = 0;
    for (std::int64_t p5 = 1; p5 < 4 * n + 4; p5 *= 5)
        for (std::int64_t p3 = p5; p3 < 4 * n + 4; p3 *= 3) {
            std::int64_t p = 2 * p3;
            while (p < n) p *= 2;
            if (best == 0 || p < best) best = p;
        }
    return best;
}

inline void add_white(Eigen::VectorXd& y, const WhiteNoise& t, double tau0, NormalGenerator& normal) {
    models::check(t, "simulate: ");
    const double s = t.sample_std(tau0);
    for (Eigen::Index k = 0; k < y.size(); ++k) y(k) += s * normal();
}

inline void add_random_walk(Eigen::VectorXd& y, const RandomWalk& t, double tau0, NormalGenerator& normal) {
    models::check(t, "simulate: ");
    const double s = t.increment_std(tau0);
    double walk = 0;
    for (Eigen::Index k = 0; k < y.size(); ++k) y(k) += walk += s * normal();
}

inline void add_gauss_markov(Eigen::VectorXd& y, const GaussMarkov& t, double tau0, NormalGenerator& normal) {
    models::check(t, "simulate: ");
    const double phi = std::exp(-tau0 / t.tc);
    const double drive = t.sigma * std::sqrt(-std::expm1(-2.0 * tau0 / t.tc));  // σ√(1 − φ²), exact for small τ0/Tc
    double x = t.sigma * normal();
    for (Eigen::Index k = 0; k < y.size(); ++k) {
        if (k > 0) x = phi * x + drive * normal();
        y(k) += x;
    }
}

/// The exact discrete state space of the gm2 (models.hpp's gm2_step: Φ = e^{F·τ0}, Qd exact), driven by
/// the Cholesky factor of Qd, from the stationary state x ~ N(0, σ²), x' ~ N(0, ω₀²σ²) (independent).
inline void add_gm2(Eigen::VectorXd& y, const SecondOrderGaussMarkov& t, double tau0, NormalGenerator& normal) {
    models::check(t, "simulate: ");
    const models::Gm2Step s = models::gm2_step(t, tau0);
    const double l11 = std::sqrt(std::max(s.qd11, 0.0)), l21 = l11 > 0 ? s.qd12 / l11 : 0.0;
    const double l22 = std::sqrt(std::max(s.qd22 - l21 * l21, 0.0));
    double x = t.sigma * normal(), v = t.w0 * t.sigma * normal();
    for (Eigen::Index k = 0; k < y.size(); ++k) {
        if (k > 0) {
            const double n1 = normal(), n2 = normal();
            const double next_x = s.phi[0][0] * x + s.phi[0][1] * v + l11 * n1;
            v = s.phi[1][0] * x + s.phi[1][1] * v + l21 * n1 + l22 * n2;
            x = next_x;
        }
        y(k) += x;
    }
}

inline void add_flicker(Eigen::VectorXd& y, const FlickerNoise& t, NormalGenerator& normal) {
    models::check(t, "simulate: ");
    const std::int64_t n = y.size(), L = fft_size(n);
    // Spectrum of white noise of variance B² (E|W_k|² = L·B²) times Kasdin's transfer function at the DFT
    // frequencies ω_k = 2πk/L; bin 0 (the divergent DC) is removed.
    std::vector<std::complex<double>> spectrum(static_cast<std::size_t>(L / 2 + 1));
    const double Ld = static_cast<double>(L);
    for (std::int64_t k = 1; k <= L / 2; ++k) {
        const double omega = 6.283185307179586 * static_cast<double>(k) / Ld;
        // (1 − e^{−iω})^{−1/2} = (2 sin(ω/2))^{−1/2}·e^{−i(π−ω)/4}, the principal branch for 0 < ω <= π.
        const std::complex<double> h = std::polar(1.0 / std::sqrt(2.0 * std::sin(0.5 * omega)), -0.25 * (3.141592653589793 - omega));
        const double a = normal(), b = normal();
        const std::complex<double> w = k == L / 2 ? std::complex<double>(std::sqrt(Ld) * t.B * a, 0.0)
                                                  : std::sqrt(Ld / 2.0) * t.B * std::complex<double>(a, b);
        spectrum[static_cast<std::size_t>(k)] = h * w;
    }
    Eigen::FFT<double> fft;
    fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
    std::vector<double> series;
    fft.inv(series, spectrum, static_cast<Eigen::Index>(L));  // includes the 1/L
    for (std::int64_t k = 0; k < n; ++k) y(k) += series[static_cast<std::size_t>(k)];
}

inline void add_quantization(Eigen::VectorXd& y, const Quantization& t, double tau0, NormalGenerator& normal) {
    models::check(t, "simulate: ");
    double previous = t.Q * normal();
    for (Eigen::Index k = 0; k < y.size(); ++k) {
        const double next = t.Q * normal();
        y(k) += (next - previous) / tau0;
        previous = next;
    }
}

inline void add_ramp(Eigen::VectorXd& y, const RateRamp& t, double tau0) {
    models::check(t, "simulate: ");
    for (Eigen::Index k = 0; k < y.size(); ++k) y(k) += t.R * tau0 * static_cast<double>(k);
}

inline void add_sinusoid(Eigen::VectorXd& y, const Sinusoid& t, double tau0, NormalGenerator& normal) {
    models::check(t, "simulate: ");
    const double phase = 6.283185307179586 * normal.uniform();
    for (Eigen::Index k = 0; k < y.size(); ++k)
        y(k) += t.A * std::sin(6.283185307179586 * t.f0 * tau0 * static_cast<double>(k) + phase);
}

inline void add_term(Eigen::VectorXd& y, const Term& term, double tau0, std::uint64_t seed) {
    NormalGenerator normal(seed);
    std::visit(
        [&](const auto& t) {
            using T = std::decay_t<decltype(t)>;
            if constexpr (std::is_same_v<T, WhiteNoise>) add_white(y, t, tau0, normal);
            else if constexpr (std::is_same_v<T, RandomWalk>) add_random_walk(y, t, tau0, normal);
            else if constexpr (std::is_same_v<T, GaussMarkov>) add_gauss_markov(y, t, tau0, normal);
            else if constexpr (std::is_same_v<T, FlickerNoise>) add_flicker(y, t, normal);
            else if constexpr (std::is_same_v<T, Quantization>) add_quantization(y, t, tau0, normal);
            else if constexpr (std::is_same_v<T, RateRamp>) add_ramp(y, t, tau0);
            else if constexpr (std::is_same_v<T, SecondOrderGaussMarkov>) add_gm2(y, t, tau0, normal);
            else {
                static_assert(std::is_same_v<T, Sinusoid>, "a simulator for every term");
                add_sinusoid(y, t, tau0, normal);
            }
        },
        term);
}

}  // namespace detail

/// The largest count simulate() takes: 2^40 samples (8 TiB of doubles), beyond any machine's memory; a
/// caller that knows its memory checks simulation_bytes() against it first.
inline constexpr std::int64_t max_simulation_count = std::int64_t(1) << 40;

/// About how many bytes simulate() allocates for `count` samples of `model`: the series (8 per sample)
/// and, with a flicker term, its FFT buffers (about 80 per sample: L <= 2·count points, complex and real).
inline double simulation_bytes(const Model& model, std::int64_t count) {
    const bool flicker = std::any_of(model.terms.begin(), model.terms.end(),
                                     [](const Term& t) { return std::holds_alternative<FlickerNoise>(t); });
    return static_cast<double>(count) * (flicker ? 88.0 : 8.0);
}

namespace detail {

inline void check_simulation(double tau0, std::int64_t count) {
    if (!(std::isfinite(tau0) && tau0 > 0))
        throw_invalid_argument("simulate: tau0 must be finite and positive, got " + std::to_string(tau0) + " s");
    if (count < 1) throw_invalid_argument("simulate: the count must be >= 1, got " + std::to_string(count));
    if (count > max_simulation_count)
        throw_invalid_argument("simulate: the count " + std::to_string(count) + " exceeds 2^40 samples (8 TiB)");
}

}  // namespace detail

/// `count` samples at interval tau0 [s] of a model (units of its terms, models.hpp), from `seed`.
/// Throws invalid_argument for tau0 not finite and positive, count < 1 or above max_simulation_count, or a
/// term's invalid parameter.
inline Eigen::VectorXd simulate(const Model& model, double tau0, std::int64_t count, std::uint64_t seed) {
    detail::check_simulation(tau0, count);
    Eigen::VectorXd y = Eigen::VectorXd::Zero(count);
    for (std::size_t i = 0; i < model.terms.size(); ++i)
        detail::add_term(y, model.terms[i], tau0, detail::split_mix64(seed + 0x9e3779b97f4a7c15ULL * (i + 1)));
    return y;
}

/// As above for a single term; the same as a model made of that term alone.
inline Eigen::VectorXd simulate(const Term& term, double tau0, std::int64_t count, std::uint64_t seed) {
    return simulate(Model{{term}}, tau0, count, seed);
}

}  // namespace allan
