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
/// n_k are standard normal deviates (normal_generator.hpp).

#include <allan/detail/math_constants.hpp>
#include <allan/error.hpp>
#include <allan/models.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

namespace allan {

namespace detail {

/// The smallest L >= n that is a multiple of 4 with no prime factor but 2, 3 and 5: Eigen's kissfft
/// makes a real inverse FFT of such an L from one complex FFT of L/2 (a multiple of 4, else it takes the
/// full complex transform), and its butterflies of 2, 3, 4 and 5 are the fast ones.
std::int64_t fft_size(std::int64_t n);

/// The largest flicker series: Eigen's FFT takes an int length, and L may reach about 1.07·n.
inline constexpr std::int64_t max_flicker_count = std::int64_t(1) << 30;

}  // namespace detail

/// What simulate() reuses between series of one length, such as a bootstrap's replicas: the flicker
/// filter's transfer function and FFT plans (their twiddle tables and buffers). One cache may serve
/// several threads at once; the series are bitwise those simulate() makes without it. With a flicker
/// term it holds about 28 bytes per FFT point, and 24 more per thread that used it, until destroyed.
class SimulationCache {
public:
    SimulationCache();
    ~SimulationCache();
    SimulationCache(const SimulationCache&) = delete;
    SimulationCache& operator=(const SimulationCache&) = delete;

    struct Impl;  // detail/simulation_terms.hpp
    Impl& impl() { return *impl_; }

private:
    std::unique_ptr<Impl> impl_;
};

namespace detail {

}  // namespace detail

/// The largest count simulate() takes: 2^40 samples (8 TiB of doubles), beyond any machine's memory; a
/// caller that knows its memory checks simulation_bytes() against it first.
inline constexpr std::int64_t max_simulation_count = std::int64_t(1) << 40;

/// About how many bytes simulate() allocates for `count` samples of `model`: the series (8 per sample)
/// and, with a flicker term, its FFT buffers (about 80 per sample: L <= 2·count points, complex and real).
double simulation_bytes(const Model& model, std::int64_t count);

namespace detail {

void check_simulation(double tau0, std::int64_t count);

}  // namespace detail

/// `count` samples at interval tau0 [s] of a model (units of its terms, models.hpp), from `seed`.
/// `cache` keeps what series of one length share (SimulationCache); the series does not depend on it.
/// Throws invalid_argument for tau0 not finite and positive, count < 1 or above max_simulation_count (with
/// a flicker term, above 2^30), or a term's invalid parameter.
Eigen::VectorXd simulate(const Model& model, double tau0, std::int64_t count, std::uint64_t seed, SimulationCache& cache);

/// As above, with a cache of its own (each call computes the flicker's transfer function and FFT plan).
Eigen::VectorXd simulate(const Model& model, double tau0, std::int64_t count, std::uint64_t seed);

/// As above for a single term; the same as a model made of that term alone.
Eigen::VectorXd simulate(const Term& term, double tau0, std::int64_t count, std::uint64_t seed);

}  // namespace allan
