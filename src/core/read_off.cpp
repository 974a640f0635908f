// Definitions of <allan/read_off.hpp>.

#include <allan/read_off.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace allan {

namespace detail::read_off {

LogCurve log_curve(const Curve& c, const char* rule, std::size_t min_points, double slope_tolerance) {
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

std::vector<Region> regions(const LogCurve& l, double slope, double tolerance) {
    std::vector<Region> out;
    for (std::size_t j = 0; j < l.slope.size(); ++j) {
        if (!(std::abs(l.slope[j] - slope) <= tolerance)) continue;
        if (!out.empty() && out.back().last == j) out.back().last = j + 1;
        else out.push_back({j, j + 1});
    }
    return out;
}

void throw_no_region(const char* rule, const LogCurve& l, const char* slope, double tolerance) {
    double lo = l.slope[0], hi = l.slope[0];
    for (double s : l.slope) {
        lo = std::min(lo, s);
        hi = std::max(hi, s);
    }
    throw_invalid_argument(std::string(rule) + ": the curve has no region of slope " + slope + " (within ±" +
                           std::to_string(tolerance) + "); its " + std::to_string(l.slope.size()) +
                           " segment slopes range from " + std::to_string(lo) + " to " + std::to_string(hi));
}

double intercept(const LogCurve& l, const Region& r, double s) {
    double sum = 0;
    for (std::size_t i = r.first; i <= r.last; ++i) sum += l.y[i] - s * l.x[i];
    return sum / static_cast<double>(r.last - r.first + 1);
}

bool parabola_vertex(const LogCurve& l, std::size_t i, double& xv, double& yv) {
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

double gm_log_dev(double v) {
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

double read_white_N(const Curve& curve, double slope_tolerance) {
    const char* rule = "read_white_N";
    const auto l = detail::read_off::log_curve(curve, rule, 2, slope_tolerance);
    const auto r = detail::read_off::regions(l, -0.5, slope_tolerance);
    if (r.empty()) detail::read_off::throw_no_region(rule, l, "-1/2", slope_tolerance);
    return std::exp(detail::read_off::intercept(l, r.front(), -0.5));
}

double read_random_walk_K(const Curve& curve, double slope_tolerance) {
    const char* rule = "read_random_walk_K";
    const auto l = detail::read_off::log_curve(curve, rule, 2, slope_tolerance);
    const auto r = detail::read_off::regions(l, 0.5, slope_tolerance);
    if (r.empty()) detail::read_off::throw_no_region(rule, l, "+1/2", slope_tolerance);
    return std::exp(detail::read_off::intercept(l, r.back(), 0.5) + 0.5 * std::log(3.0));
}

double read_flicker_B(const Curve& curve, double slope_tolerance) {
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

GaussMarkov read_gauss_markov(const Curve& curve) {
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

SecondOrderGaussMarkov read_gm2_from_peak(double tau_max, double dev_max) {
    if (!(std::isfinite(tau_max) && tau_max > 0 && std::isfinite(dev_max) && dev_max > 0))
        detail::throw_invalid_argument("read_gm2_from_peak: the peak's tau and deviation must be finite and > 0, got tau " +
                                       std::to_string(tau_max) + " s, deviation " + std::to_string(dev_max));
    return SecondOrderGaussMarkov::from_sigma(dev_max / gm2_peak_dev_over_sigma, gm2_peak_tau_times_w0 / tau_max);
}

}  // namespace allan
