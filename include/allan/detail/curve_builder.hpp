#pragma once
/// @file
/// One loop for every statistic: the working phase series, the cluster sizes of the grid, the term sums
/// of the statistic, its normalisation, paper eq. 2, and (optionally) the noise type, EDF and interval.

#include <allan/confidence.hpp>
#include <allan/curve.hpp>
#include <allan/detail/curve_start.hpp>
#include <allan/detail/phase_series.hpp>
#include <allan/detail/prefix_sum.hpp>
#include <allan/detail/term_sums.hpp>
#include <allan/detail/total_sums.hpp>
#include <allan/edf.hpp>
#include <allan/error.hpp>
#include <allan/noise_id.hpp>
#include <allan/parallel.hpp>
#include <allan/scalar_traits.hpp>
#include <allan/tau_grid.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace allan::detail {

/// Third differences (normalised by 6τ², noise identified with up to 3 differences).
bool hadamard_family(Statistic stat);

/// The statistics whose terms are m-point averages of phase (normalised by 2m²τ²).
bool modified_family(Statistic stat);

/// The windowed total variances: every term needs a gap-free window of 3m samples.
bool windowed_total(Statistic stat);

/// The statistics with a Stable32 bias rule (BiasCorrection); of these MTOT and TTOT have factor 1, as in
/// Stable32 1.60, whose PHASE.DAT runs with α identified and with α = 0 give the same values.
bool total_family(Statistic stat);

/// The factor Stable32 divides the variance of `stat` by at noise type α (total_sums.hpp); 1 when none.
double stable32_bias(Statistic stat, int alpha, std::int64_t m, std::int64_t points);

/// EDF of one point: Greenhall & Riley (2003) for the Allan and Hadamard families, SP 1065 Table 7 for TOTDEV,
/// Stable32's fits for MTOT (TTOT alike) and HTOT (edf.hpp).
double edf_of(Statistic stat, int alpha, std::int64_t m, std::int64_t points);

/// How many squares the estimate sums, the most degrees of freedom it can have: one per term, but 6m per
/// window for MTOT, TTOT and HTOT (whose terms are means over the 6m positions of a reflected window).
double squared_terms(Statistic stat, std::int64_t n, std::int64_t m);

/// The phase points the EDF of a point is computed for. Strict policy: all N_x (gaps are not counted,
/// as released). Tolerant policy: the valid samples in the terms used, + 1 (rate data), at least one
/// term's length; TOTDEV's terms reach every sample by reflection, so all its valid samples count.
/// MTOT, TTOT and HTOT keep the strict rule under either policy (statistic_curve), so they count N_x.
template <class Acc>
std::int64_t edf_points(Statistic stat, const PhaseSeries<Acc>& s, const TermSum<Acc>& t, std::int64_t m) {
    if (!s.tolerant() || windowed_total(stat)) return s.points();
    if (stat == Statistic::totdev) return std::max(s.samples - s.missing + 1, 2 * m + 1);
    const bool modified = stat == Statistic::mdev || stat == Statistic::tdev;
    const std::int64_t one_term = (modified ? m : 1) + m * (hadamard_family(stat) ? 3 : 2);
    return std::max(t.covered + 1, one_term);
}

/// The curve of `stat` from its phase series `s` (statistic_curve's work once the series is made, for any
/// input type), with the lag-1 sums `early_lag1` summed while the phase was written. Instantiated for float and double in liballan (curve_builder.cpp); other scalars here.
template <class Scalar>
BasicCurve<Scalar> curve_of_phase(Statistic stat, const PhaseSeries<typename ScalarTraits<Scalar>::accumulator>& s,
                                  const Lag1WhileSumming<typename ScalarTraits<Scalar>::accumulator>& early_lag1, double tau0,
                                  const TauGrid& grid, DataKind kind, const IntervalOptions& intervals, const GapOptions& gaps,
                                  BiasCorrection bias) {
    using Acc = typename ScalarTraits<Scalar>::accumulator;
    const bool corrects = bias == BiasCorrection::stable32 && (stat == Statistic::totdev || stat == Statistic::htotdev);
    const bool identifies = (intervals.compute || corrects) && !intervals.alpha_given;

    BasicCurve<Scalar> curve = start_curve<Scalar>(
        stat, kind, tau0, s, kind == DataKind::rate && !windowed_total(stat) ? gaps.policy : GapPolicy::strict,
        gaps.min_valid, intervals.compute ? intervals.confidence : 0.0, total_family(stat) ? bias : BiasCorrection::none);

    const std::vector<std::int64_t> ms = grid.cluster_sizes(largest_cluster_size(stat, s.points()));
    // What each statistic needs beyond the phase series, built once for all m.
    const bool all_at_once = !s.has_gaps() && (stat == Statistic::oadev || stat == Statistic::ohdev);
    const std::vector<TermSum<Acc>> overlapping =
        all_at_once ? overlapping_sums_all(s, ms, stat == Statistic::ohdev ? 3 : 2) : std::vector<TermSum<Acc>>();
    std::unique_ptr<PrefixSum<Acc>> prefix;
    if (modified_family(stat)) prefix = std::make_unique<PrefixSum<Acc>>(s.x.data(), s.points());
    PhaseSeries<Acc> reflected;
    if (stat == Statistic::totdev) reflected = reflect_both_ends(s);
    NoiseIdContext<Acc> noise_context(s);
    noise_context.adopt_lag1(early_lag1.cluster_sizes(), 0, early_lag1.sums());
    noise_context.adopt_modified_bound(early_lag1.modified_bound());
    if (identifies) {
        // The kernel's overlapping Allan sums serve the B1 fallback; the lag-1 sums of every m in one pass.
        if (all_at_once && stat == Statistic::oadev)
            for (std::size_t j = 0; j < ms.size(); ++j) noise_context.remember_overlapping_avar(ms[j], overlapping[j]);
        prepare_noise_id(noise_context, ms, hadamard_family(stat) ? 3 : 2, stat != Statistic::adev);
    }

    struct PendingInterval {
        Acc var;                  // the point's variance, as attach_interval takes it
        std::int64_t edf_points;  // the phase points its EDF counts
    };
    std::vector<PendingInterval> pending;
    for (std::size_t j = 0; j < ms.size(); ++j) {
        const std::int64_t m = ms[j];
        TermSum<Acc> t;
        switch (stat) {
            case Statistic::adev: t = sum_differences(s, m, m, 2); break;
            case Statistic::oadev: t = all_at_once ? overlapping[j] : sum_differences(s, m, 1, 2); break;
            case Statistic::mdev:
            case Statistic::tdev: t = sum_modified(s, *prefix, m); break;
            case Statistic::hdev: t = sum_differences(s, m, m, 3); break;
            case Statistic::ohdev: t = all_at_once ? overlapping[j] : sum_differences(s, m, 1, 3); break;
            case Statistic::totdev: t = sum_total(reflected, s.points(), m); break;
            case Statistic::mtotdev:
            case Statistic::ttotdev: t = sum_modified_total(s, *prefix, m); break;
            // At m = 1 Stable32 reports the overlapping Hadamard variance (its PHASE.DAT HTOTDEV = OHDEV there).
            case Statistic::htotdev: t = m == 1 ? sum_differences(s, 1, 1, 3) : sum_hadamard_total(s, m); break;
            default: throw_invalid_argument(std::string(to_string(stat)) + " is not computed by this builder");
        }
        // Skipping, an m beyond the statistic's limit is out of range too: TOTDEV's reflected terms reach
        // past (N_x − 1)/2, where its EDF is undefined.
        if (t.n == 0 || (grid.skips_out_of_range() && m > largest_cluster_size(stat, s.points()))) {
            if (grid.is_explicit() && grid.skips_out_of_range()) curve.skipped.push_back(m);
            if (grid.is_explicit() && !grid.skips_out_of_range())
                throw_invalid_argument("cluster size m = " + std::to_string(m) + " has no valid " + to_string(stat) +
                                       " term in " + std::to_string(s.samples) + " " + to_string(kind) + " samples");
            continue;
        }
        const Acc mm = static_cast<Acc>(m);
        // Normalisations of NIST SP 1065: AVAR/TOTVAR Σd²/(2τ²n) (eqs. 11, 25), MVAR Σ/(2m²τ²n) (eq. 15),
        // HVAR Σ/(6τ²n) (eq. 18); to_variance holds the 1/2 and τ0 (DataKind). TVAR = τ²/3·MVAR (eq. 17).
        // MTOT (eq. 27) and HTOT (§5.2.14) normalise their window sums as MVAR and HVAR; TTOT = τ²/3·MTOT (§5.2.13).
        Acc var = t.sum * s.to_variance / (mm * mm * static_cast<Acc>(t.n));
        if (modified_family(stat)) var /= mm * mm;
        if (hadamard_family(stat)) var /= Acc(3);
        const double tau = static_cast<double>(m) * tau0;
        if (stat == Statistic::tdev || stat == Statistic::ttotdev) var *= static_cast<Acc>(tau * tau / 3.0);
        if (!std::isfinite(static_cast<double>(var)))
            throw_invalid_argument("the " + std::string(to_string(stat)) + " variance at m = " + std::to_string(m) +
                                   " overflows: the data are too large for double arithmetic; rescale them");

        BasicCurvePoint<Scalar> p;
        p.m = m;
        p.tau = static_cast<Scalar>(tau);
        p.n = t.n;
        p.eq2_error = static_cast<Scalar>(paper_eq2_error(s.effective_samples, static_cast<double>(m)));
        if (intervals.compute || corrects) {  // the bias correction needs α even without intervals
            if (intervals.alpha_given) {
                p.alpha = intervals.alpha;
                p.alpha_method = NoiseIdMethod::given;
            } else {
                const NoiseId id = identify_noise(noise_context, m, hadamard_family(stat) ? 3 : 2,
                                                  stat != Statistic::adev);
                p.alpha = id.alpha;
                p.alpha_method = id.method;
            }
        }
        if (corrects) {
            const double factor = stable32_bias(stat, p.alpha, m, s.points());
            p.bias = static_cast<Scalar>(factor);
            var /= static_cast<Acc>(factor);
        }
        p.avar = static_cast<Scalar>(var);
        if (intervals.compute) pending.push_back({var, edf_points(stat, s, t, m)});
        curve.points.push_back(p);
    }
    if (curve.points.empty())
        throw_invalid_argument("no cluster size of the grid '" + grid.to_string() + "' has a valid " + to_string(stat) +
                               " term");
    if (intervals.compute) {
        // The EDF and the chi-square bounds of each point, pure functions of the point: on every thread.
        parallel_for(static_cast<std::int64_t>(curve.points.size()), [&](std::int64_t k) {
            BasicCurvePoint<Scalar>& p = curve.points[static_cast<std::size_t>(k)];
            const PendingInterval& w = pending[static_cast<std::size_t>(k)];
            // A sum of n squared Gaussian terms has EDF (Σλ)²/Σλ² <= n (λ the eigenvalues of their covariance,
            // Cauchy–Schwarz): no noise type can give the interval more degrees of freedom than squares summed.
            const double edf = std::min(edf_of(stat, p.alpha, p.m, w.edf_points), squared_terms(stat, p.n, p.m));
            attach_interval(p, w.var, edf, intervals.confidence);
        }, 64);
    }
    return curve;
}

extern template BasicCurve<float> curve_of_phase<float>(Statistic, const PhaseSeries<double>&, const Lag1WhileSumming<double>&, double,
                                                        const TauGrid&, DataKind, const IntervalOptions&, const GapOptions&,
                                                        BiasCorrection);
extern template BasicCurve<double> curve_of_phase<double>(Statistic, const PhaseSeries<double>&, const Lag1WhileSumming<double>&, double,
                                                          const TauGrid&, DataKind, const IntervalOptions&, const GapOptions&,
                                                          BiasCorrection);

/// The curve of `stat`. `bias` (TOTDEV, HTOTDEV; recorded for MTOT/TTOT too): BiasCorrection::stable32
/// divides each point's variance by Stable32's factor for its noise type α, which is then identified (or
/// taken as given) even when intervals are off; the interval is that of the corrected value.
/// MTOT, TTOT and HTOT use a window only when none of its samples is missing, under either gap policy:
/// the tolerant rule's cluster means do not carry over to a detrended, reflected window.
template <class Scalar, class Derived>
BasicCurve<Scalar> statistic_curve(Statistic stat, const Eigen::DenseBase<Derived>& data, double tau0,
                                   const TauGrid& grid, DataKind kind, const IntervalOptions& intervals,
                                   const GapOptions& gaps = GapOptions::strict(),
                                   BiasCorrection bias = BiasCorrection::stable32) {
    using Acc = typename ScalarTraits<Scalar>::accumulator;
    if (intervals.compute && !(intervals.confidence > 0 && intervals.confidence < 1))
        throw_invalid_argument("the confidence must lie in (0, 1), got " + std::to_string(intervals.confidence));
    if (intervals.compute && intervals.alpha_given && (intervals.alpha < -2 || intervals.alpha > 2))
        throw_invalid_argument("alpha must be one of 2, 1, 0, -1, -2, got " + std::to_string(intervals.alpha));
    const bool corrects = bias == BiasCorrection::stable32 && (stat == Statistic::totdev || stat == Statistic::htotdev);
    const bool identifies = (intervals.compute || corrects) && !intervals.alpha_given;
    // The lag-1 sums of the grid's power-of-two m computed as the phase is written (rate data; a listed
    // grid is left to the later pass, so that its errors come after the data's).
    std::vector<std::int64_t> early_ms;
    if (identifies && kind == DataKind::rate && !grid.is_explicit() && data.size() >= 2)
        early_ms = grid.cluster_sizes(largest_cluster_size(stat, data.size() + 1));
    Lag1WhileSumming<Acc> early_lag1(early_ms, lag1_min_points);
    const PhaseSeries<Acc> s = make_phase_series<Acc>(data, tau0, kind, gaps, early_ms.empty() ? nullptr : &early_lag1);
    return curve_of_phase<Scalar>(stat, s, early_lag1, tau0, grid, kind, intervals, gaps, bias);
}

}  // namespace allan::detail
