#pragma once
/// @file
/// The noise-model catalogue (Niu et al. 2013, Table 1; IEEE Std 952-1997 Annex C): the terms an Allan
/// curve is read as, each with its continuous-time Allan variance, its exact discrete-time Allan variance
/// for a sampled series (where one exists), and its one-sided PSD; and a Model, a sum of terms.
///
/// Units (docs/design.md §2): u is the data unit, times in s, frequencies in Hz.
///   quantization Q [u·s]   AVAR 3Q²/τ²          white N [u/√Hz]      AVAR N²/τ
///   flicker B [u]          AVAR 2B²ln2/π        random walk K [u·√Hz] AVAR K²τ/3
///   rate ramp R [u/s]      AVAR R²τ²/2          Gauss–Markov Tc [s], σ [u] (stationary std), q = σ·√(2/Tc)
///   sinusoid A [u], f0 [Hz]  AVAR A²·sin⁴(πf0τ)/(πf0τ)²
///   2nd-order Gauss–Markov σ [u], ω₀ [rad/s], ζ (in (0, 1))  AVAR σ²·Re[(1 − iζ/√(1−ζ²))·gm_shape((ζω₀ − iω_d)τ)]
///
/// Functions, for every term T and for Model (the sum of its terms) and Term (the variant):
///   double avar(const T&, double tau)                        continuous-time Allan variance [u²] at τ [s]
///   double avar_discrete(const T&, std::int64_t m, double tau0)  exact AVAR of the sampled series [u²]
///   bool   has_discrete_avar(const T&)                       true for every term (flicker: the Kasdin–Walter process)
///   double psd(const T&, double f)                           one-sided PSD [u²/Hz] at f [Hz]
///   double psd(const Quantization&, double f, double tau0)   quantization needs the sample interval
///   double autocovariance(const GaussMarkov& / const SecondOrderGaussMarkov&, double lag)  [u²] at lag [s]
///   double structure_function(const SecondOrderGaussMarkov&, double lag)  2(R(0) − R(lag)) [u²]
///   SpectralLine spectral_line(const Sinusoid&)              a sinusoid's power is a line, not a density
///   std::string term_name(const Term&)                       "white", "flicker", "rw", "gm", "quant", ... (term_traits.hpp)
/// Every psd is the continuous-time PSD G whose Allan integral σ²(τ) = 2∫₀^∞ G(f)·sin⁴(πfτ)/(πfτ)² df
/// gives avar (quantization: exactly at τ = m·τ0). Bad arguments throw allan::invalid_argument.

#include <allan/detail/math_constants.hpp>
#include <allan/error.hpp>

#include <cmath>
#include <complex>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace allan {

namespace detail::models {


std::string number(double x);

/// Cold path of the checks below: the message is built only when the check fails.
[[noreturn]] void throw_bad_value(const char* where, const char* name, const char* rule, double x,
                                         const char* unit);

void require_positive(double x, const char* where, const char* name, const char* unit);

void require_nonnegative(double x, const char* where, const char* name, const char* unit);

}  // namespace detail::models

/// Quantization noise: AVAR(τ) = 3Q²/τ² (IEEE 952 Annex C, quantization noise). Sampled as white
/// noise of std Q on the integral of the series (angle for a gyro), differenced: y_k = (θ_{k+1} − θ_k)/τ0.
struct Quantization {
    double Q = 0;  ///< [u·s]
    /// @param Q  quantization coefficient, in u·s (a quantizer of step S has Q = S/√12).
    static Quantization from_coefficient(double Q) { return {Q}; }
};

/// White noise (angle/velocity random walk of IEEE 952): AVAR(τ) = N²/τ.
struct WhiteNoise {
    double N = 0;  ///< noise density [u/√Hz] = [u·s^½]
    /// @param N  noise density, in u/√Hz.
    static WhiteNoise from_density(double N) { return {N}; }
    /// A white series of per-sample standard deviation s [u] at interval tau0 [s] has N = s·√τ0.
    /// Throws invalid_argument unless s >= 0 and tau0 > 0 (both finite).
    static WhiteNoise from_sample_std(double s, double tau0) {
        detail::models::require_nonnegative(s, "WhiteNoise::from_sample_std", "s", " u");
        detail::models::require_positive(tau0, "WhiteNoise::from_sample_std", "tau0", " s");
        return {s * std::sqrt(tau0)};
    }
    /// Per-sample standard deviation [u] at interval tau0 [s] (> 0, else invalid_argument).
    double sample_std(double tau0) const {
        detail::models::require_positive(tau0, "WhiteNoise::sample_std", "tau0", " s");
        return N / std::sqrt(tau0);
    }
};

/// Flicker noise (bias instability): AVAR plateau 2B²ln2/π, i.e. ADEV ≈ 0.6643·B.
struct FlickerNoise {
    double B = 0;  ///< bias-instability coefficient [u]
    /// @param B  bias-instability coefficient, in u.
    static FlickerNoise from_coefficient(double B) { return {B}; }
};

/// Random walk (rate random walk of IEEE 952): AVAR(τ) = K²τ/3.
struct RandomWalk {
    double K = 0;  ///< [u·√Hz] = [u·s^-½]
    /// @param K  random-walk coefficient, in u·√Hz.
    static RandomWalk from_density(double K) { return {K}; }
    /// A random walk whose increments per sample have standard deviation s [u] at interval tau0 [s]:
    /// K = s/√τ0. Throws invalid_argument unless s >= 0 and tau0 > 0 (both finite).
    static RandomWalk from_increment_std(double s, double tau0) {
        detail::models::require_nonnegative(s, "RandomWalk::from_increment_std", "s", " u");
        detail::models::require_positive(tau0, "RandomWalk::from_increment_std", "tau0", " s");
        return {s / std::sqrt(tau0)};
    }
    /// Standard deviation [u] of the increment per sample at interval tau0 [s] (> 0, else invalid_argument).
    double increment_std(double tau0) const {
        detail::models::require_positive(tau0, "RandomWalk::increment_std", "tau0", " s");
        return K * std::sqrt(tau0);
    }
};

/// Rate ramp (a constant drift of the series): AVAR(τ) = R²τ²/2.
struct RateRamp {
    double R = 0;  ///< [u/s]
    /// @param R  slope of the series, in u/s.
    static RateRamp from_slope(double R) { return {R}; }
};

/// 1st-order Gauss–Markov process: dx/dt = −x/Tc + w, stationary standard deviation σ, driving density q
/// with σ = q·√(Tc/2) (docs/design.md §3; the paper's Table 1 writes √(0.5·q·Tc), which is not consistent).
struct GaussMarkov {
    double tc = 0;     ///< correlation time Tc [s]
    double sigma = 0;  ///< stationary standard deviation σ [u]
    /// @param tc     correlation time, in s.  @param sigma  stationary standard deviation, in u.
    static GaussMarkov from_sigma(double tc, double sigma) { return {tc, sigma}; }
    /// @param tc  correlation time, in s.  @param q  driving white-noise density, in u/√s (u·Hz^½).
    /// Throws invalid_argument unless tc > 0 and q >= 0 (both finite).
    static GaussMarkov from_q(double tc, double q) {
        detail::models::require_positive(tc, "GaussMarkov::from_q", "tc", " s");
        detail::models::require_nonnegative(q, "GaussMarkov::from_q", "q", " u/sqrt(s)");
        return {tc, q * std::sqrt(tc / 2.0)};
    }
    /// Driving white-noise density q = σ·√(2/Tc) [u/√s]; invalid_argument unless tc > 0.
    double q() const {
        detail::models::require_positive(tc, "GaussMarkov::q", "tc", " s");
        return sigma * std::sqrt(2.0 / tc);
    }
};

/// A sinusoid of amplitude A and frequency f0 (random phase): AVAR(τ) = A²·sin⁴(πf0τ)/(πf0τ)².
struct Sinusoid {
    double A = 0;   ///< amplitude [u]
    double f0 = 0;  ///< frequency [Hz]
    /// @param A  amplitude, in u.  @param f0  frequency, in Hz.
    static Sinusoid from_amplitude(double A, double f0) { return {A, f0}; }
};

/// 2nd-order Gauss–Markov process, a damped oscillator driven by white noise (Brown & Hwang 2012, ch. 2;
/// the classic model of GPS Selective Availability): x'' + 2ζω₀x' + ω₀²x = w, E[w(t)w(s)] = q·δ(t − s),
/// q = 4ζω₀³σ². Underdamped only, 0 < ζ < 1 (ζ >= 1 is a sum of first-order GMs). Its autocovariance is
/// R(t) = σ²e^{−ζω₀|t|}(cos ω_d t + ζ/√(1−ζ²)·sin ω_d|t|), ω_d = ω₀√(1−ζ²) (autocovariance()).
struct SecondOrderGaussMarkov {
    /// The damping ratio of the literature on SA, 1/√2 (the SPEC's default).
    static constexpr double default_zeta = 0.70710678118654752440;
    double sigma = 0;            ///< stationary standard deviation σ [u]
    double w0 = 0;               ///< natural (undamped) angular frequency ω₀ [rad/s]
    double zeta = default_zeta;  ///< damping ratio ζ, dimensionless, in (0, 1)
    /// @param sigma  stationary standard deviation, in u.  @param w0  natural angular frequency, in rad/s.
    /// @param zeta   damping ratio, in (0, 1) (default 1/√2).
    static SecondOrderGaussMarkov from_sigma(double sigma, double w0, double zeta = default_zeta) { return {sigma, w0, zeta}; }
    /// Driving white-noise intensity q = 4ζω₀³σ² [u²/s³] (two-sided PSD of w).
    double q() const { return 4.0 * zeta * w0 * w0 * w0 * sigma * sigma; }
};

/// One term of a model. New alternatives go at the end (the indices of the others are kept).
using Term = std::variant<Quantization, WhiteNoise, FlickerNoise, RandomWalk, RateRamp, GaussMarkov, Sinusoid,
                          SecondOrderGaussMarkov>;

}  // namespace allan

#include <allan/term_traits.hpp>  // the facts of every term type above (names, parameters, units, bounds)

namespace allan {

/// A noise model: the sum of independent terms (their variances and PSDs add).
struct Model {
    std::vector<Term> terms;
};

/// A spectral line: power [u²] concentrated at frequency f [Hz] (a δ in the one-sided PSD).
struct SpectralLine {
    double f = 0;      ///< [Hz]
    double power = 0;  ///< [u²], the variance the line carries
};

// ---------------------------------------------------------------------------------------------------------
// Checks of the arguments and of each term's parameters (terms may be aggregate-initialised, so every
// function checks the term it is given).

namespace detail::models {

void check_tau(double tau, const char* where);
void check_frequency(double f, const char* where);

void check_cluster(std::int64_t m, double tau0, const char* where);

/// Cold path of check(): "gm: tc must be finite and > 0, got -2 s" (with `prefix` in front).
[[noreturn]] void throw_bad_parameter(const char* prefix, const char* term, const ParameterInfo& p, double x);

/// Every parameter of a term within its bound (term_traits.hpp); `prefix` goes in front of the message.
template <class T>
void check(const T& t, const char* prefix = "") {
    for (const auto& p : TermTraits<T>::parameters) {
        const double x = t.*(p.member);
        if (!(std::isfinite(x) && satisfies(p.info.bound, x))) throw_bad_parameter(prefix, TermTraits<T>::name, p.info, x);
    }
}

/// sin(π·t), reduced to |t| <= 1/2 first so that a large t (many periods) keeps its accuracy.
double sin_pi(double t);

/// e^z − 1 without cancellation for small |z|, real or complex (std has no complex expm1).
double expm1_of(double z);
std::complex<double> expm1_of(std::complex<double> z);

/// The Gauss–Markov Allan variance over σ² at x = T/Tc: (2x − 3 + 4e^{−x} − e^{−2x})/x²
/// (Table 1 with (q·Tc)² = 2σ²Tc). Below |x| = 1/2 its Taylor series Σ_{n≥3} (−1)^{n+1}(2^n − 4)x^{n−2}/n!,
/// since the closed form cancels to O(x³). Scalar is double or std::complex<double>: the Allan variance is
/// linear in the autocovariance, so e^{−λ|t|} with complex λ (Re λ > 0) gives gm_shape(λT) by analytic
/// continuation (the gm2 term).
template <class Scalar>
Scalar gm_shape(Scalar x) {
    using std::abs;
    if (abs(x) < 0.5) {
        Scalar p1 = x / 6.0, p2 = 8.0 * x / 6.0;  // x^{n−2}/n! and 2^n·x^{n−2}/n! at n = 3
        Scalar sum = 0;
        double sign = 1;
        for (int n = 3; n < 60; ++n) {
            const Scalar term = sign * (p2 - 4.0 * p1);
            sum += term;
            if (std::abs(term) <= 1e-17 * std::abs(sum)) break;
            p1 *= x / static_cast<double>(n + 1);
            p2 *= 2.0 * x / static_cast<double>(n + 1);
            sign = -sign;
        }
        return sum;
    }
    const Scalar e = std::exp(-x);
    return (2.0 - (3.0 - 4.0 * e + e * e) / x) / x;
}

/// The discrete Gauss–Markov (AR(1), φ = e^{−x}, x = τ0/Tc) Allan variance over σ² at cluster size m
/// (docs/design.md §3): (m − 3φ − mφ² + 4φ^{m+1} − φ^{2m+1}) / (m²(1−φ)²). The numerator cancels to
/// O(m³x³) while (2m+1)·|x| is small: there its Taylor series in x, Σ_{n≥3} (−1)^n c_n x^n/n! with
/// c_n = −3 − m·2^n + 4(m+1)^n − (2m+1)^n. Scalar double or std::complex<double> (as gm_shape: the sum of
/// docs/design.md §3 is a geometric one, valid for any φ ≠ 1).
template <class Scalar>
Scalar gm_discrete_shape(std::int64_t m, Scalar x) {
    using std::abs;
    const double md = static_cast<double>(m);
    const Scalar a = -expm1_of(-x);  // 1 − φ
    if ((2.0 * md + 1.0) * abs(x) < 1.0) {
        // Terms k^n·x^{n−2}/n! for k = 1, 2, m+1, 2m+1, starting at n = 3; the sum is numerator/x².
        const double k3 = md + 1.0, k4 = 2.0 * md + 1.0;
        Scalar p1 = x / 6.0, p2 = 8.0 * x / 6.0, p3 = k3 * k3 * k3 * x / 6.0, p4 = k4 * k4 * k4 * x / 6.0;
        Scalar sum = 0;
        double sign = -1;
        for (int n = 3; n < 80; ++n) {
            const Scalar term = sign * (-3.0 * p1 - md * p2 + 4.0 * p3 - p4);
            sum += term;
            if (abs(term) <= 1e-17 * abs(sum)) break;
            const Scalar step = x / static_cast<double>(n + 1);
            p1 *= step;
            p2 *= 2.0 * step;
            p3 *= k3 * step;
            p4 *= k4 * step;
            sign = -sign;
        }
        const Scalar a_over_x = a / x;
        return sum / (md * md * a_over_x * a_over_x);
    }
    const Scalar phi = std::exp(-x);
    const Scalar b = -expm1_of(-md * x);  // 1 − φ^m
    const Scalar numerator = md * -expm1_of(-2.0 * x) - phi * b * (2.0 + b);  // m(1−φ²) − φ(1−φ^m)(3−φ^m)
    return numerator / (md * md * a * a);
}

// The second-order Gauss–Markov term in complex form (Brown & Hwang 2012, ch. 2, for the process):
// R(t)/σ² = Re[(1 − ic)·e^{−λ|t|}], c = ζ/√(1−ζ²), λ = ζω₀ − iω_d, so every curve linear in R is
// σ²·Re[(1 − ic)·(the first-order GM's curve with 1/Tc → λ)]. With ζ = sin θ: λ = −iω₀e^{iθ} and
// (1 − ic)·λ^k = (−i)^k ω₀^k e^{i(k−1)θ}/cos θ, whose real part ω₀^k·cos((k−1)θ − kπ/2)/cos θ is 0 at k = 1:
// the series below drop that term exactly instead of letting it cancel.

/// cos((k−1)θ − kπ/2), without rounding kπ/2.
double gm2_series_factor(int k, double theta);

/// θ = asin ζ, cos θ = √(1 − ζ²), λ = ζω₀ − iω_d [rad/s], and the weight 1 − ic.
struct Gm2Form {
    double theta, cos_theta;
    std::complex<double> lambda, weight;
};

Gm2Form gm2_form(const SecondOrderGaussMarkov& t);

/// The gm2 Allan variance over σ² at u = ω₀τ < 1, Re[(1 − ic)·gm_shape(λτ)] from gm_shape's series:
/// Σ_{k≥2} (−1)^{k+1}(2^{k+2} − 4)/(k+2)!·u^k·cos((k−1)θ − kπ/2)/cos θ (→ u²/2: ADEV slope +1).
double gm2_shape_series(double u, const Gm2Form& g);

/// The sampled gm2's Allan variance over σ² at cluster size m, x = λτ0: Re[(1 − ic)·gm_discrete_shape(m, x)].
/// gm_discrete_shape is α₁x + O(x²) with α₁ = (2m² + 1)/(3m) real, and Re[(1 − ic)α₁x] = 0 would cancel
/// while (2m+1)|x| < 1; there the series drops it: with r = (1 − e^{−x})/x and S' the numerator series
/// without its n = 3 term α₁m²x, gm_discrete_shape − α₁x = (S' − α₁m²x·(r − 1)(r + 1))/(m²r²).
double gm2_discrete_shape(std::int64_t m, double tau0, const Gm2Form& g);

/// 1 − R(t)/σ² of the gm2 at u = ω₀|t|: for u < 1 the series −Σ_{k≥2} (−u)^k·cos((k−1)θ − kπ/2)/(k!·cos θ)
/// (→ u²/2), which does not cancel; the closed form above.
double gm2_one_minus_correlation(double u, const SecondOrderGaussMarkov& t, const Gm2Form& g);

/// The exact discretisation of the gm2 state (x [u], x' [u/s]) at step dt [s] (Brown & Hwang 2012, ch. 3;
/// Van Loan 1978): Φ = e^{F·dt}, F = [0 1; −ω₀² −2ζω₀], in closed form; Qd = q∫₀^dt h hᵀ ds with
/// h(s) = (g(s), g'(s)) and g the impulse response e^{−ζω₀s}sin(ω_d s)/ω_d. Qd12 = q·g(dt)²/2 exactly
/// (d(g²/2) = g g'); Qd11 and Qd22 from the power series of g (Taylor coefficients from g'' = −2ζω₀g' − ω₀²g)
/// while ω₀dt < 1, where P∞ − ΦP∞Φᵀ would cancel to O((ω₀dt)³); from P∞ − ΦP∞Φᵀ, P∞ = diag(σ², ω₀²σ²),
/// above. Units: Φ [1, s; 1/s², 1], Qd [u², u²/s; u²/s, u²/s²].
struct Gm2Step {
    double phi[2][2];
    double qd11, qd12, qd22;
};

Gm2Step gm2_step(const SecondOrderGaussMarkov& t, double dt);

}  // namespace detail::models

// ---------------------------------------------------------------------------------------------------------
// Continuous-time Allan variance [u²] at cluster time tau [s] (> 0).

/// 3Q²/τ². IEEE Std 952-1997 Annex C (quantization noise).
double avar(const Quantization& t, double tau);

/// N²/τ. IEEE Std 952-1997 Annex C (angle random walk); Niu et al. 2013, Table 1.
double avar(const WhiteNoise& t, double tau);

/// 2B²ln2/π, independent of τ. IEEE Std 952-1997 Annex C (bias instability); Niu et al. 2013, Table 1.
/// IEEE 952 derives it for a 1/f PSD cut off below f_c and quotes this flat part (τ ≫ 1/f_c); for the
/// PSD B²/(πf) without cut-off (psd() here) it is exact at every τ, since ∫₀^∞ sin⁴u/u³ du = ln 2.
double avar(const FlickerNoise& t, double tau);

/// K²τ/3. IEEE Std 952-1997 Annex C (rate random walk); Niu et al. 2013, Table 1.
double avar(const RandomWalk& t, double tau);

/// R²τ²/2. IEEE Std 952-1997 Annex C (rate ramp).
double avar(const RateRamp& t, double tau);

/// (q·Tc)²/T·[1 − Tc/(2T)(3 − 4e^{−T/Tc} + e^{−2T/Tc})] with q = σ·√(2/Tc). IEEE Std 952-1997
/// Annex C (correlated noise); Niu et al. 2013, Table 1, with σ = q·√(Tc/2) (docs/design.md §3).
/// A series expansion below T = Tc/2 keeps full relative accuracy as T/Tc → 0 (→ q²T/3).
double avar(const GaussMarkov& t, double tau);

/// σ²·Re[(1 − ic)·gm_shape(λτ)], λ = ζω₀ − iω_d, c = ζ/√(1−ζ²): the first-order GM's form continued to the
/// complex rate λ of R(t) = σ²Re[(1 − ic)e^{−λ|t|}] (Brown & Hwang 2012, ch. 2, for R; docs/design.md §3 for AVAR
/// as a linear functional of R). → σ²(ω₀τ)²/2 for ω₀τ ≪ 1 (slope +1 in ADEV: the process is smooth),
/// → 4ζσ²/(ω₀τ) for ω₀τ ≫ 1 (white, N² = G(0)/2). Below ω₀τ = 1 a real series that drops the term which
/// cancels exactly (see gm2_shape_series), so the relative accuracy holds as ω₀τ → 0.
double avar(const SecondOrderGaussMarkov& t, double tau);

/// A²·sin⁴(πf0τ)/(πf0τ)². IEEE Std 952-1997 Annex C (sinusoidal noise), amplitude A = Ω0;
/// it is the Allan integral of the line (A²/2)·δ(f − f0). 0 for f0 = 0 (a random constant).
double avar(const Sinusoid& t, double tau);

// ---------------------------------------------------------------------------------------------------------
// Whether a term has an exact discrete-time Allan variance: every term now (flicker's is the Kasdin–Walter
// process's); kept so that callers written for a term without one keep compiling.

bool has_discrete_avar(const Quantization&);
bool has_discrete_avar(const WhiteNoise&);
bool has_discrete_avar(const FlickerNoise&);
bool has_discrete_avar(const RandomWalk&);
bool has_discrete_avar(const RateRamp&);
bool has_discrete_avar(const GaussMarkov&);
bool has_discrete_avar(const Sinusoid&);
bool has_discrete_avar(const SecondOrderGaussMarkov&);

// ---------------------------------------------------------------------------------------------------------
// Exact Allan variance [u²] of the sampled series (sample interval tau0 [s] > 0) at cluster size m >= 1,
// τ = m·τ0: the expectation of the (non-overlapping or overlapping) Allan variance estimator.

/// 3Q²/(mτ0)², the same as the continuous form. Derived: with y_k = (θ_{k+1} − θ_k)/τ0, θ white of
/// variance Q², adjacent cluster means differ by (θ_{2m} − 2θ_m + θ_0)/(mτ0), of variance 6Q²/(mτ0)².
double avar_discrete(const Quantization& t, std::int64_t m, double tau0);

/// N²/(mτ0): the variance of a mean of m independent samples of variance N²/τ0.
double avar_discrete(const WhiteNoise& t, std::int64_t m, double tau0);

namespace detail::models {

/// ∫₀^{π/2} sin⁴(mx)/sin³x dx by Simpson's rule (cached per m, thread-local), for m <= kasdin_largest_m.
constexpr std::int64_t kasdin_largest_m = 256;
double kasdin_flicker_integral(std::int64_t m);

}  // namespace detail::models

/// The sampled flicker process simulate.hpp makes (Kasdin & Walter 1992: one-sided PSD
/// G(f) = B²τ0/sin(πfτ0) up to 1/(2τ0)): σ²(m) = ∫ G(f)·2sin⁴(πfmτ0)/(m·sin(πfτ0))² df
/// = (2B²/(πm²))·∫₀^{π/2} sin⁴(mx)/sin³x dx. It is 2B²/π at m = 1, 1/ln 2 times the continuous plateau,
/// and within 3e-5 of the plateau 2B²ln2/π from m = 256 on, where the plateau is returned. Unlike the
/// other terms' forms this one depends on how the flicker series is made; it is that of simulate().
double avar_discrete(const FlickerNoise& t, std::int64_t m, double tau0);

/// K²τ0(2m² + 1)/(6m), the sampled random walk with increments of variance K²τ0 (docs/design.md §3).
double avar_discrete(const RandomWalk& t, std::int64_t m, double tau0);

/// R²(mτ0)²/2: adjacent cluster means of y_k = R·τ0·k differ by R·m·τ0 exactly.
double avar_discrete(const RateRamp& t, std::int64_t m, double tau0);

/// σ²(1−φ²)(m − 3φ − mφ² + 4φ^{m+1} − φ^{2m+1}) / (m²(1−φ)²(1−φ²)), φ = e^{−τ0/Tc}: the AR(1)
/// series sampled from the process (docs/design.md §3). Evaluated without cancellation for τ0, mτ0 ≪ Tc.
double avar_discrete(const GaussMarkov& t, std::int64_t m, double tau0);

/// σ²·Re[(1 − ic)·D(m, λτ0)], D the AR(1) form above at the complex φ = e^{−λτ0}: the samples x(kτ0) of
/// the gm2 process taken as rate data, R(k) = σ²Re[(1 − ic)φ^{|k|}] in docs/design.md §3's sum (a geometric
/// series, valid for complex φ). Evaluated without the cancellation of its first-order term while
/// (2m+1)ω₀τ0 < 1 (gm2_discrete_shape).
double avar_discrete(const SecondOrderGaussMarkov& t, std::int64_t m, double tau0);

/// A²·sin⁴(πf0mτ0)/(m·sin(πf0τ0))², the sinusoid sampled at τ0 with a uniform random phase; derived:
/// a cluster mean is A·sin(mθ/2)/(m·sin(θ/2))·cos(·), θ = 2πf0τ0, and adjacent ones are mθ apart in phase.
/// Tends to the continuous form as τ0 → 0; 0 when f0·τ0 is an integer (the samples are constant).
double avar_discrete(const Sinusoid& t, std::int64_t m, double tau0);

// ---------------------------------------------------------------------------------------------------------
// One-sided PSD [u²/Hz] at frequency f [Hz] (> 0), docs/design.md §2: the continuous-time PSD whose Allan
// integral σ²(τ) = 2∫₀^∞ G(f)·sin⁴(πfτ)/(πfτ)² df is avar().

/// 2N². IEEE Std 952-1997 Annex C (one-sided form of docs/design.md §2).
double psd(const WhiteNoise& t, double f);

/// B²/(πf). IEEE Std 952-1997 Annex C without its low-frequency cut-off (docs/design.md §2).
double psd(const FlickerNoise& t, double f);

/// 2K²/(2πf)². IEEE Std 952-1997 Annex C (docs/design.md §2).
double psd(const RandomWalk& t, double f);

/// 4σ²Tc/(1 + (2πfTc)²) = 2(q·Tc)²/(1 + (2πfTc)²). IEEE Std 952-1997 Annex C (docs/design.md §2).
double psd(const GaussMarkov& t, double f);

/// 8ζω₀³σ²/((ω₀² − ω²)² + 4ζ²ω₀²ω²), ω = 2πf: twice the two-sided PSD q/|ω₀² − ω² + 2iζω₀ω|² of the
/// oscillator driven by white noise of intensity q = 4ζω₀³σ² (Brown & Hwang 2012, ch. 2); ∫₀^∞ G df = σ².
double psd(const SecondOrderGaussMarkov& t, double f);

/// 2Q²τ0(2πf)² for f <= 1/(2τ0), 0 above: IEEE Std 952-1997 Annex C (quantization noise), band-limited at the Nyquist
/// frequency of the sample interval tau0 [s] (> 0). Its Allan integral is exactly 3Q²/τ² at τ = m·τ0.
/// (The periodogram of the sampled series y_k = (θ_{k+1} − θ_k)/τ0 tends to (8Q²/τ0)·sin²(πfτ0), the
/// same at f ≪ 1/τ0 and lower by the factor (sin(πfτ0)/(πfτ0))² towards 1/(2τ0).)
double psd(const Quantization& t, double f, double tau0);

/// A sinusoid has no density: its power A²/2 is a line at f0 (spectral_line()). psd() returns the
/// continuous part of its spectrum, which is 0 at every f, so that a model's psd() is the density
/// of its continuous part and its lines are listed apart (spectral_lines()).
double psd(const Sinusoid& t, double f);

/// The line of a sinusoid of random phase: power A²/2 [u²] at f0 [Hz] (its autocovariance
/// (A²/2)·cos(2πf0·lag)); its Allan integral gives avar().
SpectralLine spectral_line(const Sinusoid& t);

/// A rate ramp is deterministic and non-stationary: it has no PSD. Always throws invalid_argument.
double psd(const RateRamp& t, double f);

/// Quantization's PSD depends on the sample interval: always throws invalid_argument, pointing to
/// psd(const Quantization&, f, tau0).
double psd(const Quantization& t, double f);

// ---------------------------------------------------------------------------------------------------------
// Autocovariances [u²] at a lag [s] (any sign; R is even).

/// σ²·e^{−|lag|/Tc} (docs/design.md §3).
double autocovariance(const GaussMarkov& t, double lag);

/// σ²·e^{−ζω₀|t|}(cos ω_d t + ζ/√(1−ζ²)·sin ω_d|t|), ω_d = ω₀√(1−ζ²) (Brown & Hwang 2012, ch. 2).
double autocovariance(const SecondOrderGaussMarkov& t, double lag);

/// The structure function E[(x(t + lag) − x(t))²] = 2(R(0) − R(lag)) [u²] of the gm2, without the
/// cancellation of R(0) − R(lag) for small ω₀|lag| (a series there; → σ²ω₀²lag²).
double structure_function(const SecondOrderGaussMarkov& t, double lag);

// ---------------------------------------------------------------------------------------------------------
// The same for a Term (the variant) and for a Model (the sum over its terms; an empty model gives 0).

/// The SPEC name of a term (docs/design.md §4): "quant", "white", "flicker", "rw", "ramp", "gm", "sine" or "gm2"
/// (TermTraits<T>::name).
std::string term_name(const Term& term);

double avar(const Term& term, double tau);

bool has_discrete_avar(const Term& term);

double avar_discrete(const Term& term, std::int64_t m, double tau0);

/// PSD of a term [u²/Hz]; throws invalid_argument for a ramp (no PSD) and for quantization (needs tau0).
double psd(const Term& term, double f);

/// PSD of a term [u²/Hz] of a series sampled at tau0 [s]: tau0 enters quantization only.
double psd(const Term& term, double f, double tau0);

/// Σ avar of the terms [u²] at tau [s] (> 0).
double avar(const Model& model, double tau);

/// Whether every term of the model has a discrete form.
bool has_discrete_avar(const Model& model);

/// Σ avar_discrete of the terms [u²].
double avar_discrete(const Model& model, std::int64_t m, double tau0);

/// Σ psd of the terms [u²/Hz] at f [Hz]: the continuous part (sinusoids are lines, spectral_lines()).
/// Throws invalid_argument for a model with a ramp (no PSD) or with quantization (use the tau0 overload).
double psd(const Model& model, double f);

/// As above for a series sampled at tau0 [s] (> 0), which quantization needs (0 above 1/(2τ0)).
double psd(const Model& model, double f, double tau0);

/// The model of the series multiplied by k (a change of data unit, e.g. k = 1000 for m → mm): every
/// amplitude scales by |k| (N, B, K, Q, R, σ, A: ParameterRole::amplitude), times and frequencies (Tc, ω₀,
/// f0) and shapes (ζ) are kept, so every AVAR scales by k².
Model scaled(const Model& model, double k);

/// The terms of a model that have a spectral density: all but ramps (deterministic, no PSD) and sinusoids
/// (lines, spectral_lines()). Its psd() is the model's density wherever the model has one.
Model continuous_spectrum(const Model& model);

/// The spectral lines of a model (one per sinusoid, in term order).
std::vector<SpectralLine> spectral_lines(const Model& model);

/// x with 9 significant digits (e.g. "0.0153", "1.5e-09"), as the library's messages write numbers.
std::string format_number(double x);

/// A τ [s] as the library's messages write it: whole seconds from 1000 s on (4000, 12589), else 4
/// significant digits (0.02, 512).
std::string format_tau(double tau);

}  // namespace allan
