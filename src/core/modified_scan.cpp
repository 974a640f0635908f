// The modified-variance scan of <allan/detail/modified_scan.hpp>, with its AVX2 loop.

#include <allan/detail/compensated_sum.hpp>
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

namespace modified_scan {

inline PhaseChunkMoments chunk_moments_portable(const double* x, std::int64_t count, double top) {
    PhaseChunkMoments out;
    for (std::int64_t l = 0; l < count; ++l) {
        out.sum += x[l];
        out.weighted += (top - static_cast<double>(l)) * x[l];
        out.magnitude += std::abs(x[l]);
    }
    return out;
}

#if ALLAN_SIMD_X86
__attribute__((target("avx2,fma"))) PhaseChunkMoments chunk_moments_avx2(const double* x, std::int64_t count, double top) {
    const __m256d sign = _mm256_set1_pd(-0.0), down = _mm256_set1_pd(-8.0);
    __m256d w0 = _mm256_set_pd(top - 3, top - 2, top - 1, top), w1 = _mm256_add_pd(w0, _mm256_set1_pd(-4.0));
    __m256d s0 = _mm256_setzero_pd(), s1 = s0, ws0 = s0, ws1 = s0, a0 = s0, a1 = s0;
    std::int64_t l = 0;
    for (; l + 8 <= count; l += 8) {  // the weights stay exact integers
        const __m256d u = _mm256_loadu_pd(x + l), v = _mm256_loadu_pd(x + l + 4);
        s0 = _mm256_add_pd(s0, u);
        s1 = _mm256_add_pd(s1, v);
        ws0 = _mm256_fmadd_pd(w0, u, ws0);
        ws1 = _mm256_fmadd_pd(w1, v, ws1);
        a0 = _mm256_add_pd(a0, _mm256_andnot_pd(sign, u));
        a1 = _mm256_add_pd(a1, _mm256_andnot_pd(sign, v));
        w0 = _mm256_add_pd(w0, down);
        w1 = _mm256_add_pd(w1, down);
    }
    alignas(32) double lane[3][4];  // (a lambda would not inherit the target)
    _mm256_store_pd(lane[0], _mm256_add_pd(s0, s1));
    _mm256_store_pd(lane[1], _mm256_add_pd(ws0, ws1));
    _mm256_store_pd(lane[2], _mm256_add_pd(a0, a1));
    double total[3];
    for (int i = 0; i < 3; ++i) total[i] = (lane[i][0] + lane[i][1]) + (lane[i][2] + lane[i][3]);
    PhaseChunkMoments out{total[0], total[1], total[2]};
    const PhaseChunkMoments rest = chunk_moments_portable(x + l, count - l, top - static_cast<double>(l));
    out.sum += rest.sum, out.weighted += rest.weighted, out.magnitude += rest.magnitude;
    return out;
}
#endif

}  // namespace modified_scan

PhaseChunkMoments phase_chunk_moments(const double* x, std::int64_t count, double top) {
#if ALLAN_SIMD_X86
    if (simd_path() != SimdPath::portable) return modified_scan::chunk_moments_avx2(x, count, top);
#endif
    return modified_scan::chunk_moments_portable(x, count, top);
}

ModifiedSumLowerBound::ModifiedSumLowerBound(const PhaseSeries<double>& s) : q_(static_cast<std::size_t>(s.points() + 2)) {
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

ModifiedSumLowerBound::ModifiedSumLowerBound(std::int64_t points, std::int64_t stride,
                                             const std::vector<PhaseChunkMoments>& chunks)
    : q_(static_cast<std::size_t>((points + 1) / stride + 1)), stride_(stride) {
    constexpr double u = std::numeric_limits<double>::epsilon() / 2;
    const std::int64_t steps = (points + 1) / stride;  // Q_{(k+1)·stride} needs x up to (k+1)·stride − 2 <= points − 1
    if (static_cast<std::int64_t>(chunks.size()) < steps) throw_invalid_argument("too few chunk moments for the bound");
    const double g = static_cast<double>(stride);
    // Q_{(k+1)s} = Q_{ks} + s·P_{ks} + Σ_{l<s} (s − 1 − l)·x_{ks+l} and P_{(k+1)s} = P_{ks} + Σ_{l<s} x_{ks+l}, in
    // double-double as above; s·P is exact (s a power of two). A chunk's sums of n terms in any order err by at
    // most γ_n ≈ n·u times the sum of their magnitudes (Higham 2002, §4.2), products included.
    double p_hi = 0, p_lo = 0, q_hi = 0, q_lo = 0, p_error = 0, q_error = 0;
    q_[0] = 0;
    for (std::int64_t k = 0; k < steps; ++k) {
        const PhaseChunkMoments& c = chunks[static_cast<std::size_t>(k)];
        const double gamma = 1.01 * (g + 1.0) * u;
        neumaier_add(q_hi, q_lo, g * p_hi);
        const double lo_1 = q_lo;
        q_lo += g * p_lo;
        const double lo_2 = q_lo;
        neumaier_add(q_hi, q_lo, c.weighted);
        q_error += g * p_error + gamma * (g - 1.0) * c.magnitude + u * (std::abs(lo_1) + std::abs(lo_2) + std::abs(q_lo));
        q_[static_cast<std::size_t>(k + 1)] = q_hi + q_lo;
        neumaier_add(p_hi, p_lo, c.sum);
        p_error += gamma * c.magnitude + u * std::abs(p_lo);
    }
    q_error_ = 2.0 * q_error;
}

double ModifiedSumLowerBound::operator()(std::int64_t m, std::int64_t block) const {
    constexpr double u = std::numeric_limits<double>::epsilon() / 2;
    if (m < 1 || m % stride_ != 0) return 0;
    // The last block ends where its end + 3m is the last k·stride held (every term up to there when stride is 1).
    const std::int64_t last = (static_cast<std::int64_t>(q_.size()) - 1) * stride_ - 3 * m;
    if (last <= 0) return 0;
    block = (std::max<std::int64_t>(block, 1) + stride_ - 1) / stride_ * stride_;
    const double* q = q_.data();
    auto at = [q, this](std::int64_t k) { return q[k / stride_]; };
    double bound = 0;
    std::int64_t blocks = 0;
    for (std::int64_t a = 0; a < last; a += block, ++blocks) {
        const std::int64_t b = std::min(a + block, last);
        const double qa0 = at(a), qa1 = at(a + m), qa2 = at(a + 2 * m), qa3 = at(a + 3 * m);
        const double qb0 = at(b), qb1 = at(b + m), qb2 = at(b + 2 * m), qb3 = at(b + 3 * m);
        const double sum = ((qb3 - qa3) - (qb0 - qa0)) + 3.0 * ((qb1 - qa1) - (qb2 - qa2));
        // |sum − Σ_{[a,b)} t|: the entries' bounds (16 = Σ 2|w_c|), their last rounding and the arithmetic
        // here (5u of the weighted magnitudes), with a little to spare for this line's own rounding.
        const double magnitude = (std::abs(qb0) + std::abs(qa0) + std::abs(qb3) + std::abs(qa3)) +
                                 3.0 * ((std::abs(qb1) + std::abs(qa1)) + (std::abs(qb2) + std::abs(qa2)));
        const double error = 16.5 * q_error_ + 6.5 * u * magnitude;
        const double v = std::abs(sum) - error;
        if (v > 0) bound += v * v / static_cast<double>(b - a);
    }
    // v, its square, the division and the sum each round up by at most u per operation and per term.
    return bound * (1.0 - 4.0 * static_cast<double>(blocks + 8) * u);
}

}  // namespace allan::detail
