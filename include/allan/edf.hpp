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

#include <allan/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace allan {

namespace detail {
namespace greenhall {

/// Summation limit J_max of the direct sums (Greenhall & Riley 2003, the algorithm's J_max = 100).
constexpr std::int64_t kJmax = 100;

/// Marks the F → ∞ limit of sx (eq. 8, second line).
constexpr double kInfiniteF = std::numeric_limits<double>::infinity();

/// Binomial coefficient C(n, k) for the small n used here (n <= 12), exact in double.
inline double binomial(int n, int k) {
    if (k < 0 || k > n) return 0.0;
    double c = 1.0;
    for (int i = 1; i <= k; ++i) c = c * static_cast<double>(n - k + i) / static_cast<double>(i);
    return std::round(c);
}

/// t^p·ln|t| with its limit 0 at t = 0.
inline double power_log(double t, int p) {
    if (t == 0.0) return 0.0;
    // t·t is std::pow(t, 2) bitwise (both correctly rounded) at a fraction of the cost (flicker PM).
    return (p == 2 ? t * t : std::pow(t, p)) * std::log(std::abs(t));
}

/// sw(t) of eq. (7): the generalised autocovariance kernel of S_y ∝ f^alpha, alpha = 2 … −4.
/// (Only the magnitude matters: every use is a ratio of squares of one alpha.)
inline double sw(double t, int alpha) {
    const double a = std::abs(t);
    switch (alpha) {
        case 2: return -a;
        case 1: return power_log(t, 2);
        case 0: return a * a * a;
        case -1: return -power_log(t, 4);
        case -2: return -a * a * a * a * a;
        case -3: return power_log(t, 6);
        case -4: return a * a * a * a * a * a * a;
        default: break;
    }
    ALLAN_ASSERT(false && "alpha out of range in greenhall::sw");
    return 0.0;
}

/// sx(t, F, alpha) of eq. (8): sw filtered by the F-point phase average; F = kInfiniteF is the limit
/// sw(t, alpha + 2), used for alpha <= 0 only.
inline double sx(double t, double F, int alpha) {
    if (std::isinf(F)) return sw(t, alpha + 2);
    const double h = 1.0 / F;
    return F * F * (2.0 * sw(t, alpha) - sw(t - h, alpha) - sw(t + h, alpha));
}

/// sz(t, F, alpha, d) of eq. (9): sx filtered by the d-th difference,
/// Σ_{k=-d..d} (−1)^k C(2d, d+k) sx(t + k).
inline double sz(double t, double F, int alpha, int d) {
    // (−1)^k C(2d, d+k) for d = 1 … 3, k = −d … d: the products the loop below forms, exact integers, so
    // the table gives the same sums bitwise (basic_sum calls sz up to 101 times per EDF).
    static constexpr double weights[3][7] = {{-1, 2, -1}, {1, -4, 6, -4, 1}, {-1, 6, -15, 20, -15, 6, -1}};
    double s = 0.0;
    if (d >= 1 && d <= 3) {
        for (int k = -d; k <= d; ++k) s += weights[d - 1][k + d] * sx(t + k, F, alpha);
        return s;
    }
    for (int k = -d; k <= d; ++k) {
        const double sign = (k % 2 == 0) ? 1.0 : -1.0;
        s += sign * binomial(2 * d, d + k) * sx(t + k, F, alpha);
    }
    return s;
}

/// BasicSum(J, M, S, F, alpha, d) of eq. (10):
/// sz(0)² + 2 Σ_{j=1}^{J−1} (1 − j/M) sz(j/S)² + (1 − J/M) sz(J/S)².
inline double basic_sum(std::int64_t J, double M, double S, double F, int alpha, int d) {
    const double z0 = sz(0.0, F, alpha, d);
    double sum = z0 * z0;
    for (std::int64_t j = 1; j < J; ++j) {
        const double jd = static_cast<double>(j);
        const double z = sz(jd / S, F, alpha, d);
        sum += 2.0 * (1.0 - jd / M) * z * z;
    }
    const double Jd = static_cast<double>(J);
    const double zJ = sz(Jd / S, F, alpha, d);
    return sum + (1.0 - Jd / M) * zJ * zJ;
}

/// Coefficients (a0, a1) of a large-M limit 1/edf ≈ (1/r)(a0 − a1/r), or (b0, b1) of Table 3.
struct Coefficients {
    double c0;
    double c1;
};

/// Table 1 (modified variances, F = 1): a0, a1 for alpha = 2 … −4 and d = 1 … 3; {0, 0} where
/// alpha + 2d <= 1.
inline Coefficients table1(int alpha, int d) {
    static constexpr Coefficients t[7][3] = {
        {{2.0 / 3.0, 1.0 / 3.0}, {7.0 / 9.0, 1.0 / 2.0}, {22.0 / 25.0, 2.0 / 3.0}},  // alpha = 2
        {{0.840, 0.345}, {0.997, 0.616}, {1.141, 0.843}},                             // alpha = 1
        {{1.079, 0.368}, {1.033, 0.607}, {1.184, 0.848}},                             // alpha = 0
        {{0.0, 0.0}, {1.048, 0.534}, {1.180, 0.816}},                                 // alpha = -1
        {{0.0, 0.0}, {1.302, 0.535}, {1.175, 0.777}},                                 // alpha = -2
        {{0.0, 0.0}, {0.0, 0.0}, {1.194, 0.703}},                                     // alpha = -3
        {{0.0, 0.0}, {0.0, 0.0}, {1.489, 0.702}},                                     // alpha = -4
    };
    return t[2 - alpha][d - 1];
}

/// Table 2 (unmodified variances, F = m): a0, a1 for alpha = 2 … −4 and d = 1 … 3.
/// The alpha = 2 row is C(4d, 2d)/C(2d, d)² and d/2 (Case 4).
inline Coefficients table2(int alpha, int d) {
    static constexpr Coefficients t[7][3] = {
        {{3.0 / 2.0, 1.0 / 2.0}, {35.0 / 18.0, 1.0}, {231.0 / 100.0, 3.0 / 2.0}},  // alpha = 2
        {{78.6, 25.2}, {790.0, 410.0}, {9950.0, 6520.0}},                         // alpha = 1
        {{2.0 / 3.0, 1.0 / 6.0}, {2.0 / 3.0, 1.0 / 3.0}, {7.0 / 9.0, 1.0 / 2.0}},   // alpha = 0
        {{0.0, 0.0}, {0.852, 0.375}, {0.997, 0.617}},                             // alpha = -1
        {{0.0, 0.0}, {1.079, 0.368}, {1.033, 0.607}},                             // alpha = -2
        {{0.0, 0.0}, {0.0, 0.0}, {1.053, 0.553}},                                 // alpha = -3
        {{0.0, 0.0}, {0.0, 0.0}, {1.302, 0.535}},                                 // alpha = -4
    };
    return t[2 - alpha][d - 1];
}

/// Table 3 (unmodified variances, flicker PM, alpha = 1): b0, b1 of the normaliser (b0 + b1·ln m)².
inline Coefficients table3(int d) {
    static constexpr Coefficients t[3] = {{6.0, 4.0}, {15.23, 12.0}, {47.8, 40.0}};
    return t[d - 1];
}

}  // namespace greenhall
}  // namespace detail

namespace detail::greenhall {

/// The algorithm of edf_greenhall for terms at any stride that divides m (edf_greenhall_strided explains
/// why it holds there); `name` heads the error messages.
inline double edf_at_stride(const char* name, int alpha, int d, std::int64_t m, std::int64_t n_phase, std::int64_t stride,
                            bool modified) {
    namespace gh = greenhall;
    if (alpha < -2 || alpha > 2)
        throw_invalid_argument(std::string(name) + ": alpha = " + std::to_string(alpha) +
                               " is not a power-law exponent in [-2, 2] (2 white PM ... -2 random-walk FM)");
    if (d != 2 && d != 3)
        throw_invalid_argument(std::string(name) + ": d = " + std::to_string(d) +
                               " must be 2 (Allan family) or 3 (Hadamard family)");
    if (alpha + 2 * d <= 1)
        throw_invalid_argument(std::string(name) + ": alpha + 2d = " + std::to_string(alpha + 2 * d) +
                               " <= 1: the variance does not converge for this noise");
    if (m < 1) throw_invalid_argument(std::string(name) + ": cluster size m = " + std::to_string(m) + " must be >= 1");
    if (stride < 1 || stride > m || m % stride != 0)
        throw_invalid_argument(std::string(name) + ": stride " + std::to_string(stride) + " must lie in [1, m] and divide m = " +
                               std::to_string(m));
    // Filter factor F = 1 (modified) or m (unmodified); stride factor S = m/stride (m overlapped, 1 not).
    const double md = static_cast<double>(m);
    const double S = static_cast<double>(m / stride);
    const std::int64_t L = (modified ? m : 1) + m * d;  // filter length in phase samples, L = m/F + md
    if (n_phase < L)
        throw_invalid_argument(std::string(name) + ": " + std::to_string(n_phase) + " phase points are too few for m = " +
                               std::to_string(m) + ", d = " + std::to_string(d) + ": at least " + std::to_string(L) +
                               " are needed");
    // Number of terms M = 1 + ⌊S(N − L)/m⌋, summation limit J = min(M, (d+1)S), r = M/S.
    const std::int64_t M = 1 + (n_phase - L) / stride;
    const std::int64_t J = std::min<std::int64_t>(M, (d + 1) * (m / stride));
    const double Md = static_cast<double>(M);
    const double r = Md / S;
    const double jmax = static_cast<double>(gh::kJmax);

    // 1/edf = BasicSum / (M sz(0)²), the direct sum (eq. 13) truncated where sz vanishes or at J_max.
    auto direct = [&](std::int64_t j, double terms, double spacing, double f) {
        const double z0 = gh::sz(0.0, f, alpha, d);
        return gh::basic_sum(j, terms, spacing, f, alpha, d) / (terms * z0 * z0);
    };

    double inv_edf = 0.0;
    if (modified) {
        // Case 1: modified variances, all alpha.
        if (J <= gh::kJmax) {
            inv_edf = direct(J, Md, S, 1.0);
        } else if (r >= d + 1) {
            const gh::Coefficients a = gh::table1(alpha, d);
            inv_edf = (a.c0 - a.c1 / r) / r;
        } else {
            const double z0 = gh::sz(0.0, 1.0, alpha, d);
            inv_edf = gh::basic_sum(gh::kJmax, jmax, jmax / r, 1.0, alpha, d) / (jmax * z0 * z0);
        }
    } else if (alpha <= 0) {
        // Case 2: unmodified variances, white FM to random-walk FM.
        if (J <= gh::kJmax) {
            const double f = (m * (d + 1) <= gh::kJmax) ? md : gh::kInfiniteF;
            inv_edf = direct(J, Md, S, f);
        } else if (r >= d + 1) {
            const gh::Coefficients a = gh::table2(alpha, d);
            inv_edf = (a.c0 - a.c1 / r) / r;
        } else {
            const double z0 = gh::sz(0.0, gh::kInfiniteF, alpha, d);
            inv_edf = gh::basic_sum(gh::kJmax, jmax, jmax / r, gh::kInfiniteF, alpha, d) / (jmax * z0 * z0);
        }
    } else if (alpha == 1) {
        // Case 3: unmodified variances, flicker PM (sz(0) grows like ln m: Table 3 normalises it).
        if (J <= gh::kJmax) {
            inv_edf = direct(J, Md, S, md);
        } else {
            const gh::Coefficients b = gh::table3(d);
            const double norm = b.c0 + b.c1 * std::log(md);
            if (r >= d + 1) {
                const gh::Coefficients a = gh::table2(alpha, d);
                inv_edf = (a.c0 - a.c1 / r) / (r * norm * norm);
            } else {
                const double mp = jmax / r;
                inv_edf = gh::basic_sum(gh::kJmax, jmax, mp, mp, alpha, d) / (jmax * norm * norm);
            }
        }
    } else {
        // Case 4: unmodified variances, white PM: only lags that are multiples of τ correlate, with
        // ρ_k = C(2d, d−k)/C(2d, d); K = ⌈r⌉ lags fit.
        const double K = std::ceil(r);
        if (K <= d) {
            const double c0 = gh::binomial(2 * d, d);
            double s = 0.0;
            for (int k = 1; k < static_cast<int>(K); ++k) {
                const double ck = gh::binomial(2 * d, d - k);
                s += (1.0 - k / r) * ck * ck;
            }
            inv_edf = (1.0 + 2.0 * s / (c0 * c0)) / Md;
        } else {
            const gh::Coefficients a = gh::table2(2, d);
            inv_edf = (a.c0 - a.c1 / r) / Md;
        }
    }
    return 1.0 / inv_edf;
}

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
inline double edf_greenhall(int alpha, int d, std::int64_t m, std::int64_t n_phase, bool overlapping, bool modified) {
    return detail::greenhall::edf_at_stride("edf_greenhall", alpha, d, m, n_phase, overlapping || m < 1 ? 1 : m, modified);
}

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
inline double edf_greenhall_strided(int alpha, int d, std::int64_t m, std::int64_t n_phase, std::int64_t stride) {
    return detail::greenhall::edf_at_stride("edf_greenhall_strided", alpha, d, m, n_phase, stride, false);
}

namespace detail {

/// The simple EDF approximations of NIST SP 1065 Table 5 (after Stein 1985; the overlapping Allan variance,
/// N = phase points, N >= 2m + 1): white PM (N+1)(N−2m)/(2(N−m)); flicker PM
/// exp(√(ln((N−1)/(2m))·ln((2m+1)(N−1)/4))); white FM (3(N−1)/(2m) − 2(N−2)/N)·4m²/(4m²+5); flicker FM
/// 2(N−2)²/(2.3N−4.9) at m = 1, 5N²/(4m(N+3m)) beyond; random-walk FM (N−2)/(m(N−3)²)·((N−1)² − 3m(N−1) + 4m²).
inline double sp1065_table5_edf(int alpha, std::int64_t m, std::int64_t n_phase) {
    const double N = static_cast<double>(n_phase);
    const double md = static_cast<double>(m);
    switch (alpha) {
        case 2: return (N + 1.0) * (N - 2.0 * md) / (2.0 * (N - md));
        case 1: return std::exp(std::sqrt(std::log((N - 1.0) / (2.0 * md)) * std::log((2.0 * md + 1.0) * (N - 1.0) / 4.0)));
        case 0: return (3.0 * (N - 1.0) / (2.0 * md) - 2.0 * (N - 2.0) / N) * (4.0 * md * md / (4.0 * md * md + 5.0));
        case -1: return m == 1 ? 2.0 * (N - 2.0) * (N - 2.0) / (2.3 * N - 4.9) : 5.0 * N * N / (4.0 * md * (N + 3.0 * md));
        default: break;
    }
    ALLAN_ASSERT(alpha == -2);
    return (N - 2.0) / (md * (N - 3.0) * (N - 3.0)) * ((N - 1.0) * (N - 1.0) - 3.0 * md * (N - 1.0) + 4.0 * md * md);
}

/// The two phase-noise rows of sp1065_table5_edf (alpha = 2, 1), the ones edf_totdev uses.
inline double sp1065_table5_phase_noise_edf(int alpha, std::int64_t m, std::int64_t n_phase) {
    ALLAN_ASSERT(alpha == 1 || alpha == 2);
    return sp1065_table5_edf(alpha, m, n_phase);
}

/// Checks shared by the EDF fits of the total variances: alpha in [−2, 2], m >= 1, and at least `span` phase points.
inline void check_total_edf_arguments(const char* name, int alpha, std::int64_t m, std::int64_t n_phase, std::int64_t span) {
    if (alpha < -2 || alpha > 2)
        throw_invalid_argument(std::string(name) + ": alpha = " + std::to_string(alpha) +
                               " is not a power-law exponent in [-2, 2] (2 white PM ... -2 random-walk FM)");
    if (m < 1) throw_invalid_argument(std::string(name) + ": cluster size m = " + std::to_string(m) + " must be >= 1");
    if (n_phase < span)
        throw_invalid_argument(std::string(name) + ": " + std::to_string(n_phase) + " phase points are too few for m = " +
                               std::to_string(m) + ": at least " + std::to_string(span) + " are needed");
}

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
inline double edf_totdev(int alpha, std::int64_t m, std::int64_t n_phase) {
    if (alpha < -2 || alpha > 2)
        detail::throw_invalid_argument("edf_totdev: alpha = " + std::to_string(alpha) +
                                       " is not a power-law exponent in [-2, 2] (2 white PM ... -2 random-walk FM)");
    if (m < 1) detail::throw_invalid_argument("edf_totdev: cluster size m = " + std::to_string(m) + " must be >= 1");
    if (n_phase < 2 * m + 1)
        detail::throw_invalid_argument("edf_totdev: " + std::to_string(n_phase) + " phase points are too few for m = " +
                                       std::to_string(m) + ": at least " + std::to_string(2 * m + 1) + " are needed");
    if (alpha > 0) return detail::sp1065_table5_phase_noise_edf(alpha, m, n_phase);
    static constexpr double b[3] = {1.50, 1.17, 0.93};  // SP 1065 Table 7, alpha = 0, −1, −2
    static constexpr double c[3] = {0.0, 0.22, 0.36};
    const double ratio = static_cast<double>(n_phase) / static_cast<double>(m);  // T/τ
    return b[-alpha] * ratio - c[-alpha];
}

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
inline double edf_mtotdev(int alpha, std::int64_t m, std::int64_t n_phase) {
    detail::check_total_edf_arguments("edf_mtotdev", alpha, m, n_phase, 3 * m);
    if (m <= 8) return edf_greenhall(alpha, 2, m, n_phase, true, true);
    static constexpr double b[5] = {2.16, 1.73, 1.33, 0.92, 0.79};  // alpha = 2 … −2
    static constexpr double c[5] = {2.28, 2.99, 1.89, 0.76, 0.37};
    const double ratio = static_cast<double>(n_phase) / static_cast<double>(m);  // T/τ
    // At T/τ near 3 the flicker-PM fit dips below 1 degree of freedom; an estimate has at least one.
    return std::max(1.0, b[2 - alpha] * ratio - c[2 - alpha]);
}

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
inline double edf_htotdev(int alpha, std::int64_t m, std::int64_t n_phase) {
    detail::check_total_edf_arguments("edf_htotdev", alpha, m, n_phase, 3 * m + 1);
    if (m < 16 || alpha > 0) return std::max(1.0, detail::sp1065_table5_edf(alpha, m, n_phase));
    static constexpr double b0[3] = {0.559, 0.868, 0.938};  // alpha = 0, −1, −2
    static constexpr double b1[3] = {1.004, 1.140, 1.696};
    const double ratio = static_cast<double>(n_phase) / static_cast<double>(m);  // T/τ
    return ratio / (b0[-alpha] + b1[-alpha] / ratio);
}

}  // namespace allan
