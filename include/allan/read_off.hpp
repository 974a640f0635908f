#pragma once
/// @file
/// Read-off rules: a noise term's coefficients read from an Allan-deviation curve by eye, made exact
/// (Niu et al. 2013, Table 1, last column; IEEE Std 952-1997 Annex C). They are the starting values a
/// fitter uses, not estimates: every other term present adds variance, so they read high where terms
/// overlap.
///
/// The curve is read in log-log: x = ln τ, y = ln σ(τ) (σ = p.dev()). A *segment* joins neighbouring points;
/// its slope is Δy/Δx. A *region of slope s* is a maximal run of consecutive segments whose slopes lie
/// within ±slope_tolerance of s, with the points they join (at least two). Every function needs a curve of
/// points with finite τ > 0 strictly increasing and finite variance > 0, and throws allan::invalid_argument
/// (saying which rule and why) otherwise, or when the curve has no region or hump of the shape it reads.
///
/// | rule              | region read                                    | value                              |
/// |-------------------|------------------------------------------------|------------------------------------|
/// | read_white_N      | the first region of slope −1/2 (smallest τ)    | σ at τ = 1 s of the −1/2 line      |
/// | read_random_walk_K| the last region of slope +1/2 (largest τ)      | σ at τ = 3 s of the +1/2 line      |
/// | read_flicker_B    | the lowest point of the regions of slope 0     | σ_min / √(2 ln2/π)                 |
/// | read_gauss_markov | the highest interior local maximum (the hump)  | Tc = T_max/1.8926, σ = σ_max/0.6174|
/// |                   |                                                | (maximum of the GM curve through   |
/// |                   |                                                | the top three points)              |
///
/// The line of slope ±1/2 through a region is fitted by least squares in log-log with its slope fixed,
/// i.e. its intercept is the mean of y ∓ x/2 over the region's points (unweighted). The flicker minimum is
/// refined by the parabola in log-log through the lowest point and its two neighbours.

#include <allan/curve.hpp>
#include <allan/error.hpp>
#include <allan/models.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace allan {

/// Flicker plateau of the Allan deviation over B: √(2 ln2/π) (Table 1 rounds it to 0.6643).
inline constexpr double flicker_dev_over_B = 0.66428247026796002;
/// Where the 1st-order Gauss–Markov Allan deviation peaks, T_max/Tc (Table 1: 1.8926; docs/design.md §3).
/// The root of d/du [(1/u)(1 − (3 − 4e^−u + e^−2u)/(2u))] = 0, computed to 40 digits with mpmath.
inline constexpr double gauss_markov_peak_tau_over_tc = 1.8926178329250188;
/// The Gauss–Markov peak Allan deviation over the stationary σ, σ_max/σ (Table 1: 0.6174).
inline constexpr double gauss_markov_peak_dev_over_sigma = 0.61736428314444137;
/// Where the Allan deviation of a second-order Gauss–Markov process with ζ = 1/√2 (models.hpp's
/// SecondOrderGaussMarkov, the SA model) peaks, τ_max·ω₀. The root of d ln σ²/d ln τ = 0 for
/// σ²(τ) = τ⁻²∫_{−τ}^{τ}(τ − |t|)(R(t) − R(τ + t)) dt (docs/design.md §3, continuous form) with
/// R(t) = e^{−ζω₀|t|}(cos ω_d t + ζ/√(1−ζ²)·sin ω_d|t|) (Brown & Hwang 2012, ch. 2), by mpmath quadrature
/// and root finding at 40 digits (2.939548535491189421513821).
inline constexpr double gm2_peak_tau_times_w0 = 2.9395485354911894;
/// Its peak Allan deviation over the stationary σ, σ_max/σ (0.7318894201724173508915856, as above).
inline constexpr double gm2_peak_dev_over_sigma = 0.73188942017241735;
/// Default half-width of the slope band of a region (slopes within s ± 0.1).
inline constexpr double read_off_slope_tolerance = 0.1;

namespace detail::read_off {

/// A curve in log-log: x = ln τ, y = ln σ, and the slope of each segment.
struct LogCurve {
    std::vector<double> x, y, slope;
};

inline LogCurve log_curve(const Curve& c, const char* rule, std::size_t min_points, double slope_tolerance) {
    if (!(slope_tolerance > 0) || !std::isfinite(slope_tolerance))
        throw_invalid_argument(std::string(rule) + ": slope tolerance must be finite and > 0, got " +
                               std::to_string(slope_tolerance));
    if (c.size() < min_points)
        throw_invalid_argument(std::string(rule) + " needs a curve of at least " + std::to_string(min_points) +
                               " points, got " + std::to_string(c.size()));
    LogCurve l;
    for (std::size_t i = 0; i < c.size(); ++i) {
        const CurvePoint& p = c[i];
        if (!(p.tau > 0) || !std::isfinite(p.tau) || !(p.avar > 0) || !std::isfinite(p.avar))
            throw_invalid_argument(std::string(rule) + ": point " + std::to_string(i) + " (tau " + std::to_string(p.tau) +
                                   " s, avar " + std::to_string(p.avar) + ") needs finite tau > 0 and variance > 0");
        if (i > 0 && !(p.tau > c[i - 1].tau))
            throw_invalid_argument(std::string(rule) + ": tau must increase strictly, point " + std::to_string(i) +
                                   " has tau " + std::to_string(p.tau) + " s after " + std::to_string(c[i - 1].tau) + " s");
        l.x.push_back(std::log(p.tau));
        l.y.push_back(0.5 * std::log(p.avar));
    }
    for (std::size_t i = 0; i + 1 < l.x.size(); ++i) l.slope.push_back((l.y[i + 1] - l.y[i]) / (l.x[i + 1] - l.x[i]));
    return l;
}

/// A region: points first … last (inclusive) joined by segments of slope within the band.
struct Region {
    std::size_t first, last;
};

inline std::vector<Region> regions(const LogCurve& l, double slope, double tolerance) {
    std::vector<Region> out;
    for (std::size_t j = 0; j < l.slope.size(); ++j) {
        if (!(std::abs(l.slope[j] - slope) <= tolerance)) continue;
        if (!out.empty() && out.back().last == j) out.back().last = j + 1;
        else out.push_back({j, j + 1});
    }
    return out;
}

[[noreturn]] inline void throw_no_region(const char* rule, const LogCurve& l, const char* slope, double tolerance) {
    double lo = l.slope[0], hi = l.slope[0];
    for (double s : l.slope) {
        lo = std::min(lo, s);
        hi = std::max(hi, s);
    }
    throw_invalid_argument(std::string(rule) + ": the curve has no region of slope " + slope + " (within ±" +
                           std::to_string(tolerance) + "); its " + std::to_string(l.slope.size()) +
                           " segment slopes range from " + std::to_string(lo) + " to " + std::to_string(hi));
}

/// Intercept at x = 0 of the least-squares line of fixed slope s through the region's points.
inline double intercept(const LogCurve& l, const Region& r, double s) {
    double sum = 0;
    for (std::size_t i = r.first; i <= r.last; ++i) sum += l.y[i] - s * l.x[i];
    return sum / static_cast<double>(r.last - r.first + 1);
}

/// Vertex (xv, yv) of the parabola through points i−1, i, i+1; false (xv, yv untouched) on a line.
inline bool parabola_vertex(const LogCurve& l, std::size_t i, double& xv, double& yv) {
    const double x0 = l.x[i - 1], x1 = l.x[i], x2 = l.x[i + 1];
    const double f01 = l.slope[i - 1], f12 = l.slope[i];
    const double a = (f12 - f01) / (x2 - x0);  // second divided difference: y = y0 + f01(x−x0) + a(x−x0)(x−x1)
    if (a == 0 || !std::isfinite(a)) return false;
    const double x = 0.5 * (x0 + x1) - f01 / (2 * a);
    const double y = l.y[i - 1] + f01 * (x - x0) + a * (x - x0) * (x - x1);
    if (!std::isfinite(x) || !std::isfinite(y)) return false;
    xv = x;
    yv = y;
    return true;
}

/// ln of the Gauss–Markov Allan deviation over σ at T = e^v·Tc (docs/design.md §3, with (q·Tc)² = 2σ²Tc):
/// ½ ln[(2u − 3 + 4e^−u − e^−2u)/u²], u = T/Tc. Below u = 1/2 the numerator, which cancels to 2u³/3,
/// comes from its series u³·Σ_{k≥3} (−1)^k (4 − 2^k) u^(k−3)/k!.
inline double gm_log_dev(double v) {
    const double u = std::exp(v);
    if (u >= 0.5) return 0.5 * std::log((2 * u - 3 + 4 * std::exp(-u) - std::exp(-2 * u)) / (u * u));
    double sum = 0, power = 1.0 / 6.0, two_k = 8;  // power = u^(k−3)/k!
    for (int k = 3; k < 30; ++k) {
        sum += (k % 2 ? -1.0 : 1.0) * (4 - two_k) * power;
        power *= u / (k + 1);
        two_k *= 2;
    }
    return 0.5 * (std::log(sum) + v);  // ½ ln(u³·sum/u²)
}

}  // namespace detail::read_off

/// White-noise density N [u/√Hz] (AVAR N²/τ): σ at τ = 1 s of the slope −1/2 line through the curve's
/// first region of slope −1/2 (IEEE 952 Annex C; Table 1). Curve: Allan deviation in u over τ in s.
inline double read_white_N(const Curve& curve, double slope_tolerance = read_off_slope_tolerance) {
    const char* rule = "read_white_N";
    const auto l = detail::read_off::log_curve(curve, rule, 2, slope_tolerance);
    const auto r = detail::read_off::regions(l, -0.5, slope_tolerance);
    if (r.empty()) detail::read_off::throw_no_region(rule, l, "-1/2", slope_tolerance);
    return std::exp(detail::read_off::intercept(l, r.front(), -0.5));
}

/// Random-walk coefficient K [u·√Hz] (AVAR K²τ/3): σ at τ = 3 s of the slope +1/2 line through the
/// curve's last region of slope +1/2 (IEEE 952 Annex C; Table 1).
inline double read_random_walk_K(const Curve& curve, double slope_tolerance = read_off_slope_tolerance) {
    const char* rule = "read_random_walk_K";
    const auto l = detail::read_off::log_curve(curve, rule, 2, slope_tolerance);
    const auto r = detail::read_off::regions(l, 0.5, slope_tolerance);
    if (r.empty()) detail::read_off::throw_no_region(rule, l, "+1/2", slope_tolerance);
    return std::exp(detail::read_off::intercept(l, r.back(), 0.5) + 0.5 * std::log(3.0));
}

/// Flicker (bias-instability) coefficient B [u] (AVAR plateau 2B²ln2/π): the lowest σ of the curve's
/// regions of slope 0, refined by the parabola through its neighbours when they rise on both sides,
/// divided by √(2 ln2/π) ≈ 0.6643 (IEEE 952 Annex C; Table 1).
inline double read_flicker_B(const Curve& curve, double slope_tolerance = read_off_slope_tolerance) {
    const char* rule = "read_flicker_B";
    const auto l = detail::read_off::log_curve(curve, rule, 2, slope_tolerance);
    const auto r = detail::read_off::regions(l, 0.0, slope_tolerance);
    if (r.empty()) detail::read_off::throw_no_region(rule, l, "0", slope_tolerance);
    std::size_t lowest = r.front().first;
    for (const auto& region : r)
        for (std::size_t i = region.first; i <= region.last; ++i)
            if (l.y[i] < l.y[lowest]) lowest = i;
    double y = l.y[lowest], xv = 0, yv = 0;
    if (lowest > 0 && lowest + 1 < l.y.size() && l.y[lowest - 1] >= y && l.y[lowest + 1] >= y &&
        detail::read_off::parabola_vertex(l, lowest, xv, yv))
        y = std::min(y, yv);
    return std::exp(y) / flicker_dev_over_B;
}

/// 1st-order Gauss–Markov term [Tc in s, σ in u] at the curve's hump, its highest interior local maximum:
/// the Gauss–Markov Allan deviation (docs/design.md §3) through the top point and its two neighbours, i.e. the
/// hump's maximum T_max, σ_max located on the exact GM shape rather than on a parabola, and then
/// Tc = T_max/1.8926, σ = σ_max/0.6174 (Niu et al. 2013, Table 1; the exact constants above). Exact for a
/// pure Gauss–Markov curve on any grid; on a sum it reads the hump as if it were a GM alone.
inline GaussMarkov read_gauss_markov(const Curve& curve) {
    const char* rule = "read_gauss_markov";
    const auto l = detail::read_off::log_curve(curve, rule, 3, read_off_slope_tolerance);
    std::size_t top = 0;
    for (std::size_t i = 1; i + 1 < l.y.size(); ++i)
        if (l.y[i] > l.y[i - 1] && l.y[i] >= l.y[i + 1] && (top == 0 || l.y[i] > l.y[top])) top = i;
    if (top == 0)
        detail::throw_invalid_argument(std::string(rule) + ": the curve has no hump (no interior local maximum of σ "
                                       "among its " + std::to_string(l.y.size()) + " points)");
    // y = ln σ + g(x − ln Tc). Since g is concave, g(x2 − a) − g(x0 − a) increases with a = ln Tc; the
    // template's peak lies between the outer points, which brackets a. Bisection to the last bit.
    using detail::read_off::gm_log_dev;
    const double x0 = l.x[top - 1], x2 = l.x[top + 1], target = l.y[top + 1] - l.y[top - 1];
    const double ln_peak = std::log(gauss_markov_peak_tau_over_tc);
    double lo = x0 - ln_peak, hi = x2 - ln_peak;
    for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        (gm_log_dev(x2 - mid) - gm_log_dev(x0 - mid) < target ? lo : hi) = mid;
    }
    const double a = 0.5 * (lo + hi);
    double b = 0;
    for (std::size_t j = top - 1; j <= top + 1; ++j) b += (l.y[j] - gm_log_dev(l.x[j] - a)) / 3;
    return GaussMarkov::from_sigma(std::exp(a), std::exp(b));
}

/// The second-order Gauss–Markov term with ζ = 1/√2 whose Allan deviation peaks at tau_max [s] with the value
/// dev_max [u] (both finite and > 0, else invalid_argument): ω₀ = 2.9395/τ_max [rad/s], σ = σ_max/0.7319 [u]
/// (the constants above). The inverse of reading the hump of a pure gm2 curve; with other terms present it
/// reads high, as every read-off rule does.
inline SecondOrderGaussMarkov read_gm2_from_peak(double tau_max, double dev_max) {
    if (!(std::isfinite(tau_max) && tau_max > 0 && std::isfinite(dev_max) && dev_max > 0))
        detail::throw_invalid_argument("read_gm2_from_peak: the peak's tau and deviation must be finite and > 0, got tau " +
                                       std::to_string(tau_max) + " s, deviation " + std::to_string(dev_max));
    return SecondOrderGaussMarkov::from_sigma(dev_max / gm2_peak_dev_over_sigma, gm2_peak_tau_times_w0 / tau_max);
}

}  // namespace allan
