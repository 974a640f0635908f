// Definitions of <allan/noise_id.hpp>.

#include <allan/noise_id.hpp>

namespace allan {

namespace detail {

double lag1_autocorrelation(const MaskedSeries& s) {
    double mean = 0;
    std::int64_t count = 0;
    for (std::size_t k = 0; k < s.v.size(); ++k)
        if (s.ok[k]) mean += s.v[k], ++count;
    mean /= static_cast<double>(count);
    double num = 0, den = 0;
    for (std::size_t k = 0; k < s.v.size(); ++k) {
        if (!s.ok[k]) continue;
        den += (s.v[k] - mean) * (s.v[k] - mean);
        if (k + 1 < s.v.size() && s.ok[k + 1]) num += (s.v[k] - mean) * (s.v[k + 1] - mean);
    }
    return den > 0 ? num / den : 0.0;
}

MaskedSeries difference(const MaskedSeries& s) {
    MaskedSeries d;
    for (std::size_t k = 0; k + 1 < s.v.size(); ++k) {
        d.v.push_back(s.v[k + 1] - s.v[k]);
        d.ok.push_back(static_cast<char>(s.ok[k] && s.ok[k + 1]));
    }
    return d;
}

int clamp_alpha(int alpha) { return std::clamp(alpha, -2, 2); }

NoiseId lag1_noise_id(MaskedSeries x, bool phase, int dmax) {
    for (int d = 0;; ++d) {
        const double r1 = lag1_autocorrelation(x);
        const double rho = r1 / (1.0 + r1);
        if (rho < 0.25 || d >= dmax) {
            NoiseId id;
            id.alpha = clamp_alpha(static_cast<int>(-std::nearbyint(2.0 * rho)) - 2 * d + (phase ? 2 : 0));
            id.method = NoiseIdMethod::lag1_acf;
            id.differences = d;
            id.rho = rho;
            return id;
        }
        x = difference(x);
    }
}

double b1_expected(double n, int mu) {
    if (mu == 0) return n * std::log(n) / (2.0 * (n - 1.0) * std::log(2.0));
    return n * (1.0 - std::pow(n, mu)) / (2.0 * (n - 1.0) * (1.0 - std::pow(2.0, mu)));
}

double rn_expected_white_pm(double m) { return 1.0 / m; }

double rn_expected_flicker_pm(double m) {
    const double avar = (1.038 + 3.0 * std::log(2.0 * pi * 0.5 * m)) / (4.0 * pi * pi);
    const double mvar = 3.0 * std::log(256.0 / 27.0) / (8.0 * pi * pi);
    return mvar / avar;
}

RnThresholds rn_thresholds(std::int64_t m) {
    const double md = static_cast<double>(m);
    const double flicker = rn_expected_flicker_pm(md);
    return {std::sqrt(rn_expected_white_pm(md) * flicker), std::sqrt(flicker * 0.5)};
}

double rn_above(std::int64_t m) {
    const RnThresholds thresholds = rn_thresholds(m);
    return std::max(thresholds.white, thresholds.flicker) * (1.0 + rn_margin);
}

double rn_stop_sum(std::int64_t m, std::int64_t total, const TermSum<double>& adev_terms) {
    const double md = static_cast<double>(m);
    return rn_above(m) * (1.0 + 4.0 * rn_fast_tolerance) * md * md * static_cast<double>(total) *
           (adev_terms.sum / static_cast<double>(adev_terms.n));
}

int rn_alpha_fast(const PhaseSeries<double>& s, std::int64_t m, const TermSum<double>& adev_terms,
                         double max_abs_x, const ModifiedSumLowerBound* lower) {
    const RnThresholds thresholds = rn_thresholds(m);
    const std::int64_t total = s.points() - 3 * m + 1;
    if (total <= 0) return 2;  // no modified term: as rn_alpha_exact
    const double above = rn_above(m);
    const double stop = rn_stop_sum(m, total, adev_terms);
    if (lower && (*lower)(m, std::max<std::int64_t>(1, m / 4)) >= stop) return 0;
    ModifiedScan scan = modified_scan_sum(s, m, stop, false, max_abs_x);
    // The bound from max |x| is loose where the phase drifts far (its steps are much smaller than x): gather them.
    if (!(scan.relative_error <= rn_fast_tolerance) && max_abs_x >= 0)
        scan = modified_scan_sum(s, m, stop);
    if (!(scan.relative_error <= rn_fast_tolerance)) return NoiseIdContext<double>::rn_undecided;
    const double rn = rn_ratio(scan.sum, total, adev_terms, m);  // of the partial sum when stopped early
    if (!scan.complete()) return rn * (1.0 - rn_fast_tolerance) >= above ? 0 : NoiseIdContext<double>::rn_undecided;
    for (double threshold : {thresholds.white, thresholds.flicker})
        if (!(std::abs(rn - threshold) > rn_margin * threshold)) return NoiseIdContext<double>::rn_undecided;
    return thresholds.alpha(rn);
}

std::int64_t rung_below(std::int64_t m) {
    std::int64_t r = 1;
    while (r * 2 < m) r *= 2;
    return m > 1 ? r : 0;
}

}  // namespace detail
}  // namespace allan
