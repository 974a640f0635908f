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

#include <cstddef>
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

LogCurve log_curve(const Curve& c, const char* rule, std::size_t min_points, double slope_tolerance);

/// A region: points first … last (inclusive) joined by segments of slope within the band.
struct Region {
    std::size_t first, last;
};

std::vector<Region> regions(const LogCurve& l, double slope, double tolerance);

[[noreturn]] void throw_no_region(const char* rule, const LogCurve& l, const char* slope, double tolerance);

/// Intercept at x = 0 of the least-squares line of fixed slope s through the region's points.
double intercept(const LogCurve& l, const Region& r, double s);

/// Vertex (xv, yv) of the parabola through points i−1, i, i+1; false (xv, yv untouched) on a line.
bool parabola_vertex(const LogCurve& l, std::size_t i, double& xv, double& yv);

/// ln of the Gauss–Markov Allan deviation over σ at T = e^v·Tc (docs/design.md §3, with (q·Tc)² = 2σ²Tc):
/// ½ ln[(2u − 3 + 4e^−u − e^−2u)/u²], u = T/Tc. Below u = 1/2 the numerator, which cancels to 2u³/3,
/// comes from its series u³·Σ_{k≥3} (−1)^k (4 − 2^k) u^(k−3)/k!.
double gm_log_dev(double v);

}  // namespace detail::read_off

/// White-noise density N [u/√Hz] (AVAR N²/τ): σ at τ = 1 s of the slope −1/2 line through the curve's
/// first region of slope −1/2 (IEEE 952 Annex C; Table 1). Curve: Allan deviation in u over τ in s.
double read_white_N(const Curve& curve, double slope_tolerance = read_off_slope_tolerance);

/// Random-walk coefficient K [u·√Hz] (AVAR K²τ/3): σ at τ = 3 s of the slope +1/2 line through the
/// curve's last region of slope +1/2 (IEEE 952 Annex C; Table 1).
double read_random_walk_K(const Curve& curve, double slope_tolerance = read_off_slope_tolerance);

/// Flicker (bias-instability) coefficient B [u] (AVAR plateau 2B²ln2/π): the lowest σ of the curve's
/// regions of slope 0, refined by the parabola through its neighbours when they rise on both sides,
/// divided by √(2 ln2/π) ≈ 0.6643 (IEEE 952 Annex C; Table 1).
double read_flicker_B(const Curve& curve, double slope_tolerance = read_off_slope_tolerance);

/// 1st-order Gauss–Markov term [Tc in s, σ in u] at the curve's hump, its highest interior local maximum:
/// the Gauss–Markov Allan deviation (docs/design.md §3) through the top point and its two neighbours, i.e. the
/// hump's maximum T_max, σ_max located on the exact GM shape rather than on a parabola, and then
/// Tc = T_max/1.8926, σ = σ_max/0.6174 (Niu et al. 2013, Table 1; the exact constants above). Exact for a
/// pure Gauss–Markov curve on any grid; on a sum it reads the hump as if it were a GM alone.
GaussMarkov read_gauss_markov(const Curve& curve);

/// The second-order Gauss–Markov term with ζ = 1/√2 whose Allan deviation peaks at tau_max [s] with the value
/// dev_max [u] (both finite and > 0, else invalid_argument): ω₀ = 2.9395/τ_max [rad/s], σ = σ_max/0.7319 [u]
/// (the constants above). The inverse of reading the hump of a pure gm2 curve; with other terms present it
/// reads high, as every read-off rule does.
SecondOrderGaussMarkov read_gm2_from_peak(double tau_max, double dev_max);

}  // namespace allan
