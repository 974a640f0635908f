#pragma once
/// @file
/// The curves of Thêo1, ThêoBR and ThêoH (theo.hpp): which m they use, the Thêo1 sums, the ThêoBR
/// ratio, the bias, and the noise type, EDF and interval of each point.

#include <allan/confidence.hpp>
#include <allan/curve.hpp>
#include <allan/detail/curve_builder.hpp>
#include <allan/detail/curve_start.hpp>
#include <allan/detail/phase_series.hpp>
#include <allan/detail/term_sums.hpp>
#include <allan/detail/theo1_sums.hpp>
#include <allan/detail/theo1_tables.hpp>
#include <allan/error.hpp>
#include <allan/noise_id.hpp>
#include <allan/scalar_traits.hpp>
#include <allan/tau_grid.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace allan::detail {

enum class TheoKind { theo1, theo_br, theoh };

inline const char* theo_name(TheoKind k) { return k == TheoKind::theo1 ? "Theo1" : k == TheoKind::theo_br ? "TheoBR" : "TheoH"; }

/// An m of an explicit grid that the statistic cannot use: listed in `skipped` when the grid allows it,
/// else an invalid_argument saying why.
template <class Scalar>
void refuse_cluster_size(const TauGrid& grid, BasicCurve<Scalar>& curve, std::int64_t m, const std::string& why) {
    if (!grid.is_explicit()) return;
    if (grid.skips_out_of_range()) {
        curve.skipped.push_back(m);
        return;
    }
    throw_invalid_argument("cluster size m = " + std::to_string(m) + ": " + why);
}

/// The number n + 1 of AVAR/Thêo1 pairs of ThêoBR: n = ⌊N/6⌋ − 3 with N = N_x − 1 frequency samples, so
/// that the last Allan term 9 + 3n <= N/2 exists (with N = N_x it would not when 6 divides N_x; otherwise
/// the two are the same).
inline std::int64_t theo_br_pairs(std::int64_t nx) { return (nx - 1) / 6 - 2; }

/// The ThêoBR ratio (SP 1065 eq. 33; Howe 2006): k = (1/(n+1)) Σ_{i=0}^{n} AVAR(9+3i)/Thêo1(12+4i),
/// each pair at the same τ = (9+3i)·τ0. Pairs without a value (gaps) are left out; a series without
/// variation has no bias to remove (k = 1).
template <class Acc>
double theo_br_ratio(const PhaseSeries<Acc>& s, const std::vector<Theo1Terms>& theo_terms) {
    const std::int64_t n = theo_br_pairs(s.points()) - 1;
    std::vector<std::int64_t> allan_m;
    for (std::int64_t i = 0; i <= n; ++i) allan_m.push_back(9 + 3 * i);
    std::vector<TermSum<Acc>> allan;
    if (!s.has_gaps()) {
        allan = overlapping_sums_all(s, allan_m, 2);
    } else {
        for (std::int64_t m : allan_m) allan.push_back(sum_differences(s, m, 1, 2));
    }
    double total = 0;
    std::int64_t used = 0, degenerate = 0;
    for (std::int64_t i = 0; i <= n; ++i) {
        const TermSum<Acc>& a = allan[static_cast<std::size_t>(i)];
        const Theo1Terms& t = theo_terms[static_cast<std::size_t>(i)];
        if (a.n == 0 || !t.complete) continue;
        const double ma = static_cast<double>(allan_m[static_cast<std::size_t>(i)]), mt = 12.0 + 4.0 * static_cast<double>(i);
        // AVAR and Thêo1 both divided by to_variance (curve_builder.hpp, Theo1Terms).
        const double avar = static_cast<double>(a.sum) / (ma * ma * static_cast<double>(a.n));
        const double theo = 2.0 * t.weighted_mean / (0.75 * mt * mt);
        if (!(theo > 0)) {
            ++degenerate;
            continue;
        }
        total += avar / theo;
        ++used;
    }
    if (used == 0) {
        if (degenerate > 0) return 1.0;
        throw_invalid_argument("ThêoBR: no pair AVAR(9+3i)/Thêo1(12+4i) has valid terms: every one touches a gap");
    }
    return total / static_cast<double>(used);
}

/// The curve of Thêo1, ThêoBR or ThêoH from its phase series `s` (strict gap rule), once theo_curve has
/// checked the options. Instantiated for float and double in liballan (theo.cpp); other scalars here.
template <class Scalar>
BasicCurve<Scalar> theo_curve_of_phase(TheoKind which, const PhaseSeries<typename ScalarTraits<Scalar>::accumulator>& s,
                                       double tau0, const TauGrid& grid, DataKind kind, const IntervalOptions& intervals,
                                       BiasCorrection bias) {
    using Acc = typename ScalarTraits<Scalar>::accumulator;
    const std::int64_t nx = s.points();
    const std::string name = theo_name(which);
    if (which != TheoKind::theo1 && theo_br_pairs(nx) < 1)
        throw_invalid_argument(name + " needs at least 19 phase points (its AVAR/Thêo1 ratio has ⌊(N_x − 1)/6⌋ − 2 terms), got " +
                               std::to_string(nx));

    BasicCurve<Scalar> curve = start_curve<Scalar>(which == TheoKind::theoh ? Statistic::theoh : Statistic::theo1, kind,
                                                   tau0, s, GapPolicy::strict, 1.0,
                                                   intervals.compute ? intervals.confidence : 0.0,
                                                   which == TheoKind::theo1 ? bias : BiasCorrection::stable32);

    // ThêoH (SP 1065 eq. 34): AVAR for m < k/τ0, ThêoBR for 0.75·m >= k/τ0, k the largest τ <= 20 % of
    // T = (N_x − 1)·τ0.
    const std::int64_t switch_m = (nx - 1) / 5;
    std::vector<std::int64_t> allan_m, theo_m;
    for (std::int64_t m : grid.cluster_sizes(nx - 1)) {
        if (which == TheoKind::theoh && m < switch_m) {
            allan_m.push_back(m);
            continue;
        }
        const bool in_range = m >= 2 && m <= nx - 1 && (which != TheoKind::theoh || 4 * switch_m <= 3 * m);
        if (m % 2 != 0 || !in_range) {
            const std::string why = m % 2 != 0 ? name + " needs an even cluster size"
                                  : which == TheoKind::theoh && m <= nx - 1
                                      ? "ThêoH has no point there: AVAR stops below m = " + std::to_string(switch_m) +
                                            " (20 % of the record), ThêoBR starts at 0.75·m >= " + std::to_string(switch_m)
                                      : name + " needs 2 <= m <= N_x − 1 = " + std::to_string(nx - 1);
            refuse_cluster_size(grid, curve, m, why);
            continue;
        }
        theo_m.push_back(m);
    }

    // The Thêo1 sums: the grid's m, and for ThêoBR the ratio's 12 + 4i.
    std::vector<std::int64_t> wanted = theo_m;
    const std::int64_t ratio_terms = which == TheoKind::theo1 ? 0 : theo_br_pairs(nx);
    for (std::int64_t i = 0; i < ratio_terms; ++i) wanted.push_back(12 + 4 * i);
    std::sort(wanted.begin(), wanted.end());
    wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
    const std::vector<Theo1Terms> sums = theo1_terms(s, wanted);
    auto sums_at = [&](std::int64_t m) {
        return sums[static_cast<std::size_t>(std::lower_bound(wanted.begin(), wanted.end(), m) - wanted.begin())];
    };
    double ratio = 1.0;
    if (which != TheoKind::theo1) {
        std::vector<Theo1Terms> ratio_sums;
        for (std::int64_t i = 0; i < ratio_terms; ++i) ratio_sums.push_back(sums_at(12 + 4 * i));
        ratio = theo_br_ratio(s, ratio_sums);
    }

    if (!allan_m.empty()) {
        const TauGrid allan_grid = TauGrid::explicit_list(allan_m).skip_out_of_range();
        BasicCurve<Scalar> allan =
            curve_of_phase<Scalar>(Statistic::oadev, s, Lag1WhileSumming<Acc>({}, lag1_min_points), tau0, allan_grid, kind, intervals,
                                   GapOptions::strict(), BiasCorrection::stable32);
        for (std::int64_t m : allan.skipped) refuse_cluster_size(grid, curve, m, "no valid AVAR term (every one touches a gap)");
        curve.points = allan.points;
    }

    NoiseIdContext<Acc> noise_context(s);
    const std::int64_t lag1_limit = std::max<std::int64_t>(1, (nx - 1) / lag1_min_points);
    for (std::int64_t m : theo_m) {
        const Theo1Terms t = sums_at(m);
        if (!t.complete || t.n == 0) {
            refuse_cluster_size(grid, curve, m, "no valid " + name + " term for some δ (every one touches a gap)");
            continue;
        }
        const double md = static_cast<double>(m);
        Acc var = static_cast<Acc>(t.weighted_mean) * Acc(2) * s.to_variance / static_cast<Acc>(0.75 * md * md);
        BasicCurvePoint<Scalar> p;
        p.m = m;
        p.tau = static_cast<Scalar>(0.75 * md * tau0);
        p.n = t.n;
        p.eq2_error = static_cast<Scalar>(paper_eq2_error(s.effective_samples, 0.75 * md));
        const bool need_alpha = intervals.compute || (which == TheoKind::theo1 && bias == BiasCorrection::stable32);
        if (need_alpha) {
            if (intervals.alpha_given) {
                p.alpha = intervals.alpha;
                p.alpha_method = NoiseIdMethod::given;
            } else {
                // Thêo1 at m estimates the Allan variance at τ = 0.75·m·τ0: the noise type is the one there,
                // while the lag-1 method has its 30 points; beyond, that of the last such τ (theo.hpp).
                const std::int64_t allan_equivalent = std::max<std::int64_t>(1, std::llround(0.75 * md));
                const std::int64_t at = std::min(allan_equivalent, lag1_limit);
                NoiseId id = identify_noise(noise_context, at, 2, true);
                if (at < allan_equivalent) id.method = NoiseIdMethod::carried;
                p.alpha = id.alpha;
                p.alpha_method = id.method;
            }
        }
        double factor = 1.0;  // AVAR/Thêo1, multiplied in
        if (which != TheoKind::theo1)
            factor = ratio;
        else if (bias == BiasCorrection::stable32)
            factor = theo1_bias_ratio(p.alpha, m);
        var *= static_cast<Acc>(factor);
        p.bias = static_cast<Scalar>(1.0 / factor);
        if (!std::isfinite(static_cast<double>(var)))
            throw_invalid_argument("the " + name + " variance at m = " + std::to_string(m) +
                                   " overflows: the data are too large for double arithmetic; rescale them");
        p.avar = static_cast<Scalar>(var);
        if (intervals.compute) {
            // At least one degree of freedom (the random-walk FM fit turns negative near m = N_x), at most
            // one per term (curve_builder.hpp).
            const double edf = std::clamp(theo1_edf_fit(p.alpha, m, nx), 1.0, static_cast<double>(t.n));
            attach_interval(p, var, edf, intervals.confidence);
        }
        curve.points.push_back(p);
    }
    if (curve.points.empty())
        throw_invalid_argument("no cluster size of the grid '" + grid.to_string() + "' has a valid " + name + " term in " +
                               std::to_string(s.samples) + " " + to_string(kind) + " samples");
    return curve;
}

extern template BasicCurve<float> theo_curve_of_phase<float>(TheoKind, const PhaseSeries<double>&, double, const TauGrid&, DataKind,
                                                             const IntervalOptions&, BiasCorrection);
extern template BasicCurve<double> theo_curve_of_phase<double>(TheoKind, const PhaseSeries<double>&, double, const TauGrid&, DataKind,
                                                               const IntervalOptions&, BiasCorrection);

template <class Scalar, class Derived>
BasicCurve<Scalar> theo_curve(TheoKind which, const Eigen::DenseBase<Derived>& data, double tau0, const TauGrid& grid,
                              DataKind kind, const IntervalOptions& intervals, const GapOptions& gaps,
                              BiasCorrection bias) {
    using Acc = typename ScalarTraits<Scalar>::accumulator;
    if (intervals.compute && !(intervals.confidence > 0 && intervals.confidence < 1))
        throw_invalid_argument("the confidence must lie in (0, 1), got " + std::to_string(intervals.confidence));
    if (intervals.alpha_given && (intervals.alpha < -2 || intervals.alpha > 2))
        throw_invalid_argument("alpha must be one of 2, 1, 0, -1, -2, got " + std::to_string(intervals.alpha));
    // Strict gap rule always (theo.hpp): a term is used only if every sample it touches is valid.
    if (gaps.policy == GapPolicy::tolerant && !(gaps.min_valid > 0 && gaps.min_valid <= 1))
        throw_invalid_argument("min_valid must lie in (0, 1], got " + std::to_string(gaps.min_valid));
    const PhaseSeries<Acc> s = make_phase_series<Acc>(data, tau0, kind, GapOptions::strict());
    return theo_curve_of_phase<Scalar>(which, s, tau0, grid, kind, intervals, bias);
}

}  // namespace allan::detail
