#include <allan/error.hpp>
#include <allan/io/gnss_errors.hpp>
#include <allan/parallel.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>
#include <vector>
#include <optional>
#include <string>

namespace allan::io {
namespace {

// "a,b,c" as three finite numbers; the message names the field that is not one.
std::array<double, 3> parse_triple(const std::string& text, const char* what) {
    std::array<double, 3> v{};
    std::size_t start = 0;
    for (int i = 0; i < 3; ++i) {
        const std::size_t comma = text.find(',', start);
        const bool last = i == 2;
        if (last != (comma == std::string::npos))
            throw invalid_argument(std::string("--ref") + what + " '" + text + "': expected three comma-separated numbers");
        const std::string field = text.substr(start, last ? std::string::npos : comma - start);
        const char* end = field.data() + field.size();
        const auto [ptr, ec] = std::from_chars(field.data(), end, v[static_cast<std::size_t>(i)]);
        if (field.empty() || ec != std::errc() || ptr != end || !std::isfinite(v[static_cast<std::size_t>(i)]))
            throw invalid_argument(std::string("--ref") + what + " '" + text + "': field " + std::to_string(i + 1) + " '" +
                                   field + "' is not a finite number");
        start = comma + 1;
    }
    return v;
}

}  // namespace

// A reference more than 100 km below the ellipsoid is a typing error (0,0,0 ECEF is the Earth's centre).
constexpr double kLowestReference = -100e3;  // [m] ellipsoidal height

ReferenceChoice ReferenceChoice::parse(const std::string& text, bool ecef) {
    if (!ecef && text == "mean") return mean();
    const std::array<double, 3> v = parse_triple(text, ecef ? "-ecef" : "");
    if (!ecef && std::abs(v[0]) > 90) throw invalid_argument("--ref '" + text + "': latitude " + std::to_string(v[0]) + " is beyond ±90°");
    const double h = ecef ? to_geodetic(Ecef{v[0], v[1], v[2]}).h : v[2];
    if (!(h >= kLowestReference))
        throw invalid_argument(std::string("--ref") + (ecef ? "-ecef" : "") + " '" + text + "': the point is " +
                               std::to_string(static_cast<long long>(std::llround(-h))) +
                               " m below the WGS84 ellipsoid, more than 100 km below the Earth's surface");
    return ecef ? at(Ecef{v[0], v[1], v[2]}) : at(Geodetic{v[0], v[1], v[2]});
}

namespace {

// Seconds as a user writes them: 600, 0.5, 1e+06 (no trailing zeros).
std::string seconds_text(double s) {
    char text[32];
    std::snprintf(text, sizeof text, "%.10g", s);
    return text;
}

}  // namespace

void TimeWindow::validate() const {
    if (!(std::isfinite(skip) && skip >= 0)) throw invalid_argument("--skip " + seconds_text(skip) + ": must be a finite number of seconds >= 0");
    if (!(duration > 0)) throw invalid_argument("--duration " + seconds_text(duration) + ": must be a number of seconds > 0");
}

SolutionFile apply_window(const SolutionFile& file, const TimeWindow& window) {
    window.validate();
    if (window.whole() || file.epochs.empty()) return file;
    constexpr double tolerance = 1e-6;  // [s] the resolution at which make_uniform_grid reads intervals
    const double first = file.epochs.front().time;
    SolutionFile out = file;
    out.epochs.clear();
    for (const SolutionEpoch& e : file.epochs)
        if (window.contains(e.time - first, tolerance)) out.epochs.push_back(e);
    if (out.epochs.size() < 2)
        throw invalid_argument(file.path + ": --skip " + seconds_text(window.skip) + " s" +
                               (std::isinf(window.duration) ? "" : " --duration " + seconds_text(window.duration) + " s") +
                               " leaves " + std::to_string(out.epochs.size()) + " of " + std::to_string(file.epochs.size()) +
                               " epochs (the file spans " + seconds_text(file.epochs.back().time - first) +
                               " s): at least 2 are needed");
    return out;
}

namespace {

// Epochs per task of the per-epoch loops: fixed, so the tasks never depend on the thread count.
constexpr std::int64_t kEpochChunk = std::int64_t{1} << 16;

std::int64_t chunk_count(std::size_t items) { return (static_cast<std::int64_t>(items) + kEpochChunk - 1) / kEpochChunk; }

// The items [begin, end) of chunk k of `items`.
std::pair<std::size_t, std::size_t> chunk_range(std::int64_t k, std::size_t items) {
    const auto begin = static_cast<std::size_t>(k * kEpochChunk);
    return {begin, std::min(items, begin + static_cast<std::size_t>(kEpochChunk))};
}

// The grid as the file's order defines it, throwing at the first bad epoch: what the chunked loops of
// make_uniform_grid() fall back on when one of them finds a bad epoch, so the message names the first one.
[[noreturn]] void throw_first_grid_error(const SolutionFile& file, double tau0, double tolerance) {
    const auto& ep = file.epochs;
    for (std::size_t i = 1; i < ep.size(); ++i) {
        const double dt = ep[i].time - ep[i - 1].time;
        if (dt < 0)
            throw parse_error(file.path, ep[i].line, 0,
                              "time goes backwards (" + std::to_string(-dt) + " s before the epoch of line " +
                                  std::to_string(ep[i - 1].line) + ")");
        if (dt == 0) throw parse_error(file.path, ep[i].line, 0, "duplicate epoch (the same time as line " + std::to_string(ep[i - 1].line) + ")");
    }
    for (const SolutionEpoch& e : ep) {
        const double k = (e.time - ep.front().time) / tau0;
        const double nearest = std::round(k);
        if (std::abs(k - nearest) > tolerance)
            throw parse_error(file.path, e.line, 0,
                              "epoch off the " + std::to_string(tau0) + " s grid by " + std::to_string((k - nearest) * tau0) + " s");
    }
    throw error("make_uniform_grid: a chunk found a bad epoch that the file's order does not");  // unreachable
}

}  // namespace

UniformGrid make_uniform_grid(const SolutionFile& file, double tolerance) {
    const auto& ep = file.epochs;
    if (ep.size() < 2)
        throw invalid_argument(file.path + ": " + std::to_string(ep.size()) + " solution epoch(s): at least 2 are needed");
    // The modal interval, on a microsecond scale so that printed times with rounding still agree. Each chunk
    // counts the intervals ending in it (a file has few distinct ones: a short list beats a map).
    const std::int64_t chunks = chunk_count(ep.size());
    std::vector<std::vector<std::pair<long long, std::int64_t>>> chunk_counts(static_cast<std::size_t>(chunks));
    std::vector<char> chunk_bad(static_cast<std::size_t>(chunks), 0);
    allan::parallel_for(chunks, [&](std::int64_t k) {
        auto [begin, end] = chunk_range(k, ep.size());
        auto& counts = chunk_counts[static_cast<std::size_t>(k)];
        for (std::size_t i = std::max<std::size_t>(begin, 1); i < end; ++i) {
            const double dt = ep[i].time - ep[i - 1].time;
            if (dt < 0 || dt == 0) {
                chunk_bad[static_cast<std::size_t>(k)] = 1;
                return;
            }
            const long long us = std::llround(dt * 1e6);
            auto at = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.first == us; });
            if (at == counts.end()) at = counts.insert(counts.end(), {us, 0});
            ++at->second;
        }
    });
    if (std::find(chunk_bad.begin(), chunk_bad.end(), 1) != chunk_bad.end()) throw_first_grid_error(file, 1.0, kNaN);
    std::map<long long, std::int64_t> counts;
    for (const auto& chunk : chunk_counts)
        for (const auto& [us, n] : chunk) counts[us] += n;
    const auto modal = std::max_element(counts.begin(), counts.end(),
                                        [](const auto& a, const auto& b) { return a.second < b.second; });
    UniformGrid g;
    g.tau0 = static_cast<double>(modal->first) * 1e-6;
    g.t0 = ep.front().time;
    g.slot.resize(ep.size());
    allan::parallel_for(chunks, [&](std::int64_t k) {
        auto [begin, end] = chunk_range(k, ep.size());
        for (std::size_t i = begin; i < end; ++i) {
            const double at = (ep[i].time - g.t0) / g.tau0;
            const double nearest = std::round(at);
            if (std::abs(at - nearest) > tolerance) {
                chunk_bad[static_cast<std::size_t>(k)] = 1;
                return;
            }
            g.slot[i] = static_cast<std::int64_t>(nearest);
        }
    });
    if (std::find(chunk_bad.begin(), chunk_bad.end(), 1) != chunk_bad.end()) throw_first_grid_error(file, g.tau0, tolerance);
    g.slots = g.slot.back() + 1;
    return g;
}

ErrorSeries gnss_errors(const SolutionFile& file, const ReferenceChoice& reference, const std::vector<int>& keep_quality) {
    ErrorSeries out;
    out.grid = make_uniform_grid(file);
    auto kept = [&](const SolutionEpoch& e) {
        return keep_quality.empty() || std::find(keep_quality.begin(), keep_quality.end(), e.quality) != keep_quality.end();
    };

    // e/n/u positions from a base: without the base, only differences from the mean are defined.
    const bool local_only = file.kind == PositionKind::enu && !file.reference_geodetic;
    if (local_only && reference.kind != ReferenceChoice::Kind::mean)
        throw invalid_argument(file.path + ": the positions are e/n/u from a base the file does not locate; use --ref mean");
    std::optional<EnuFrame> base;
    if (file.kind == PositionKind::enu && file.reference_geodetic) {
        const auto& r = *file.reference_geodetic;
        base.emplace(Geodetic{r[0], r[1], r[2]});
    }
    std::vector<std::size_t> kept_epochs;
    kept_epochs.reserve(file.epochs.size());
    for (std::size_t i = 0; i < file.epochs.size(); ++i) {
        if (kept(file.epochs[i])) kept_epochs.push_back(i);
        else ++out.filtered;
    }
    out.epochs = static_cast<std::int64_t>(kept_epochs.size());
    if (kept_epochs.empty()) throw invalid_argument(file.path + ": no solution is left after the quality filter");

    // Every kept epoch as its difference [m] from an anchor: the base of e/n/u positions, else the first kept
    // point (in ECEF, or in the file's local frame when it has no base). Differences keep every digit of a
    // 6e6 m coordinate, and e/n/u ones need no geodesy at all (R(base)·enu).
    const auto epoch_at = [&](std::size_t j) -> const SolutionEpoch& { return file.epochs[kept_epochs[j]]; };
    const auto position = [&](const SolutionEpoch& e) -> std::array<double, 3> {
        if (file.kind != PositionKind::geodetic) return {e.a, e.b, e.c};
        const Ecef x = to_ecef(Geodetic{e.a, e.b, e.c});
        return {x.x, x.y, x.z};
    };
    const std::array<double, 3> anchor = base ? std::array<double, 3>{base->origin_ecef().x, base->origin_ecef().y, base->origin_ecef().z}
                                              : position(epoch_at(0));
    std::vector<std::array<double, 3>> offsets(kept_epochs.size());
    const std::int64_t chunks = chunk_count(kept_epochs.size());
    allan::parallel_for(chunks, [&](std::int64_t k) {
        auto [begin, end] = chunk_range(k, kept_epochs.size());
        for (std::size_t j = begin; j < end; ++j) {
            const SolutionEpoch& e = epoch_at(j);
            if (base) {
                offsets[j] = base->difference_of_enu({e.a, e.b, e.c});
            } else {
                const std::array<double, 3> p = position(e);
                offsets[j] = {p[0] - anchor[0], p[1] - anchor[1], p[2] - anchor[2]};
            }
        }
    });

    // The mean difference, in file order (a sum that does not depend on the thread count).
    std::array<double, 3> mean_offset{};
    {
        std::array<double, 3> sum{};
        for (const auto& d : offsets)
            for (std::size_t k = 0; k < 3; ++k) sum[k] += d[k];
        for (std::size_t k = 0; k < 3; ++k) mean_offset[k] = sum[k] / static_cast<double>(offsets.size());
    }

    out.e = Eigen::VectorXd::Constant(out.grid.slots, kNaN);
    out.n = out.e;
    out.u = out.e;
    // Each error from the reference's difference from the anchor: the file's own e/n/u axes when it has no
    // base (no geodesy possible), else the ENU at the reference, R(ref)ᵀ·(d − d_ref).
    std::array<double, 3> reference_offset = mean_offset;
    std::optional<EnuFrame> frame;
    if (local_only) {
        out.reference = {kNaN, kNaN, kNaN};
        out.reference_ecef = {kNaN, kNaN, kNaN};
    } else {
        switch (reference.kind) {
            case ReferenceChoice::Kind::mean:
                out.reference_ecef = {anchor[0] + mean_offset[0], anchor[1] + mean_offset[1], anchor[2] + mean_offset[2]};
                break;
            case ReferenceChoice::Kind::ecef: out.reference_ecef = reference.ecef; break;
            case ReferenceChoice::Kind::geodetic: out.reference_ecef = to_ecef(reference.geodetic); break;
        }
        out.reference = reference.kind == ReferenceChoice::Kind::geodetic ? reference.geodetic : to_geodetic(out.reference_ecef);
        frame.emplace(out.reference);
        if (reference.kind != ReferenceChoice::Kind::mean) {
            const Ecef x = frame->origin_ecef();
            reference_offset = {x.x - anchor[0], x.y - anchor[1], x.z - anchor[2]};
        }
    }
    allan::parallel_for(chunks, [&](std::int64_t k) {
        auto [begin, end] = chunk_range(k, kept_epochs.size());
        for (std::size_t j = begin; j < end; ++j) {
            const std::array<double, 3> d = {offsets[j][0] - reference_offset[0], offsets[j][1] - reference_offset[1],
                                             offsets[j][2] - reference_offset[2]};
            const std::array<double, 3> enu = frame ? frame->enu_of_difference(d) : d;
            const auto s = static_cast<Eigen::Index>(out.grid.slot[kept_epochs[j]]);
            out.e(s) = enu[0];
            out.n(s) = enu[1];
            out.u(s) = enu[2];
        }
    });
    out.gaps = out.grid.slots - out.epochs;
    return out;
}

namespace {

AxisStatistics axis_statistics(const Eigen::VectorXd& v) {
    AxisStatistics a;
    double sum = 0, sum2 = 0;
    for (Eigen::Index i = 0; i < v.size(); ++i) {
        if (std::isnan(v(i))) continue;
        ++a.count;
        sum += v(i);
        sum2 += v(i) * v(i);
        a.max_abs = std::max(a.max_abs, std::abs(v(i)));
    }
    if (a.count == 0) return a;
    const auto n = static_cast<double>(a.count);
    a.mean = sum / n;
    a.rms = std::sqrt(sum2 / n);
    double dev2 = 0;  // second pass: no cancellation when the mean is large
    for (Eigen::Index i = 0; i < v.size(); ++i)
        if (!std::isnan(v(i))) dev2 += (v(i) - a.mean) * (v(i) - a.mean);
    a.std = a.count > 1 ? std::sqrt(dev2 / (n - 1)) : 0.0;
    return a;
}

}  // namespace

namespace {

// Mean and sample sd of the valid values of v[begin, end); count < 2 leaves sd NaN.
struct Spread {
    std::int64_t count = 0;
    double mean = kNaN, sd = kNaN;
};

Spread spread(const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Index begin, Eigen::Index end) {
    Spread s;
    double sum = 0;
    for (Eigen::Index i = begin; i < end; ++i)
        if (!std::isnan(v(i))) sum += v(i), ++s.count;
    if (s.count == 0) return s;
    s.mean = sum / static_cast<double>(s.count);
    double ss = 0;
    for (Eigen::Index i = begin; i < end; ++i)
        if (!std::isnan(v(i))) ss += (v(i) - s.mean) * (v(i) - s.mean);
    if (s.count > 1) s.sd = std::sqrt(ss / static_cast<double>(s.count - 1));
    return s;
}

// The rms of the valid values of v[begin, end) about `centre`; NaN when there is none.
double rms_about(const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Index begin, Eigen::Index end, double centre) {
    double ss = 0;
    std::int64_t count = 0;
    for (Eigen::Index i = begin; i < end; ++i)
        if (!std::isnan(v(i))) ss += (v(i) - centre) * (v(i) - centre), ++count;
    return count ? std::sqrt(ss / static_cast<double>(count)) : kNaN;
}

}  // namespace

Convergence detect_convergence(const Eigen::Ref<const Eigen::VectorXd>& v, double tau0) {
    constexpr double kFirst = 0.1, kRatio = 3, kBlock = 0.01;  // the rule of gnss_errors.hpp
    constexpr std::int64_t kMinValid = 10;
    Convergence c;
    const Eigen::Index n = v.size(), head = static_cast<Eigen::Index>(std::floor(kFirst * static_cast<double>(n)));
    const Spread first = spread(v, 0, head), rest = spread(v, head, n);
    if (first.count < kMinValid || rest.count < kMinValid || !(rest.sd > 0)) return c;
    c.ratio = first.sd / rest.sd;
    if (!(c.ratio > kRatio)) return c;
    c.found = true;
    const Eigen::Index block = std::max<Eigen::Index>(1, static_cast<Eigen::Index>(std::llround(kBlock * static_cast<double>(n))));
    Eigen::Index settled = -1;
    for (Eigen::Index b = 0; b + block <= n / 2; b += block)
        if (rms_about(v, b, b + block, rest.mean) > kRatio * rest.sd) settled = b + block;
    // Some block of the first 10 % stands out (their mean square about any centre exceeds 9 sd²); should
    // rounding of the block length leave none, the first 10 % it is.
    c.settled = static_cast<double>(settled < 0 ? head : settled) * tau0;
    return c;
}

ErrorStatistics error_statistics(const ErrorSeries& errors) {
    ErrorStatistics s;
    std::vector<double> horizontal;
    double sum2 = 0;
    // Four independent serial passes, one task each: the axes, and the horizontal errors.
    allan::parallel_for(4, [&](std::int64_t task) {
        if (task < 3) {
            const Eigen::VectorXd* axis[] = {&errors.e, &errors.n, &errors.u};
            AxisStatistics* into[] = {&s.e, &s.n, &s.u};
            *into[task] = axis_statistics(*axis[task]);
            return;
        }
        horizontal.reserve(static_cast<std::size_t>(errors.e.size()));
        for (Eigen::Index i = 0; i < errors.e.size(); ++i) {
            if (std::isnan(errors.e(i))) continue;
            const double r2 = errors.e(i) * errors.e(i) + errors.n(i) * errors.n(i);
            horizontal.push_back(std::sqrt(r2));
            sum2 += r2;
        }
    });
    if (horizontal.empty()) return s;
    const std::size_t mid = horizontal.size() / 2;
    std::nth_element(horizontal.begin(), horizontal.begin() + static_cast<std::ptrdiff_t>(mid), horizontal.end());
    s.cep50 = horizontal[mid];
    if (horizontal.size() % 2 == 0) {
        const double below = *std::max_element(horizontal.begin(), horizontal.begin() + static_cast<std::ptrdiff_t>(mid));
        s.cep50 = 0.5 * (s.cep50 + below);
    }
    s.drms2 = 2.0 * std::sqrt(sum2 / static_cast<double>(horizontal.size()));
    return s;
}

}  // namespace allan::io
