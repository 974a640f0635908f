#pragma once
/// @file
/// Power spectral density by Welch's method (Welch 1967) with IEEE Std 952's frequency averaging, to
/// cross-check an Allan analysis (Niu et al. 2013, Figs. 6 and 9): one-sided density in u²/Hz (docs/design.md §2).
///
/// Segments of length L (default: the largest power of two <= N/4) with 50 % overlap, a periodic Hann
/// window, the mean (or a line) removed per segment, |FFT|² scaled by 2τ0/Σw² (not doubled at 0 and
/// Nyquist), averaged over the segments. Gaps (NaN): a segment with at most 1 % of it missing (an option)
/// is used with its gaps filled by linear interpolation for the PSD only, and the filled samples counted; one
/// with more is skipped and counted; when fewer than 4 segments are left (an option), L halves until enough
/// are usable (Psd records the length asked for and the one used).
/// Frequency averaging: the raw estimates in log-spaced bins of K per decade; each bin gives the
/// geometric-mean frequency, the mean PSD, its count, and a chi-square interval with
/// EDF = 2·n·S·(0.947)/1.5 — S segments (0.947: the overlap correlation of Hann at 50 %), n estimates
/// (1.5: the Hann window's noise bandwidth in bins, by which neighbouring estimates overlap).

#include <allan/confidence.hpp>
#include <allan/error.hpp>

#include <Eigen/Core>
#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace allan {

struct PsdOptions {
    std::int64_t segment = 0;  ///< segment length L in samples; 0: the largest power of two <= N/4
    bool detrend_line = false; ///< remove a least-squares line per segment instead of the mean
    int bins_per_decade = 10;  ///< K of the frequency averaging
    double confidence = 0.683;
    /// A segment whose missing samples (NaN) are at most this fraction of L is used, with them filled by
    /// linear interpolation for the PSD only (counted in Psd::filled); 0: a segment with any gap is skipped.
    double max_fill = 0.01;
    /// L halves while fewer than this many segments (or all there are, when fewer) are usable: 4 is about
    /// half the 7 of the default length, so that losing up to 3 segments to gaps keeps the lowest octave.
    int min_segments = 4;
    std::int64_t shortest_segment = 8;  ///< L is not halved below this (>= 8)
};

struct PsdPoint {
    double f = 0;    ///< geometric mean of the bin's frequencies [Hz]
    double psd = 0;  ///< mean one-sided PSD in the bin [u²/Hz]
    std::int64_t n = 0;  ///< raw frequency estimates averaged
    double ci_lo = 0, ci_hi = 0;  ///< chi-square interval of psd at PsdOptions::confidence
};

struct Psd {
    double tau0 = 0;
    /// L used, segments averaged, and segments at that L skipped for more gaps than PsdOptions::max_fill.
    std::int64_t segment_length = 0, segments = 0, skipped = 0;
    std::int64_t requested_length = 0;  ///< L asked for (or the default's); larger than segment_length when gaps shortened it
    std::int64_t filled = 0;            ///< missing samples filled by interpolation in the segments used, each once
    std::int64_t filled_segments = 0;   ///< segments used that had samples filled
    std::vector<double> f, raw;    ///< the Welch estimate at f_j = j/(Lτ0), j = 1 … L/2
    std::vector<PsdPoint> points;  ///< frequency-averaged
};

/// Slope and level of log G over log f: G ≈ level·f^slope, by least squares on the averaged points in
/// [f_from, f_to], weighted by their EDF; sd from that weighting.
struct PsdSlope {
    double slope = 0, slope_sd = 0, level_at_1hz = 0, level_sd = 0;
    int points = 0;
};

namespace detail::spectral {

/// Hann-window overlap correlation factor at 50 % and noise bandwidth in bins (Harris 1978, Table 1).
constexpr double kOverlapFactor = 0.947, kNoiseBandwidth = 1.5;

/// missing[i] = number of NaN in y[0, i), i = 0 … N.
template <class Derived>
std::vector<std::int64_t> missing_before(const Eigen::DenseBase<Derived>& y) {
    std::vector<std::int64_t> missing(static_cast<std::size_t>(y.size()) + 1, 0);
    for (Eigen::Index i = 0; i < y.size(); ++i)
        missing[static_cast<std::size_t>(i) + 1] = missing[static_cast<std::size_t>(i)] + std::isnan(static_cast<double>(y(i)));
    return missing;
}

inline std::int64_t missing_in(const std::vector<std::int64_t>& missing, std::int64_t from, std::int64_t to) {
    return missing[static_cast<std::size_t>(to)] - missing[static_cast<std::size_t>(from)];
}

/// Most missing samples a segment of L may have and still be used (filled).
inline std::int64_t fill_limit(std::int64_t L, double max_fill) {
    return static_cast<std::int64_t>(std::floor(max_fill * static_cast<double>(L)));
}

struct SegmentCount {
    std::int64_t total = 0, usable = 0;
};

/// Segments of L at a stride of L/2 (50 % overlap) in a series of N = missing.size() − 1, and those usable.
inline SegmentCount count_segments(const std::vector<std::int64_t>& missing, std::int64_t L, double max_fill) {
    const std::int64_t n = static_cast<std::int64_t>(missing.size()) - 1, limit = fill_limit(L, max_fill);
    SegmentCount c;
    for (std::int64_t start = 0; start + L <= n; start += L / 2) {
        ++c.total;
        c.usable += missing_in(missing, start, start + L) <= limit;
    }
    return c;
}

/// The segment length: the longest of requested, requested/2, … (>= o.shortest_segment) at which at least
/// min(o.min_segments, all segments) are usable; failing that the longest with one usable; 0 when none has.
inline std::int64_t usable_length(const std::vector<std::int64_t>& missing, std::int64_t requested, const PsdOptions& o) {
    std::int64_t fallback = 0;
    for (std::int64_t L = requested; L >= o.shortest_segment; L /= 2) {
        const SegmentCount c = count_segments(missing, L, o.max_fill);
        if (c.usable >= std::min<std::int64_t>(o.min_segments, c.total)) return L;
        if (fallback == 0 && c.usable > 0) fallback = L;
    }
    return fallback;
}

/// Copies y[start, start + L) into out, each run of NaN replaced by the line between the valid samples on
/// either side of it in the whole series (the nearest one at an end of the series).
template <class Derived>
void filled_segment(const Eigen::DenseBase<Derived>& y, std::int64_t start, std::int64_t L, std::vector<double>& out) {
    const std::int64_t n = y.size();
    const auto at = [&](std::int64_t i) { return static_cast<double>(y(i)); };
    for (std::int64_t k = 0; k < L;) {
        if (!std::isnan(at(start + k))) {
            out[static_cast<std::size_t>(k)] = at(start + k);
            ++k;
            continue;
        }
        std::int64_t lo = start + k - 1, hi = start + k;
        while (lo >= 0 && std::isnan(at(lo))) --lo;
        while (hi < n && std::isnan(at(hi))) ++hi;
        const double a = lo >= 0 ? at(lo) : at(hi), b = hi < n ? at(hi) : a;  // a run at an end holds its one neighbour
        for (; k < L && start + k < hi; ++k) {
            const double t = lo >= 0 && hi < n ? static_cast<double>(start + k - lo) / static_cast<double>(hi - lo) : 0.0;
            out[static_cast<std::size_t>(k)] = a + t * (b - a);
        }
    }
}

/// Removes the mean (or a least-squares line about the centre) of a segment and applies the window.
inline void detrend_and_window(std::vector<double>& segment, const std::vector<double>& window, bool line) {
    const std::size_t L = segment.size();
    double mean = 0, slope = 0;
    for (double v : segment) mean += v;
    mean /= static_cast<double>(L);
    const auto centred = [&](std::size_t k) { return static_cast<double>(k) - 0.5 * static_cast<double>(L - 1); };
    if (line) {
        double num = 0, den = 0;
        for (std::size_t k = 0; k < L; ++k) {
            num += centred(k) * (segment[k] - mean);
            den += centred(k) * centred(k);
        }
        slope = num / den;
    }
    for (std::size_t k = 0; k < L; ++k) segment[k] = (segment[k] - mean - slope * centred(k)) * window[k];
}

/// Periodic Hann window of L points (Harris 1978).
inline std::vector<double> hann(std::int64_t L) {
    std::vector<double> w(static_cast<std::size_t>(L));
    for (std::int64_t k = 0; k < L; ++k)
        w[static_cast<std::size_t>(k)] = 0.5 * (1 - std::cos(6.283185307179586 * static_cast<double>(k) / static_cast<double>(L)));
    return w;
}

/// EDF of an averaged point of n raw estimates from S segments (see the file comment).
inline double point_edf(std::int64_t segments, std::int64_t n) {
    return 2.0 * static_cast<double>(segments) * kOverlapFactor * std::max(1.0, static_cast<double>(n) / kNoiseBandwidth);
}

/// The raw estimates of out (f, raw, segments) averaged in log-spaced bins of K per decade.
inline void average_in_bins(Psd& out, int bins_per_decade, double confidence) {
    const double f1 = out.f.front();
    std::size_t j = 0;
    for (int bin = 0; j < out.f.size(); ++bin) {
        const double upper = f1 * std::pow(10.0, static_cast<double>(bin + 1) / bins_per_decade);
        PsdPoint p;
        double log_f = 0;
        for (; j < out.f.size() && out.f[j] < upper * (1 - 1e-12); ++j) {
            p.psd += out.raw[j];
            log_f += std::log(out.f[j]);
            ++p.n;
        }
        if (p.n == 0) continue;
        p.psd /= static_cast<double>(p.n);
        p.f = std::exp(log_f / static_cast<double>(p.n));
        const ConfidenceInterval ci = chi_square_interval(std::sqrt(p.psd), point_edf(out.segments, p.n), confidence);
        p.ci_lo = ci.lo * ci.lo;
        p.ci_hi = ci.hi * ci.hi;
        out.points.push_back(p);
    }
}

inline void check_psd_options(double tau0, const PsdOptions& o) {
    if (!(std::isfinite(tau0) && tau0 > 0)) throw_invalid_argument("psd: tau0 must be finite and positive");
    if (o.bins_per_decade < 1) throw_invalid_argument("psd: bins per decade must be >= 1");
    if (!(o.max_fill >= 0 && o.max_fill < 1)) throw_invalid_argument("psd: max_fill must lie in [0, 1), got " + std::to_string(o.max_fill));
    if (o.min_segments < 1) throw_invalid_argument("psd: min_segments must be >= 1, got " + std::to_string(o.min_segments));
    if (o.shortest_segment < 8)
        throw_invalid_argument("psd: shortest_segment must be >= 8, got " + std::to_string(o.shortest_segment));
}

/// The segment length asked for: o.segment, or the largest power of two <= N/4 (at least the shortest).
inline std::int64_t requested_length(std::int64_t n, const PsdOptions& o) {
    if (n < o.shortest_segment)
        throw_invalid_argument("psd needs at least " + std::to_string(o.shortest_segment) + " samples, got " + std::to_string(n));
    if (o.segment != 0 && o.segment < o.shortest_segment)
        throw_invalid_argument("psd: segment length " + std::to_string(o.segment) + " must be >= " + std::to_string(o.shortest_segment));
    if (o.segment > n)
        throw_invalid_argument("psd needs at least " + std::to_string(o.segment) + " samples for segments of " +
                               std::to_string(o.segment) + ", got " + std::to_string(n));
    if (o.segment != 0) return o.segment;
    std::int64_t L = o.shortest_segment;
    while (2 * L <= n / 4) L *= 2;
    return L;
}

[[noreturn]] inline void throw_no_usable_segment(std::int64_t n, std::int64_t missing, std::int64_t requested, const PsdOptions& o) {
    const std::string of_n = " (of " + std::to_string(n) + "; the rest are gaps)";
    if (n - missing < o.shortest_segment)
        throw_invalid_argument("psd needs at least " + std::to_string(o.shortest_segment) + " valid samples, got " +
                               std::to_string(n - missing) + of_n);
    char percent[32];
    std::snprintf(percent, sizeof percent, "%g", 100 * o.max_fill);
    throw_invalid_argument("psd: every segment of " + std::to_string(requested) + " down to " + std::to_string(o.shortest_segment) +
                           " samples has more gaps than can be filled (at most " + percent + " % of a segment); " +
                           std::to_string(n - missing) + " of " + std::to_string(n) + " samples are valid");
}

}  // namespace detail::spectral

/// Welch PSD of rate samples y (unit u) at interval tau0 [s]. Gaps (NaN): a segment with at most
/// PsdOptions::max_fill of its samples missing is filled (linear interpolation, counted), one with more is
/// skipped; when too few segments are left, L halves (PsdOptions::min_segments). Throws invalid_argument
/// for a bad tau0 or option, a series shorter than the segment (or than 8 samples), or no usable segment
/// at any length.
template <class Derived>
Psd welch_psd(const Eigen::DenseBase<Derived>& y, double tau0, const PsdOptions& o = {}) {
    namespace sp = detail::spectral;
    sp::check_psd_options(tau0, o);
    const std::int64_t n = y.size();
    Psd out;
    out.tau0 = tau0;
    out.requested_length = sp::requested_length(n, o);
    const std::vector<std::int64_t> missing = sp::missing_before(y);
    const std::int64_t L = sp::usable_length(missing, out.requested_length, o);
    if (L == 0) sp::throw_no_usable_segment(n, missing.back(), out.requested_length, o);
    out.segment_length = L;
    const std::int64_t half = L / 2, limit = sp::fill_limit(L, o.max_fill);
    const std::vector<double> window = sp::hann(L);
    double w2 = 0;
    for (double w : window) w2 += w * w;
    out.raw.assign(static_cast<std::size_t>(half), 0.0);
    Eigen::FFT<double> fft;
    std::vector<double> segment(static_cast<std::size_t>(L));
    std::vector<std::complex<double>> spectrum;
    std::int64_t counted_to = 0;  // filled samples before this index are counted already (segments overlap)
    for (std::int64_t start = 0; start + L <= n; start += half) {
        const std::int64_t gaps = sp::missing_in(missing, start, start + L);
        if (gaps > limit) {
            ++out.skipped;
            continue;
        }
        sp::filled_segment(y, start, L, segment);
        if (gaps > 0) {
            ++out.filled_segments;
            out.filled += sp::missing_in(missing, std::max(start, counted_to), start + L);
            counted_to = start + L;
        }
        sp::detrend_and_window(segment, window, o.detrend_line);
        fft.fwd(spectrum, segment);
        for (std::int64_t j = 1; j <= half; ++j) {
            const double scale = (2 * j == L ? 1.0 : 2.0) * tau0 / w2;  // one-sided: doubled except at Nyquist
            out.raw[static_cast<std::size_t>(j - 1)] += scale * std::norm(spectrum[static_cast<std::size_t>(j)]);
        }
        ++out.segments;
    }
    for (std::int64_t j = 1; j <= half; ++j) {
        out.raw[static_cast<std::size_t>(j - 1)] /= static_cast<double>(out.segments);
        out.f.push_back(static_cast<double>(j) / (static_cast<double>(L) * tau0));
    }
    sp::average_in_bins(out, o.bins_per_decade, o.confidence);
    return out;
}

/// One line on what the estimate used: "9 segments of 4096 samples (0 skipped for gaps), 69 missing samples
/// filled by linear interpolation in 9 segments", with ", shortened from 4096 for gaps" when L was halved.
inline std::string psd_summary(const Psd& p) {
    auto count = [](std::int64_t n, const char* one, const char* many) { return std::to_string(n) + " " + (n == 1 ? one : many); };
    std::string s = count(p.segments, "segment", "segments") + " of " + std::to_string(p.segment_length) + " samples (" +
                    std::to_string(p.skipped) + " skipped for gaps)";
    if (p.segment_length < p.requested_length) s += ", shortened from " + std::to_string(p.requested_length) + " for gaps";
    if (p.filled > 0)
        s += ", " + count(p.filled, "missing sample", "missing samples") + " filled by linear interpolation in " +
             count(p.filled_segments, "segment", "segments");
    return s;
}

/// Slope of the averaged PSD over [f_from, f_to] (see PsdSlope).
inline PsdSlope psd_slope(const Psd& psd, double f_from, double f_to) {
    double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    PsdSlope r;
    for (const PsdPoint& p : psd.points) {
        if (p.f < f_from || p.f > f_to || !(p.psd > 0)) continue;
        // var(ln Ĝ) ≈ 2/EDF; weight by its inverse.
        const double w = detail::spectral::point_edf(psd.segments, p.n) / 2, x = std::log(p.f), yv = std::log(p.psd);
        sw += w, sx += w * x, sy += w * yv, sxx += w * x * x, sxy += w * x * yv;
        ++r.points;
    }
    if (r.points < 2) detail::throw_invalid_argument("psd slope: fewer than 2 averaged points in the range");
    const double det = sw * sxx - sx * sx;
    r.slope = (sw * sxy - sx * sy) / det;
    const double intercept = (sxx * sy - sx * sxy) / det;
    r.slope_sd = std::sqrt(sw / det);
    r.level_at_1hz = std::exp(intercept);
    r.level_sd = r.level_at_1hz * std::sqrt(sxx / det);
    return r;
}

}  // namespace allan
