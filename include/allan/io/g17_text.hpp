#pragma once
/// @file
/// A double as printf's "%.17g" (17 significant digits: every double reads back exactly), the bytes of
/// std::to_chars(first, last, v, std::chars_format::general, 17) for every double, at several times its
/// speed: `allan simulate` writes its text with it (docs/design.md §4). Header-only; where the compiler has no
/// 128-bit integers or the machine is big-endian, it is std::to_chars itself.

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__) && defined(__x86_64__)
#include <emmintrin.h>
#endif

namespace allan::io {

/// The most characters format_g17 writes: "-1.2345678901234567e-308".
inline constexpr std::size_t g17_max_chars = 24;

namespace detail::g17 {

// The fast path needs 128-bit integers (GCC, Clang) and stores digit words in little-endian byte order.
#if defined(__SIZEOF_INT128__) && defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
#define ALLAN_G17_FAST_PATH 1  // the tests check its parts
__extension__ typedef unsigned __int128 uint128;

// The fast path: normal doubles with 2^-121 <= |v| < 2^54 (about 3.8e-37 to 1.8e16).
//
// Why it is exact (our argument): v = f·2^e with f < 2^53. With k = floor(log10|v|) and s = 16 - k, the
// 17 digits are q = round-half-even(v·10^s) = round-half-even(f·5^s·2^(s+e)). In the range 0 <= s <= 53
// and -(s+e) <= 120, so M = 5^s·2^(120+s+e) is an integer below 2^128 (f·M < 2^180: q < 10^18 below),
// and f·M = v·10^s·2^120 is formed exactly in 192 bits: q is its top bits above bit 120 and the rest
// is the exact remainder, so the rounding (ties to even, as glibc's printf and libstdc++'s to_chars
// round) is exact. M depends on the binary exponent only, through s: one table entry per exponent.
inline constexpr int min_binary_exponent = -121;  // 120 + s + e >= 0
inline constexpr int max_binary_exponent = 53;    // floor(log10 2^53) = 15: s - 1 >= 0 on a retry

/// floor(e·log10 2) for |e| <= 2620 (315653 / 2^20 approximates log10 2; Dragonbox's floor_log10_pow2).
constexpr int floor_log10_pow2(int e) { return (e * 315653) >> 20; }

struct PowersOfFive {
    uint128 value[56] = {};
    constexpr PowersOfFive() {
        uint128 p = 1;
        for (uint128& v : value) {
            v = p;
            p *= 5;
        }
    }
};
inline constexpr PowersOfFive powers_of_five{};

/// M = 5^s·2^(120+s+e) for each binary exponent of the fast path, s = 16 - floor_log10_pow2(exponent).
struct Multipliers {
    uint128 value[max_binary_exponent - min_binary_exponent + 1] = {};
    constexpr Multipliers() {
        for (int exponent = min_binary_exponent; exponent <= max_binary_exponent; ++exponent) {
            const int s = 16 - floor_log10_pow2(exponent), e = exponent - 52;
            value[exponent - min_binary_exponent] = powers_of_five.value[s] << (120 + s + e);
        }
    }
};
inline constexpr Multipliers multipliers{};

inline constexpr std::uint64_t ten_to_16 = 10000000000000000ULL;
inline constexpr std::uint64_t ten_to_17 = 100000000000000000ULL;

/// round-half-even(f·2^exponent·10^s), s = 16 - floor_log10_pow2(exponent), from the table: the fast
/// path's first try.
inline std::uint64_t rounded_from_table(std::uint64_t f, int exponent) {
    const uint128 m = multipliers.value[exponent - min_binary_exponent];
    const uint128 low = static_cast<uint128>(f) * static_cast<std::uint64_t>(m);
    const uint128 upper = static_cast<uint128>(f) * static_cast<std::uint64_t>(m >> 64) + (low >> 64);  // f·M >> 64
    const auto q = static_cast<std::uint64_t>(upper >> 56);                                              // f·M >> 120
    const auto rest = static_cast<std::uint64_t>(upper) & ((std::uint64_t(1) << 56) - 1);  // bits 64..119
    const std::uint64_t half = rest >> 55, beyond_half = (rest << 9) | static_cast<std::uint64_t>(low);
    return q + (half & ((beyond_half != 0) | (q & 1)));
}

/// round-half-even(f·2^e·10^s) for s in [0, 55] and -(s+e) < 128: the retry, with one digit less.
inline std::uint64_t scaled_rounded(std::uint64_t f, int e, int s) {
    const uint128 p5 = powers_of_five.value[s];
    const uint128 low = static_cast<uint128>(f) * static_cast<std::uint64_t>(p5);
    const uint128 high = static_cast<uint128>(f) * static_cast<std::uint64_t>(p5 >> 64);  // 0 for s <= 27
    // The product is high·2^64 + low. A shift above 64 drops the low word into a sticky flag; at most 64,
    // the result (< 10^18) times 2^shift is below 2^124, so the product fits in 128 bits.
    const int r = -(s + e);
    uint128 n;
    int shift;
    bool sticky = false;
    if (r > 64) {
        n = high + (low >> 64);
        shift = r - 64;
        sticky = static_cast<std::uint64_t>(low) != 0;
    } else {
        n = (high << 64) + low;
        shift = r;
    }
    if (shift <= 0) return static_cast<std::uint64_t>(n << -shift);  // an integer already: exact
    // Half an ulp less one, plus one where a tie goes up (q odd) or the dropped bits make it no tie.
    const uint128 odd_or_sticky = ((n >> shift) & 1) | static_cast<uint128>(sticky);
    return static_cast<std::uint64_t>((n + (static_cast<uint128>(1) << (shift - 1)) - 1 + odd_or_sticky) >> shift);
}

/// The 8 decimal digits of x < 10^8 as ASCII in a word, the first in its lowest byte: the two halves of
/// four digits in 32-bit lanes, split into pairs in 16-bit lanes, then into digits in bytes (SWAR; P.
/// Khuong's encode_ten_thousands, in D. Lemire's "Converting integers to fix-digit representations
/// quickly", 2021). 10486/2^20 is 1/100 below 10^4, and 103/2^10 is 1/10 below 100.
inline std::uint64_t eight_digits(std::uint32_t x) {
    const std::uint64_t merged = std::uint64_t(x / 10000) | std::uint64_t(x % 10000) << 32;
    const std::uint64_t hundreds = ((merged * 10486) >> 20) & 0x0000007f0000007f;
    const std::uint64_t pairs = ((merged - 100 * hundreds) << 16) + hundreds;
    const std::uint64_t tens = ((pairs * 103) >> 10) & 0x000f000f000f000f;
    return (tens + ((pairs - 10 * tens) << 8)) | 0x3030303030303030;
}

/// The 16 decimal digits of x < 10^16 as ASCII, the first in the lowest byte of `first8`.
struct SixteenDigits {
    std::uint64_t first8, last8;
};

#if defined(__SSE2__) && defined(__x86_64__)
/// Four groups of four digits, each in four 16-bit lanes as 4·group, divided at once by 1000, 100, 10 and 1
/// (multiply-high by 2^23/1000, 2^19/100, 2^17/10 and 2^15, then by 2^7, 2^11, 2^13, 2^15); less ten times
/// the lane before, a digit per lane (W. Muła's SSE2 conversion, as in M. Yip's itoa-benchmark, u64toa_sse2).
inline SixteenDigits sixteen_digits(std::uint64_t x) {
    const auto high = static_cast<std::uint32_t>(x / 100000000), low = static_cast<std::uint32_t>(x % 100000000);
    const std::uint64_t groups = std::uint64_t(high / 10000) | std::uint64_t(high % 10000) << 16 | std::uint64_t(low / 10000) << 32 |
                                 std::uint64_t(low % 10000) << 48;
    const __m128i packed = _mm_cvtsi64_si128(static_cast<long long>(groups << 2));  // 4·group < 2^16
    const __m128i times_four = _mm_unpacklo_epi16(packed, packed);
    const __m128i reciprocals = _mm_set_epi16(-32768, 13108, 5243, 8389, -32768, 13108, 5243, 8389);
    const __m128i shifts = _mm_set_epi16(-32768, 1 << 13, 1 << 11, 1 << 7, -32768, 1 << 13, 1 << 11, 1 << 7);
    const auto digits = [&](__m128i replicated) {
        const __m128i quotients = _mm_mulhi_epu16(_mm_mulhi_epu16(replicated, reciprocals), shifts);  // g/1000, g/100, g/10, g
        return _mm_sub_epi16(quotients, _mm_slli_epi64(_mm_mullo_epi16(quotients, _mm_set1_epi16(10)), 16));
    };
    const __m128i bytes = _mm_add_epi8(_mm_packus_epi16(digits(_mm_unpacklo_epi32(times_four, times_four)),
                                                        digits(_mm_unpackhi_epi32(times_four, times_four))),
                                       _mm_set1_epi8('0'));
    return {static_cast<std::uint64_t>(_mm_cvtsi128_si64(bytes)), static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_unpackhi_epi64(bytes, bytes)))};
}
#else
inline SixteenDigits sixteen_digits(std::uint64_t x) {
    return {eight_digits(static_cast<std::uint32_t>(x / 100000000)), eight_digits(static_cast<std::uint32_t>(x % 100000000))};
}
#endif

/// For whole = 1 .. 15 digits before the point: `before`, the mask of their bytes, and `point`, '.' in
/// the byte after them.
struct PointMasks {
    uint128 before[16] = {}, point[16] = {};
    constexpr PointMasks() {
        for (int whole = 1; whole < 16; ++whole) {
            before[whole] = (static_cast<uint128>(1) << (8 * whole)) - 1;
            point[whole] = static_cast<uint128>('.') << (8 * whole);
        }
    }
};
inline constexpr PointMasks point_masks{};

inline void store(char* p, std::uint64_t word) { std::memcpy(p, &word, sizeof word); }
inline void store(char* p, uint128 word) { std::memcpy(p, &word, sizeof word); }
#endif

}  // namespace detail::g17

/// Writes `v` as printf's "%.17g" would, without its locale and format parsing: exactly the bytes of
/// std::to_chars(out, out + g17_max_chars, v, std::chars_format::general, 17), and returns their end.
/// `out` must have room for g17_max_chars characters; no terminating NUL is written.
inline char* format_g17(char* out, double v) {
#if defined(ALLAN_G17_FAST_PATH)
    namespace g = detail::g17;
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    const int exponent = static_cast<int>((bits >> 52) & 0x7ff) - 1023;  // floor(log2 |v|) for a normal v
    if (exponent >= g::min_binary_exponent && exponent <= g::max_binary_exponent) {
        const std::uint64_t f = (bits & ((std::uint64_t(1) << 52) - 1)) | (std::uint64_t(1) << 52);
        const int e = exponent - 52;
        // k <= floor(log10 |v|) <= k + 1 (10^k <= 2^exponent <= |v| < 2^(exponent+1) < 2·10^(k+1)), so
        // q >= 10^16. q >= 10^17 means the decimal exponent is k + 1, or k and a carry into the next decade
        // (9.99...995 rounding up to 10^17); either way the retry with one digit less gives q < 10^17
        // (10^16 for the carry), as |v| < 2·10^(k+1) cannot round up to 10^(k+2).
        int k = g::floor_log10_pow2(exponent);
        std::uint64_t q = g::rounded_from_table(f, exponent);
        if (q >= g::ten_to_17) q = g::scaled_rounded(f, e, 16 - ++k);
        // The 17 digits in registers (no store and reload of a digit buffer): `first`, then 8 in each word.
        const std::uint64_t rest = q % g::ten_to_16;
        const auto first = static_cast<char>('0' + q / g::ten_to_16);
        const g::SixteenDigits sixteen = g::sixteen_digits(rest);
        const std::uint64_t middle = sixteen.first8, last = sixteen.last8;
        // Significant digits without the trailing zeros (%g without '#' drops them): the zero digits at
        // the top of a word, where the digit values are its bytes less '0'.
        constexpr std::uint64_t zeros = 0x3030303030303030;
        const int n = (last ^ zeros) != 0     ? 17 - __builtin_clzll(last ^ zeros) / 8
                      : (middle ^ zeros) != 0 ? 9 - __builtin_clzll(middle ^ zeros) / 8
                                              : 1;

        // %g's layout (C11 7.21.6.1p8; C++17 [charconv.to.chars]): with P = 17 and decimal exponent X = k,
        // fixed notation when -4 <= X < P, else d.ddde-XX; here X < 17 and X >= -37 (two exponent digits).
        char* p = out;
        *p = '-';
        p += bits >> 63;  // without a branch: the sign of noise is a coin toss
        if (k >= 0) {
            // The digits 0..15 in one 128-bit word, a point after the first k + 1 of them, digit 16 after.
            const int whole = k + 1;
            const auto digits = static_cast<g::uint128>(static_cast<unsigned char>(first)) | static_cast<g::uint128>(middle) << 8 |
                                static_cast<g::uint128>(last) << 72;
            const auto sixteenth = static_cast<char>(last >> 56);
            if (whole <= 15) {
                const g::uint128 before = g::point_masks.before[whole];
                g::store(p, (digits & before) | g::point_masks.point[whole] | (digits & ~before) << 8);
                p[16] = static_cast<char>(digits >> 120);
                p[17] = sixteenth;
            } else {
                g::store(p, digits);
                p[16] = whole == 16 ? '.' : sixteenth;
                p[17] = sixteenth;
            }
            return p + (n > whole ? n + 1 : whole);
        }
        if (k >= -4) {
            g::store(p, std::uint64_t(0x3030303030302e30));  // "0.000000"
            p += 1 - k;  // "0." and -k - 1 zeros
            p[0] = first;
            g::store(p + 1, middle);
            g::store(p + 9, last);
            return p + n;
        }
        p[0] = first;
        p[1] = '.';
        g::store(p + 2, middle);
        g::store(p + 10, last);
        p += n > 1 ? n + 1 : 1;
        p[0] = 'e';
        p[1] = '-';
        p[2] = static_cast<char>('0' + -k / 10);
        p[3] = static_cast<char>('0' + -k % 10);
        return p + 4;
    }
#endif
    // Zero, subnormals, |v| >= 2^54 or < 2^-121, infinities and NaN: rare in a series.
    return std::to_chars(out, out + g17_max_chars, v, std::chars_format::general, 17).ptr;
}

}  // namespace allan::io
