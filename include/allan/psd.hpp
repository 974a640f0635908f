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
#include <allan/series_view.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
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

std::int64_t missing_in(const std::vector<std::int64_t>& missing, std::int64_t from, std::int64_t to);

/// Most missing samples a segment of L may have and still be used (filled).
std::int64_t fill_limit(std::int64_t L, double max_fill);

struct SegmentCount {
    std::int64_t total = 0, usable = 0;
};

/// Segments of L at a stride of L/2 (50 % overlap) in a series of N = missing.size() − 1, and those usable.
SegmentCount count_segments(const std::vector<std::int64_t>& missing, std::int64_t L, double max_fill);

/// The segment length: the longest of requested, requested/2, … (>= o.shortest_segment) at which at least
/// min(o.min_segments, all segments) are usable; failing that the longest with one usable; 0 when none has.
std::int64_t usable_length(const std::vector<std::int64_t>& missing, std::int64_t requested, const PsdOptions& o);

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
void detrend_and_window(std::vector<double>& segment, const std::vector<double>& window, bool line);

/// Periodic Hann window of L points (Harris 1978).
std::vector<double> hann(std::int64_t L);

/// EDF of an averaged point of n raw estimates from S segments (see the file comment).
double point_edf(std::int64_t segments, std::int64_t n);

/// The raw estimates of out (f, raw, segments) averaged in log-spaced bins of K per decade.
void average_in_bins(Psd& out, int bins_per_decade, double confidence);

void check_psd_options(double tau0, const PsdOptions& o);

/// The segment length asked for: o.segment, or the largest power of two <= N/4 (at least the shortest).
std::int64_t requested_length(std::int64_t n, const PsdOptions& o);

[[noreturn]] void throw_no_usable_segment(std::int64_t n, std::int64_t missing, std::int64_t requested, const PsdOptions& o);

/// welch_psd() on a series in double: the estimator itself, compiled in the library.
Psd welch_psd_of(const Eigen::VectorXd& y, double tau0, const PsdOptions& o);

}  // namespace detail::spectral

/// Welch PSD of rate samples y (unit u) at interval tau0 [s]. Gaps (NaN): a segment with at most
/// PsdOptions::max_fill of its samples missing is filled (linear interpolation, counted), one with more is
/// skipped; when too few segments are left, L halves (PsdOptions::min_segments). Throws invalid_argument
/// for a bad tau0 or option, a series shorter than the segment (or than 8 samples), or no usable segment
/// at any length.
template <class Derived>
Psd welch_psd(const Eigen::DenseBase<Derived>& y, double tau0, const PsdOptions& o = {}) {
    // One copy in double (N·8 bytes, small beside the FFTs), so that the estimator is compiled once.
    return detail::spectral::welch_psd_of(y.derived().template cast<double>().eval(), tau0, o);
}

/// One line on what the estimate used: "9 segments of 4096 samples (0 skipped for gaps), 69 missing samples
/// filled by linear interpolation in 9 segments", with ", shortened from 4096 for gaps" when L was halved.
std::string psd_summary(const Psd& p);

/// Slope of the averaged PSD over [f_from, f_to] (see PsdSlope).
PsdSlope psd_slope(const Psd& psd, double f_from, double f_to);

// The same statistics of a std::vector, a pointer and a length, a std::span (series_view.hpp).
ALLAN_SERIES_INPUTS(welch_psd)

}  // namespace allan
