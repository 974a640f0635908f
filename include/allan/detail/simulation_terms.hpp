#pragma once
/// @file
/// Inside simulate() (simulate.hpp): the per-term generators, the flicker's transfer function and
/// four-step inverse FFT, and what a SimulationCache keeps. Not part of the interface; the tests of the
/// simulator reach in here.

#include <allan/detail/math_constants.hpp>
#include <allan/normal_generator.hpp>
#include <allan/models.hpp>
#include <allan/simulate.hpp>

#include <Eigen/Core>
#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

namespace allan {

namespace detail {

/// Kasdin & Walter's (1992) H(e^{iω}) = (1 − e^{−iω})^{−1/2} at the DFT frequencies ω_k = 2πk/L,
/// k = 0 … L/2; bin 0 (the divergent DC) is removed. It depends on L alone: computed once per length.
std::vector<std::complex<double>> flicker_transfer(std::int64_t L);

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

/// The cache's contents (simulate.hpp's SimulationCache), guarded by one mutex.
struct SimulationCache::Impl {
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
        FftLease(Impl& cache, std::unique_ptr<detail::FlickerFft> fft) : cache_(cache), fft_(std::move(fft)) {}
        FftLease(const FftLease&) = delete;
        FftLease& operator=(const FftLease&) = delete;
        ~FftLease() {
            const std::lock_guard<std::mutex> lock(cache_.mutex_);
            cache_.idle_.push_back(std::move(fft_));
        }
        detail::FlickerFft* operator->() const { return fft_.get(); }

    private:
        Impl& cache_;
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

void add_white(Eigen::VectorXd& y, const WhiteNoise& t, double tau0, NormalGenerator& normal);

void add_random_walk(Eigen::VectorXd& y, const RandomWalk& t, double tau0, NormalGenerator& normal);

void add_gauss_markov(Eigen::VectorXd& y, const GaussMarkov& t, double tau0, NormalGenerator& normal);

/// The exact discrete state space of the gm2 (models.hpp's gm2_step: Φ = e^{F·τ0}, Qd exact), driven by
/// the Cholesky factor of Qd, from the stationary state x ~ N(0, σ²), x' ~ N(0, ω₀²σ²) (independent).
void add_gm2(Eigen::VectorXd& y, const SecondOrderGaussMarkov& t, double tau0, NormalGenerator& normal);

void add_flicker(Eigen::VectorXd& y, const FlickerNoise& t, NormalGenerator& normal, SimulationCache& cache);

void add_quantization(Eigen::VectorXd& y, const Quantization& t, double tau0, NormalGenerator& normal);

void add_ramp(Eigen::VectorXd& y, const RateRamp& t, double tau0);

void add_sinusoid(Eigen::VectorXd& y, const Sinusoid& t, double tau0, NormalGenerator& normal);

void add_term(Eigen::VectorXd& y, const Term& term, double tau0, std::uint64_t seed, SimulationCache& cache);

}  // namespace detail

}  // namespace allan
