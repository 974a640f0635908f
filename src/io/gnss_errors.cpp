#include <allan/error.hpp>
#include <allan/io/gnss_errors.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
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

UniformGrid make_uniform_grid(const SolutionFile& file, double tolerance) {
    const auto& ep = file.epochs;
    if (ep.size() < 2)
        throw invalid_argument(file.path + ": " + std::to_string(ep.size()) + " solution epoch(s): at least 2 are needed");
    // The modal interval, on a microsecond scale so that printed times with rounding still agree.
    std::map<long long, std::int64_t> counts;
    for (std::size_t i = 1; i < ep.size(); ++i) {
        const double dt = ep[i].time - ep[i - 1].time;
        if (dt < 0)
            throw parse_error(file.path, ep[i].line, 0,
                              "time goes backwards (" + std::to_string(-dt) + " s before the epoch of line " +
                                  std::to_string(ep[i - 1].line) + ")");
        if (dt == 0) throw parse_error(file.path, ep[i].line, 0, "duplicate epoch (the same time as line " + std::to_string(ep[i - 1].line) + ")");
        ++counts[std::llround(dt * 1e6)];
    }
    const auto modal = std::max_element(counts.begin(), counts.end(),
                                        [](const auto& a, const auto& b) { return a.second < b.second; });
    UniformGrid g;
    g.tau0 = static_cast<double>(modal->first) * 1e-6;
    g.t0 = ep.front().time;
    g.slot.reserve(ep.size());
    for (const SolutionEpoch& e : ep) {
        const double k = (e.time - g.t0) / g.tau0;
        const double nearest = std::round(k);
        if (std::abs(k - nearest) > tolerance)
            throw parse_error(file.path, e.line, 0,
                              "epoch off the " + std::to_string(g.tau0) + " s grid by " +
                                  std::to_string((k - nearest) * g.tau0) + " s");
        g.slot.push_back(static_cast<std::int64_t>(nearest));
    }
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
    // Every kept epoch in ECEF (or in the file's local frame when it has no base).
    std::vector<std::array<double, 3>> points;
    std::vector<std::int64_t> slots;
    for (std::size_t i = 0; i < file.epochs.size(); ++i) {
        const SolutionEpoch& e = file.epochs[i];
        if (!kept(e)) {
            ++out.filtered;
            continue;
        }
        std::array<double, 3> p{};
        if (file.kind == PositionKind::geodetic) {
            const Ecef x = to_ecef(Geodetic{e.a, e.b, e.c});
            p = {x.x, x.y, x.z};
        } else if (file.kind == PositionKind::ecef || local_only) {
            p = {e.a, e.b, e.c};
        } else {
            const Ecef x = base->ecef({e.a, e.b, e.c});
            p = {x.x, x.y, x.z};
        }
        points.push_back(p);
        slots.push_back(out.grid.slot[i]);
    }
    out.epochs = static_cast<std::int64_t>(points.size());
    if (points.empty()) throw invalid_argument(file.path + ": no solution is left after the quality filter");

    // The mean about the first point keeps every digit of a 6e6 m coordinate.
    std::array<double, 3> mean = points.front();
    {
        std::array<double, 3> sum{};
        for (const auto& p : points)
            for (int k = 0; k < 3; ++k) sum[static_cast<std::size_t>(k)] += p[static_cast<std::size_t>(k)] - points.front()[static_cast<std::size_t>(k)];
        for (int k = 0; k < 3; ++k) mean[static_cast<std::size_t>(k)] += sum[static_cast<std::size_t>(k)] / static_cast<double>(points.size());
    }

    out.e = Eigen::VectorXd::Constant(out.grid.slots, kNaN);
    out.n = out.e;
    out.u = out.e;
    if (local_only) {
        // No geodesy possible: the file's own e/n/u axes, about their mean.
        out.reference = {kNaN, kNaN, kNaN};
        out.reference_ecef = {kNaN, kNaN, kNaN};
        for (std::size_t i = 0; i < points.size(); ++i) {
            const auto s = static_cast<Eigen::Index>(slots[i]);
            out.e(s) = points[i][0] - mean[0];
            out.n(s) = points[i][1] - mean[1];
            out.u(s) = points[i][2] - mean[2];
        }
    } else {
        switch (reference.kind) {
            case ReferenceChoice::Kind::mean: out.reference_ecef = {mean[0], mean[1], mean[2]}; break;
            case ReferenceChoice::Kind::ecef: out.reference_ecef = reference.ecef; break;
            case ReferenceChoice::Kind::geodetic: out.reference_ecef = to_ecef(reference.geodetic); break;
        }
        out.reference = reference.kind == ReferenceChoice::Kind::geodetic ? reference.geodetic : to_geodetic(out.reference_ecef);
        const EnuFrame frame(out.reference);
        for (std::size_t i = 0; i < points.size(); ++i) {
            const auto enu = frame.enu(Ecef{points[i][0], points[i][1], points[i][2]});
            const auto s = static_cast<Eigen::Index>(slots[i]);
            out.e(s) = enu[0];
            out.n(s) = enu[1];
            out.u(s) = enu[2];
        }
    }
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
    s.e = axis_statistics(errors.e);
    s.n = axis_statistics(errors.n);
    s.u = axis_statistics(errors.u);
    std::vector<double> horizontal;
    double sum2 = 0;
    for (Eigen::Index i = 0; i < errors.e.size(); ++i) {
        if (std::isnan(errors.e(i))) continue;
        const double r2 = errors.e(i) * errors.e(i) + errors.n(i) * errors.n(i);
        horizontal.push_back(std::sqrt(r2));
        sum2 += r2;
    }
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
