// Definitions of <allan/slopes.hpp>.

#include <allan/slopes.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

namespace allan {

namespace detail::slopes {

void check_curve(const Curve& c, const char* fn, std::size_t min_points) {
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

double log_dev(const CurvePoint& p) { return 0.5 * std::log(p.avar); }

double normal_quantile(double p) {
    double lo = -40, hi = 40;
    for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

double log_dev_variance(const CurvePoint& p, double confidence) {
    if (std::isfinite(p.edf) && p.edf > 0) return 1.0 / (2.0 * p.edf);
    if (confidence > 0 && confidence < 1 && std::isfinite(p.ci_lo) && std::isfinite(p.ci_hi) && p.ci_lo > 0 &&
        p.ci_hi > p.ci_lo) {
        const double h = std::log(p.ci_hi / p.ci_lo) / (2.0 * normal_quantile(0.5 * (1.0 + confidence)));
        return h * h;
    }
    return std::numeric_limits<double>::quiet_NaN();
}

double filter_shape(Statistic stat, double m, double omega) {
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

std::vector<double> estimate_correlation(Statistic stat, const std::vector<double>& m, double alpha) {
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

double alpha_of_slope(Statistic stat, double b) {
    const double alpha = stat == Statistic::tdev ? 1.0 - 2.0 * b : -2.0 * b - 1.0;
    return std::clamp(alpha, -2.0, 2.0);
}

double plain_slope(const std::vector<double>& x, const std::vector<double>& y, std::size_t first,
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

std::vector<double> local_slopes(const Curve& curve) {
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

LineFit fit_line(const Curve& curve, double tau_from, double tau_to) {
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

std::vector<Region> dominant_regions(const Curve& curve, double tolerance) {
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
