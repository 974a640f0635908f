#pragma once
/// @file
/// The total variances (NIST SP 1065 §5.2.11–5.2.14): statistics that extend the series (or each window of it)
/// by reflection, so that every term is kept at large τ and the estimate has more degrees of freedom there.
/// Parameters, units and intervals as in variance.hpp, plus:
///
/// `bias`: Stable32 divides TOTVAR and HTOTVAR by their expected bias for the point's noise type α
/// (BiasCorrection::stable32, the default; BasicCurvePoint::bias holds the factor, BasicCurve::bias_correction
/// the rule). α is then identified (or taken from IntervalOptions::with_alpha) even when intervals are off
/// (IntervalOptions::none()), and the interval is that of the corrected value. BiasCorrection::none gives the
/// estimates as summed. MTOT and TTOT have no correction in Stable32 (1.60), so their factor is 1 either way.
///
/// Gaps: TOTDEV follows the gap policy like the Allan family; MTOT, TTOT and HTOT use a window only when
/// none of its samples is missing, under either policy (curve.gap_policy reports strict).

#include <allan/curve.hpp>
#include <allan/detail/curve_builder.hpp>
#include <allan/series_view.hpp>
#include <allan/tau_grid.hpp>

#include <Eigen/Core>

namespace allan {

/// Total variance (SP 1065 eq. 25): Tot σ²(τ) = Σ_{i=2}^{N_x−1} (x*_{i−m} − 2x*_i + x*_{i+m})² / (2τ²(N_x − 2)),
/// x* the phase points reflected about both ends; n = N_x − 2 at every m (Stable32's "#"). m <= (N_x − 1)/2.
/// Bias (stable32): divided by 1 − a·τ/T with T = N_x·τ0 (Stable32's record length for the total variances),
/// a = 1/(3 ln 2) ≈ 0.481 for flicker FM (α = −1), 3/4 for random-walk FM (α = −2), 0 otherwise (Howe 1999).
template <class Derived>
BasicCurve<typename Derived::Scalar> total_var(const Eigen::DenseBase<Derived>& data, double tau0, const TauGrid& grid,
                                               DataKind kind = DataKind::rate, const IntervalOptions& intervals = {},
                                               const GapOptions& gaps = GapOptions::strict(),
                                               BiasCorrection bias = BiasCorrection::stable32) {
    return detail::statistic_curve<typename Derived::Scalar>(Statistic::totdev, data, tau0, grid, kind, intervals, gaps, bias);
}

/// Modified total variance (SP 1065 §5.2.12, eq. 27; Howe & Vernotte 1999): for each of the n = N_x − 3m + 1
/// windows of 3m phase points, the linear frequency is removed by the half-average slope (means of the first
/// and last ⌊3m/2⌋ points), the window is extended to 9m points by uninverted even reflection at both ends,
/// and the 6m second differences of its m-point averages x̄ are averaged:
/// Mod Tot σ²(τ) = Σ_windows (1/(6m)) Σ_{j<6m} (x̄_{j+2m} − 2x̄_{j+m} + x̄_j)² / (2τ²n). m <= N_x/3.
/// Cost O(N·m) per m (O(m) per window): about 10 s for an octave grid over 1e5 samples.
template <class Derived>
BasicCurve<typename Derived::Scalar> modified_total_var(const Eigen::DenseBase<Derived>& data, double tau0,
                                                        const TauGrid& grid, DataKind kind = DataKind::rate,
                                                        const IntervalOptions& intervals = {},
                                                        const GapOptions& gaps = GapOptions::strict(),
                                                        BiasCorrection bias = BiasCorrection::stable32) {
    return detail::statistic_curve<typename Derived::Scalar>(Statistic::mtotdev, data, tau0, grid, kind, intervals, gaps, bias);
}

/// Time total variance (SP 1065 §5.2.13): σ_x²(τ) = (τ²/3)·Mod Tot σ²(τ), in s² for phase data in s and (u·s)²
/// for rate data in u; TTOTDEV = √ of it. n as modified_total_var.
template <class Derived>
BasicCurve<typename Derived::Scalar> time_total_var(const Eigen::DenseBase<Derived>& data, double tau0,
                                                    const TauGrid& grid, DataKind kind = DataKind::rate,
                                                    const IntervalOptions& intervals = {},
                                                    const GapOptions& gaps = GapOptions::strict(),
                                                    BiasCorrection bias = BiasCorrection::stable32) {
    return detail::statistic_curve<typename Derived::Scalar>(Statistic::ttotdev, data, tau0, grid, kind, intervals, gaps, bias);
}

/// Hadamard total variance (SP 1065 §5.2.14; Howe et al. 2000): for each of the n = N_x − 3m windows of 3m rate
/// samples y (phase data: y_k = (x_{k+1} − x_k)/τ0), the linear frequency drift is removed by the half-average
/// slope, the window is extended to 9m samples by uninverted even reflection, and the 6m second differences
/// of its m-sample averages ȳ are averaged: Tot Hσ²(τ) = Σ_windows (1/(6m)) Σ_{j<6m} (ȳ_{j+2m} − 2ȳ_{j+m} + ȳ_j)² / (6n).
/// At m = 1 it is the overlapping Hadamard variance, as in Stable32. m <= (N_x − 1)/3.
/// Bias (stable32, m > 1): divided by 1 + a, a = −0.005 white FM, −0.149 flicker FM, −0.229 random-walk FM,
/// 0 for the phase noises (Howe et al. 2000). Cost as modified_total_var.
template <class Derived>
BasicCurve<typename Derived::Scalar> hadamard_total_var(const Eigen::DenseBase<Derived>& data, double tau0,
                                                        const TauGrid& grid, DataKind kind = DataKind::rate,
                                                        const IntervalOptions& intervals = {},
                                                        const GapOptions& gaps = GapOptions::strict(),
                                                        BiasCorrection bias = BiasCorrection::stable32) {
    return detail::statistic_curve<typename Derived::Scalar>(Statistic::htotdev, data, tau0, grid, kind, intervals, gaps, bias);
}

// The same statistics of a std::vector, a pointer and a length, a std::span (series_view.hpp).
ALLAN_SERIES_INPUTS(total_var)
ALLAN_SERIES_INPUTS(modified_total_var)
ALLAN_SERIES_INPUTS(time_total_var)
ALLAN_SERIES_INPUTS(hadamard_total_var)

}  // namespace allan
