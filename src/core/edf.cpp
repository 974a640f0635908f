// Definitions of <allan/edf.hpp>.

#include <allan/edf.hpp>

#include <allan/detail/curve_builder.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace allan {

namespace detail {

namespace greenhall {

double binomial(int n, int k) {
    if (k < 0 || k > n) return 0.0;
    double c = 1.0;
    for (int i = 1; i <= k; ++i) c = c * static_cast<double>(n - k + i) / static_cast<double>(i);
    return std::round(c);
}

double power_log(double t, int p) {
    if (t == 0.0) return 0.0;
    // t·t is std::pow(t, 2) bitwise (both correctly rounded) at a fraction of the cost (flicker PM).
    return (p == 2 ? t * t : std::pow(t, p)) * std::log(std::abs(t));
}

double sw(double t, int alpha) {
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

double sx(double t, double F, int alpha) {
    if (std::isinf(F)) return sw(t, alpha + 2);
    const double h = 1.0 / F;
    return F * F * (2.0 * sw(t, alpha) - sw(t - h, alpha) - sw(t + h, alpha));
}

double sz(double t, double F, int alpha, int d) {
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

double basic_sum(std::int64_t J, double M, double S, double F, int alpha, int d) {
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

Coefficients table1(int alpha, int d) {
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

Coefficients table2(int alpha, int d) {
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

Coefficients table3(int d) {
    static constexpr Coefficients t[3] = {{6.0, 4.0}, {15.23, 12.0}, {47.8, 40.0}};
    return t[d - 1];
}

}  // namespace greenhall

}  // namespace detail

namespace detail::greenhall {

double edf_at_stride(const char* name, int alpha, int d, std::int64_t m, std::int64_t n_phase, std::int64_t stride,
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

double edf_greenhall(int alpha, int d, std::int64_t m, std::int64_t n_phase, bool overlapping, bool modified) {
    return detail::greenhall::edf_at_stride("edf_greenhall", alpha, d, m, n_phase, overlapping || m < 1 ? 1 : m, modified);
}

double edf_greenhall_strided(int alpha, int d, std::int64_t m, std::int64_t n_phase, std::int64_t stride) {
    return detail::greenhall::edf_at_stride("edf_greenhall_strided", alpha, d, m, n_phase, stride, false);
}

namespace detail {

double sp1065_table5_edf(int alpha, std::int64_t m, std::int64_t n_phase) {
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

double sp1065_table5_phase_noise_edf(int alpha, std::int64_t m, std::int64_t n_phase) {
    ALLAN_ASSERT(alpha == 1 || alpha == 2);
    return sp1065_table5_edf(alpha, m, n_phase);
}

void check_total_edf_arguments(const char* name, int alpha, std::int64_t m, std::int64_t n_phase, std::int64_t span) {
    if (alpha < -2 || alpha > 2)
        throw_invalid_argument(std::string(name) + ": alpha = " + std::to_string(alpha) +
                               " is not a power-law exponent in [-2, 2] (2 white PM ... -2 random-walk FM)");
    if (m < 1) throw_invalid_argument(std::string(name) + ": cluster size m = " + std::to_string(m) + " must be >= 1");
    if (n_phase < span)
        throw_invalid_argument(std::string(name) + ": " + std::to_string(n_phase) + " phase points are too few for m = " +
                               std::to_string(m) + ": at least " + std::to_string(span) + " are needed");
}

}  // namespace detail

double edf_totdev(int alpha, std::int64_t m, std::int64_t n_phase) {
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

double edf_mtotdev(int alpha, std::int64_t m, std::int64_t n_phase) {
    detail::check_total_edf_arguments("edf_mtotdev", alpha, m, n_phase, 3 * m);
    if (m <= 8) return edf_greenhall(alpha, 2, m, n_phase, true, true);
    static constexpr double b[5] = {2.16, 1.73, 1.33, 0.92, 0.79};  // alpha = 2 … −2
    static constexpr double c[5] = {2.28, 2.99, 1.89, 0.76, 0.37};
    const double ratio = static_cast<double>(n_phase) / static_cast<double>(m);  // T/τ
    // At T/τ near 3 the flicker-PM fit dips below 1 degree of freedom; an estimate has at least one.
    return std::max(1.0, b[2 - alpha] * ratio - c[2 - alpha]);
}

double edf_htotdev(int alpha, std::int64_t m, std::int64_t n_phase) {
    detail::check_total_edf_arguments("edf_htotdev", alpha, m, n_phase, 3 * m + 1);
    if (m < 16 || alpha > 0) return std::max(1.0, detail::sp1065_table5_edf(alpha, m, n_phase));
    static constexpr double b0[3] = {0.559, 0.868, 0.938};  // alpha = 0, −1, −2
    static constexpr double b1[3] = {1.004, 1.140, 1.696};
    const double ratio = static_cast<double>(n_phase) / static_cast<double>(m);  // T/τ
    return ratio / (b0[-alpha] + b1[-alpha] / ratio);
}

double edf(Statistic stat, int alpha, std::int64_t m, std::int64_t n_phase) {
    const double e = detail::edf_of(stat, alpha, m, n_phase);
    if (e == 0)
        detail::throw_invalid_argument(std::string("edf: ") + to_string(stat) +
                                       " has no EDF of this form (Thêo1 and ThêoH compute theirs with the curve; MTIE and TIE rms have none)");
    return e;
}

}  // namespace allan
