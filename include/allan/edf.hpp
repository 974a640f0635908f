#pragma once
/// @file
/// Equivalent degrees of freedom (EDF) of the Allan-family variance estimators, the input of the
/// chi-square confidence intervals of confidence.hpp.
///
/// edf_greenhall: the general algorithm of C. A. Greenhall and W. J. Riley, "Uncertainty of stability
/// variances based on finite differences", Proc. 35th PTTI Meeting (2003) — the one Stable32 uses — for
/// the (modified or unmodified, overlapped or not) Allan and Hadamard variances under power-law noise.
/// edf_totdev: the empirical fit of NIST SP 1065 (Riley 2008) Table 7 for the total variance;
/// edf_mtotdev and edf_htotdev: the fits Stable32 uses for the modified (and time) and Hadamard total variances.
///
/// All take the number of PHASE points N_x. Rate (frequency) data of N samples have N_x = N + 1
/// phase points (docs/design.md §2); this is the count that reproduces Stable32 for frequency input too.

#include <allan/curve.hpp>
#include <allan/error.hpp>

#include <cstdint>
#include <limits>

namespace allan {

namespace detail {
namespace greenhall {

/// Summation limit J_max of the direct sums (Greenhall & Riley 2003, the algorithm's J_max = 100).
constexpr std::int64_t kJmax = 100;

/// Marks the F → ∞ limit of sx (eq. 8, second line).
constexpr double kInfiniteF = std::numeric_limits<double>::infinity();

/// Binomial coefficient C(n, k) for the small n used here (n <= 12), exact in double.
double binomial(int n, int k);

/// t^p·ln|t| with its limit 0 at t = 0.
double power_log(double t, int p);

/// sw(t) of eq. (7): the generalised autocovariance kernel of S_y ∝ f^alpha, alpha = 2 … −4.
/// (Only the magnitude matters: every use is a ratio of squares of one alpha.)
double sw(double t, int alpha);

/// sx(t, F, alpha) of eq. (8): sw filtered by the F-point phase average; F = kInfiniteF is the limit
/// sw(t, alpha + 2), used for alpha <= 0 only.
double sx(double t, double F, int alpha);

/// sz(t, F, alpha, d) of eq. (9): sx filtered by the d-th difference,
/// Σ_{k=-d..d} (−1)^k C(2d, d+k) sx(t + k).
double sz(double t, double F, int alpha, int d);

/// BasicSum(J, M, S, F, alpha, d) of eq. (10):
/// sz(0)² + 2 Σ_{j=1}^{J−1} (1 − j/M) sz(j/S)² + (1 − J/M) sz(J/S)².
double basic_sum(std::int64_t J, double M, double S, double F, int alpha, int d);

/// Coefficients (a0, a1) of a large-M limit 1/edf ≈ (1/r)(a0 − a1/r), or (b0, b1) of Table 3.
struct Coefficients {
    double c0;
    double c1;
};

/// Table 1 (modified variances, F = 1): a0, a1 for alpha = 2 … −4 and d = 1 … 3; {0, 0} where
/// alpha + 2d <= 1.
Coefficients table1(int alpha, int d);

/// Table 2 (unmodified variances, F = m): a0, a1 for alpha = 2 … −4 and d = 1 … 3.
/// The alpha = 2 row is C(4d, 2d)/C(2d, d)² and d/2 (Case 4).
Coefficients table2(int alpha, int d);

/// Table 3 (unmodified variances, flicker PM, alpha = 1): b0, b1 of the normaliser (b0 + b1·ln m)².
Coefficients table3(int d);

}  // namespace greenhall
}  // namespace detail

namespace detail::greenhall {

/// The algorithm of edf_greenhall for terms at any stride that divides m (edf_greenhall_strided explains
/// why it holds there); `name` heads the error messages.
double edf_at_stride(const char* name, int alpha, int d, std::int64_t m, std::int64_t n_phase, std::int64_t stride,
                            bool modified);

}  // namespace detail::greenhall

/// Equivalent degrees of freedom of an Allan- or Hadamard-family variance estimate under power-law noise
/// S_y(f) ∝ f^alpha, by the algorithm of Greenhall & Riley (2003) (its Cases 1–4, with J_max = 100).
///
/// | statistic | d | overlapping | modified |
/// |-----------|---|-------------|----------|
/// | ADEV      | 2 | false       | false    |
/// | OADEV     | 2 | true        | false    |
/// | MDEV, TDEV| 2 | true        | true     |
/// | HDEV      | 3 | false       | false    |
/// | OHDEV     | 3 | true        | false    |
///
/// @param alpha        noise exponent of S_y ∝ f^alpha: 2 white PM, 1 flicker PM, 0 white FM,
///                     −1 flicker FM, −2 random-walk FM.
/// @param d            order of the phase difference: 2 Allan family, 3 Hadamard family.
/// @param m            cluster size (averaging factor), τ = m·τ0; m >= 1.
/// @param n_phase      number of phase points N_x (rate data of N samples: N + 1). It must leave at
///                     least one term: N_x >= L = m/F + m·d (F = 1 modified, F = m unmodified).
/// @param overlapping  true for the fully overlapped estimators (stride τ0), false for stride τ.
/// @param modified     true for the modified variances (MVAR, TVAR).
/// @return the EDF, a positive real number (dimensionless).
/// @throws allan::invalid_argument for alpha outside [−2, 2], d not 2 or 3, alpha + 2d <= 1 (the
///         variance does not converge), m < 1, or too few points.
double edf_greenhall(int alpha, int d, std::int64_t m, std::int64_t n_phase, bool overlapping, bool modified);

/// Equivalent degrees of freedom of an unmodified Allan- or Hadamard-family variance whose terms are taken
/// at every `stride`-th position: i = 0, s, 2s, … (1 <= s <= m, s dividing m), as OnlineAllan sums them
/// above its exact limit. Stride 1 is the overlapping estimator and stride m the non-overlapping one, and
/// for those two this returns exactly what edf_greenhall(alpha, d, m, n_phase, true/false, false) returns.
///
/// Why this is Greenhall & Riley (2003)'s algorithm with S = m/s (their "stride factor", S = m for stride
/// 1 and S = 1 for stride m) and M = 1 + ⌊(N_x − L)/s⌋ terms, L = 1 + d·m: the estimate is the mean of M
/// terms z_i = Δ^d_m x at i = 0, s, 2s, …, samples of one stationary Gaussian process z(t) at spacing
/// s·τ0 = τ/S. The estimate v = (1/M) Σ z_i² has E v = R_z(0) and Var v = (2/M²) Σ_{j,k} R_z((j − k)τ/S)², so
/// 1/edf = Var v/(2(E v)²) = (1/M) Σ_{|j|<M} (1 − |j|/M) ρ_z(j/S)², where ρ_z(t) = sz(t)/sz(0) depends on
/// the lag t in units of τ only (eqs. 7–9, F = m): that is BasicSum(J, M, S, F)/(M sz(0)²) of eq. (10) with the same J = min(M,
/// (d+1)S) cut-off (ρ_z vanishes beyond d+1 τ for F = m), and the large-M limits (1/r)(a0 − a1/r) of Table 2
/// with r = M/S, whose derivation is in the ratio r alone. White PM (Case 4): terms correlate only at lags
/// k·m = k·S positions, ρ_k = C(2d, d−k)/C(2d, d), the number of pairs at that lag being M − kS, so
/// 1/edf = (1/M)(1 + 2 Σ_{k<K} (1 − k/r) ρ_k²), K = ⌈r⌉: the same expression in r as the two known cases.
///
/// @param alpha    noise exponent of S_y ∝ f^alpha, −2 … 2 (as edf_greenhall).
/// @param d        2 (Allan family) or 3 (Hadamard family).
/// @param m        cluster size, >= 1.
/// @param n_phase  number of phase points N_x (rate data of N samples: N + 1), at least 1 + d·m.
/// @param stride   spacing of the terms in samples, 1 <= stride <= m, dividing m.
/// @return the EDF (dimensionless).
/// @throws allan::invalid_argument for the arguments edf_greenhall refuses and a stride that does not divide m.
double edf_greenhall_strided(int alpha, int d, std::int64_t m, std::int64_t n_phase, std::int64_t stride);

namespace detail {

/// The simple EDF approximations of NIST SP 1065 Table 5 (after Stein 1985; the overlapping Allan variance,
/// N = phase points, N >= 2m + 1): white PM (N+1)(N−2m)/(2(N−m)); flicker PM
/// exp(√(ln((N−1)/(2m))·ln((2m+1)(N−1)/4))); white FM (3(N−1)/(2m) − 2(N−2)/N)·4m²/(4m²+5); flicker FM
/// 2(N−2)²/(2.3N−4.9) at m = 1, 5N²/(4m(N+3m)) beyond; random-walk FM (N−2)/(m(N−3)²)·((N−1)² − 3m(N−1) + 4m²).
double sp1065_table5_edf(int alpha, std::int64_t m, std::int64_t n_phase);

/// The two phase-noise rows of sp1065_table5_edf (alpha = 2, 1), the ones edf_totdev uses.
double sp1065_table5_phase_noise_edf(int alpha, std::int64_t m, std::int64_t n_phase);

/// Checks shared by the EDF fits of the total variances: alpha in [−2, 2], m >= 1, and at least `span` phase points.
void check_total_edf_arguments(const char* name, int alpha, std::int64_t m, std::int64_t n_phase, std::int64_t span);

}  // namespace detail

/// Equivalent degrees of freedom of the total variance (TOTVAR), NIST SP 1065 §5.3, Table 7:
/// edf = b·(T/τ) − c with T/τ = N_x/m; white FM b = 1.50, c = 0; flicker FM b = 1.17, c = 0.22;
/// random-walk FM b = 0.93, c = 0.36.
///
/// Table 7 has no entry for the phase noises (alpha = 1, 2). For them this returns the simple
/// approximations of SP 1065 Table 5 (detail::sp1065_table5_phase_noise_edf), because that is what
/// Stable32 does: its TOTDEV intervals for flicker PM reproduce Table 5 to a few 1e-4 and differ from
/// the overlapping-AVAR EDF edf_greenhall(1, 2, m, N, true, false) by up to 2.6 % in the bounds (the
/// GPS and Keysight TIC references in tests/data/stable32; see tests/edf_test.cpp).
///
/// @param alpha    noise exponent of S_y ∝ f^alpha, 2 … −2.
/// @param m        cluster size, m >= 1.
/// @param n_phase  number of phase points N_x (rate data of N samples: N + 1); N_x >= 2m + 1.
/// @return the EDF (dimensionless), >= 1 for every allowed argument.
/// @throws allan::invalid_argument for alpha outside [−2, 2], m < 1 or too few points.
double edf_totdev(int alpha, std::int64_t m, std::int64_t n_phase);

/// Equivalent degrees of freedom of the modified total variance (MTOT) and of TTOT, as Stable32 computes them:
/// for m <= 8 the Greenhall–Riley EDF of the modified Allan variance, edf_greenhall(alpha, 2, m, N_x, true,
/// true); beyond, the fit edf = b·(T/τ) − c (Howe & Vernotte 1999) with T/τ = N_x/m and the coefficients
/// D. A. Howe revised in 2000 for Stable32 (white PM b = 2.16, c = 2.28; flicker PM 1.73, 2.99; white FM
/// 1.33, 1.89; flicker FM 0.92, 0.76; random-walk FM 0.79, 0.37; W. J. Riley's Stable32 EDF notes), not the
/// first fit that NIST SP 1065 Table 8 prints (1.90, 2.1 … 0.75, 0.31). Both halves reproduce the intervals
/// of Stable32's PHASE.DAT MTOTDEV and TTOTDEV runs to 1e-3 (tests/total_test.cpp); SP 1065's coefficients
/// would not (white FM at m = 16: 68 instead of 81 degrees of freedom).
///
/// @param alpha    noise exponent of S_y ∝ f^alpha, 2 … −2.
/// @param m        cluster size, m >= 1.
/// @param n_phase  number of phase points N_x (rate data of N samples: N + 1); N_x >= 3m.
/// @return the EDF (dimensionless), > 0.
/// @throws allan::invalid_argument for alpha outside [−2, 2], m < 1 or too few points.
double edf_mtotdev(int alpha, std::int64_t m, std::int64_t n_phase);

/// Equivalent degrees of freedom of the Hadamard total variance (HTOT), as Stable32 computes them: for the
/// FM noises (alpha <= 0) at m >= 16, the fit of Howe et al. (2000), "A total estimator of the Hadamard
/// function used for GPS operations" (Proc. 32nd PTTI), edf = (T/τ)/(b0 + b1·τ/T) with T/τ = N_x/m and
/// white FM b0 = 0.559, b1 = 1.004; flicker FM 0.868, 1.140; random-walk FM 0.938, 1.696. Below m = 16, and
/// for the phase noises at every m, the simple approximations of NIST SP 1065 Table 5
/// (detail::sp1065_table5_edf). This reproduces Stable32's PHASE.DAT HTOTDEV intervals to 1e-3 (white FM,
/// every m; white PM, every m); for flicker PM Stable32's intervals are 2e-3 (m = 128) to 1e-2 (m = 256)
/// narrower, by a rule it does not publish (tests/total_test.cpp).
///
/// @param alpha    noise exponent of S_y ∝ f^alpha, 2 … −2.
/// @param m        cluster size, m >= 1.
/// @param n_phase  number of phase points N_x (rate data of N samples: N + 1); N_x >= 3m + 1.
/// @return the EDF (dimensionless), > 0.
/// @throws allan::invalid_argument for alpha outside [−2, 2], m < 1 or too few points.
double edf_htotdev(int alpha, std::int64_t m, std::int64_t n_phase);

/// Equivalent degrees of freedom of one point of `stat` as the curves compute them: edf_greenhall for the
/// Allan and Hadamard families (adev, oadev, mdev, tdev, hdev, ohdev, each with its d, overlap and
/// modification), edf_totdev, edf_mtotdev (mtotdev and ttotdev) and edf_htotdev for the total family.
/// @param n_phase  number of phase points N_x (rate data of N samples: N + 1).
/// @throws allan::invalid_argument for a statistic without such an EDF (Thêo1, ThêoH, MTIE, TIE rms) and
///         for the arguments the functions above refuse.
double edf(Statistic stat, int alpha, std::int64_t m, std::int64_t n_phase);

}  // namespace allan
