#pragma once
/// @file
/// The resolution of a series: whether its values are quantised (rounded to multiples of a step, as an
/// RTK receiver's NMEA heights are to 0.1 m), and the step. A model fitted to such a series is partly a
/// model of the rounding, which adds a variance of q²/12 (Widrow & Kollár 2008, ch. 4, for a step q
/// finer than the signal's spread); the commands report the step and let the automatic fit try `quant`.
///
/// The rule (detect_resolution), on the finite values only:
/// 1. *Levels.* The sorted values, with neighbours closer than 1e-4·sd merged into one level (so that the
///    float jitter of a geodetic transform, ~1e-9 m on a 0.1 m step, does not split a level).
/// 2. *Few levels.* Two levels over ten samples or more are a quantised series, whatever its values:
///    nothing continuous repeats two values only.
/// 3. *A lattice.* With three levels or more, every gap between neighbouring levels must be a whole
///    multiple k·q (within 0.5 % of q) of one step q, read as the span of the levels over Σk with k from
///    the smallest gap. For a continuous series the ratio of a gap to the smallest one has an evenly
///    spread fraction, so each gap passes by chance with probability 0.01 and D levels with about
///    0.01^(D−2): never for noise (D ≈ N), nor for a series whose long static stretch repeats one value
///    (the rest are continuous) or that holds each value for many samples (each level continuous).
/// 4. *A step that matters.* The step must be at least 0.05 sd: the data's 10-digit printout is a
///    lattice too, but its q²/12 is nothing against the variance. The rule thus never judges a lattice
///    whose tolerance (0.5 % of q) the merging (1e-4 sd) could fill.
/// Scale invariant: multiplying the series by any k multiplies the step by |k| and changes nothing else.

#include <allan/parallel.hpp>
#include <allan/series_view.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace allan {

/// What detect_resolution found.
struct Resolution {
    double quantum = 0;         ///< the step, in the data's unit; 0 when the series is not quantised
    std::int64_t levels = 0;    ///< distinct values (float jitter merged)
    std::int64_t samples = 0;   ///< finite values examined
    bool detected() const { return quantum > 0; }
};

namespace detail::resolution {

constexpr double merge_fraction = 1e-4;        ///< of the sd: closer values are one level
constexpr double lattice_tolerance = 5e-3;     ///< of the step: how near a whole multiple a gap must be
constexpr double significant_fraction = 0.05;  ///< of the sd: the smallest step reported
constexpr std::int64_t min_samples = 10;       ///< fewer finite values say nothing

/// The first value of each level of the sorted values `v`, neighbours within `merge` joined.
std::vector<double> levels(const std::vector<double>& v, double merge);

/// The step q of which every gap between the levels is a whole multiple (rule 3), or 0 when none is;
/// `jitter` is the float error a level may carry.
double lattice_step(const std::vector<double>& level, double jitter);


/// The levels of the finite values of x without sorting them (rule 1), when that is cheap: buckets of
/// half the merge distance keep each one's smallest and largest value; no level can break inside a
/// bucket, so joining neighbouring buckets whose gap is at most `merge` gives the sorted rule's levels
/// exactly. Empty when the buckets would outnumber half the samples (the caller sorts instead).
/// Large series fill one set of buckets per thread over fixed slices of the samples, then take the
/// extremes across sets: minima and maxima are exact, so the levels do not depend on the thread count.
template <class Derived>
std::vector<double> bucketed_levels(const Eigen::DenseBase<Derived>& x, std::int64_t samples, double low, double high,
                                    double merge) {
    struct Extremes {
        double smallest = std::numeric_limits<double>::infinity(), largest = -std::numeric_limits<double>::infinity();
    };
    const double width = merge / 2;
    const double span = (high - low) / width;
    if (!(span < static_cast<double>(samples) / 2)) return {};
    const auto buckets = static_cast<std::size_t>(span) + 1;
    // One set of buckets per thread while the sets stay small (16 MiB each), the samples cut in slices.
    const std::int64_t n = x.size();
    const std::int64_t sets = buckets <= (std::size_t(1) << 20) && n >= (std::int64_t(1) << 20)
                                  ? std::max<std::int64_t>(1, std::min<std::int64_t>(threads(), 4))
                                  : 1;
    std::vector<std::vector<Extremes>> set(static_cast<std::size_t>(sets));
    // A product for the quotient: a bucket may then span a few ulps more than `width`, and the join of
    // neighbours works on the values themselves, so the levels are still exact.
    const double per_width = 1 / width;
    const auto last = static_cast<std::int64_t>(buckets - 1);
    parallel_for(sets, [&](std::int64_t t) {
        std::vector<Extremes>& bucket = set[static_cast<std::size_t>(t)];
        bucket.resize(buckets);
        for (Eigen::Index i = n * t / sets, end = n * (t + 1) / sets; i < end; ++i) {
            const auto value = static_cast<double>(x.derived().coeff(i));
            if (!std::isfinite(value)) continue;
            // value >= low: the signed conversion is exact and, unlike the unsigned one, one instruction.
            Extremes& e = bucket[static_cast<std::size_t>(std::min(last, static_cast<std::int64_t>((value - low) * per_width)))];
            e.smallest = std::min(e.smallest, value);
            e.largest = std::max(e.largest, value);
        }
    }, 1);
    std::vector<double> level;
    double previous = 0;
    for (std::size_t b = 0; b < buckets; ++b) {
        Extremes e = set[0][b];
        for (std::size_t t = 1; t < set.size(); ++t) {
            e.smallest = std::min(e.smallest, set[t][b].smallest);
            e.largest = std::max(e.largest, set[t][b].largest);
        }
        if (!(e.smallest <= e.largest)) continue;  // empty
        if (level.empty() || e.smallest - previous > merge) level.push_back(e.smallest);
        previous = e.largest;
    }
    return level;
}

/// Count, extremes and the sums Σ(v − c), Σ(v − c)² about the first finite value c of a slice.
struct Moments {
    std::int64_t count = 0;
    double shift = 0, sum = 0, squares = 0;
    double low = std::numeric_limits<double>::infinity(), high = -std::numeric_limits<double>::infinity();
};

template <class Derived>
Moments moments(const Eigen::DenseBase<Derived>& x, Eigen::Index first, Eigen::Index end) {
    Moments r;
    Eigen::Index i = first;
    for (; i < end && r.count == 0; ++i) {  // the shift: the first finite value
        const auto value = static_cast<double>(x.derived().coeff(i));
        if (!std::isfinite(value)) continue;
        r.count = 1;
        r.shift = r.low = r.high = value;
    }
    if (r.count == 0) return r;
    // The rest in four lanes without branches (a non-finite value adds nothing), so that the compiler keeps
    // four independent sums in vector registers; lanes are added in a fixed order.
    constexpr int lanes = 4;
    double sum[lanes] = {}, squares[lanes] = {}, count[lanes] = {};
    double low[lanes], high[lanes];
    for (int j = 0; j < lanes; ++j) low[j] = high[j] = r.shift;
    for (; i + lanes <= end; i += lanes)
        for (int j = 0; j < lanes; ++j) {
            const auto value = static_cast<double>(x.derived().coeff(i + j));
            const bool finite = value - value == 0;  // false for ±∞ and NaN
            const double d = finite ? value - r.shift : 0.0;
            sum[j] += d;
            squares[j] += d * d;
            count[j] += finite ? 1.0 : 0.0;
            low[j] = finite && value < low[j] ? value : low[j];
            high[j] = finite && value > high[j] ? value : high[j];
        }
    for (; i < end; ++i) {
        const auto value = static_cast<double>(x.derived().coeff(i));
        if (!std::isfinite(value)) continue;
        const double d = value - r.shift;
        sum[0] += d;
        squares[0] += d * d;
        count[0] += 1;
        low[0] = std::min(low[0], value);
        high[0] = std::max(high[0], value);
    }
    for (int j = 0; j < lanes; ++j) {
        r.sum += sum[j];
        r.squares += squares[j];
        r.count += static_cast<std::int64_t>(count[j]);
        r.low = std::min(r.low, low[j]);
        r.high = std::max(r.high, high[j]);
    }
    return r;
}

/// Chan, Golub & LeVeque (1979): the moments of two slices combined, about a's shift.
Moments combine(Moments a, const Moments& b);

}  // namespace detail::resolution

/// The quantum of a series (the rule in this file's comment); NaN values are ignored. Two O(N) passes on
/// the library's threads, plus a sort only when the values spread over more than N/2 merge distances.
/// @param x  the samples, in any unit u. @return the step in u, or quantum 0 when there is none.
template <class Derived>
Resolution detect_resolution(const Eigen::DenseBase<Derived>& x) {
    namespace dr = detail::resolution;
    using Scalar = typename Derived::Scalar;
    Resolution r;
    // One pass over the finite values, in fixed slices on the library's threads: count, extremes, and the
    // shifted sums that give the sd without a second pass.
    constexpr Eigen::Index slice = Eigen::Index(1) << 16;
    const Eigen::Index slices = (x.size() + slice - 1) / slice;
    std::vector<dr::Moments> part(static_cast<std::size_t>(slices));
    parallel_for(slices, [&](std::int64_t k) {
        part[static_cast<std::size_t>(k)] = dr::moments(x, k * slice, std::min(x.size(), (k + 1) * slice));
    }, 4);
    dr::Moments all;
    for (const dr::Moments& m : part) all = dr::combine(all, m);
    r.samples = all.count;
    const double low = all.low, high = all.high;
    if (r.samples < dr::min_samples) return r;
    const double mean_offset = all.sum / static_cast<double>(r.samples);
    const double squares = std::max(0.0, all.squares - mean_offset * all.sum);  // Σ(v − mean)²
    const double sd = std::sqrt(squares / static_cast<double>(r.samples - 1));
    if (!(sd > 0) || !std::isfinite(sd)) return r;  // constant (or overflowing): no step to speak of
    // A value's own rounding: a few ulps of the largest magnitude, in the data's scalar type.
    const double largest = std::max(std::abs(low), std::abs(high));
    const double jitter = 16 * static_cast<double>(std::numeric_limits<Scalar>::epsilon()) * largest;
    const double merge = std::max(dr::merge_fraction * sd, jitter);
    std::vector<double> level = dr::bucketed_levels(x, r.samples, low, high, merge);
    if (level.empty()) {
        std::vector<double> v;
        v.reserve(static_cast<std::size_t>(r.samples));
        for (Eigen::Index i = 0; i < x.size(); ++i) {
            const auto value = static_cast<double>(x.derived().coeff(i));
            if (std::isfinite(value)) v.push_back(value);
        }
        std::sort(v.begin(), v.end());
        level = dr::levels(v, merge);
    }
    r.levels = static_cast<std::int64_t>(level.size());
    if (level.size() < 2) return r;
    const double q = level.size() == 2 ? level[1] - level[0] : dr::lattice_step(level, jitter);
    if (q >= dr::significant_fraction * sd && q > 4 * jitter) r.quantum = q;
    return r;
}

// The same statistics of a std::vector, a pointer and a length, a std::span (series_view.hpp).
ALLAN_SERIES_INPUTS(detect_resolution)

}  // namespace allan
