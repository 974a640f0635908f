#pragma once
/// @file
/// The hot loops of OnlineAllan (online_allan.hpp), on blocks of a level's phase buffer:
///
/// - chain_squared_differences: the Allan terms of a chain of cluster sizes m, 2m, 4m, … (the octave grid)
///   in one pass. Anchored at the term's last point k, d = (x_k − 2x_{k−m}) + x_{k−2m}, so x_{k−2m} is
///   also the middle point of the term at 2m: G sizes read G + 2 streams instead of 3G.
/// - lag1_block_sums: the three difference series of the lag-1 noise identification (online_lag1.hpp)
///   and their Σv, Σv², Σv_{p−1}v_p, computed on the fly from the decimated phase in one pass.
///
/// One body each, written with GCC/Clang vector types, compiled twice: for the baseline (portable) and,
/// on x86-64, for AVX2+FMA (simd.hpp's dispatch; the AVX-512 path takes the AVX2 one). Other compilers
/// get a plain scalar loop. The paths differ only in rounding (fused multiply-adds, lane order).

#include <allan/simd.hpp>

#include <cstdint>
#include <cstring>

namespace allan::detail {

/// The most sizes one chain_squared_differences call takes (accumulators stay in registers).
constexpr int max_chain = 8;

/// Σv, Σv², Σv_{p−1}v_p of the three series (v = w − shift) of one lag1_block_sums call.
struct Lag1Block {
    double sum[3] = {0, 0, 0}, squares[3] = {0, 0, 0}, products[3] = {0, 0, 0};
};

namespace online_kernel {

// The scalar forms, for the tails of the vector loops and for compilers without vector types.
inline double chain_tail(const double* x, std::int64_t lag, std::int64_t from, std::int64_t count) {
    double s = 0;
    for (const double *p = x + from, *end = x + count; p < end; ++p) {
        const double d = (p[0] - 2.0 * p[-lag]) + p[-2 * lag];
        s += d * d;
    }
    return s;
}

template <int Lowest>
inline void lag1_tail(const double* u, std::int64_t from, std::int64_t count, const double* shift, Lag1Block& out) {
    for (const double *e = u + from, *end = u + count; e < end; ++e) {  // pointers: GCC 12 misreads the indices
        const double d10 = e[0] - e[-1], d11 = e[-1] - e[-2], d12 = e[-2] - e[-3];
        const double d20 = d10 - d11, d21 = d11 - d12;
        double now[3], before[3];
        if constexpr (Lowest == 0) {
            now[0] = e[0], before[0] = e[-1], now[1] = d10, before[1] = d11, now[2] = d20, before[2] = d21;
        } else {
            const double d13 = e[-3] - e[-4], d22 = d12 - d13;
            now[0] = d10, before[0] = d11, now[1] = d20, before[1] = d21, now[2] = d20 - d21, before[2] = d21 - d22;
        }
        for (int q = 0; q < 3; ++q) {
            const double a = now[q] - shift[q], b = before[q] - shift[q];
            out.sum[q] += a;
            out.squares[q] += a * a;
            out.products[q] += b * a;
        }
    }
}

#if defined(__GNUC__) || defined(__clang__)
#define ALLAN_ONLINE_VECTORS 1
typedef double Lanes __attribute__((vector_size(32)));  // four doubles; two SSE2 registers on the baseline

#define ALLAN_ALWAYS_INLINE inline __attribute__((always_inline))

// Vectors pass by reference only: by value, a 32-byte vector changes the baseline ABI (GCC's -Wpsabi).
#define ALLAN_LOAD(v, p) std::memcpy(&(v), (p), sizeof(Lanes))

ALLAN_ALWAYS_INLINE double lane_sum(const Lanes& v) { return (v[0] + v[2]) + (v[1] + v[3]); }

// out[g] = Σ_{j<count} ((x[j] − 2x[j−2^g m]) + x[j−2^{g+1} m])², x anchored at the terms' last points.
template <int G>
ALLAN_ALWAYS_INLINE void chain_body(const double* x, std::int64_t m, std::int64_t count, double* out) {
    Lanes acc[static_cast<std::size_t>(G)];
    for (int g = 0; g < G; ++g) acc[g] = Lanes{0, 0, 0, 0};
    const Lanes two = {2, 2, 2, 2};
    std::int64_t j = 0;
    for (; j + 4 <= count; j += 4) {
        Lanes end, mid;
        ALLAN_LOAD(end, x + j);
        ALLAN_LOAD(mid, x + j - m);
        for (int g = 0; g < G; ++g) {
            Lanes start;
            ALLAN_LOAD(start, x + j - (m << (g + 1)));
            const Lanes d = (end - two * mid) + start;
            acc[g] += d * d;
            mid = start;
        }
    }
    for (int g = 0; g < G; ++g) out[g] = lane_sum(acc[g]) + chain_tail(x, m << g, j, count);
}

// Orders Lowest … Lowest + 2 of the successive differences of u at p and p − 1, for p in [from, count)
// (from >= 4: u[p − 4] is read), shifted, summed.
template <int Lowest>
ALLAN_ALWAYS_INLINE void lag1_body(const double* u, std::int64_t from, std::int64_t count, const double* shift,
                                   Lag1Block& out) {
    Lanes s[3], sum[3], sq[3], pr[3];
    for (int q = 0; q < 3; ++q) {
        s[q] = Lanes{shift[q], shift[q], shift[q], shift[q]};
        sum[q] = sq[q] = pr[q] = Lanes{0, 0, 0, 0};
    }
    auto add = [&](int q, const Lanes& now, const Lanes& before) {
        const Lanes a = now - s[q], b = before - s[q];
        sum[q] += a;
        sq[q] += a * a;
        pr[q] += b * a;
    };
    std::int64_t p = from;
    for (; p + 4 <= count; p += 4) {
        Lanes a0, a1, a2, a3;
        ALLAN_LOAD(a0, u + p);
        ALLAN_LOAD(a1, u + p - 1);
        ALLAN_LOAD(a2, u + p - 2);
        ALLAN_LOAD(a3, u + p - 3);
        const Lanes d10 = a0 - a1, d11 = a1 - a2, d12 = a2 - a3;  // first differences at p, p−1, p−2
        const Lanes d20 = d10 - d11, d21 = d11 - d12;              // second at p, p−1
        if constexpr (Lowest == 0) {
            add(0, a0, a1);
            add(1, d10, d11);
            add(2, d20, d21);
        } else {
            Lanes a4;
            ALLAN_LOAD(a4, u + p - 4);
            const Lanes d13 = a3 - a4, d22 = d12 - d13, d30 = d20 - d21, d31 = d21 - d22;
            add(0, d10, d11);
            add(1, d20, d21);
            add(2, d30, d31);
        }
    }
    for (int q = 0; q < 3; ++q) {
        out.sum[q] = lane_sum(sum[q]);
        out.squares[q] = lane_sum(sq[q]);
        out.products[q] = lane_sum(pr[q]);
    }
    lag1_tail<Lowest>(u, p, count, shift, out);
}

template <int G>
inline void chain_portable(const double* x, std::int64_t m, std::int64_t count, double* out) {
    chain_body<G>(x, m, count, out);
}

template <int Lowest>
inline void lag1_portable(const double* u, std::int64_t from, std::int64_t count, const double* shift, Lag1Block& out) {
    lag1_body<Lowest>(u, from, count, shift, out);
}

#if ALLAN_SIMD_X86
template <int G>
__attribute__((target("avx2,fma"))) inline void chain_avx2(const double* x, std::int64_t m, std::int64_t count, double* out) {
    chain_body<G>(x, m, count, out);
}

template <int Lowest>
__attribute__((target("avx2,fma"))) inline void lag1_avx2(const double* u, std::int64_t from, std::int64_t count,
                                                          const double* shift, Lag1Block& out) {
    lag1_body<Lowest>(u, from, count, shift, out);
}
#endif

template <int G>
inline void chain(const double* x, std::int64_t m, std::int64_t count, double* out) {
#if ALLAN_SIMD_X86
    if (simd_path() != SimdPath::portable) return chain_avx2<G>(x, m, count, out);
#endif
    chain_portable<G>(x, m, count, out);
}

#else  // neither GCC nor Clang: the plain loops

template <int G>
inline void chain(const double* x, std::int64_t m, std::int64_t count, double* out) {
    for (int g = 0; g < G; ++g) out[g] = chain_tail(x, m << g, 0, count);
}

#endif

}  // namespace online_kernel

/// out[g] = Σ_{j<count} (x[j] − 2x[j − 2^g·m] + x[j − 2^{g+1}·m])² for g < size (1 <= size <= max_chain):
/// the overlapping Allan terms (NIST SP 1065 eq. 11) of the sizes m, 2m, …, 2^{size−1}m whose last point
/// is x[j]. x[−2^size·m] must be readable.
inline void chain_squared_differences(const double* x, std::int64_t m, int size, std::int64_t count, double* out) {
    switch (size) {
        case 1: return online_kernel::chain<1>(x, m, count, out);
        case 2: return online_kernel::chain<2>(x, m, count, out);
        case 3: return online_kernel::chain<3>(x, m, count, out);
        case 4: return online_kernel::chain<4>(x, m, count, out);
        case 5: return online_kernel::chain<5>(x, m, count, out);
        case 6: return online_kernel::chain<6>(x, m, count, out);
        case 7: return online_kernel::chain<7>(x, m, count, out);
        default: return online_kernel::chain<8>(x, m, count, out);
    }
}

/// For p in [from, count), from >= 4: the successive differences of u of orders `lowest`, lowest + 1,
/// lowest + 2 (lowest 0 or 1) at p, each less its shift, and their sums, squares and products with the
/// value at p − 1 (Riley & Greenhall 2004's lag-1 sums, as online_lag1.hpp keeps them). u has no NaN.
inline void lag1_block_sums(const double* u, std::int64_t from, std::int64_t count, int lowest, const double* shift,
                            Lag1Block& out) {
#if ALLAN_ONLINE_VECTORS
#if ALLAN_SIMD_X86
    if (simd_path() != SimdPath::portable) {
        if (lowest == 0) return online_kernel::lag1_avx2<0>(u, from, count, shift, out);
        return online_kernel::lag1_avx2<1>(u, from, count, shift, out);
    }
#endif
    if (lowest == 0) return online_kernel::lag1_portable<0>(u, from, count, shift, out);
    online_kernel::lag1_portable<1>(u, from, count, shift, out);
#else
    out = Lag1Block{};
    if (lowest == 0) return online_kernel::lag1_tail<0>(u, from, count, shift, out);
    online_kernel::lag1_tail<1>(u, from, count, shift, out);
#endif
}

}  // namespace allan::detail
