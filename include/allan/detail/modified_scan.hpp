#pragma once
/// @file
/// The fast sum of squared modified-Allan terms behind the R(n) test of the noise identification
/// (noise_id.hpp), with a bound on its rounding error and an early stop, so that R(n) = MVAR/AVAR can be
/// compared with its thresholds without the exact sums of NIST SP 1065 eq. (15) at every m.
///
/// t_j = Σ_{i=j}^{j+m−1} (x_{i+2m} − 2x_{i+m} + x_i) and t_{j+1} = t_j + s_j with the step
/// s_j = x_{j+3m} − 3x_{j+2m} + 3x_{j+m} − x_j, so Σ_j t_j² is one running sum over the phase: t_0 from
/// its m terms, then four t at a time as t_j plus an in-register prefix sum of four steps (AVX2), no
/// prefix arrays. The terms are summed in order, in blocks; after each block the caller's stop value is
/// checked: the squares are non-negative, so a partial sum is a lower bound of the whole sum.
/// The result carries a bound of its relative error (from the magnitudes the loop saw), which
/// the caller uses to tell when the fast value decides a comparison exactly and when to ask the exact sum.

#include <allan/detail/compensated_sum.hpp>
#include <allan/detail/phase_series.hpp>
#include <allan/detail/work_buffer.hpp>
#include <allan/simd.hpp>

#include <Eigen/Core>

#if ALLAN_SIMD_X86
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace allan::detail {

/// Σ t_j² over the first `terms` of `total` terms, and a bound of its relative error.
struct ModifiedScan {
    double sum = 0;            ///< Σ_{j<terms} t_j²
    std::int64_t terms = 0;    ///< terms summed (== total unless stopped early)
    std::int64_t total = 0;    ///< terms of the full sum, N_x − 3m + 1
    double relative_error = 0; ///< bound: |sum − exact partial sum| <= relative_error · sum (rounding only)
    bool complete() const { return terms == total; }
};

namespace modified_scan {

/// What one block of the loop leaves: the running t, squares, and the magnitudes the error bound needs.
struct Running {
    double t = 0;          // t_j of the next term
    double squares = 0;    // Σ t² so far
    double magnitude = 0;  // Σ (|x_{j+3m} − x_j| + 3|x_{j+m} − x_{j+2m}|) over the steps taken
    double max_t = 0;      // max |t| so far
};

// Terms j0 … j0 + count − 1; the steps s_j exist for j < last (the term `last` has none).
inline void block_portable(const double* x, std::int64_t m, std::int64_t j0, std::int64_t count, std::int64_t last,
                           Running& r) {
    double squares = 0;
    for (std::int64_t j = j0; j < j0 + count; ++j) {
        squares += r.t * r.t;
        r.max_t = std::max(r.max_t, std::abs(r.t));
        if (j < last) {
            const double a = x[j + 3 * m] - x[j], b = x[j + m] - x[j + 2 * m];
            r.magnitude += std::abs(a) + 3.0 * std::abs(b);
            r.t += a + 3.0 * b;  // no std::fma: a library call where the build has no FMA
        }
    }
    r.squares += squares;
}

#if ALLAN_SIMD_X86
// t_{p+1} … t_{p+4} from carry = t_p (all lanes) and the steps at p: carry + the inclusive prefix sum of the
// four steps; carry becomes t_{p+4}; mag and mx gather the error bound's magnitudes (a lambda would not
// inherit the target).
template <bool Track>
__attribute__((target("avx2,fma"), always_inline)) inline __m256d step4(const double* p, std::int64_t m, __m256d& carry,
                                                                     __m256d& mag, __m256d& mx) {
    const __m256d sign = _mm256_set1_pd(-0.0), three = _mm256_set1_pd(3.0);
    const __m256d a = _mm256_sub_pd(_mm256_loadu_pd(p + 3 * m), _mm256_loadu_pd(p));
    const __m256d b = _mm256_sub_pd(_mm256_loadu_pd(p + m), _mm256_loadu_pd(p + 2 * m));
    if constexpr (Track) mag = _mm256_add_pd(mag, _mm256_fmadd_pd(three, _mm256_andnot_pd(sign, b), _mm256_andnot_pd(sign, a)));
    const __m256d v = _mm256_fmadd_pd(three, b, a);
    // (s0, s0+s1, s2, s2+s3) within each half, then + (0, 0, s0+s1, s0+s1): the inclusive prefix sum.
    const __m256d v1 = _mm256_add_pd(v, _mm256_unpacklo_pd(_mm256_setzero_pd(), v));
    const __m256d v2 = _mm256_add_pd(v1, _mm256_permute_pd(_mm256_permute2f128_pd(v1, v1, 0x08), 0xF));
    const __m256d t4 = _mm256_add_pd(carry, v2);
    carry = _mm256_add_pd(carry, _mm256_permute2f128_pd(_mm256_permute_pd(v2, 0xF), v2, 0x11));
    mx = _mm256_max_pd(mx, _mm256_andnot_pd(sign, t4));
    return t4;
}

// The same terms, four at a time: with the steps v = s_k … s_{k+3}, t_{k+1} … t_{k+4} = t_k + the inclusive
// prefix sum of v (two shifts), and t_{k+4} becomes the next t_k. Squares of t_{k+1..k+4} in two accumulators.
template <bool Track>
__attribute__((target("avx2,fma"))) inline void block_avx2(const double* x, std::int64_t m, std::int64_t j0,
                                                           std::int64_t count, std::int64_t last, Running& r) {
    // t_{j0} first (its step is in the vector loop), then the vector loop over steps k = j0 … while k + 4 <= last
    // and the terms t_{k+1..k+4} stay inside the block.
    double squares_head = r.t * r.t;
    r.max_t = std::max(r.max_t, std::abs(r.t));
    const std::int64_t end = j0 + count;  // one past the block's last term
    const __m256d zero = _mm256_setzero_pd();
    __m256d carry = _mm256_set1_pd(r.t), sq0 = zero, sq1 = zero, mag = zero, mx = zero;
    std::int64_t k = j0;
    // Terms t_{k+1..k+4} need k + 4 < end (inside the block) and steps k … k + 3 < last.
    const std::int64_t vector_end = std::min(end - 1, last);  // k + 4 <= vector_end
    for (; k + 8 <= vector_end; k += 8) {
        const __m256d t0 = step4<Track>(x + k, m, carry, mag, mx), t1 = step4<Track>(x + k + 4, m, carry, mag, mx);
        sq0 = _mm256_fmadd_pd(t0, t0, sq0);
        sq1 = _mm256_fmadd_pd(t1, t1, sq1);
    }
    for (; k + 4 <= vector_end; k += 4) {
        const __m256d t0 = step4<Track>(x + k, m, carry, mag, mx);
        sq0 = _mm256_fmadd_pd(t0, t0, sq0);
    }
    alignas(32) double lane[4];
    _mm256_store_pd(lane, _mm256_add_pd(sq0, sq1));
    double squares = squares_head + ((lane[0] + lane[1]) + (lane[2] + lane[3]));
    _mm256_store_pd(lane, mag);
    r.magnitude += (lane[0] + lane[1]) + (lane[2] + lane[3]);  // 0 when not tracked
    _mm256_store_pd(lane, mx);
    r.max_t = std::max({r.max_t, lane[0], lane[1], lane[2], lane[3]});
    _mm256_store_pd(lane, carry);
    double t = lane[0];  // t_k, already summed (the head, or the last lane of the vector loop)
    // The rest of the block one term at a time: the step of term k gives t_{k+1}, summed while in the block.
    for (; k < end && k < last; ++k) {
        const double a = x[k + 3 * m] - x[k], b = x[k + m] - x[k + 2 * m];
        r.magnitude += std::abs(a) + 3.0 * std::abs(b);
        t += std::fma(3.0, b, a);
        if (k + 1 < end) {
            squares += t * t;
            r.max_t = std::max(r.max_t, std::abs(t));
        }
    }
    r.t = t;
    r.squares += squares;
}
#endif

}  // namespace modified_scan

/// Σ t_j² of the modified Allan variance at m of a gap-free series, summed in blocks of 4096 terms, in order,
/// stopping after the first block whose partial sum reaches `stop_at` (infinity: never). `portable` forces
/// the scalar loop (tests compare the paths). The bound (Higham, "Accuracy and Stability of Numerical
/// Algorithms", 2002, §4.2: a sum of k terms errs by at most (k−1)ε Σ|partial sums|): the steps and the sums
/// of four steps err by at most 9ε Σ(|x_{j+3m} − x_j| + 3|x_{j+m} − x_{j+2m}|), each addition to the running t
/// by ε·max|t|, t_0 by (256 + 8)ε Σ|its terms|; an error δ of every t moves Σt² by at most 2δ√(nΣt²) + nδ², and
/// the sum of the squares itself is within (block + blocks + 2)ε of exact.
/// `max_abs_x` (>= 0: max |x_k| of the series, which the caller knows) replaces the step magnitudes the
/// vector loop would otherwise gather by their bound 8·max|x| per step (a quarter fewer operations).
inline ModifiedScan modified_scan_sum(const PhaseSeries<double>& s, std::int64_t m,
                                      double stop_at = std::numeric_limits<double>::infinity(), bool portable = false,
                                      double max_abs_x = -1) {
    ModifiedScan out;
    const std::int64_t last = s.points() - 3 * m;
    if (m < 1 || last < 0) return out;
    out.total = last + 1;
    const double* x = s.x.data();
    modified_scan::Running r;
    // t_0 in pieces of 256 terms (any order of summation errs by at most 255ε Σ|terms| within a piece), the
    // pieces added with compensation (2ε more): its bound does not grow with m.
    using Map = Eigen::Map<const Eigen::ArrayXd>;
    constexpr std::int64_t piece = 256;
    double t0_magnitude = 0, t0_sum = 0, t0_compensation = 0;
    for (std::int64_t i = 0; i < m; i += piece) {
        const std::int64_t c = std::min(piece, m - i);
        const double part = (Map(x + i + 2 * m, c) - 2.0 * Map(x + i + m, c) + Map(x + i, c)).sum();
        t0_magnitude += (Map(x + i + 2 * m, c).abs() + 2.0 * Map(x + i + m, c).abs() + Map(x + i, c).abs()).sum();
        const double sum = t0_sum + part;  // Neumaier's compensated step
        t0_compensation += std::abs(t0_sum) >= std::abs(part) ? (t0_sum - sum) + part : (part - sum) + t0_sum;
        t0_sum = sum;
    }
    r.t = t0_sum + t0_compensation;
    constexpr std::int64_t block = 4096;
    constexpr double eps = std::numeric_limits<double>::epsilon();
    bool vector = !portable;
#if ALLAN_SIMD_X86
    vector = vector && simd_path() != SimdPath::portable;
#else
    vector = false;
#endif
    std::int64_t blocks = 0;
    auto bound = [&] {
        const double n = static_cast<double>(out.terms);
        // Steps and the partial sums of four: 9ε·magnitude; the running t: one rounding per addition.
        const double additions = vector ? n / 4.0 + 3.0 : n + 2.0;
        const double magnitude = vector && max_abs_x >= 0 ? 8.0 * max_abs_x * n : r.magnitude;
        const double delta = eps * (static_cast<double>(piece + 8) * t0_magnitude * 1.01 + 9.0 * magnitude + additions * r.max_t);
        const double sum = r.squares;
        if (!(sum > 0)) return delta > 0 ? std::numeric_limits<double>::infinity() : 0.0;
        return (2.0 * delta * std::sqrt(n * sum) + n * delta * delta) / sum +
               static_cast<double>(block + blocks + 2) * eps;
    };
    for (std::int64_t j0 = 0; j0 <= last; j0 += block) {
        const std::int64_t count = std::min(block, last + 1 - j0);
#if ALLAN_SIMD_X86
        if (vector)
            max_abs_x >= 0 ? modified_scan::block_avx2<false>(x, m, j0, count, last, r)
                           : modified_scan::block_avx2<true>(x, m, j0, count, last, r);
        else
#endif
            modified_scan::block_portable(x, m, j0, count, last, r);
        out.terms = j0 + count;
        ++blocks;
        if (r.squares >= stop_at && out.terms < out.total) break;
    }
    out.sum = r.squares;
    out.relative_error = bound();
    return out;
}

/// Lower bounds of Σ_{j<total} t_j² at any m from second prefix sums, at a cost of four lookups per block of terms
/// instead of one step per term: the R(n) test's white-FM verdict (Σt² above a stop value) needs only a lower
/// bound, and a thousand-fold cheaper one decides most m of an all-τ grid. With P_k = Σ_{i<k} x_i and
/// Q_k = Σ_{i<k} P_i, t_j = P_{j+3m} − 3P_{j+2m} + 3P_{j+m} − P_j, so the sum of t over a block [a, b) is
/// Σ_c w_c (Q_{b+cm} − Q_{a+cm}) with w = (−1, 3, −3, 1), and Cauchy–Schwarz gives Σ_{[a,b)} t² >= (Σ_{[a,b)} t)²/(b − a).
/// t changes by a step of a single term's size per j, so over blocks of m/4 terms the bound keeps most of the sum
/// wherever t is smooth (FM noise); where it is not (PM noise) the bound is weak and the caller scans.
class ModifiedSumLowerBound {
public:
    /// Q_0 … Q_{N_x+1} of the series, in double rounded from double-double sums (Neumaier), with a bound of their
    /// rounding: |q_k − Q_k| <= q_error_ + u·|q_k| (u = ε/2).
    explicit ModifiedSumLowerBound(const PhaseSeries<double>& s) : q_(static_cast<std::size_t>(s.points() + 2)) {
        constexpr double u = std::numeric_limits<double>::epsilon() / 2;
        const double* x = s.x.data();
        const std::int64_t n = s.points();
        // P and Q as hi + lo; TwoSum's error terms are exact, so the only roundings are those of the lo parts,
        // each at most u·|lo| (Higham 2002, §4.3), and Q inherits the error of every P it adds.
        double p_hi = 0, p_lo = 0, q_hi = 0, q_lo = 0, p_error = 0, q_error = 0;
        q_[0] = 0;
        for (std::int64_t k = 0; k <= n; ++k) {
            // Q_{k+1} = Q_k + P_k
            neumaier_add(q_hi, q_lo, p_hi);
            const double q_lo_mid = q_lo;
            q_lo += p_lo;
            q_error += p_error + u * (std::abs(q_lo_mid) + std::abs(q_lo));
            q_[static_cast<std::size_t>(k + 1)] = q_hi + q_lo;
            if (k == n) break;
            // P_{k+1} = P_k + x_k
            neumaier_add(p_hi, p_lo, x[k]);
            p_error += u * std::abs(p_lo);
        }
        // The bound's own sums of non-negative terms err by at most n·u relative: doubling covers them.
        q_error_ = 2.0 * q_error;
    }

    /// A value <= Σ_{j<total} t_j² at m, rounding included (total = N_x − 3m + 1 terms), from blocks of `block`
    /// terms; 0 when there are no terms.
    double operator()(std::int64_t m, std::int64_t block) const {
        constexpr double u = std::numeric_limits<double>::epsilon() / 2;
        const std::int64_t total = static_cast<std::int64_t>(q_.size()) - 1 - 3 * m;
        if (m < 1 || total <= 0) return 0;
        block = std::max<std::int64_t>(block, 1);
        const double* q = q_.data();
        double bound = 0;
        std::int64_t blocks = 0;
        for (std::int64_t a = 0; a < total; a += block, ++blocks) {
            const std::int64_t b = std::min(a + block, total);
            const double d0 = q[b] - q[a], d1 = q[b + m] - q[a + m], d2 = q[b + 2 * m] - q[a + 2 * m],
                         d3 = q[b + 3 * m] - q[a + 3 * m];
            const double sum = (d3 - d0) + 3.0 * (d1 - d2);
            // |sum − Σ_{[a,b)} t|: the entries' bounds (16 = Σ 2|w_c|), their last rounding and the arithmetic
            // here (5u of the weighted magnitudes), with a little to spare for this line's own rounding.
            const double magnitude = (std::abs(q[b]) + std::abs(q[a]) + std::abs(q[b + 3 * m]) + std::abs(q[a + 3 * m])) +
                                     3.0 * ((std::abs(q[b + m]) + std::abs(q[a + m])) +
                                            (std::abs(q[b + 2 * m]) + std::abs(q[a + 2 * m])));
            const double error = 16.5 * q_error_ + 6.5 * u * magnitude;
            const double v = std::abs(sum) - error;
            if (v > 0) bound += v * v / static_cast<double>(b - a);
        }
        // v, its square, the division and the sum each round up by at most u per operation and per term.
        return bound * (1.0 - 4.0 * static_cast<double>(blocks + 8) * u);
    }

private:
    WorkBuffer<double> q_;
    double q_error_ = 0;
};

}  // namespace allan::detail
