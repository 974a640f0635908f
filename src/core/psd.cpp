// Definitions of <allan/psd.hpp>.

#include <allan/psd.hpp>

#include <unsupported/Eigen/FFT>

#include <cstdio>

namespace allan {

namespace detail::spectral {

std::int64_t missing_in(const std::vector<std::int64_t>& missing, std::int64_t from, std::int64_t to) {
    return missing[static_cast<std::size_t>(to)] - missing[static_cast<std::size_t>(from)];
}

std::int64_t fill_limit(std::int64_t L, double max_fill) {
    return static_cast<std::int64_t>(std::floor(max_fill * static_cast<double>(L)));
}

SegmentCount count_segments(const std::vector<std::int64_t>& missing, std::int64_t L, double max_fill) {
    const std::int64_t n = static_cast<std::int64_t>(missing.size()) - 1, limit = fill_limit(L, max_fill);
    SegmentCount c;
    for (std::int64_t start = 0; start + L <= n; start += L / 2) {
        ++c.total;
        c.usable += missing_in(missing, start, start + L) <= limit;
    }
    return c;
}

std::int64_t usable_length(const std::vector<std::int64_t>& missing, std::int64_t requested, const PsdOptions& o) {
    std::int64_t fallback = 0;
    for (std::int64_t L = requested; L >= o.shortest_segment; L /= 2) {
        const SegmentCount c = count_segments(missing, L, o.max_fill);
        if (c.usable >= std::min<std::int64_t>(o.min_segments, c.total)) return L;
        if (fallback == 0 && c.usable > 0) fallback = L;
    }
    return fallback;
}

void detrend_and_window(std::vector<double>& segment, const std::vector<double>& window, bool line) {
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

std::vector<double> hann(std::int64_t L) {
    std::vector<double> w(static_cast<std::size_t>(L));
    for (std::int64_t k = 0; k < L; ++k)
        w[static_cast<std::size_t>(k)] = 0.5 * (1 - std::cos(6.283185307179586 * static_cast<double>(k) / static_cast<double>(L)));
    return w;
}

double point_edf(std::int64_t segments, std::int64_t n) {
    return 2.0 * static_cast<double>(segments) * kOverlapFactor * std::max(1.0, static_cast<double>(n) / kNoiseBandwidth);
}

void average_in_bins(Psd& out, int bins_per_decade, double confidence) {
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

void check_psd_options(double tau0, const PsdOptions& o) {
    if (!(std::isfinite(tau0) && tau0 > 0)) throw_invalid_argument("psd: tau0 must be finite and positive");
    if (o.bins_per_decade < 1) throw_invalid_argument("psd: bins per decade must be >= 1");
    if (!(o.max_fill >= 0 && o.max_fill < 1)) throw_invalid_argument("psd: max_fill must lie in [0, 1), got " + std::to_string(o.max_fill));
    if (o.min_segments < 1) throw_invalid_argument("psd: min_segments must be >= 1, got " + std::to_string(o.min_segments));
    if (o.shortest_segment < 8)
        throw_invalid_argument("psd: shortest_segment must be >= 8, got " + std::to_string(o.shortest_segment));
}

std::int64_t requested_length(std::int64_t n, const PsdOptions& o) {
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

void throw_no_usable_segment(std::int64_t n, std::int64_t missing, std::int64_t requested, const PsdOptions& o) {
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

Psd welch_psd_of(const Eigen::VectorXd& y, double tau0, const PsdOptions& o) {
    check_psd_options(tau0, o);
    const std::int64_t n = y.size();
    Psd out;
    out.tau0 = tau0;
    out.requested_length = requested_length(n, o);
    const std::vector<std::int64_t> missing = missing_before(y);
    const std::int64_t L = usable_length(missing, out.requested_length, o);
    if (L == 0) throw_no_usable_segment(n, missing.back(), out.requested_length, o);
    out.segment_length = L;
    const std::int64_t half = L / 2, limit = fill_limit(L, o.max_fill);
    const std::vector<double> window = hann(L);
    double w2 = 0;
    for (double w : window) w2 += w * w;
    out.raw.assign(static_cast<std::size_t>(half), 0.0);
    Eigen::FFT<double> fft;
    std::vector<double> segment(static_cast<std::size_t>(L));
    std::vector<std::complex<double>> spectrum;
    std::int64_t counted_to = 0;  // filled samples before this index are counted already (segments overlap)
    for (std::int64_t start = 0; start + L <= n; start += half) {
        const std::int64_t gaps = missing_in(missing, start, start + L);
        if (gaps > limit) {
            ++out.skipped;
            continue;
        }
        filled_segment(y, start, L, segment);
        if (gaps > 0) {
            ++out.filled_segments;
            out.filled += missing_in(missing, std::max(start, counted_to), start + L);
            counted_to = start + L;
        }
        detrend_and_window(segment, window, o.detrend_line);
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
    average_in_bins(out, o.bins_per_decade, o.confidence);
    return out;
}

}  // namespace detail::spectral

std::string psd_summary(const Psd& p) {
    auto count = [](std::int64_t n, const char* one, const char* many) { return std::to_string(n) + " " + (n == 1 ? one : many); };
    std::string s = count(p.segments, "segment", "segments") + " of " + std::to_string(p.segment_length) + " samples (" +
                    std::to_string(p.skipped) + " skipped for gaps)";
    if (p.segment_length < p.requested_length) s += ", shortened from " + std::to_string(p.requested_length) + " for gaps";
    if (p.filled > 0)
        s += ", " + count(p.filled, "missing sample", "missing samples") + " filled by linear interpolation in " +
             count(p.filled_segments, "segment", "segments");
    return s;
}

PsdSlope psd_slope(const Psd& psd, double f_from, double f_to) {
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
