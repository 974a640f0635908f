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

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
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

inline void check_curve(const Curve& c, const char* fn, std::size_t min_points) {
    if (c.size() < min_points)
        throw_invalid_argument(std::string(fn) + " needs a curve of at least " + std::to_string(min_points) +
                               " points, got " + std::to_string(c.size()));
    for (std::size_t i = 0; i < c.size(); ++i) {
        const CurvePoint& p = c[i];
        if (!(p.tau > 0) || !std::isfinite(p.tau) || !(p.avar > 0) || !std::isfinite(p.avar))
            throw_invalid_argument(std::string(fn) + ": point " + std::to_string(i) + " (tau " + std::to_string(p.tau) +
                                   " s, avar " + std::to_string(p.avar) + ") needs finite tau > 0 and variance > 0");
        if (i > 0 && !(p.tau > c[i - 1].tau))
            throw_invalid_argument(std::string(fn) + ": tau must increase strictly, point " + std::to_string(i) +
                                   " has tau " + std::to_string(p.tau) + " s after " + std::to_string(c[i - 1].tau) + " s");
    }
}

inline double log_dev(const CurvePoint& p) { return 0.5 * std::log(p.avar); }

/// Standard normal quantile by bisection on erfc (used only for the interval fallback of the weights).
inline double normal_quantile(double p) {
    double lo = -40, hi = 40;
    for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

/// Variance of ln σ̂ at a point: 1/(2·edf) (chi-square with edf degrees of freedom, delta method), or from
/// the interval, (ln(ci_hi/ci_lo)/(2z))² with z the normal quantile of (1 + confidence)/2; NaN if neither.
inline double log_dev_variance(const CurvePoint& p, double confidence) {
    if (std::isfinite(p.edf) && p.edf > 0) return 1.0 / (2.0 * p.edf);
    if (confidence > 0 && confidence < 1 && std::isfinite(p.ci_lo) && std::isfinite(p.ci_hi) && p.ci_lo > 0 &&
        p.ci_hi > p.ci_lo) {
        const double h = std::log(p.ci_hi / p.ci_lo) / (2.0 * normal_quantile(0.5 * (1.0 + confidence)));
        return h * h;
    }
    return std::numeric_limits<double>::quiet_NaN();
}

/// Shape of the statistic's squared transfer function on rate samples at cluster size m, up to a factor
/// (it cancels in a correlation): ω in (0, π] rad/sample. Allan: a first difference of m-sample means,
/// sin⁴(mω/2)/sin²(ω/2); Hadamard: a second difference, sin⁶(mω/2)/sin²(ω/2); modified Allan (and TDEV):
/// the mean of m shifted Allan differences, sin⁶(mω/2)/sin⁴(ω/2) (NIST SP 1065 §5.2, Fig. 38 forms).
inline double filter_shape(Statistic stat, double m, double omega) {
    const double s = std::sin(0.5 * m * omega), s1 = std::sin(0.5 * omega);
    const double s2 = s * s, s12 = s1 * s1;
    switch (stat) {
        case Statistic::hdev:
        case Statistic::ohdev: return s2 * s2 * s2 / s12;
        case Statistic::mdev:
        case Statistic::tdev: return s2 * s2 * s2 / (s12 * s12);
        default: return s2 * s2 / s12;
    }
}

/// Correlation matrix (row-major, k×k) of the variance estimates at cluster sizes m under power-law noise
/// with rate PSD ∝ (2 sin(ω/2))^α: for long series of Gaussian noise the covariance of two quadratic
/// estimators is ∝ ∫₀^π S(ω)²|H_i(ω)|²|H_j(ω)|² dω, and its normalization cancels in the correlation.
/// Midpoint rule with 4·m_max + 256 nodes (at most 2^22): for even α the integrand is a cosine polynomial
/// of degree below 3(m_i + m_j) + 2, which the rule integrates exactly.
inline std::vector<double> estimate_correlation(Statistic stat, const std::vector<double>& m, double alpha) {
    const std::size_t k = m.size();
    const double m_max = *std::max_element(m.begin(), m.end());
    const double nodes_d = std::min(4.0 * m_max + 256.0, 4194304.0);
    const auto nodes = static_cast<std::int64_t>(nodes_d);
    std::vector<double> cov(k * k, 0.0), h(k);
    const double step = detail::pi / static_cast<double>(nodes);
    for (std::int64_t q = 0; q < nodes; ++q) {
        const double omega = (static_cast<double>(q) + 0.5) * step;
        const double s = std::pow(2.0 * std::sin(0.5 * omega), alpha);
        for (std::size_t i = 0; i < k; ++i) h[i] = s * filter_shape(stat, m[i], omega);
        for (std::size_t i = 0; i < k; ++i)
            for (std::size_t j = i; j < k; ++j) cov[i * k + j] += h[i] * h[j];
    }
    std::vector<double> r(k * k);
    for (std::size_t i = 0; i < k; ++i)
        for (std::size_t j = i; j < k; ++j) {
            const double v = i == j ? 1.0 : cov[i * k + j] / std::sqrt(cov[i * k + i] * cov[j * k + j]);
            r[i * k + j] = r[j * k + i] = v;
        }
    return r;
}

/// The rate-PSD exponent α (S_y ∝ f^α) of a power law whose deviation has log-log slope b:
/// σ² ∝ τ^(−α−1) for the Allan, Hadamard and modified Allan variances, τ^(1−α) for TDEV; clamped to [−2, 2].
inline double alpha_of_slope(Statistic stat, double b) {
    const double alpha = stat == Statistic::tdev ? 1.0 - 2.0 * b : -2.0 * b - 1.0;
    return std::clamp(alpha, -2.0, 2.0);
}

/// Unweighted least-squares slope of y on x over points first … last.
inline double plain_slope(const std::vector<double>& x, const std::vector<double>& y, std::size_t first,
                          std::size_t last) {
    double mx = 0, my = 0;
    const double n = static_cast<double>(last - first + 1);
    for (std::size_t i = first; i <= last; ++i) {
        mx += x[i] / n;
        my += y[i] / n;
    }
    double sxy = 0, sxx = 0;
    for (std::size_t i = first; i <= last; ++i) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
    }
    return sxy / sxx;
}

}  // namespace detail::slopes

/// Local slope d ln σ / d ln τ at every point of the curve (dimensionless, one per point). Interior points:
/// the central difference over the point's two neighbours, (y_{i+1} − y_{i−1})/(x_{i+1} − x_{i−1}) (the
/// secant through them, exact for a power law on any grid); the first and last points: the one-sided
/// difference with their only neighbour. Needs at least 2 points.
inline std::vector<double> local_slopes(const Curve& curve) {
    detail::slopes::check_curve(curve, "local_slopes", 2);
    const std::size_t n = curve.size();
    std::vector<double> x(n), y(n), s(n);
    for (std::size_t i = 0; i < n; ++i) {
        x[i] = std::log(curve[i].tau);
        y[i] = detail::slopes::log_dev(curve[i]);
    }
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? n - 1 : i + 1;
        s[i] = (y[b] - y[a]) / (x[b] - x[a]);
    }
    return s;
}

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
inline LineFit fit_line(const Curve& curve, double tau_from, double tau_to) {
    using detail::throw_invalid_argument;
    detail::slopes::check_curve(curve, "fit_line", 0);
    if (!std::isfinite(tau_from) || !std::isfinite(tau_to) || !(tau_from > 0) || !(tau_from <= tau_to))
        throw_invalid_argument("fit_line: the tau range must be finite with 0 < tau_from <= tau_to, got [" +
                               std::to_string(tau_from) + ", " + std::to_string(tau_to) + "] s");
    std::vector<double> x, y, v, m;
    for (std::size_t i = 0; i < curve.size(); ++i) {
        const CurvePoint& p = curve[i];
        if (p.tau < tau_from || p.tau > tau_to) continue;
        const double var = detail::slopes::log_dev_variance(p, curve.confidence);
        if (!(var > 0) || !std::isfinite(var))
            throw_invalid_argument("fit_line: point " + std::to_string(i) + " (tau " + std::to_string(p.tau) +
                                   " s) has no edf and no confidence interval to weight it by");
        x.push_back(std::log(p.tau));
        y.push_back(detail::slopes::log_dev(p));
        v.push_back(var);
        m.push_back(p.m > 0 ? static_cast<double>(p.m) : p.tau / (curve.tau0 > 0 ? curve.tau0 : 1.0));
    }
    const std::size_t k = x.size();
    if (k < 2)
        throw_invalid_argument("fit_line needs at least 2 points with tau in [" + std::to_string(tau_from) + ", " +
                               std::to_string(tau_to) + "] s, got " + std::to_string(k));
    // Centred at the weighted mean of x so that the normal equations are diagonal.
    double sw = 0, swx = 0;
    for (std::size_t i = 0; i < k; ++i) {
        sw += 1 / v[i];
        swx += x[i] / v[i];
    }
    const double xm = swx / sw;
    double sxx = 0, sxy = 0, sy = 0;
    for (std::size_t i = 0; i < k; ++i) {
        const double w = 1 / v[i], dx = x[i] - xm;
        sxx += w * dx * dx;
        sxy += w * dx * y[i];
        sy += w * y[i];
    }
    const double b = sxy / sxx, c = sy / sw;  // y = c + b(x − xm)
    const double a = c - b * xm;
    // Each estimate is linear in y: b = Σ g_i y_i, a = Σ f_i y_i.
    std::vector<double> g(k), f(k);
    for (std::size_t i = 0; i < k; ++i) {
        const double w = 1 / v[i];
        g[i] = w * (x[i] - xm) / sxx;
        f[i] = w / sw - xm * g[i];
    }
    double chi2 = 0;
    for (std::size_t i = 0; i < k; ++i) {
        const double r = y[i] - a - b * x[i];
        chi2 += r * r / v[i];
    }
    const std::vector<double> R =
        detail::slopes::estimate_correlation(curve.stat, m, detail::slopes::alpha_of_slope(curve.stat, b));
    double vb = 0, va = 0, vb0 = 0, va0 = 0;
    for (std::size_t i = 0; i < k; ++i) {
        vb0 += g[i] * g[i] * v[i];
        va0 += f[i] * f[i] * v[i];
        for (std::size_t j = 0; j < k; ++j) {
            const double cij = R[i * k + j] * std::sqrt(v[i] * v[j]);
            vb += g[i] * g[j] * cij;
            va += f[i] * f[j] * cij;
        }
    }
    LineFit out;
    out.slope = b;
    out.intercept_at_1s = std::exp(a);
    out.slope_sd = std::sqrt(std::max(vb, vb0));
    out.intercept_sd = out.intercept_at_1s * std::sqrt(std::max(va, va0));
    out.slope_sd_independent = std::sqrt(vb0);
    out.intercept_sd_independent = out.intercept_at_1s * std::sqrt(va0);
    for (std::size_t i = 0; i < curve.size(); ++i) {
        if (curve[i].tau >= tau_from && curve[i].tau <= tau_to) {
            if (out.points == 0) out.tau_from = curve[i].tau;
            out.tau_to = curve[i].tau;
            ++out.points;
        }
    }
    out.chi2 = chi2;
    return out;
}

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
inline std::vector<Region> dominant_regions(const Curve& curve, double tolerance = 0.15) {
    if (!(tolerance > 0) || !(tolerance < 0.25))
        detail::throw_invalid_argument("dominant_regions: tolerance must be in (0, 0.25), got " + std::to_string(tolerance));
    const std::vector<double> s = local_slopes(curve);
    const std::size_t n = s.size();
    std::vector<double> x(n), y(n);
    for (std::size_t i = 0; i < n; ++i) {
        x[i] = std::log(curve[i].tau);
        y[i] = detail::slopes::log_dev(curve[i]);
    }
    constexpr double th = hump_slope_threshold;
    std::vector<Region> out;
    std::vector<bool> in_hump(n, false);
    for (std::size_t i = 0; i < n;) {
        if (!(s[i] > th)) {
            ++i;
            continue;
        }
        std::size_t r = i;
        while (r + 1 < n && s[r + 1] > th) ++r;
        std::size_t t = r + 1;
        while (t < n && std::abs(s[t]) <= th) ++t;
        const bool top_ok = t == r + 1 || curve[t - 1].tau / curve[r + 1].tau <= hump_max_top_ratio;
        if (t < n && s[t] < -th && top_ok) {
            std::size_t f = t;
            while (f + 1 < n && s[f + 1] < -th) ++f;
            Region h;
            h.kind = RegionKind::gauss_markov_hump;
            h.first = i;
            h.last = f;
            std::size_t top = i;
            for (std::size_t j = i; j <= f; ++j) {
                if (y[j] > y[top]) top = j;
                in_hump[j] = true;
            }
            h.tau_peak = curve[top].tau;
            out.push_back(h);
            i = f + 1;
        } else {
            i = r + 1;
        }
    }
    constexpr double levels[] = {-1.0, -0.5, 0.0, 0.5, 1.0};
    constexpr RegionKind kinds[] = {RegionKind::quantization, RegionKind::white, RegionKind::flicker,
                                    RegionKind::random_walk, RegionKind::ramp};
    auto level_of = [&](std::size_t i) {
        if (in_hump[i]) return -1;
        for (int l = 0; l < 5; ++l)
            if (std::abs(s[i] - levels[l]) <= tolerance) return l;
        return -1;
    };
    for (std::size_t i = 0; i < n;) {
        const int l = level_of(i);
        std::size_t j = i;
        while (l >= 0 && j + 1 < n && level_of(j + 1) == l) ++j;
        if (l >= 0 && j > i) {
            Region g;
            g.kind = kinds[l];
            g.first = i;
            g.last = j;
            out.push_back(g);
        }
        i = j + 1;
    }
    std::sort(out.begin(), out.end(), [](const Region& p, const Region& q) { return p.first < q.first; });
    for (Region& g : out) {
        g.tau_from = curve[g.first].tau;
        g.tau_to = curve[g.last].tau;
        g.slope = detail::slopes::plain_slope(x, y, g.first, g.last);
    }
    return out;
}

}  // namespace allan
