#pragma once
/// @file
/// The model curve of each statistic a curve can hold: for every noise term (models.hpp), the exact
/// expectation of the estimator of adev/oadev, mdev, tdev and hdev/ohdev for the sampled series (rate
/// samples y_k at interval τ0, made as simulate.hpp makes them), i.e. what a curve's `avar` field holds on
/// average: u² for the variances, (u·s)² for tdev (the time variance). totdev has none (refused).
///
///   bool   has_expected_statistic(Statistic)                        adev, oadev, mdev, tdev, hdev, ohdev
///   double expected_statistic(const Term&, Statistic, m, tau0)      one term at cluster size m, τ = m·τ0
///   double expected_statistic(const Model&, Statistic, m, tau0)     the sum over the model's terms
///   ExpectedStatisticTable(stat, ms, tau0)                           prepared points, for a fit
///
/// Method: Greenhall's structure-function form (Greenhall 1983, "A structure function representation
/// theorem with applications to frequency stability estimation"; NIST SP 1065 §5.2 for the estimators).
/// Each statistic is s·E[z²] with z = Σ_j v_j·y_{i+j} an integer-weighted filter of the rate data:
///   AVAR  v = box_m * (δ_m − δ_0)             s = 1/(2m²)   (SP 1065 eq. 11; its mean over i: oadev)
///   MVAR  v = box_m * box_m * (δ_m − δ_0)     s = 1/(2m⁴)   (eq. 15)      TVAR = (mτ0)²/3·MVAR (eq. 17)
///   HVAR  v = box_m * (δ_0 − 2δ_m + δ_2m)     s = 1/(6m²)   (eq. 18; its mean over i: ohdev)
/// Since Σv = 0, E[z²] = −Σ_{k≥1} ρ(k)·D(k), with ρ the autocorrelation of v and D(k) = E[(y_{i+k} − y_i)²]
/// the term's structure function (2(R(0) − R(k)) for a stationary one). The estimator removes the mean
/// first; Σv = 0 makes that irrelevant. ρ is a polynomial (degree 1; degree 3 for MVAR) between multiples
/// of m. What the terms need of it is computed once per (filter, m), in O(m), and cached:
///   white    D = 2N²/τ0                               → ρ(0)·N²/τ0
///   quant    D(1) = 6Q²/τ0², D(k≥2) = 4Q²/τ0²          → 2(ρ(0) − ρ(1))·Q²/τ0²
///   rw       D = K²τ0·k                               → −K²τ0·Σ_k k·ρ(k)
///   flicker  D = (4B²/π)·Σ_{j=1}^{k} 1/(2j−1)          → a cached sum (Kasdin–Walter, as simulated)
///   ramp     deterministic                            → (Rτ0·Σ_j j·v_j)²
///   gm, gm2, sine: R(k) = Re(a·e^{λk}) → a Taylor series in λ of the D-form when |λ|·span <= 2, the
///            geometric sums over ρ's polynomial pieces in closed form otherwise (no cancellation in either).
/// For adev/oadev the closed forms of models.hpp (avar_discrete) are returned, except flicker's, whose
/// avar_discrete is the plateau beyond m = 256 (within 3e-5) while this one is exact at every m.
///
/// Cost: O(1) per term and point (about 0.1 µs) once a (filter, m) is known; the first use of a (filter, m)
/// costs O(m) (a few ms at m = 3e4). The free functions keep a per-thread cache (thread_local, bounded), so
/// they may be called from several threads; an ExpectedStatisticTable holds its points' data itself and is
/// immutable, so one table may be evaluated from several threads at once.
/// Bad arguments (totdev, m < 1, tau0 not finite and > 0, a term's invalid parameter) throw
/// allan::invalid_argument.

#include <allan/curve.hpp>
#include <allan/detail/compensated_sum.hpp>
#include <allan/detail/math_constants.hpp>
#include <allan/error.hpp>
#include <allan/models.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

namespace allan {

/// Whether expected_statistic() has a model curve for `stat`: adev, oadev, mdev, tdev, hdev and ohdev.
/// Not totdev: its expectation depends on the reflected extension and on the record length (it is biased
/// for random-walk FM), so it is no function of the term and m alone.
bool has_expected_statistic(Statistic stat);

namespace detail::expected {


/// The three filters behind the six statistics (adev/oadev share one expectation, as do hdev/ohdev, and
/// tdev is mdev times (mτ0)²/3).
enum class Filter { allan, modified, hadamard };

Filter filter_of(Statistic stat);

/// Moments μ_1 … μ_series_terms are kept: with |λ|·span <= series_radius the series' remainder is below
/// 2^29/29! ≈ 6e-23 of its first term.
constexpr int series_terms = 28;
constexpr double series_radius = 2.0;
/// Up to this m (span <= 3m) a term's sum is taken directly over ρ, which is then kept.
constexpr std::int64_t direct_largest_m = 8;
/// The per-thread cache is emptied when it reaches this many (filter, m).
constexpr std::size_t cache_capacity = 2048;

/// (m − |j|)₊: the autocorrelation of box_m, m ones.
double triangle(std::int64_t m, std::int64_t j);

/// box_m^{*4}(K), the discrete cubic B-spline: Σ_{j: jm <= K} (−1)^j·C(4, j)·C(K − jm + 3, 3), taken on the
/// nearer half of its symmetric support [0, 4m − 4], where only j = 0, 1 contribute.
double box4(std::int64_t m, std::int64_t K);

/// ρ(k) = Σ_j v_j·v_{j+k} for the integer weights v of `filter` (file comment): the autocorrelation of the
/// outer difference (δ_m − δ_0: 2, −1 at ±m; δ_0 − 2δ_m + δ_2m: 6, −4 at ±m, 1 at ±2m) convolved with
/// that of the boxes (a triangle, or for MVAR's two boxes the B-spline box_m^{*4} centred).
double autocorrelation(Filter filter, std::int64_t m, std::int64_t k);

/// The largest lag with ρ ≠ 0 (the filter is span + 1 samples long) and the number of pieces [im, (i+1)m)
/// on which ρ is one polynomial.
std::int64_t span_of(Filter filter, std::int64_t m);
int piece_count(Filter filter);

/// One polynomial piece P(t) = ρ(a + t), t = 0 … m, in the form the closed-form sums need: the forward
/// differences Δ^p P (unit step in t) at t = 0 and at t = m, p = 0 … 3.
struct Piece {
    std::array<double, 4> start{}, end{};
};

/// What every term needs of ρ at one (filter, m); all of it independent of the term.
struct FilterResponse {
    Filter filter = Filter::allan;
    std::int64_t m = 0;
    std::int64_t span = 0;     ///< L: ρ(k) = 0 for k > L
    double scale = 0;          ///< the statistic (MVAR for tdev) is scale·E[z²]
    double rho0 = 0, rho1 = 0; ///< ρ(0), ρ(1)
    double lag_moment = 0;     ///< Σ_{k≥1} k·ρ(k)
    double flicker_sum = 0;    ///< Σ_{k≥1} ρ(k)·Σ_{j=1}^{k} 1/(2j−1)
    double drift_gain = 0;     ///< Σ_j j·v_j (closed form: m², m³, 0)
    std::array<double, series_terms + 1> moments{};  ///< moments[n] = Σ_{k≥1} ρ(k)·(k/L)^n, n >= 1
    std::vector<Piece> pieces;  ///< m > direct_largest_m: the pieces [im, (i+1)m)
    std::vector<double> rho;    ///< m <= direct_largest_m: ρ(0 … L)
};

/// The cubic through (s_j, y_j), j = 0 … 3, s_0 = 0, as coefficients of 1, s, s², s³ (Newton's divided
/// differences, then expanded).
std::array<double, 4> cubic_through(const std::array<double, 4>& s, std::array<double, 4> y);

/// ρ's piece [a, a + m] from four well-spread points (ρ is exactly cubic there), so that its differences
/// are as accurate as ρ itself: differencing adjacent values would cost a factor m³ for MVAR.
Piece make_piece(Filter filter, std::int64_t m, std::int64_t a);

FilterResponse make_filter_response(Filter filter, std::int64_t m);

/// The response of (filter, m), from this thread's cache.
std::shared_ptr<const FilterResponse> cached_response(Filter filter, std::int64_t m);

// ---------------------------------------------------------------------------------------------------------
// Terms with R(k) = Re(a·e^{λk}), k >= 0 (gm, gm2, sine).

/// R(k) = Re(amplitude·e^{λk}), λ = −decay + 2πi·cycles per sample, cycles reduced to [−1/2, 1/2] (the
/// samples alias to it exactly). `smooth`: Re(amplitude·λ) = 0 exactly (R′(0) = 0, gm2), so the first-order
/// terms, which would only cancel, are dropped.
struct ExponentialCovariance {
    std::complex<double> amplitude;  ///< [u²]; Re(amplitude) = R(0)
    double decay = 0;                ///< per sample, >= 0
    double cycles = 0;               ///< per sample, in [−1/2, 1/2]
    bool smooth = false;
};

/// e^{λk}, the phase reduced to a fraction of a turn before the trigonometry.
std::complex<double> power_of(const ExponentialCovariance& e, double k);

/// e^{λk} − 1 without cancellation.
std::complex<double> expm1_of(const ExponentialCovariance& e, double k);

std::complex<double> lambda_of(const ExponentialCovariance& e);

/// E[z²] = 2·Re(a·Σ_{n≥1} λ^n/n!·Σ_k ρ(k)k^n): the D-form −Σρ(k)·2Re(a(1 − e^{λk})) expanded in λ.
double exponential_series(const FilterResponse& f, const ExponentialCovariance& e);

/// E[z²] = Re(a·(2S − ρ(0))), S = Σ_{k≥0} ρ(k)r^k, r = e^{λ}. On a piece, Σ_{t<m} P(t)r^t = Q(0) − Q(m)r^m
/// with Q − r·Q(· + 1) = P, i.e. Q = Σ_p β^pΔ^pP/(1 − r), β = r/(1 − r) (summation by parts).
double exponential_pieces(const FilterResponse& f, const ExponentialCovariance& e);

/// e^z − 1 − z − z²/2 at z = λk, |z| <= 1, by its series.
std::complex<double> expm1_beyond_quadratic(const ExponentialCovariance& e, double k);

/// E[z²] = 2·Re(a·Σ_{k≥1} ρ(k)(e^{λk} − 1)), term by term (small m). While |λ|·span <= 1 its first- and
/// second-order parts come from the exact moments Σkρ(k) and Σk²ρ(k) instead, which would cancel in the
/// sum (the first vanishes for a smooth covariance, the second for HVAR).
double exponential_direct(const FilterResponse& f, const ExponentialCovariance& e);

double filtered_variance(const FilterResponse& f, const ExponentialCovariance& e);

// ---------------------------------------------------------------------------------------------------------
// E[z²] of each term, z = Σ v_j·y_j (file comment; the samples as simulate.hpp makes them).

/// y_k = (N/√τ0)·n_k.
double filtered_variance(const WhiteNoise& t, const FilterResponse& f, double tau0);

/// y_k = (θ_{k+1} − θ_k)/τ0, θ white of variance Q²: R(0) = 2Q²/τ0², R(±1) = −Q²/τ0².
double filtered_variance(const Quantization& t, const FilterResponse& f, double tau0);

/// Increments of variance K²τ0: D(k) = K²τ0·k.
double filtered_variance(const RandomWalk& t, const FilterResponse& f, double tau0);

/// Kasdin–Walter flicker (one-sided PSD B²τ0/sin(πfτ0) up to 1/(2τ0)): D(k) = 4∫G(f)sin²(πfkτ0)df
/// = (4B²/π)∫₀^{π/2} sin²(kx)/sin x dx = (4B²/π)Σ_{j=1}^{k} 1/(2j−1), since sin²(kx)/sin x = Σ_j sin((2j−1)x).
double filtered_variance(const FlickerNoise& t, const FilterResponse& f, double);

/// y_k = R·τ0·k: z = Rτ0·Σ_j j·v_j for every i (Σv = 0).
double filtered_variance(const RateRamp& t, const FilterResponse& f, double tau0);

/// AR(1) with φ = e^{−τ0/Tc}: R(k) = σ²φ^k.
double filtered_variance(const GaussMarkov& t, const FilterResponse& f, double tau0);

/// Random phase: R(k) = (A²/2)·cos(2πf0τ0k); 0 when f0·τ0 is an integer (constant samples).
double filtered_variance(const Sinusoid& t, const FilterResponse& f, double tau0);

/// R(k) = σ²·Re[(1 − ic)·e^{(−ζω₀ + iω_d)kτ0}], c = ζ/√(1−ζ²) (models.hpp, gm2_form); smooth unless the
/// sampling aliases ω_d (ω_d·τ0 > π).
double filtered_variance(const SecondOrderGaussMarkov& t, const FilterResponse& f, double tau0);

template <class T, class = void>
struct has_structure_function : std::false_type {};
template <class T>
struct has_structure_function<T, std::void_t<decltype(structure_function(std::declval<const T&>(), 0.0))>> : std::true_type {};

/// Any other stationary term, from its structure function or else its autocovariance (found by
/// argument-dependent lookup, lag in s): E[z²] = −Σ_{k≥1} ρ(k)·D(k), O(m) per evaluation. A new term
/// with R(k) = Re(a·e^{λk}) needs only an overload like gm2's above to be O(1).
template <class T>
auto filtered_variance(const T& t, const FilterResponse& f, double tau0) -> decltype(autocovariance(t, 0.0), double()) {
    CompensatedSum<double> sum;
    const double r0 = autocovariance(t, 0.0);
    for (std::int64_t k = 1; k <= f.span; ++k) {
        const double lag = static_cast<double>(k) * tau0;
        double d;
        if constexpr (has_structure_function<T>::value) d = structure_function(t, lag);
        else d = 2.0 * (r0 - autocovariance(t, lag));
        sum.add(-autocorrelation(f.filter, f.m, k) * d);
    }
    return sum.value();
}

// ---------------------------------------------------------------------------------------------------------

[[noreturn]] void throw_no_model_curve(Statistic stat);

void check_point(Statistic stat, std::int64_t m, double tau0);

bool allan_family(Statistic stat);

/// Whether the term's value at an AVAR point is models.hpp's avar_discrete (all but flicker, file comment).
template <class T>
constexpr bool avar_closed_form = !std::is_same_v<T, FlickerNoise>;

/// One term's statistic at a checked point by the structure-function route, `f` the response of
/// (filter_of(stat), m).
template <class T>
double filter_statistic(const T& t, Statistic stat, double tau0, const FilterResponse& f) {
    models::check(t);
    double v = std::max(0.0, filtered_variance(t, f, tau0)) * f.scale;  // a variance: no rounding below 0
    if (stat == Statistic::tdev) {
        const double tau = static_cast<double>(f.m) * tau0;
        v *= tau * tau / 3.0;
    }
    return v;
}

/// The structure-function route for every statistic, AVAR included (the tests' check of avar_discrete).
double filter_statistic(const Term& term, Statistic stat, std::int64_t m, double tau0);

/// One term's statistic at a checked point; `f` the response of (filter_of(stat), m), which an AVAR point
/// needs for flicker only (else it may be null).
template <class T>
double term_statistic(const T& t, Statistic stat, std::int64_t m, double tau0, const FilterResponse* f) {
    if constexpr (avar_closed_form<T>)
        if (allan_family(stat)) return avar_discrete(t, m, tau0);
    return filter_statistic(t, stat, tau0, *f);
}

double term_statistic(const Term& term, Statistic stat, std::int64_t m, double tau0, const FilterResponse* f);

/// Whether an AVAR point of the term needs the filter response.
bool needs_response(const Term& term, Statistic stat);

}  // namespace detail::expected

/// The expectation of the estimator of `stat` for the sampled series of one term, at cluster size m >= 1
/// (τ = m·τ0) and sample interval tau0 [s] > 0: what the curve's `avar` field holds on average, in u² (the
/// term's data unit u; tdev: the time variance, in (u·s)²). adev and oadev share it, as hdev and ohdev do.
/// Exact for the sampled series (file comment), not the continuous-time curve. Throws invalid_argument for
/// totdev (no model curve), m < 1, tau0 not finite and > 0, or an invalid term.
double expected_statistic(const Term& term, Statistic stat, std::int64_t m, double tau0);

/// The sum over the model's terms [u²; tdev (u·s)²] (0 for an empty model); arguments as above.
double expected_statistic(const Model& model, Statistic stat, std::int64_t m, double tau0);

/// A statistic's model curve at fixed points (a fit's points): built once from the statistic, the cluster
/// sizes and τ0 (the O(m) work per point done here), then evaluated for any model in O(1) per term and
/// point. Values as expected_statistic(). Immutable: may be evaluated from several threads at once.
class ExpectedStatisticTable {
public:
    /// @param stat  the curve's statistic (not totdev).  @param ms  cluster sizes (each >= 1), in order.
    /// @param tau0  sample interval [s] (> 0).  Throws invalid_argument as expected_statistic().
    ExpectedStatisticTable(Statistic stat, const std::vector<std::int64_t>& ms, double tau0) : stat_(stat), tau0_(tau0) {
        if (ms.empty()) detail::expected::check_point(stat, 1, tau0);
        m_ = ms;
        responses_.reserve(ms.size());
        for (const std::int64_t m : ms) {
            detail::expected::check_point(stat, m, tau0);
            responses_.push_back(detail::expected::cached_response(detail::expected::filter_of(stat), m));
        }
    }

    Statistic statistic() const noexcept { return stat_; }
    double tau0() const noexcept { return tau0_; }
    std::size_t size() const noexcept { return m_.size(); }
    /// Cluster size of point `point` (< size()).
    std::int64_t m(std::size_t point) const { return m_[point]; }

    /// One term at point `point` (< size()) [u²; tdev (u·s)²].
    double value(const Term& term, std::size_t point) const {
        ALLAN_ASSERT(point < size());
        return detail::expected::term_statistic(term, stat_, m_[point], tau0_, responses_[point].get());
    }

    /// The model (sum of its terms) at point `point` (< size()).
    double value(const Model& model, std::size_t point) const {
        double sum = 0;
        for (const Term& term : model.terms) sum += value(term, point);
        return sum;
    }

    /// The term at every point, in the order of the cluster sizes.
    Eigen::VectorXd values(const Term& term) const {
        Eigen::VectorXd out(static_cast<Eigen::Index>(size()));
        for (std::size_t i = 0; i < size(); ++i) out(static_cast<Eigen::Index>(i)) = value(term, i);
        return out;
    }

    /// The model at every point, in the order of the cluster sizes.
    Eigen::VectorXd values(const Model& model) const {
        Eigen::VectorXd out = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(size()));
        for (const Term& term : model.terms) out += values(term);
        return out;
    }

private:
    Statistic stat_;
    double tau0_;
    std::vector<std::int64_t> m_;
    std::vector<std::shared_ptr<const detail::expected::FilterResponse>> responses_;
};

}  // namespace allan
