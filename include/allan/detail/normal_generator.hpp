#pragma once
/// @file
/// Standard normal deviates reproducible on every platform (DESIGN §2): raw 64-bit words of
/// std::mt19937_64 (fully specified by the standard), turned into normals by Boost.Random's ziggurat
/// (Marsaglia & Tsang 2000, with Boost's 128-layer tables: header-only, the tables are constants), never by
/// std::normal_distribution, whose algorithm each standard library chooses. One word makes a deviate in
/// about 99 % of draws (8 bits pick the layer and sign, 56 the abscissa); only the rare wedge and tail
/// draws call exp or log, so the deviates are the same wherever the C library's exp and log agree to the
/// last bit at the rejection test (always, in practice).

#include <boost/random/normal_distribution.hpp>

#include <cstdint>
#include <random>

namespace allan::detail {

/// SplitMix64 (Steele, Lea & Flood 2014): decorrelated seeds for the independent streams of a model.
inline std::uint64_t split_mix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

class NormalGenerator {
public:
    explicit NormalGenerator(std::uint64_t seed) : bits_(seed) {}

    /// Uniform in (0, 1), 53 random bits.
    double uniform() { return (static_cast<double>(bits_() >> 11) + 0.5) * 0x1.0p-53; }

    /// A standard normal deviate.
    double operator()() { return normal_(bits_); }

private:
    std::mt19937_64 bits_;
    boost::random::normal_distribution<double> normal_;  // mean 0, sd 1: the ziggurat's own deviate
};

}  // namespace allan::detail
