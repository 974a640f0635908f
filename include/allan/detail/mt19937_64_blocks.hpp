#pragma once
/// @file
/// std::mt19937_64's words, 312 at a time: the same seeding, recurrence and tempering (C++17
/// [rand.eng.mers]; Matsumoto & Nishimura 1998; Nishimura 2000 for the 64-bit parameters), so the words
/// are bitwise those of std::mt19937_64, but each block of 312 is made in two passes over the state (the
/// recurrence, then the tempering) that run 4 words at a time on AVX2 (simd.hpp's dispatch; the
/// portable loops are plain C++), both compiled in src/core/normal_generator.cpp. libstdc++'s engine makes them one word per call, scalar.

#include <cstddef>
#include <cstdint>

namespace allan::detail {

class Mt19937_64Blocks {
public:
    static constexpr std::size_t block = 312;  // n, the state's length in words

    /// As std::mt19937_64(seed) ([rand.eng.mers]/9: x_i = f·(x_{i−1} ⊕ (x_{i−1} >> 62)) + i).
    explicit Mt19937_64Blocks(std::uint64_t seed) {
        state_[0] = seed;
        for (std::size_t i = 1; i < block; ++i)
            state_[i] = 6364136223846793005ULL * (state_[i - 1] ^ (state_[i - 1] >> 62)) + static_cast<std::uint64_t>(i);
    }

    /// The next 312 words of the stream into out[0 … 312), on the path simd_path() selects.
    void generate(std::uint64_t* out);

private:
    std::uint64_t state_[block];
};

}  // namespace allan::detail
