// The compiled parts of <allan/normal_generator.hpp> and <allan/detail/mt19937_64_blocks.hpp>: the engine's
// block generation (portable and AVX2; no user of the headers parses <immintrin.h>) and the ziggurat's rare
// wedge and tail draws, which run Boost.Random's own code (Boost stays private to liballan).

#include <allan/detail/mt19937_64_blocks.hpp>
#include <allan/normal_generator.hpp>
#include <allan/simd.hpp>

#include <boost/random/normal_distribution.hpp>

#if ALLAN_SIMD_X86
#include <immintrin.h>
#endif

#include <cstddef>
#include <cstdint>

namespace allan {
namespace detail {
namespace {

// std::mt19937_64's parameters ([rand.predef]/2): m = 156, r = 31, a, u = 29, d, s = 17, b, t = 37, c, l = 43.
constexpr std::size_t block = Mt19937_64Blocks::block;
constexpr std::size_t shift = 156;
constexpr std::uint64_t upper_mask = ~((std::uint64_t(1) << 31) - 1), matrix_a = 0xb5026f5aa96619e9ULL;
constexpr std::uint64_t temper_d = 0x5555555555555555ULL, temper_b = 0x71d67fffeda60000ULL, temper_c = 0xfff7eee000000000ULL;

std::uint64_t twist(std::uint64_t current, std::uint64_t next, std::uint64_t far) {
    const std::uint64_t y = (current & upper_mask) | (next & ~upper_mask);
    return far ^ (y >> 1) ^ ((std::uint64_t(0) - (y & 1)) & matrix_a);
}

std::uint64_t temper(std::uint64_t z) {
    z ^= (z >> 29) & temper_d;
    z ^= (z << 17) & temper_b;
    z ^= (z << 37) & temper_c;
    return z ^ (z >> 43);
}

// The two passes of one block (the recurrence in place, then the tempering); both paths give the same words.
void generate_portable(std::uint64_t* x, std::uint64_t* out) {
    for (std::size_t i = 0; i < block - shift; ++i) x[i] = twist(x[i], x[i + 1], x[i + shift]);
    for (std::size_t i = block - shift; i < block - 1; ++i) x[i] = twist(x[i], x[i + 1], x[i + shift - block]);
    x[block - 1] = twist(x[block - 1], x[0], x[shift - 1]);
    for (std::size_t i = 0; i < block; ++i) out[i] = temper(x[i]);
}

#if ALLAN_SIMD_X86
// x[i … i+4) from x[i … i+5) and x[far … far+4): four steps of the recurrence.
__attribute__((target("avx2"))) void twist4(std::uint64_t* x, std::size_t i, std::size_t far) {
    const __m256i lo = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(x + i));
    const __m256i hi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(x + i + 1));
    const __m256i f = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(x + far));
    const __m256i y = _mm256_or_si256(_mm256_and_si256(lo, _mm256_set1_epi64x(static_cast<long long>(upper_mask))),
                                      _mm256_andnot_si256(_mm256_set1_epi64x(static_cast<long long>(upper_mask)), hi));
    const __m256i odd = _mm256_sub_epi64(_mm256_setzero_si256(), _mm256_and_si256(y, _mm256_set1_epi64x(1)));  // all ones where y is odd
    const __m256i a = _mm256_and_si256(odd, _mm256_set1_epi64x(static_cast<long long>(matrix_a)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(x + i), _mm256_xor_si256(_mm256_xor_si256(f, _mm256_srli_epi64(y, 1)), a));
}

__attribute__((target("avx2"))) void generate_avx2(std::uint64_t* x, std::uint64_t* out) {
    // i < 156 reads the old x[i + 156]; from 156 on the new x[i − 156], written 156 words before.
    std::size_t i = 0;
    for (; i < block - shift; i += 4) twist4(x, i, i + shift);
    for (; i + 4 < block; i += 4) twist4(x, i, i - shift);  // x[i + 4] is read before it is written
    for (; i < block - 1; ++i) x[i] = twist(x[i], x[i + 1], x[i - shift]);
    x[block - 1] = twist(x[block - 1], x[0], x[shift - 1]);
    const __m256i b = _mm256_set1_epi64x(static_cast<long long>(temper_b)), c = _mm256_set1_epi64x(static_cast<long long>(temper_c));
    const __m256i d = _mm256_set1_epi64x(static_cast<long long>(temper_d));
    for (std::size_t j = 0; j < block; j += 4) {
        __m256i z = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(x + j));
        z = _mm256_xor_si256(z, _mm256_and_si256(_mm256_srli_epi64(z, 29), d));
        z = _mm256_xor_si256(z, _mm256_and_si256(_mm256_slli_epi64(z, 17), b));
        z = _mm256_xor_si256(z, _mm256_and_si256(_mm256_slli_epi64(z, 37), c));
        z = _mm256_xor_si256(z, _mm256_srli_epi64(z, 43));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + j), z);
    }
}
#endif

}  // namespace

void Mt19937_64Blocks::generate(std::uint64_t* out) {
#if ALLAN_SIMD_X86
    if (simd_path() != SimdPath::portable) return generate_avx2(state_, out);
#endif
    generate_portable(state_, out);
}

}  // namespace detail

NormalGenerator::NormalGenerator(std::uint64_t seed) : bits_(seed), table_x_(boost::random::detail::normal_table<double>::table_x) {}

void NormalGenerator::fill(double* out, std::size_t n) {
    while (n > 0) {
        if (next_ == kWords) refill();
        const std::size_t available = n < kWords - next_ ? n : kWords - next_;
        const std::uint64_t* words = words_.data() + next_;
        std::size_t k = 0;
        for (double x; k < available && ziggurat_fast_path(words[k], x); ++k) out[k] = x;
        next_ += k, out += k, n -= k;
        if (k < available) *out++ = rare_path(), --n;  // 2.8 % of draws (1 − mean of x[i+1]/x[i]): a wedge or the tail
    }
}

namespace {

/// The engine Boost's code draws from on the rare paths: the generator's buffered stream of words.
template <class NextWord>
struct BufferedWords {
    using result_type = std::uint64_t;
    static constexpr result_type min() { return 0; }
    static constexpr result_type max() { return ~result_type(0); }
    result_type operator()() { return next_word(); }
    NextWord next_word;
};

}  // namespace

double NormalGenerator::rare_path() {
    auto next = [this] { return next_word(); };
    BufferedWords<decltype(next)> words{next};
    boost::random::normal_distribution<double> normal;  // mean 0, sd 1: only parameters, no state between draws
    return normal(words);
}

}  // namespace allan
