// The modified-variance scan of <allan/detail/modified_scan.hpp>, with its AVX2 loop.

#include <allan/detail/modified_scan.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#if ALLAN_SIMD_X86
#include <immintrin.h>
#endif

namespace allan::detail {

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
__attribute__((target("avx2,fma"))) void block_avx2(const double* x, std::int64_t m, std::int64_t j0,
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

ModifiedScan modified_scan_sum(const PhaseSeries<double>& s, std::int64_t m,
                                      double stop_at, bool portable,
                                      double max_abs_x) {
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

}  // namespace allan::detail
