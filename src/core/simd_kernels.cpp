// The AVX2+FMA and AVX-512F kernels of <allan/detail/simd_kernels.hpp> and <allan/detail/lag1_sums.hpp>,
// compiled here so that no user of the headers parses <immintrin.h>.

#include <allan/detail/lag1_sums.hpp>
#include <allan/detail/simd_kernels.hpp>

#if ALLAN_SIMD_X86
#include <immintrin.h>

namespace allan::detail::simd {

#define ALLAN_TARGET_AVX2 __attribute__((target("avx2,fma")))
#define ALLAN_TARGET_AVX512 __attribute__((target("avx512f,avx2,fma")))

/// Horizontal sum of the four lanes, in a fixed order.
ALLAN_TARGET_AVX2 inline double horizontal_sum(__m256d v) {
    const __m128d pair = _mm_add_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
    return _mm_cvtsd_f64(_mm_add_sd(pair, _mm_unpackhi_pd(pair, pair)));
}

/// Horizontal sum of the eight lanes, in a fixed order (through memory: GCC 12's 512-bit extract and
/// reduce intrinsics trip -Wuninitialized).
ALLAN_TARGET_AVX512 inline double horizontal_sum(__m512d v) {
    alignas(64) double lane[8];
    _mm512_store_pd(lane, v);
    return ((lane[0] + lane[4]) + (lane[1] + lane[5])) + ((lane[2] + lane[6]) + (lane[3] + lane[7]));
}

/// The difference of the given order with lag m at p[0], for four (eight) consecutive i:
/// x_{i+2m} − 2x_{i+m} + x_i (2) or x_{i+3m} − 3x_{i+2m} + 3x_{i+m} − x_i (3).
template <int Order>
ALLAN_TARGET_AVX2 inline __m256d difference4(const double* p, std::int64_t m) {
    if constexpr (Order == 2)
        return _mm256_fnmadd_pd(_mm256_set1_pd(2.0), _mm256_loadu_pd(p + m),
                                _mm256_add_pd(_mm256_loadu_pd(p), _mm256_loadu_pd(p + 2 * m)));
    else
        return _mm256_fmadd_pd(_mm256_set1_pd(3.0), _mm256_sub_pd(_mm256_loadu_pd(p + m), _mm256_loadu_pd(p + 2 * m)),
                               _mm256_sub_pd(_mm256_loadu_pd(p + 3 * m), _mm256_loadu_pd(p)));
}

template <int Order>
ALLAN_TARGET_AVX512 inline __m512d difference8(const double* p, std::int64_t m) {
    if constexpr (Order == 2)
        return _mm512_fnmadd_pd(_mm512_set1_pd(2.0), _mm512_loadu_pd(p + m),
                                _mm512_add_pd(_mm512_loadu_pd(p), _mm512_loadu_pd(p + 2 * m)));
    else
        return _mm512_fmadd_pd(_mm512_set1_pd(3.0), _mm512_sub_pd(_mm512_loadu_pd(p + m), _mm512_loadu_pd(p + 2 * m)),
                               _mm512_sub_pd(_mm512_loadu_pd(p + 3 * m), _mm512_loadu_pd(p)));
}

/// The same difference at one i, for the tails.
template <int Order>
inline double difference1(const double* p, std::int64_t m) {
    if constexpr (Order == 2)
        return (p[2 * m] - 2.0 * p[m]) + p[0];
    else
        return (p[3 * m] - p[0]) + 3.0 * (p[m] - p[2 * m]);
}

template <int Order>
ALLAN_TARGET_AVX2 inline double difference_squares_avx2(const double* x, std::int64_t m, std::int64_t count) {
    __m256d s0 = _mm256_setzero_pd(), s1 = s0, s2 = s0, s3 = s0;
    std::int64_t i = 0;
    for (; i + 16 <= count; i += 16) {
        const __m256d d0 = difference4<Order>(x + i, m), d1 = difference4<Order>(x + i + 4, m);
        const __m256d d2 = difference4<Order>(x + i + 8, m), d3 = difference4<Order>(x + i + 12, m);
        s0 = _mm256_fmadd_pd(d0, d0, s0);
        s1 = _mm256_fmadd_pd(d1, d1, s1);
        s2 = _mm256_fmadd_pd(d2, d2, s2);
        s3 = _mm256_fmadd_pd(d3, d3, s3);
    }
    for (; i + 4 <= count; i += 4) {
        const __m256d d0 = difference4<Order>(x + i, m);
        s0 = _mm256_fmadd_pd(d0, d0, s0);
    }
    double tail = 0;
    for (; i < count; ++i) {
        const double d = difference1<Order>(x + i, m);
        tail += d * d;
    }
    return horizontal_sum(_mm256_add_pd(_mm256_add_pd(s0, s1), _mm256_add_pd(s2, s3))) + tail;
}

template <int Order>
ALLAN_TARGET_AVX512 inline double difference_squares_avx512(const double* x, std::int64_t m, std::int64_t count) {
    __m512d s0 = _mm512_setzero_pd(), s1 = s0, s2 = s0, s3 = s0;
    std::int64_t i = 0;
    for (; i + 32 <= count; i += 32) {
        const __m512d d0 = difference8<Order>(x + i, m), d1 = difference8<Order>(x + i + 8, m);
        const __m512d d2 = difference8<Order>(x + i + 16, m), d3 = difference8<Order>(x + i + 24, m);
        s0 = _mm512_fmadd_pd(d0, d0, s0);
        s1 = _mm512_fmadd_pd(d1, d1, s1);
        s2 = _mm512_fmadd_pd(d2, d2, s2);
        s3 = _mm512_fmadd_pd(d3, d3, s3);
    }
    for (; i + 8 <= count; i += 8) {
        const __m512d d0 = difference8<Order>(x + i, m);
        s0 = _mm512_fmadd_pd(d0, d0, s0);
    }
    double tail = 0;
    for (; i < count; ++i) {
        const double d = difference1<Order>(x + i, m);
        tail += d * d;
    }
    return horizontal_sum(_mm512_add_pd(_mm512_add_pd(s0, s1), _mm512_add_pd(s2, s3))) + tail;
}

/// Σ_{i<count} d_i² for the differences of the given order (2 or 3) with lag m starting at x.
double difference_squares_avx2(const double* x, std::int64_t m, std::int64_t count, int order) {
    return order == 2 ? difference_squares_avx2<2>(x, m, count) : difference_squares_avx2<3>(x, m, count);
}

double difference_squares_avx512(const double* x, std::int64_t m, std::int64_t count, int order) {
    return order == 2 ? difference_squares_avx512<2>(x, m, count) : difference_squares_avx512<3>(x, m, count);
}

/// Octave chains m_k = 2^k·m0, k < G: x_{i+2m_k} is x_{i+m_{k+1}}, so one load per m and vector serves
/// two terms, and the loop runs at the speed of the FMA units rather than of the loads. Adds
/// Σ_{i<count} (x_{i+2m_k} − 2x_{i+m_k} + x_i)² to sums[k].
template <std::size_t G>
ALLAN_TARGET_AVX2 inline void octave_chain_squares_avx2(const double* x, std::int64_t m0, std::int64_t count, double* sums) {
    const double* window[G + 1];  // window[k] = x + 2^k·m0
    for (std::size_t k = 0; k <= G; ++k) window[k] = x + (m0 << k);
    __m256d acc[G];
    for (std::size_t k = 0; k < G; ++k) acc[k] = _mm256_setzero_pd();
    const __m256d two = _mm256_set1_pd(2.0);
    std::int64_t i = 0;
    for (; i + 4 <= count; i += 4) {
        const __m256d base = _mm256_loadu_pd(x + i);
        __m256d near = _mm256_loadu_pd(window[0] + i);
        for (std::size_t k = 0; k < G; ++k) {
            const __m256d far = _mm256_loadu_pd(window[k + 1] + i);
            const __m256d d = _mm256_fnmadd_pd(two, near, _mm256_add_pd(base, far));
            acc[k] = _mm256_fmadd_pd(d, d, acc[k]);
            near = far;
        }
    }
    for (std::size_t k = 0; k < G; ++k) {
        double tail = 0;
        for (std::int64_t j = i; j < count; ++j) {
            const double d = (window[k + 1][j] - 2.0 * window[k][j]) + x[j];
            tail += d * d;
        }
        sums[k] += horizontal_sum(acc[k]) + tail;
    }
}

/// octave_chain_squares_avx2 for a chain of g <= 8 cluster sizes.
void octave_chain_squares_avx2(const double* x, std::int64_t m0, std::int64_t count, std::size_t g, double* sums) {
    switch (g) {
        case 1: return octave_chain_squares_avx2<1>(x, m0, count, sums);
        case 2: return octave_chain_squares_avx2<2>(x, m0, count, sums);
        case 3: return octave_chain_squares_avx2<3>(x, m0, count, sums);
        case 4: return octave_chain_squares_avx2<4>(x, m0, count, sums);
        case 5: return octave_chain_squares_avx2<5>(x, m0, count, sums);
        case 6: return octave_chain_squares_avx2<6>(x, m0, count, sums);
        case 7: return octave_chain_squares_avx2<7>(x, m0, count, sums);
        default: return octave_chain_squares_avx2<8>(x, m0, count, sums);
    }
}

/// The modified-variance term R2 − 2R1 + R0 at j, for the k-th range sums of m points
/// R_k = (hi_{j+(k+1)m} − hi_{j+km}) + (lo_{j+(k+1)m} − lo_{j+km}) of a double-double prefix sum.
ALLAN_TARGET_AVX2 inline __m256d range4(const double* hi, const double* lo, std::int64_t a, std::int64_t b) {
    return _mm256_add_pd(_mm256_sub_pd(_mm256_loadu_pd(hi + b), _mm256_loadu_pd(hi + a)),
                         _mm256_sub_pd(_mm256_loadu_pd(lo + b), _mm256_loadu_pd(lo + a)));
}

ALLAN_TARGET_AVX2 inline __m256d modified_term4(const double* hi, const double* lo, std::int64_t j, std::int64_t m) {
    return _mm256_fnmadd_pd(_mm256_set1_pd(2.0), range4(hi, lo, j + m, j + 2 * m),
                            _mm256_add_pd(range4(hi, lo, j + 2 * m, j + 3 * m), range4(hi, lo, j, j + m)));
}

ALLAN_TARGET_AVX512 inline __m512d range8(const double* hi, const double* lo, std::int64_t a, std::int64_t b) {
    return _mm512_add_pd(_mm512_sub_pd(_mm512_loadu_pd(hi + b), _mm512_loadu_pd(hi + a)),
                         _mm512_sub_pd(_mm512_loadu_pd(lo + b), _mm512_loadu_pd(lo + a)));
}

ALLAN_TARGET_AVX512 inline __m512d modified_term8(const double* hi, const double* lo, std::int64_t j, std::int64_t m) {
    return _mm512_fnmadd_pd(_mm512_set1_pd(2.0), range8(hi, lo, j + m, j + 2 * m),
                            _mm512_add_pd(range8(hi, lo, j + 2 * m, j + 3 * m), range8(hi, lo, j, j + m)));
}

inline double modified_term1(const double* hi, const double* lo, std::int64_t j, std::int64_t m) {
    auto range = [&](std::int64_t a, std::int64_t b) { return (hi[b] - hi[a]) + (lo[b] - lo[a]); };
    return (range(j + 2 * m, j + 3 * m) - 2.0 * range(j + m, j + 2 * m)) + range(j, j + m);
}

/// Σ_{j<count} of the squared modified-variance terms (term_sums.hpp, sum_modified).
ALLAN_TARGET_AVX2 double modified_squares_avx2(const double* hi, const double* lo, std::int64_t m, std::int64_t count) {
    __m256d s0 = _mm256_setzero_pd(), s1 = s0;
    std::int64_t j = 0;
    for (; j + 8 <= count; j += 8) {
        const __m256d t0 = modified_term4(hi, lo, j, m), t1 = modified_term4(hi, lo, j + 4, m);
        s0 = _mm256_fmadd_pd(t0, t0, s0);
        s1 = _mm256_fmadd_pd(t1, t1, s1);
    }
    double tail = 0;
    for (; j < count; ++j) {
        const double t = modified_term1(hi, lo, j, m);
        tail += t * t;
    }
    return horizontal_sum(_mm256_add_pd(s0, s1)) + tail;
}

ALLAN_TARGET_AVX512 double modified_squares_avx512(const double* hi, const double* lo, std::int64_t m,
                                                          std::int64_t count) {
    __m512d s0 = _mm512_setzero_pd(), s1 = s0;
    std::int64_t j = 0;
    for (; j + 16 <= count; j += 16) {
        const __m512d t0 = modified_term8(hi, lo, j, m), t1 = modified_term8(hi, lo, j + 8, m);
        s0 = _mm512_fmadd_pd(t0, t0, s0);
        s1 = _mm512_fmadd_pd(t1, t1, s1);
    }
    double tail = 0;
    for (; j < count; ++j) {
        const double t = modified_term1(hi, lo, j, m);
        tail += t * t;
    }
    return horizontal_sum(_mm512_add_pd(s0, s1)) + tail;
}

/// Knuth's TwoSum per lane (Knuth, TAOCP vol. 2, §4.2.2, Theorem B): s + e = old s + v exactly; e is
/// added to the lane's compensation, so a long sum keeps O(eps) error without a branch.
ALLAN_TARGET_AVX2 inline void two_sum_add(__m256d& s, __m256d& c, __m256d v) {
    const __m256d t = _mm256_add_pd(s, v), bv = _mm256_sub_pd(t, s);
    c = _mm256_add_pd(c, _mm256_add_pd(_mm256_sub_pd(s, _mm256_sub_pd(t, bv)), _mm256_sub_pd(v, bv)));
    s = t;
}

/// Σ of the non-NaN y_k as sum + compensation (a double-double), and the count of NaN ones. An infinite
/// sample makes the sum non-finite, which the caller checks (phase_series.hpp).
ALLAN_TARGET_AVX2 void valid_sum_avx2(const double* y, std::int64_t n, double& sum, double& compensation,
                                             std::int64_t& nans) {
    __m256d s0 = _mm256_setzero_pd(), c0 = s0, s1 = s0, c1 = s0;
    __m256i missing = _mm256_setzero_si256();  // −1 per NaN lane, summed
    std::int64_t k = 0;
    for (; k + 8 <= n; k += 8) {
        const __m256d v0 = _mm256_loadu_pd(y + k), v1 = _mm256_loadu_pd(y + k + 4);
        const __m256d ok0 = _mm256_cmp_pd(v0, v0, _CMP_ORD_Q), ok1 = _mm256_cmp_pd(v1, v1, _CMP_ORD_Q);
        two_sum_add(s0, c0, _mm256_and_pd(v0, ok0));
        two_sum_add(s1, c1, _mm256_and_pd(v1, ok1));
        missing = _mm256_add_epi64(missing, _mm256_add_epi64(_mm256_castpd_si256(ok0), _mm256_castpd_si256(ok1)));
    }
    alignas(32) double lanes[16];
    alignas(32) std::int64_t counts[4];
    _mm256_store_pd(lanes, s0);
    _mm256_store_pd(lanes + 4, s1);
    _mm256_store_pd(lanes + 8, c0);
    _mm256_store_pd(lanes + 12, c1);
    _mm256_store_si256(reinterpret_cast<__m256i*>(counts), missing);
    // Each ok lane is −1 (all bits) when valid: missing holds −(valid samples) per lane.
    std::int64_t valid = 0;
    for (std::int64_t c : counts) valid -= c;
    nans = k - valid;
    sum = 0;
    compensation = 0;
    for (double v : lanes) neumaier_add(sum, compensation, v);
    for (; k < n; ++k) {
        if (y[k] != y[k]) {
            ++nans;
            continue;
        }
        neumaier_add(sum, compensation, y[k]);
    }
}

/// Inclusive prefix sums of the four lanes: (a, a+b, a+b+c, a+b+c+d).
ALLAN_TARGET_AVX2 inline __m256d lane_prefix(__m256d v) {
    // shift by one lane: (0, a, b, c); then by two: (0, 0, a, a+b)
    const __m256d s1 = _mm256_blend_pd(_mm256_permute4x64_pd(v, 0x90), _mm256_setzero_pd(), 0x1);
    v = _mm256_add_pd(v, s1);
    const __m256d s2 = _mm256_blend_pd(_mm256_permute4x64_pd(v, 0x40), _mm256_setzero_pd(), 0x3);
    return _mm256_add_pd(v, s2);
}

/// One block of the compensated cumulative sum (phase_series.hpp, cumulative_block): out[k] = off_hi +
/// (off_lo + L_{k+1}) for the block-local running total L of y_j − mean (NaN adding nothing), whose final
/// value is returned in (total_hi, total_lo). L is compensated every eight samples (Neumaier), as the
/// portable loop does every four.
ALLAN_TARGET_AVX2 void cumulative_block_avx2(const double* y, std::int64_t n, double mean, double off_hi,
                                                    double off_lo, double* out, double& total_hi, double& total_lo) {
    const __m256d mu = _mm256_set1_pd(mean), oh = _mm256_set1_pd(off_hi), ol = _mm256_set1_pd(off_lo);
    double hi = 0, lo = 0;
    std::int64_t k = 0;
    for (; k + 8 <= n; k += 8) {
        __m256d v0 = _mm256_loadu_pd(y + k), v1 = _mm256_loadu_pd(y + k + 4);
        v0 = _mm256_and_pd(_mm256_sub_pd(v0, mu), _mm256_cmp_pd(v0, v0, _CMP_ORD_Q));
        v1 = _mm256_and_pd(_mm256_sub_pd(v1, mu), _mm256_cmp_pd(v1, v1, _CMP_ORD_Q));
        const __m256d p0 = lane_prefix(v0);
        const __m256d last0 = _mm256_permute4x64_pd(p0, 0xFF);
        const __m256d p1 = _mm256_add_pd(lane_prefix(v1), last0);
        const __m256d h = _mm256_set1_pd(hi), l = _mm256_set1_pd(lo);
        _mm256_storeu_pd(out + k, _mm256_add_pd(oh, _mm256_add_pd(ol, _mm256_add_pd(h, _mm256_add_pd(l, p0)))));
        _mm256_storeu_pd(out + k + 4, _mm256_add_pd(oh, _mm256_add_pd(ol, _mm256_add_pd(h, _mm256_add_pd(l, p1)))));
        neumaier_add(hi, lo, _mm256_cvtsd_f64(_mm256_permute4x64_pd(p1, 0xFF)));
    }
    for (; k < n; ++k) {
        neumaier_add(hi, lo, y[k] != y[k] ? 0.0 : y[k] - mean);
        out[k] = off_hi + (off_lo + (hi + lo));
    }
    total_hi = hi;
    total_lo = lo;
}

}  // namespace allan::detail::simd


namespace allan::detail {

// The same sums on double with AVX2+FMA: u for eight lanes from loads of p at offsets 0 … Q + 1, the
// lagged products from u of lanes j and j + 1 (two overlapping loads), two accumulators each.
// The Q-th difference of p minus c at j … j + 3 (a lambda would not inherit the target).
template <int Q>
__attribute__((target("avx2,fma"))) inline __m256d shifted_difference4(const double* p, std::int64_t j, __m256d c) {
    __m256d v = _mm256_sub_pd(_mm256_loadu_pd(p + j + Q), c);
    for (int i = 1; i <= Q; ++i) v = _mm256_fmadd_pd(_mm256_set1_pd(difference_weights[Q][i]), _mm256_loadu_pd(p + j + Q - i), v);
    return v;
}

template <int Q>
__attribute__((target("avx2,fma"))) void add_difference_sums_avx2_of(const double* p, std::int64_t count, std::int64_t lagged,
                                                                  double c, Lag1Sums<double>& out) {
    const __m256d shift = _mm256_set1_pd(c);
    __m256d s0 = _mm256_setzero_pd(), s1 = s0, q0 = s0, q1 = s0, r0 = s0, r1 = s0;
    const std::int64_t whole = std::min(count, lagged) / 8 * 8;
    for (std::int64_t j = 0; j < whole; j += 8) {
        const __m256d a0 = shifted_difference4<Q>(p, j, shift), b0 = shifted_difference4<Q>(p, j + 1, shift);
        const __m256d a1 = shifted_difference4<Q>(p, j + 4, shift), b1 = shifted_difference4<Q>(p, j + 5, shift);
        s0 = _mm256_add_pd(s0, a0);
        s1 = _mm256_add_pd(s1, a1);
        q0 = _mm256_fmadd_pd(a0, a0, q0);
        q1 = _mm256_fmadd_pd(a1, a1, q1);
        r0 = _mm256_fmadd_pd(a0, b0, r0);
        r1 = _mm256_fmadd_pd(a1, b1, r1);
    }
    alignas(32) double lane[3][4];
    _mm256_store_pd(lane[0], _mm256_add_pd(s0, s1));
    _mm256_store_pd(lane[1], _mm256_add_pd(q0, q1));
    _mm256_store_pd(lane[2], _mm256_add_pd(r0, r1));
    double sum = (lane[0][0] + lane[0][1]) + (lane[0][2] + lane[0][3]);
    double squares = (lane[1][0] + lane[1][1]) + (lane[1][2] + lane[1][3]);
    double products = (lane[2][0] + lane[2][1]) + (lane[2][2] + lane[2][3]);
    auto one = [&](std::int64_t j) {
        double v = p[j + Q] - c;
        for (int i = 1; i <= Q; ++i) v += difference_weights[Q][i] * p[j + Q - i];
        return v;
    };
    for (std::int64_t j = whole; j < count; ++j) {
        const double a = one(j);
        sum += a;
        squares += a * a;
        if (j < lagged) products += a * one(j + 1);
    }
    out.sum += sum;
    out.squares += squares;
    out.lagged += products;
}

void add_difference_sums_avx2(int q, const double* p, std::int64_t count, std::int64_t lagged, double c,
                              Lag1Sums<double>& out) {
    switch (q) {
        case 0: return add_difference_sums_avx2_of<0>(p, count, lagged, c, out);
        case 1: return add_difference_sums_avx2_of<1>(p, count, lagged, c, out);
        case 2: return add_difference_sums_avx2_of<2>(p, count, lagged, c, out);
        case 3: return add_difference_sums_avx2_of<3>(p, count, lagged, c, out);
        default: return add_difference_sums_avx2_of<4>(p, count, lagged, c, out);
    }
}

__attribute__((target("avx2,fma"))) std::int64_t keep_even_points_avx2(const double* from, std::int64_t points, double* to) {
    const std::int64_t kept = (points + 1) / 2;
    std::int64_t i = 0;
    for (; 2 * i + 16 <= points; i += 8) {
        const __m256d v0 = _mm256_loadu_pd(from + 2 * i), v1 = _mm256_loadu_pd(from + 2 * i + 4);
        const __m256d v2 = _mm256_loadu_pd(from + 2 * i + 8), v3 = _mm256_loadu_pd(from + 2 * i + 12);
        _mm256_storeu_pd(to + i, _mm256_permute4x64_pd(_mm256_unpacklo_pd(v0, v1), 0xD8));  // lanes 0, 2 of each
        _mm256_storeu_pd(to + i + 4, _mm256_permute4x64_pd(_mm256_unpacklo_pd(v2, v3), 0xD8));
    }
    for (; i < kept; ++i) to[i] = from[2 * i];
    return kept;
}

}  // namespace allan::detail
#endif  // ALLAN_SIMD_X86
