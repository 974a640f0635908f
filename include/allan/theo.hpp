#pragma once
/// @file
/// Thêo1, ThêoBR and ThêoH (NIST SP 1065 §5.2.15–16; Howe & Peppler 2003; Howe 2006): estimators of the
/// Allan variance that reach τ = 0.75·(N_x − 1)·τ0, where the Allan variance itself stops at half the
/// record, with more degrees of freedom at the long τ.
///
/// Common parameters as in variance.hpp: `data` rate samples (unit u) or phase samples (s), NaN for
/// missing ones; `tau0` [s]; `grid` the cluster sizes m; `kind`; `intervals` (noise type, EDF and χ²
/// bounds). Variances are in u² for rate data and dimensionless for phase data in s. Rate data are
/// analysed through their phase (docs/design.md §2), so both kinds give the same result.
///
/// Cluster sizes: Thêo1 is defined for even m only, 2 <= m <= N_x − 1, and a point at m has τ = 0.75·m·τ0
/// (`tau` of the point; `m` keeps the averaging factor, Stable32's "AF"). The odd m of a grid are skipped;
/// an odd or out-of-range m of an explicit list throws (or is listed in `skipped`, TauGrid::skip_out_of_range).
/// n = (N_x − m)·m/2 terms (Stable32's "Thêo1 #").
///
/// Gaps: strict always — a term is used only if every sample it touches is valid, and each inner index
/// δ is averaged over its own valid terms. `gaps` is taken for a signature like the other statistics',
/// but a tolerant request is answered by the strict rule too (there is no cluster mean to take over the
/// valid samples); the curve's gap_policy says so.
///
/// Noise type of a point (for the bias and the interval): `intervals.alpha` when given, else the one
/// noise_id.hpp finds at the Allan cluster size nearest τ, round(0.75·m): Thêo1 at m estimates the Allan
/// variance at τ = 0.75·m·τ0, so that is where its noise type is. Beyond the τ where the lag-1 method has
/// its 30 points (m_A > (N_x − 1)/30) the α of that last τ is kept (method `carried`): there noise_id falls
/// back on the B1 ratio of 5 to 30 clusters, which on PHASE.DAT (white FM) reads flicker PM at m = 256,
/// and Thêo1's bias for PM types (0.3 at that τ) would then turn one misreading into a factor 3 in the
/// variance. Thêo1 is most used at those long τ; where its noise type matters, give it (IntervalOptions::
/// with_alpha), or use ThêoBR, which needs none. EDF: the fits of Howe (2006) by noise type (edf_theo1), at
/// least 1 and at most n.
///
/// Cost: Thêo1 costs O((N_x − m)·m) per m by its definition; here the sums are exact but use an
/// autocorrelation form where it is accurate to 1e-10 (detail/theo1_sums.hpp), so that an octave grid of
/// 1e5 points takes 0.08 s (white noise) to 0.2 s (random-walk FM) against 1.1 s for the direct sum.
/// ThêoBR and ThêoH need Thêo1 at every fourth m up to 2N_x/3 for their ratio: O(N_x²), 0.04 s at
/// N_x = 1e4 and 0.3–0.4 s at 3e4 (benchmarks/README.md), more for strongly red noise, whose smallest m
/// need the direct sum.

#include <allan/curve.hpp>
#include <allan/detail/theo1_tables.hpp>
#include <allan/detail/theo_curve.hpp>
#include <allan/error.hpp>
#include <allan/series_view.hpp>
#include <allan/tau_grid.hpp>

#include <Eigen/Core>

#include <cstdint>

namespace allan {

/// Thêo1 (NIST SP 1065 eq. 29, Howe & Peppler 2003), for even m at τ = 0.75·m·τ0:
/// Thêo1(m) = 1/(0.75·(N_x − m)·(m·τ0)²) · Σ_{i=0}^{N_x−m−1} Σ_{δ=0}^{m/2−1} [(x_i − x_{i−δ+m/2}) + (x_{i+m} − x_{i+δ+m/2})]² / (m/2 − δ).
/// Thêo1 is unbiased against the Allan variance for white FM only. `bias`:
/// - BiasCorrection::stable32 (default): multiplied by the expected AVAR/Thêo1 of the point's noise type α,
///   a + b/(0.75·m)^c (theo1_bias); `bias` of the point holds the reciprocal. With α given this is
///   Stable32's Thêo1 with its noise type set (its α = 0 tables have no correction, as here).
///   Stable32's Thêo1 with the noise type left automatic applies ThêoBR's run-wide ratio instead:
///   that is theo_br.
/// - BiasCorrection::none: the estimate as summed.
template <class Derived>
BasicCurve<typename Derived::Scalar> theo1(const Eigen::DenseBase<Derived>& data, double tau0, const TauGrid& grid,
                                           DataKind kind = DataKind::rate, const IntervalOptions& intervals = {},
                                           const GapOptions& gaps = GapOptions::strict(),
                                           BiasCorrection bias = BiasCorrection::stable32) {
    return detail::theo_curve<typename Derived::Scalar>(detail::TheoKind::theo1, data, tau0, grid, kind, intervals, gaps,
                                                        bias);
}

/// ThêoBR, the bias-removed Thêo1 (NIST SP 1065 eq. 33; Howe 2006): Thêo1(m) times the ratio
/// k = (1/(n+1)) Σ_{i=0}^{n} AVAR(9+3i)/Thêo1(12+4i), n = ⌊N/6⌋ − 3 (N = N_x − 1, the frequency samples:
/// the last Allan term 9 + 3n then lies within the record), the mean over the whole range where both
/// exist of the overlapping Allan variance over Thêo1 at the same τ = (9+3i)·τ0. It needs no noise
/// type. This is what Stable32 reports as Thêo1 with the noise type left automatic (its PHASE.DAT table:
/// k = 0.60279, one factor for every τ). `bias` of each point holds 1/k; theo_br_alpha(1/bias) is the
/// run-wide noise type Stable32 reads off k. The curve's stat is Statistic::theo1, its bias_correction
/// stable32. Needs N_x >= 19.
template <class Derived>
BasicCurve<typename Derived::Scalar> theo_br(const Eigen::DenseBase<Derived>& data, double tau0, const TauGrid& grid,
                                             DataKind kind = DataKind::rate, const IntervalOptions& intervals = {},
                                             const GapOptions& gaps = GapOptions::strict()) {
    return detail::theo_curve<typename Derived::Scalar>(detail::TheoKind::theo_br, data, tau0, grid, kind, intervals, gaps,
                                                        BiasCorrection::stable32);
}

/// ThêoH, the hybrid of the Allan variance and ThêoBR (NIST SP 1065 eq. 34; Howe 2006): the overlapping
/// Allan variance (overlapping_avar, with its intervals) at the grid's m < k/τ0, and ThêoBR at its even
/// m with 0.75·m >= k/τ0, up to m = N_x − 1 (τ = 0.75·(N_x − 1)·τ0), where k is the largest τ <= 20 % of
/// the record T = (N_x − 1)·τ0. The grid's m between the two parts (k/τ0 <= m < k/(0.75·τ0)) and its odd
/// m above k/τ0 have no point. On a one-hour 1 Hz GNSS log this gives τ up to 45 min. `bias` is 1 on the
/// Allan points and 1/k (theo_br) on the ThêoBR points. Needs N_x >= 19.
template <class Derived>
BasicCurve<typename Derived::Scalar> theoh(const Eigen::DenseBase<Derived>& data, double tau0, const TauGrid& grid,
                                           DataKind kind = DataKind::rate, const IntervalOptions& intervals = {},
                                           const GapOptions& gaps = GapOptions::strict()) {
    return detail::theo_curve<typename Derived::Scalar>(detail::TheoKind::theoh, data, tau0, grid, kind, intervals, gaps,
                                                        BiasCorrection::stable32);
}

/// The expected AVAR/Thêo1 at even m for noise type α (2 white PM … −2 random-walk FM): a + b/(0.75·m)^c with
/// (a, b, c) = (0.09, 0.74, 0.40) white PM, (0.14, 0.82, 0.30) flicker PM, (1, 0, 0) white FM,
/// (1.87, −1.05, 0.79) flicker FM, (2.70, −1.53, 0.85) random-walk FM (Howe 2006; NIST SP 1065 §5.2.15).
/// Dimensionless; throws invalid_argument for α outside −2 … 2 or m < 2.
double theo1_bias(int alpha, std::int64_t m);

/// Equivalent degrees of freedom of Thêo1 at even m from N_x phase points under noise type α (Howe 2006,
/// as NIST SP 1065 §5.3 gives it, with r = 0.75·m):
/// white PM 0.86(N+1)(N − 4r/3)/(N − r) · r/(r + 1.14); flicker PM (4.798N² − 6.374Nr + 12.387r)/(√(r + 36.6)(N − r)) · r/(r + 0.3);
/// white FM ((4.1N + 0.8)/r − (3.1N + 6.5)/N) · r^1.5/(r^1.5 + 5.2); flicker FM (2N² − 1.3Nr − 3.5r)/(Nr) · r³/(r³ + 2.3);
/// random-walk FM (4.4N − 2)/(2.9r) · ((4.4N − 1)² − 8.6r(4.4N − 1) + 11.4r²)/(4.4N − 3)².
/// The value of the fit, which for random-walk FM is <= 0 beyond r ≈ 0.63·N (the curves then use 1).
/// Throws invalid_argument for α outside −2 … 2, m < 2 or m > N_x − 1.
double edf_theo1(int alpha, std::int64_t m, std::int64_t n_phase);

/// The run-wide noise type Stable32 reads off a ThêoBR ratio k = AVAR/Thêo1 (theo_br: 1/bias): the nearest
/// of the nominal Thêo1 biases 0.4, 0.6, 1, 1.71, 2.24 of white PM … random-walk FM (Howe & Peppler 2003),
/// boundaries at their geometric means. Returns α in 2 … −2.
int theo_br_alpha(double ratio);

// The same statistics of a std::vector, a pointer and a length, a std::span (series_view.hpp).
ALLAN_SERIES_INPUTS(theo1)
ALLAN_SERIES_INPUTS(theo_br)
ALLAN_SERIES_INPUTS(theoh)

}  // namespace allan
