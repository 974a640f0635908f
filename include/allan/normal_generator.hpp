#pragma once
/// @file
/// Standard normal deviates reproducible on every platform (docs/design.md §2), for a caller's own
/// Monte Carlo (a filter's truth noise, say) as for the simulator: raw 64-bit words of std::mt19937_64
/// (fully specified by the standard), turned into normals by Boost.Random's ziggurat (Marsaglia & Tsang
/// 2000, with Boost's 128-layer tables), never by std::normal_distribution, whose algorithm each standard
/// library chooses. One word makes a deviate in about 97 % of draws (8 bits pick the layer and sign, 56 the
/// abscissa); only the rare wedge and tail draws call exp or log, so the deviates are the same wherever the
/// C library's exp and log agree to the last bit at the rejection test (always, in practice).
///
/// The engine's words are made 312 at a time into a buffer (detail/mt19937_64_blocks.hpp, bitwise
/// std::mt19937_64's), and fill() runs the ziggurat's one-word fast path over them in a tight loop; a
/// wedge or tail draw is handed to Boost's own code (compiled in liballan), reading the same buffer.
/// Every deviate, from fill(), operator() or uniform() in any interleaving, is the one that
/// boost::random::normal_distribution<double> would return from a plain std::mt19937_64 of the same seed.

#include <allan/detail/mt19937_64_blocks.hpp>

#include <array>
#include <cstddef>
#include <cstdint>

namespace allan {

/// SplitMix64 (Steele, Lea & Flood 2014): decorrelated seeds for independent streams, e.g.
/// NormalGenerator(split_mix64(seed + k)) for the k-th of several.
inline std::uint64_t split_mix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

/// One reproducible stream of standard normal deviates (and uniforms) from a 64-bit seed.
class NormalGenerator {
public:
    explicit NormalGenerator(std::uint64_t seed);

    /// Uniform in (0, 1), 53 random bits of one word.
    double uniform() { return (static_cast<double>(next_word() >> 11) + 0.5) * 0x1.0p-53; }

    /// A standard normal deviate.
    double operator()() {
        if (next_ == kWords) refill();
        double x;
        if (ziggurat_fast_path(words_[next_], x)) {
            ++next_;
            return x;
        }
        return rare_path();
    }

    /// The next n standard normal deviates of the stream, into out[0 … n): the values n calls of
    /// operator() would return.
    void fill(double* out, std::size_t n);

private:
    static constexpr std::size_t kWords = detail::Mt19937_64Blocks::block;  // engine words made at a time (2.4 KiB)

    std::uint64_t next_word() {
        if (next_ == kWords) refill();
        return words_[next_++];
    }

    void refill() {
        bits_.generate(words_.data());
        next_ = 0;
    }

    /// Boost's unit_normal_distribution on one word, when it accepts at once (boost/random/
    /// normal_distribution.hpp; boost/random/detail/int_float_pair.hpp, generate_int_float_pair<double, 8>
    /// for a 64-bit engine): bits 0–7 are the sign (bit 0) and the layer, the abscissa is bits 8–63 with
    /// bit 11 cleared (its "zero out unused bits"), rounded to double, times 2^-56.
    bool ziggurat_fast_path(std::uint64_t word, double& out) const {
        const std::size_t layer = (word & 255) >> 1;
        const double x = static_cast<double>((word & ~(std::uint64_t(1) << 11)) >> 8) * 0x1.0p-56 * table_x_[layer];
        if (!(x < table_x_[layer + 1])) return false;
        static constexpr double sign[2] = {-1.0, 1.0};  // Boost's (i & 1)·2 − 1, from a table: no branch
        out = x * sign[word & 1] + 0.0;  // normal_distribution returns x·σ + μ (σ = 1, μ = 0): −0 becomes +0
        return true;
    }

    /// A draw that the fast path rejects: Boost's own algorithm from the same (unconsumed) word on, so the
    /// wedge's uniform and the tail's exponentials take the same words and give the same value.
    double rare_path();

    detail::Mt19937_64Blocks bits_;
    std::array<std::uint64_t, kWords> words_{};  // made but not yet consumed from words_[next_] on: state
    std::size_t next_ = kWords;
    const double* table_x_;  // Boost's ziggurat abscissae (normal_table<double>::table_x, 129 values)
};

}  // namespace allan
