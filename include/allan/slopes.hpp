#pragma once
/// @file
/// Slopes of an Allan-family curve in log-log: the local slope at every point, a weighted straight line
/// over a τ range (Niu et al. 2013, §"Allan variance analysis": "a dashed straight line with a slope of
/// −0.41 … crosses T = 1 s at a value of 3.9 mm"), and the dominant noise term of each τ region from
/// the slopes of Table 1 (quantization −1, white −1/2, flicker 0, random walk +1/2, ramp +1; IEEE Std
/// 952-1997 Annex C) with the Gauss–Markov hump.
///
/// Throughout, x = ln τ (τ in s) and y = ln σ with σ = p.dev() in the curve's unit. Every function needs
/// a curve of points with finite τ > 0 strictly increasing and finite variance > 0, and throws
/// allan::invalid_argument (saying which point and why) otherwise.

#include <allan/curve.hpp>
#include <allan/detail/math_constants.hpp>
#include <allan/error.hpp>

#include <cstddef>
#include <limits>
#include <vector>

namespace allan {

/// A straight line ln σ = ln σ(1 s) + slope·ln τ fitted to a curve over a τ range (fit_line).
struct LineFit {
    double slope = 0;            ///< d ln σ / d ln τ (dimensionless)
    double slope_sd = 0;         ///< standard error of slope, allowing for the correlation of neighbouring points
    double intercept_at_1s = 0;  ///< σ at τ = 1 s on the line, in the curve's unit (exp of the intercept)
    double intercept_sd = 0;     ///< standard error of intercept_at_1s, in the curve's unit (as slope_sd)
    double tau_from = 0;         ///< τ of the first point used [s]
    double tau_to = 0;           ///< τ of the last point used [s]
    int points = 0;              ///< number of points used
    double slope_sd_independent = 0;      ///< slope_sd as if the points were independent (a lower bound)
    double intercept_sd_independent = 0;  ///< intercept_sd as if the points were independent (a lower bound)
    double chi2 = 0;  ///< Σ (residual/σ_i)² in ln σ; ≈ points − 2 for a line that fits (independent points)
};

/// Dominant term of a τ region, by its slope in log-log (Niu et al. 2013, Table 1).
enum class RegionKind {
    quantization,       ///< slope −1
    white,              ///< slope −1/2
    flicker,            ///< slope 0
    random_walk,        ///< slope +1/2
    ramp,               ///< slope +1
    gauss_markov_hump,  ///< a rise, a maximum, a fall (1st-order Gauss–Markov; peak at T = 1.8926·Tc)
};

inline const char* to_string(RegionKind kind) {
    switch (kind) {
        case RegionKind::quantization: return "quantization";
        case RegionKind::white: return "white";
        case RegionKind::flicker: return "flicker";
        case RegionKind::random_walk: return "random_walk";
        case RegionKind::ramp: return "ramp";
        case RegionKind::gauss_markov_hump: return "gauss_markov_hump";
    }
    return "?";
}

/// One region of dominant_regions.
struct Region {
    RegionKind kind = RegionKind::white;
    double tau_from = 0;  ///< τ of the region's first point [s]
    double tau_to = 0;    ///< τ of the region's last point [s]
    double slope = 0;     ///< unweighted least-squares slope of ln σ on ln τ over the region's points
    double tau_peak = std::numeric_limits<double>::quiet_NaN();  ///< hump: τ of its highest point [s]; else NaN
    std::size_t first = 0;  ///< index of the first point in the curve
    std::size_t last = 0;   ///< index of the last point (inclusive)
};

/// Slope above which a point is rising, and below whose negative it is falling, for the hump rule.
inline constexpr double hump_slope_threshold = 0.25;
/// Largest τ ratio spanned by the points between a hump's rise and its fall (slopes within ±0.25). The
/// continuous Gauss–Markov curve (docs/design.md §3) crosses slope +0.25 at T ≈ 0.79·Tc and −0.25 at T ≈ 4.4·Tc
/// (ratio ≈ 5.6); a longer flat stretch is a flicker plateau, not a hump.
inline constexpr double hump_max_top_ratio = 10.0;

namespace detail::slopes {

void check_curve(const Curve& c, const char* fn, std::size_t min_points);

double log_dev(const CurvePoint& p);

/// Standard normal quantile by bisection on erfc (used only for the interval fallback of the weights).
double normal_quantile(double p);

/// Variance of ln σ̂ at a point: 1/(2·edf) (chi-square with edf degrees of freedom, delta method), or from
/// the interval, (ln(ci_hi/ci_lo)/(2z))² with z the normal quantile of (1 + confidence)/2; NaN if neither.
double log_dev_variance(const CurvePoint& p, double confidence);

/// Shape of the statistic's squared transfer function on rate samples at cluster size m, up to a factor
/// (it cancels in a correlation): ω in (0, π] rad/sample. Allan: a first difference of m-sample means,
/// sin⁴(mω/2)/sin²(ω/2); Hadamard: a second difference, sin⁶(mω/2)/sin²(ω/2); modified Allan (and TDEV):
/// the mean of m shifted Allan differences, sin⁶(mω/2)/sin⁴(ω/2) (NIST SP 1065 §5.2, Fig. 38 forms).
double filter_shape(Statistic stat, double m, double omega);

/// Correlation matrix (row-major, k×k) of the variance estimates at cluster sizes m under power-law noise
/// with rate PSD ∝ (2 sin(ω/2))^α: for long series of Gaussian noise the covariance of two quadratic
/// estimators is ∝ ∫₀^π S(ω)²|H_i(ω)|²|H_j(ω)|² dω, and its normalization cancels in the correlation.
/// Midpoint rule with 4·m_max + 256 nodes (at most 2^22): for even α the integrand is a cosine polynomial
/// of degree below 3(m_i + m_j) + 2, which the rule integrates exactly.
std::vector<double> estimate_correlation(Statistic stat, const std::vector<double>& m, double alpha);

/// The rate-PSD exponent α (S_y ∝ f^α) of a power law whose deviation has log-log slope b:
/// σ² ∝ τ^(−α−1) for the Allan, Hadamard and modified Allan variances, τ^(1−α) for TDEV; clamped to [−2, 2].
double alpha_of_slope(Statistic stat, double b);

/// Unweighted least-squares slope of y on x over points first … last.
double plain_slope(const std::vector<double>& x, const std::vector<double>& y, std::size_t first,
                          std::size_t last);

}  // namespace detail::slopes

/// Local slope d ln σ / d ln τ at every point of the curve (dimensionless, one per point). Interior points:
/// the central difference over the point's two neighbours, (y_{i+1} − y_{i−1})/(x_{i+1} − x_{i−1}) (the
/// secant through them, exact for a power law on any grid); the first and last points: the one-sided
/// difference with their only neighbour. Needs at least 2 points.
std::vector<double> local_slopes(const Curve& curve);

/// Weighted least-squares line ln σ = a + b·ln τ through the points with τ in [tau_from, tau_to] (s).
///
/// Weights: 1/var(ln σ̂_i) with var(ln σ̂_i) = 1/(2·edf_i) (σ̂² ~ σ²χ²_edf/edf, delta method); a point
/// without a finite edf > 0 uses its interval, var = (ln(ci_hi/ci_lo)/(2z))² at the curve's confidence
/// (z = 1.0 at 68.3 %). Returns slope b, intercept_at_1s = e^a (σ at τ = 1 s, the curve's unit) and their
/// standard errors (that of e^a by the delta method, e^a·sd(a)).
///
/// Standard errors. `*_independent` are the textbook (XᵀWX)⁻¹ errors, which assume independent points.
/// Points of one curve are computed from the same data and neighbouring τ are positively correlated, so
/// those are lower bounds. `slope_sd` and `intercept_sd` keep the same estimates but take the covariance
/// of the ln σ̂_i as D·R·D (D = diag of the per-point sd above), with R the large-sample correlation of
/// the variance estimates at the points' m under the power-law noise that has the fitted slope
/// (detail::slopes::estimate_correlation), through the sandwich (XᵀWX)⁻¹XᵀW·DRD·WX(XᵀWX)⁻¹. R is that of
/// overlapping estimators on long series; it ignores the edge effects at the largest τ and a mixture of
/// noise types, so it is an approximation, not a bound (each is reported at least as large as its
/// independent counterpart). Measured on 400 simulated series of 2^15 samples, octave grid: white noise
/// over 1…1000 s, scatter of the slope 0.0037, slope_sd 0.0036, slope_sd_independent 0.0026 (coverage
/// of ±slope_sd 69 %, of ±2·slope_sd 95.5 %; of ±slope_sd_independent 52 %); random walk over 16…2048 s,
/// 0.0216 / 0.0205 / 0.0126 (64 %, 93.5 %; 38 %). Up to τ = N/4 (8192 s) slope_sd reads 20 % low.
///
/// Throws invalid_argument for a range that is not finite, 0 < tau_from <= tau_to; fewer than 2 points in
/// range; a point in range with neither edf nor interval; or a bad curve (see the file comment).
LineFit fit_line(const Curve& curve, double tau_from, double tau_to);

/// The dominant term of each τ region of the curve, in increasing τ, from its local slopes s_i
/// (local_slopes) and y_i = ln σ_i. The rule:
///  1. Humps first. A hump is a *rise* (a maximal run of consecutive points with s > +0.25), then a
///     *top* (zero or more points with −0.25 <= s <= +0.25, spanning a τ ratio of at most
///     hump_max_top_ratio = 10), then a *fall* (at least one point with s < −0.25, the run taken maximal).
///     σ rises into the top and falls out of it, so its maximum over the hump lies in the top or at its
///     edges; the hump region spans all three runs and tau_peak is the τ of its highest point.
///  2. Every other point gets the level L in {−1, −1/2, 0, +1/2, +1} with |s_i − L| <= tolerance (at most
///     one, as tolerance < 1/4), or none. A maximal run of at least 2 consecutive points of the same level
///     is a region of that kind; single points and points of no level (transitions) belong to no region.
/// Region::slope is the unweighted least-squares slope of y on x over the region's points.
/// Throws invalid_argument unless 0 < tolerance < 0.25, or for a bad curve of fewer than 2 points.
std::vector<Region> dominant_regions(const Curve& curve, double tolerance = 0.15);

}  // namespace allan
