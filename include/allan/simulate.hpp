#pragma once
/// @file
/// Synthetic series of any noise model (models.hpp), to check a fitted model against the data it came
/// from (Niu et al. 2013, Fig. 5). Reproducible on every platform from the seed (docs/design.md §2).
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

#include <allan/detail/math_constants.hpp>
#include <allan/detail/normal_generator.hpp>
#include <allan/error.hpp>
#include <allan/models.hpp>

#include <Eigen/Core>
#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <variant>
#include <vector>

namespace allan {

namespace detail {

/// The smallest L >= n that is a multiple of 4 with no prime factor but 2, 3 and 5: Eigen's kissfft
/// makes a real inverse FFT of such an L from one complex FFT of L/2 (a multiple of 4, else it takes the
/// full complex transform), and its butterflies of 2, 3, 4 and 5 are the fast ones.
inline std::int64_t fft_size(std::int64_t n) {
    std::int64_t best = 0;
    for (std::int64_t p5 = 1; p5 < 4 * n + 4; p5 *= 5)
        for (std::int64_t p3 = p5; p3 < 4 * n + 4; p3 *= 3) {
            std::int64_t p = 4 * p3;
            while (p < n) p *= 2;
            if (best == 0 || p < best) best = p;
        }
    return best;
}

/// The largest flicker series: Eigen's FFT takes an int length, and L may reach about 1.07·n.
inline constexpr std::int64_t max_flicker_count = std::int64_t(1) << 30;

/// Kasdin & Walter's (1992) H(e^{iω}) = (1 − e^{−iω})^{−1/2} at the DFT frequencies ω_k = 2πk/L,
/// k = 0 … L/2; bin 0 (the divergent DC) is removed. It depends on L alone: computed once per length.
inline std::vector<std::complex<double>> flicker_transfer(std::int64_t L) {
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

/// The real inverse DFT of L points (a multiple of 4) from its half spectrum X_0 … X_{L/2}, unscaled:
/// y_n = Σ_k X_k e^{2πink/L} over the Hermitian spectrum. As Eigen's kissfft does it, the real transform is
/// one complex inverse DFT of M = L/2 points of the packed spectrum (z_j = y_{2j} + i·y_{2j+1}); that
/// transform is Bailey's four-step (J. Supercomputing 4, 1990): M = N1·N2, N2 transforms of N1 points, a
/// twiddle, N1 transforms of N2 points, each small enough for the cache. (kissfft's one transform of
/// 5e5 points streams from memory at every stage: about twice as slow.) These are its constant tables.
struct FourStepTables {
    explicit FourStepTables(std::int64_t length) : L(length), M(length / 2) {
        // N1 ≈ √M from M's factors (2, 3, 5: fft_size), largest first into the smaller side.
        std::int64_t rest = M;
        for (std::int64_t p : {5, 3, 2})
            while (rest % p == 0) {
                rest /= p;
                (n1 <= n2 ? n1 : n2) *= p;
            }
        if (M < 4096) n1 = 1, n2 = M;  // small: one transform
        const double Md = static_cast<double>(M);
        pack.resize(static_cast<std::size_t>(M / 2 + 1));
        for (std::int64_t k = 1; k <= M / 2; ++k) {  // i·e^{iπk/M} (Eigen's conj of its real twiddle)
            const double a = pi * static_cast<double>(k) / Md;
            pack[static_cast<std::size_t>(k)] = {-std::sin(a), std::cos(a)};
        }
        if (n1 > 1) {
            twiddle.resize(static_cast<std::size_t>(M));
            for (std::int64_t i = 0; i < n1; ++i)
                for (std::int64_t k = 0; k < n2; ++k) {  // e^{2πi·i·k/M}, the product reduced mod M exactly
                    const double a = 2 * pi * static_cast<double>((i * k) % M) / Md;
                    twiddle[static_cast<std::size_t>(i * n2 + k)] = {std::cos(a), std::sin(a)};
                }
        }
    }
    std::int64_t L, M, n1 = 1, n2 = 1;
    std::vector<std::complex<double>> pack, twiddle;
};

/// The four-step transform's plans and buffers. Eigen's FFT objects keep scratch space, so one series uses
/// a plan at a time; every plan of a length computes bitwise the same values.
class FlickerFft {
public:
    explicit FlickerFft(const FourStepTables& tables) : t_(tables) {
        fft1_.SetFlag(Eigen::FFT<double>::Unscaled);
        fft2_.SetFlag(Eigen::FFT<double>::Unscaled);
    }

    /// y[0 … L) from X[0 … L/2], which it overwrites (the packed spectrum is made in place).
    void inverse(std::complex<double>* X, double* y) {
        using C = std::complex<double>;
        const auto M = static_cast<std::size_t>(t_.M), n1 = static_cast<std::size_t>(t_.n1), n2 = static_cast<std::size_t>(t_.n2);
        const C dc = X[0], nyquist = X[M];
        for (std::size_t k = 1; k <= M / 2; ++k) {
            const C fk = X[k], fnkc = std::conj(X[M - k]), even = fk + fnkc, odd = (fk - fnkc) * t_.pack[k];
            X[k] = even + odd;
            X[M - k] = std::conj(even - odd);
        }
        X[0] = C(dc.real() + nyquist.real(), dc.real() - nyquist.real());
        const auto put = [y](std::size_t j, const C& v) { y[2 * j] = v.real(), y[2 * j + 1] = v.imag(); };
        work_.resize(M);
        if (n1 == 1) {
            fft2_.inv(work_.data(), X, static_cast<Eigen::Index>(M));
            for (std::size_t j = 0; j < M; ++j) put(j, work_[j]);
            return;
        }
        // z[i + N1·j] = Σ_k e^{2πi·jk/N2}·e^{2πi·ik/M}·Σ_l Z[N2·l + k]·e^{2πi·il/N1}, in tiles of T columns
        // (then rows), so that the strided reads and writes use whole cache lines.
        constexpr std::size_t T = 8;
        tile_in_.resize(T * std::max(n1, n2));
        tile_out_.resize(T * std::max(n1, n2));
        for (std::size_t k0 = 0; k0 < n2; k0 += T) {
            const std::size_t t = std::min(T, n2 - k0);
            for (std::size_t l = 0; l < n1; ++l)
                for (std::size_t c = 0; c < t; ++c) tile_in_[c * n1 + l] = X[l * n2 + k0 + c];
            for (std::size_t c = 0; c < t; ++c)
                fft1_.inv(tile_out_.data() + c * n1, tile_in_.data() + c * n1, static_cast<Eigen::Index>(n1));
            for (std::size_t i = 0; i < n1; ++i)
                for (std::size_t c = 0; c < t; ++c) work_[i * n2 + k0 + c] = tile_out_[c * n1 + i] * t_.twiddle[i * n2 + k0 + c];
        }
        for (std::size_t i0 = 0; i0 < n1; i0 += T) {
            const std::size_t t = std::min(T, n1 - i0);
            for (std::size_t c = 0; c < t; ++c)
                fft2_.inv(tile_out_.data() + c * n2, work_.data() + (i0 + c) * n2, static_cast<Eigen::Index>(n2));
            for (std::size_t j = 0; j < n2; ++j)
                for (std::size_t c = 0; c < t; ++c) put(i0 + c + n1 * j, tile_out_[c * n2 + j]);
        }
    }

    std::int64_t length() const { return t_.L; }
    std::vector<std::complex<double>> spectrum;  // the caller's buffers, kept with the plan
    std::vector<double> series;

private:
    const FourStepTables& t_;
    Eigen::FFT<double> fft1_, fft2_;
    std::vector<std::complex<double>> work_, tile_in_, tile_out_;
};

/// What every flicker series of FFT length L shares: the transfer function and the FFT's tables.
struct FlickerTables {
    explicit FlickerTables(std::int64_t L) : transfer(flicker_transfer(L)), fft(L) {}
    std::vector<std::complex<double>> transfer;
    FourStepTables fft;
};

}  // namespace detail

/// What simulate() reuses between series of one length, such as a bootstrap's replicas: the flicker
/// filter's transfer function and FFT plans (their twiddle tables and buffers). One cache may serve
/// several threads at once; the series are bitwise those simulate() makes without it. With a flicker
/// term it holds about 28 bytes per FFT point, and 24 more per thread that used it, until destroyed.
class SimulationCache {
public:
    SimulationCache() = default;
    SimulationCache(const SimulationCache&) = delete;
    SimulationCache& operator=(const SimulationCache&) = delete;

    /// For simulate(): the flicker's tables at FFT length L, computed on first use.
    const detail::FlickerTables& flicker_tables(std::int64_t L) {
        const std::lock_guard<std::mutex> lock(mutex_);
        std::unique_ptr<const detail::FlickerTables>& t = tables_[L];
        if (!t) t = std::make_unique<const detail::FlickerTables>(L);
        return *t;  // the map never erases: the reference lives as long as the cache
    }

    /// An FFT plan lent to one series; it goes back to the cache's idle plans when the lease ends.
    class FftLease {
    public:
        FftLease(SimulationCache& cache, std::unique_ptr<detail::FlickerFft> fft) : cache_(cache), fft_(std::move(fft)) {}
        FftLease(const FftLease&) = delete;
        FftLease& operator=(const FftLease&) = delete;
        ~FftLease() {
            const std::lock_guard<std::mutex> lock(cache_.mutex_);
            cache_.idle_.push_back(std::move(fft_));
        }
        detail::FlickerFft* operator->() const { return fft_.get(); }

    private:
        SimulationCache& cache_;
        std::unique_ptr<detail::FlickerFft> fft_;
    };

    /// For simulate(): an FFT plan of length L for one series, an idle one when there is one.
    FftLease lend_fft(std::int64_t L) {
        const detail::FlickerTables& tables = flicker_tables(L);
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            for (auto it = idle_.begin(); it != idle_.end(); ++it)
                if ((*it)->length() == L) {
                    std::unique_ptr<detail::FlickerFft> fft = std::move(*it);
                    idle_.erase(it);
                    return FftLease(*this, std::move(fft));
                }
        }
        return FftLease(*this, std::make_unique<detail::FlickerFft>(tables.fft));
    }

private:
    std::mutex mutex_;
    std::map<std::int64_t, std::unique_ptr<const detail::FlickerTables>> tables_;
    std::vector<std::unique_ptr<detail::FlickerFft>> idle_;
};

namespace detail {

/// Deviates for the add_* loops: count draws of `normal` in blocks (NormalGenerator::fill), each block
/// handed to body(d, first, length) as d[0 … length), the draws first … first + length − 1 in stream order.
/// Every block but the last has an even length, as the bodies that take the draws in pairs need.
template <class Body>
void draw_normals(NormalGenerator& normal, std::int64_t count, Body&& body) {
    constexpr std::int64_t block = 2048;  // 16 KiB on the stack
    double d[block];
    for (std::int64_t first = 0; first < count; first += block) {
        const std::int64_t length = std::min(block, count - first);
        normal.fill(d, static_cast<std::size_t>(length));
        body(static_cast<const double*>(d), first, length);
    }
}

inline void add_white(Eigen::VectorXd& y, const WhiteNoise& t, double tau0, NormalGenerator& normal) {
    models::check(t, "simulate: ");
    const double s = t.sample_std(tau0);
    draw_normals(normal, y.size(), [&](const double* d, std::int64_t first, std::int64_t length) {
        double* out = y.data() + first;
        for (std::int64_t j = 0; j < length; ++j) out[j] += s * d[j];
    });
}

inline void add_random_walk(Eigen::VectorXd& y, const RandomWalk& t, double tau0, NormalGenerator& normal) {
    models::check(t, "simulate: ");
    const double s = t.increment_std(tau0);
    double walk = 0;
    draw_normals(normal, y.size(), [&](const double* d, std::int64_t first, std::int64_t length) {
        double* out = y.data() + first;
        for (std::int64_t j = 0; j < length; ++j) out[j] += walk += s * d[j];
    });
}

inline void add_gauss_markov(Eigen::VectorXd& y, const GaussMarkov& t, double tau0, NormalGenerator& normal) {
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

/// The exact discrete state space of the gm2 (models.hpp's gm2_step: Φ = e^{F·τ0}, Qd exact), driven by
/// the Cholesky factor of Qd, from the stationary state x ~ N(0, σ²), x' ~ N(0, ω₀²σ²) (independent).
inline void add_gm2(Eigen::VectorXd& y, const SecondOrderGaussMarkov& t, double tau0, NormalGenerator& normal) {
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

inline void add_flicker(Eigen::VectorXd& y, const FlickerNoise& t, NormalGenerator& normal, SimulationCache& cache) {
    models::check(t, "simulate: ");
    const std::int64_t n = y.size(), L = fft_size(n);  // n <= max_flicker_count: simulate() checked it
    const std::vector<std::complex<double>>& h = cache.flicker_tables(L).transfer;
    const SimulationCache::FftLease plan = cache.lend_fft(L);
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

inline void add_quantization(Eigen::VectorXd& y, const Quantization& t, double tau0, NormalGenerator& normal) {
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

inline void add_term(Eigen::VectorXd& y, const Term& term, double tau0, std::uint64_t seed, SimulationCache& cache) {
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
/// `cache` keeps what series of one length share (SimulationCache); the series does not depend on it.
/// Throws invalid_argument for tau0 not finite and positive, count < 1 or above max_simulation_count (with
/// a flicker term, above 2^30), or a term's invalid parameter.
inline Eigen::VectorXd simulate(const Model& model, double tau0, std::int64_t count, std::uint64_t seed, SimulationCache& cache) {
    detail::check_simulation(tau0, count);
    for (const Term& t : model.terms)
        if (std::holds_alternative<FlickerNoise>(t) && count > detail::max_flicker_count)
            detail::throw_invalid_argument("simulate: a flicker term takes at most 2^30 samples (the FFT's int length), got " +
                                           std::to_string(count));
    Eigen::VectorXd y = Eigen::VectorXd::Zero(count);
    for (std::size_t i = 0; i < model.terms.size(); ++i)
        detail::add_term(y, model.terms[i], tau0, detail::split_mix64(seed + 0x9e3779b97f4a7c15ULL * (i + 1)), cache);
    return y;
}

/// As above, with a cache of its own (each call computes the flicker's transfer function and FFT plan).
inline Eigen::VectorXd simulate(const Model& model, double tau0, std::int64_t count, std::uint64_t seed) {
    SimulationCache cache;
    return simulate(model, tau0, count, seed, cache);
}

/// As above for a single term; the same as a model made of that term alone.
inline Eigen::VectorXd simulate(const Term& term, double tau0, std::int64_t count, std::uint64_t seed) {
    return simulate(Model{{term}}, tau0, count, seed);
}

}  // namespace allan
