// Definitions of <allan/simulate.hpp>.

#include <allan/simulate.hpp>

#include <allan/detail/simulation_terms.hpp>

#include <string>
#include <variant>

namespace allan {

SimulationCache::SimulationCache() : impl_(std::make_unique<Impl>()) {}
SimulationCache::~SimulationCache() = default;

namespace detail {

std::int64_t fft_size(std::int64_t n) {
    std::int64_t best = 0;
    for (std::int64_t p5 = 1; p5 < 4 * n + 4; p5 *= 5)
        for (std::int64_t p3 = p5; p3 < 4 * n + 4; p3 *= 3) {
            std::int64_t p = 4 * p3;
            while (p < n) p *= 2;
            if (best == 0 || p < best) best = p;
        }
    return best;
}

std::vector<std::complex<double>> flicker_transfer(std::int64_t L) {
    std::vector<std::complex<double>> h(static_cast<std::size_t>(L / 2 + 1));
    const double Ld = static_cast<double>(L);
    for (std::int64_t k = 1; k <= L / 2; ++k) {
        const double omega = 6.283185307179586 * static_cast<double>(k) / Ld;
        // = (2 sin(ω/2))^{−1/2}·e^{−i(π−ω)/4}, the principal branch for 0 < ω <= π.
        const double r = 1.0 / std::sqrt(2.0 * std::sin(0.5 * omega)), theta = -0.25 * (detail::pi - omega);
        h[static_cast<std::size_t>(k)] = {r * std::cos(theta), r * std::sin(theta)};
    }
    return h;
}

void add_white(Eigen::VectorXd& y, const WhiteNoise& t, double tau0, NormalGenerator& normal) {
    models::check(t, "simulate: ");
    const double s = t.sample_std(tau0);
    draw_normals(normal, y.size(), [&](const double* d, std::int64_t first, std::int64_t length) {
        double* out = y.data() + first;
        for (std::int64_t j = 0; j < length; ++j) out[j] += s * d[j];
    });
}

void add_random_walk(Eigen::VectorXd& y, const RandomWalk& t, double tau0, NormalGenerator& normal) {
    models::check(t, "simulate: ");
    const double s = t.increment_std(tau0);
    double walk = 0;
    draw_normals(normal, y.size(), [&](const double* d, std::int64_t first, std::int64_t length) {
        double* out = y.data() + first;
        for (std::int64_t j = 0; j < length; ++j) out[j] += walk += s * d[j];
    });
}

void add_gauss_markov(Eigen::VectorXd& y, const GaussMarkov& t, double tau0, NormalGenerator& normal) {
    models::check(t, "simulate: ");
    const double phi = std::exp(-tau0 / t.tc);
    const double drive = t.sigma * std::sqrt(-std::expm1(-2.0 * tau0 / t.tc));  // σ√(1 − φ²), exact for small τ0/Tc
    double x = t.sigma * normal();
    if (y.size() == 0) return;
    y(0) += x;
    draw_normals(normal, y.size() - 1, [&](const double* d, std::int64_t first, std::int64_t length) {
        double* out = y.data() + 1 + first;  // the draw for sample k >= 1 is draw k − 1 after the start
        for (std::int64_t j = 0; j < length; ++j) out[j] += x = phi * x + drive * d[j];
    });
}

void add_gm2(Eigen::VectorXd& y, const SecondOrderGaussMarkov& t, double tau0, NormalGenerator& normal) {
    models::check(t, "simulate: ");
    const models::Gm2Step s = models::gm2_step(t, tau0);
    const double l11 = std::sqrt(std::max(s.qd11, 0.0)), l21 = l11 > 0 ? s.qd12 / l11 : 0.0;
    const double l22 = std::sqrt(std::max(s.qd22 - l21 * l21, 0.0));
    double x = t.sigma * normal(), v = t.w0 * t.sigma * normal();
    if (y.size() == 0) return;
    y(0) += x;
    // Sample k >= 1 takes the pair (n1, n2) = draws 2(k − 1), 2(k − 1) + 1 after the start (blocks are even).
    draw_normals(normal, 2 * (y.size() - 1), [&](const double* d, std::int64_t first, std::int64_t length) {
        double* out = y.data() + 1 + first / 2;
        for (std::int64_t j = 0; j < length / 2; ++j) {
            const double n1 = d[2 * j], n2 = d[2 * j + 1];
            const double next_x = s.phi[0][0] * x + s.phi[0][1] * v + l11 * n1;
            v = s.phi[1][0] * x + s.phi[1][1] * v + l21 * n1 + l22 * n2;
            x = next_x;
            out[j] += x;
        }
    });
}

void add_flicker(Eigen::VectorXd& y, const FlickerNoise& t, NormalGenerator& normal, SimulationCache& cache) {
    models::check(t, "simulate: ");
    const std::int64_t n = y.size(), L = fft_size(n);  // n <= max_flicker_count: simulate() checked it
    const std::vector<std::complex<double>>& h = cache.impl().flicker_tables(L).transfer;
    const SimulationCache::Impl::FftLease plan = cache.impl().lend_fft(L);
    // Spectrum of white noise of variance B² (E|W_k|² = L·B²) times the transfer function, with the
    // inverse FFT's 1/L folded in: W_k/L = B/√(2L)·(a + ib), and at the Nyquist bin B/√L·a (real).
    std::vector<std::complex<double>>& spectrum = plan->spectrum;
    spectrum.resize(static_cast<std::size_t>(L / 2 + 1));
    spectrum[0] = 0.0;
    const double s = t.B / std::sqrt(2.0 * static_cast<double>(L));
    // Bins 1 … L/2 − 1 take the pairs (a, b) in order, then the Nyquist bin one draw (blocks are even).
    draw_normals(normal, 2 * (L / 2 - 1), [&](const double* d, std::int64_t first, std::int64_t length) {
        std::complex<double>* bin = spectrum.data() + 1 + first / 2;
        const std::complex<double>* hk = h.data() + 1 + first / 2;
        for (std::int64_t j = 0; j < length / 2; ++j) {
            const double a = s * d[2 * j], b = s * d[2 * j + 1];
            bin[j] = {hk[j].real() * a - hk[j].imag() * b, hk[j].real() * b + hk[j].imag() * a};
        }
    });
    const std::size_t nyquist = static_cast<std::size_t>(L / 2);
    spectrum[nyquist] = h[nyquist] * (t.B / std::sqrt(static_cast<double>(L)) * normal());
    plan->series.resize(static_cast<std::size_t>(L));
    plan->inverse(spectrum.data(), plan->series.data());
    for (std::int64_t k = 0; k < n; ++k) y(k) += plan->series[static_cast<std::size_t>(k)];
}

void add_quantization(Eigen::VectorXd& y, const Quantization& t, double tau0, NormalGenerator& normal) {
    models::check(t, "simulate: ");
    double previous = t.Q * normal();
    draw_normals(normal, y.size(), [&](const double* d, std::int64_t first, std::int64_t length) {
        double* out = y.data() + first;
        for (std::int64_t j = 0; j < length; ++j) {
            const double next = t.Q * d[j];
            out[j] += (next - previous) / tau0;
            previous = next;
        }
    });
}

void add_ramp(Eigen::VectorXd& y, const RateRamp& t, double tau0) {
    models::check(t, "simulate: ");
    for (Eigen::Index k = 0; k < y.size(); ++k) y(k) += t.R * tau0 * static_cast<double>(k);
}

void add_sinusoid(Eigen::VectorXd& y, const Sinusoid& t, double tau0, NormalGenerator& normal) {
    models::check(t, "simulate: ");
    const double phase = 6.283185307179586 * normal.uniform();
    for (Eigen::Index k = 0; k < y.size(); ++k)
        y(k) += t.A * std::sin(6.283185307179586 * t.f0 * tau0 * static_cast<double>(k) + phase);
}

void add_term(Eigen::VectorXd& y, const Term& term, double tau0, std::uint64_t seed, SimulationCache& cache) {
    NormalGenerator normal(seed);
    std::visit(
        [&](const auto& t) {
            using T = std::decay_t<decltype(t)>;
            if constexpr (std::is_same_v<T, WhiteNoise>) add_white(y, t, tau0, normal);
            else if constexpr (std::is_same_v<T, RandomWalk>) add_random_walk(y, t, tau0, normal);
            else if constexpr (std::is_same_v<T, GaussMarkov>) add_gauss_markov(y, t, tau0, normal);
            else if constexpr (std::is_same_v<T, FlickerNoise>) add_flicker(y, t, normal, cache);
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

double simulation_bytes(const Model& model, std::int64_t count) {
    const bool flicker = std::any_of(model.terms.begin(), model.terms.end(),
                                     [](const Term& t) { return std::holds_alternative<FlickerNoise>(t); });
    return static_cast<double>(count) * (flicker ? 88.0 : 8.0);
}

namespace detail {

void check_simulation(double tau0, std::int64_t count) {
    if (!(std::isfinite(tau0) && tau0 > 0))
        throw_invalid_argument("simulate: tau0 must be finite and positive, got " + std::to_string(tau0) + " s");
    if (count < 1) throw_invalid_argument("simulate: the count must be >= 1, got " + std::to_string(count));
    if (count > max_simulation_count)
        throw_invalid_argument("simulate: the count " + std::to_string(count) + " exceeds 2^40 samples (8 TiB)");
}

}  // namespace detail

Eigen::VectorXd simulate(const Model& model, double tau0, std::int64_t count, std::uint64_t seed, SimulationCache& cache) {
    detail::check_simulation(tau0, count);
    for (const Term& t : model.terms)
        if (std::holds_alternative<FlickerNoise>(t) && count > detail::max_flicker_count)
            detail::throw_invalid_argument("simulate: a flicker term takes at most 2^30 samples (the FFT's int length), got " +
                                           std::to_string(count));
    Eigen::VectorXd y = Eigen::VectorXd::Zero(count);
    for (std::size_t i = 0; i < model.terms.size(); ++i)
        detail::add_term(y, model.terms[i], tau0, split_mix64(seed + 0x9e3779b97f4a7c15ULL * (i + 1)), cache);
    return y;
}

Eigen::VectorXd simulate(const Model& model, double tau0, std::int64_t count, std::uint64_t seed) {
    SimulationCache cache;
    return simulate(model, tau0, count, seed, cache);
}

Eigen::VectorXd simulate(const Term& term, double tau0, std::int64_t count, std::uint64_t seed) {
    return simulate(Model{{term}}, tau0, count, seed);
}

}  // namespace allan
