#pragma once
/// @file
/// Time-interval error statistics (NIST SP 1065 §5.2.17–18; ITU-T G.810): MTIE, the largest peak-to-peak
/// phase excursion within a window of τ = m·τ0, and TIE rms, the rms of the phase change over τ. Both
/// are in phase units (s for phase data in s; u·s for rate data in u), and both are stored squared in
/// `avar`, so that dev() returns MTIE or TIE rms.
///
/// Parameters: `data` rate samples (u) or phase samples (s), NaN for missing ones; `tau0` [s]; `grid` the
/// m, 1 <= m <= N_x − 1 (an explicit m outside throws, or is listed in `skipped`); `kind`. Rate data are
/// analysed through their phase with their mean removed (docs/design.md §2), so a constant frequency offset does
/// not enter; remove it from phase data too for the same result (a frequency offset is a phase ramp,
/// which MTIE and TIE rms, unlike the Allan family, do not cancel).
///
/// Gaps: strict — a window or difference is used only if every sample it touches is valid (`gaps` is
/// taken for a signature like the other statistics', and a tolerant request is answered by the strict
/// rule, as curve.gap_policy says). No intervals (Stable32 gives none): edf, ci_lo, ci_hi and eq2_error
/// are NaN, alpha_method none, confidence 0.

#include <allan/curve.hpp>
#include <allan/detail/curve_start.hpp>
#include <allan/detail/phase_series.hpp>
#include <allan/detail/time_error_sums.hpp>
#include <allan/error.hpp>
#include <allan/scalar_traits.hpp>
#include <allan/series_view.hpp>
#include <allan/tau_grid.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace allan {

namespace detail {

/// MTIE or TIE rms from the phase series `s` (strict gap rule). Instantiated for float and double in
/// liballan (time_error.cpp); other scalars here.
template <class Scalar>
BasicCurve<Scalar> time_error_curve_of_phase(Statistic stat, const PhaseSeries<typename ScalarTraits<Scalar>::accumulator>& s,
                                             double tau0, const TauGrid& grid, DataKind kind) {
    using Acc = typename ScalarTraits<Scalar>::accumulator;
    const std::int64_t nx = s.points();
    const char* name = to_string(stat);
    BasicCurve<Scalar> curve = start_curve<Scalar>(stat, kind, tau0, s, GapPolicy::strict, 1.0, 0.0, BiasCorrection::none);
    // Rate data: x is in u·samples (phase_series.hpp), so τ0 turns it into u·s.
    const Acc unit = kind == DataKind::rate ? static_cast<Acc>(tau0) : Acc(1);
    const auto runs = valid_phase_runs(s);
    std::vector<Acc> work;
    const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
    for (std::int64_t m : grid.cluster_sizes(nx - 1)) {
        TimeErrorTerms<Acc> t;
        if (m <= nx - 1) t = stat == Statistic::mtie ? mtie_terms(s, runs, m, work) : tie_terms(s, m);
        if (t.n == 0) {
            if (grid.is_explicit() && grid.skips_out_of_range()) curve.skipped.push_back(m);
            if (grid.is_explicit() && !grid.skips_out_of_range())
                throw_invalid_argument("cluster size m = " + std::to_string(m) + " has no valid " + name + " term in " +
                                       std::to_string(s.samples) + " " + to_string(kind) + " samples (it needs m <= N_x - 1 = " +
                                       std::to_string(nx - 1) + " and a stretch of m + 1 valid phase points)");
            continue;
        }
        const Acc value = stat == Statistic::mtie ? t.value * unit : std::sqrt(t.value / static_cast<Acc>(t.n)) * unit;
        BasicCurvePoint<Scalar> p;
        p.m = m;
        p.tau = static_cast<Scalar>(static_cast<double>(m) * tau0);
        p.avar = static_cast<Scalar>(value * value);
        p.n = t.n;
        p.eq2_error = nan;
        if (!std::isfinite(static_cast<double>(p.avar)))
            throw_invalid_argument(std::string("the ") + name + " at m = " + std::to_string(m) +
                                   " overflows: the data are too large for double arithmetic; rescale them");
        curve.points.push_back(p);
    }
    if (curve.points.empty())
        throw_invalid_argument("no cluster size of the grid '" + grid.to_string() + "' has a valid " + name + " term");
    return curve;
}

extern template BasicCurve<float> time_error_curve_of_phase<float>(Statistic, const PhaseSeries<double>&, double, const TauGrid&,
                                                                   DataKind);
extern template BasicCurve<double> time_error_curve_of_phase<double>(Statistic, const PhaseSeries<double>&, double, const TauGrid&,
                                                                     DataKind);

template <class Scalar, class Derived>
BasicCurve<Scalar> time_error_curve(Statistic stat, const Eigen::DenseBase<Derived>& data, double tau0, const TauGrid& grid,
                                    DataKind kind, const GapOptions& gaps) {
    using Acc = typename ScalarTraits<Scalar>::accumulator;
    if (gaps.policy == GapPolicy::tolerant && !(gaps.min_valid > 0 && gaps.min_valid <= 1))
        throw_invalid_argument("min_valid must lie in (0, 1], got " + std::to_string(gaps.min_valid));
    const PhaseSeries<Acc> s = make_phase_series<Acc>(data, tau0, kind, GapOptions::strict());
    return time_error_curve_of_phase<Scalar>(stat, s, tau0, grid, kind);
}

}  // namespace detail

/// Maximum time interval error (NIST SP 1065 §5.2.17): MTIE(m) = max over i of
/// (max − min of x_i … x_{i+m}), the windows of m + 1 phase points, τ = m·τ0; n = N_x − m windows.
/// Exact, O(N_x) per m (sliding extremes), in phase units (file comment).
template <class Derived>
BasicCurve<typename Derived::Scalar> mtie(const Eigen::DenseBase<Derived>& data, double tau0, const TauGrid& grid,
                                          DataKind kind = DataKind::rate, const GapOptions& gaps = GapOptions::strict()) {
    return detail::time_error_curve<typename Derived::Scalar>(Statistic::mtie, data, tau0, grid, kind, gaps);
}

/// Rms time interval error (NIST SP 1065 §5.2.18): TIE rms(m) = √( Σ_{i=0}^{N_x−m−1} (x_{i+m} − x_i)² / (N_x − m) ),
/// τ = m·τ0; n = N_x − m differences. In phase units (file comment).
template <class Derived>
BasicCurve<typename Derived::Scalar> tie_rms(const Eigen::DenseBase<Derived>& data, double tau0, const TauGrid& grid,
                                             DataKind kind = DataKind::rate, const GapOptions& gaps = GapOptions::strict()) {
    return detail::time_error_curve<typename Derived::Scalar>(Statistic::tierms, data, tau0, grid, kind, gaps);
}

// The same statistics of a std::vector, a pointer and a length, a std::span (series_view.hpp).
ALLAN_SERIES_INPUTS(mtie)
ALLAN_SERIES_INPUTS(tie_rms)

}  // namespace allan
