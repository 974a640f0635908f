#pragma once
/// @file
/// The cluster sizes m (τ = m·τ0) at which a statistic is evaluated (docs/design.md §2).

#include <allan/error.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace allan {

/// A rule that yields cluster sizes m = 1, 2, ... up to the largest m a statistic can use.
class TauGrid {
public:
    enum class Kind { octave, decade, all, per_decade, explicit_list };

    /// m = 1, 2, 4, 8, ...
    static TauGrid octave() { return TauGrid(Kind::octave); }
    /// m = 1, 2, 4, 10, 20, 40, 100, ... (Stable32's decade spacing).
    static TauGrid decade() { return TauGrid(Kind::decade); }
    /// Every m = 1, 2, 3, ...
    static TauGrid all() { return TauGrid(Kind::all); }
    /// The largest K of per_decade(): at 10000 per decade every m up to 4000 is on the grid already (use all()).
    static constexpr int max_per_decade = 10000;

    /// K log-spaced m per decade: m_j = round(10^(j/K)), duplicates removed. @param per_decade 1 <= K <= max_per_decade.
    static TauGrid per_decade(int per_decade) {
        if (per_decade < 1 || per_decade > max_per_decade)
            detail::throw_invalid_argument("per-decade grid needs 1 <= K <= " + std::to_string(max_per_decade) + ", got " +
                                           std::to_string(per_decade));
        TauGrid g(Kind::per_decade);
        g.per_decade_ = per_decade;
        return g;
    }
    /// The largest m of explicit_list(): 2^53, exact as a double τ/τ0, and far beyond any series in memory,
    /// so that the statistics' 2m, 3m, 4m cannot overflow std::int64_t.
    static constexpr std::int64_t max_cluster_size = std::int64_t(1) << 53;

    /// Exactly these m (sorted, duplicates removed); each must lie in [1, max_cluster_size], and a statistic
    /// throws if one has no term (unless skip_out_of_range()).
    static TauGrid explicit_list(std::vector<std::int64_t> m) {
        if (m.empty()) detail::throw_invalid_argument("explicit tau grid is empty");
        for (std::int64_t v : m)
            if (v < 1 || v > max_cluster_size)
                detail::throw_invalid_argument("cluster size m must lie in [1, 2^53], got " + std::to_string(v));
        std::sort(m.begin(), m.end());
        m.erase(std::unique(m.begin(), m.end()), m.end());
        TauGrid g(Kind::explicit_list);
        g.explicit_ = std::move(m);
        return g;
    }

    /// Parses the command's --taus text: `octave`, `decade`, `all`, `per-decade:K`, or a list (see parse_list).
    /// @param tau0  sample interval [s], needed only by a list in seconds.
    static TauGrid parse(const std::string& text, double tau0 = std::numeric_limits<double>::quiet_NaN()) {
        if (text == "octave") return octave();
        if (text == "decade") return decade();
        if (text == "all") return all();
        const std::string prefix = "per-decade:";
        if (text.compare(0, prefix.size(), prefix) == 0) {
            const std::int64_t k = parse_positive(text.substr(prefix.size()), text, prefix.size());
            if (k > max_per_decade)  // checked before narrowing, so that 2147483648 is not read as a negative int
                detail::throw_invalid_argument("tau grid '" + text + "': per-decade:K needs K <= " + std::to_string(max_per_decade) +
                                               " (use all for every m), got " + std::to_string(k));
            return per_decade(static_cast<int>(k));
        }
        return explicit_list(parse_list(text, tau0));
    }

    /// Whether `text` is a list of τ in seconds (`10s,100s`), which parse() converts with tau0.
    static bool in_seconds(const std::string& text) { return !text.empty() && text.back() == 's' && !is_keyword(text); }

    /// Throws what parse(text, tau0) throws for a bad text, for any tau0: a seconds list is checked
    /// except for being whole multiples of tau0 (for a command, before the series that gives tau0 is read).
    static void check(const std::string& text) {
        if (in_seconds(text))
            parse_fields(text, 1.0, false);
        else
            parse(text);
    }

    /// The values of a list, in the order written (not sorted, duplicates kept): either cluster sizes m
    /// (`1,10,100`) or cluster times in seconds (`10s,100s,1e4s`; τ = m·τ0, so each τ/τ0 must be an integer
    /// within 1e-9 relative). A list is one or the other: `10s,20` is refused, since a user who writes one
    /// unit may mean it for all. @param tau0 sample interval [s], finite and > 0 for a list in seconds.
    static std::vector<std::int64_t> parse_list(const std::string& text, double tau0 = std::numeric_limits<double>::quiet_NaN()) {
        if (in_seconds(text) && !(std::isfinite(tau0) && tau0 > 0))
            detail::throw_invalid_argument("tau grid '" + text + "' is in seconds: it needs the sample interval tau0 (finite and > 0), got " +
                                           number_text(tau0));
        return parse_fields(text, tau0, true);
    }

    /// This grid, but an explicit m that has no term for the statistic and series (m too large, or every
    /// term touching a gap) is left out of the curve and listed in its `skipped` instead of throwing.
    /// The other grids stop at the largest usable m anyway.
    TauGrid skip_out_of_range(bool skip = true) const {
        TauGrid g = *this;
        g.skip_out_of_range_ = skip;
        return g;
    }
    bool skips_out_of_range() const noexcept { return skip_out_of_range_; }

    Kind kind() const noexcept { return kind_; }
    bool is_explicit() const noexcept { return kind_ == Kind::explicit_list; }

    /// Ascending cluster sizes m <= m_max. An explicit list is returned whole: the statistic checks it.
    std::vector<std::int64_t> cluster_sizes(std::int64_t m_max) const {
        if (kind_ == Kind::explicit_list) return explicit_;
        std::vector<std::int64_t> out;
        switch (kind_) {
            case Kind::octave:
                for (std::int64_t m = 1; m <= m_max; m *= 2) out.push_back(m);
                break;
            case Kind::decade:
                for (std::int64_t d = 1; d <= m_max; d *= 10)
                    for (std::int64_t f : {1, 2, 4})
                        if (f * d <= m_max) out.push_back(f * d);
                break;
            case Kind::all:
                for (std::int64_t m = 1; m <= m_max; ++m) out.push_back(m);
                break;
            case Kind::per_decade:
                for (int j = 0;; ++j) {
                    const double v = std::round(std::pow(10.0, static_cast<double>(j) / per_decade_));
                    if (v > static_cast<double>(m_max)) break;
                    const auto m = static_cast<std::int64_t>(v);
                    if (out.empty() || out.back() != m) out.push_back(m);
                }
                break;
            case Kind::explicit_list:
                break;
        }
        return out;
    }

    /// The text form that parse() reads back.
    std::string to_string() const {
        switch (kind_) {
            case Kind::octave: return "octave";
            case Kind::decade: return "decade";
            case Kind::all: return "all";
            case Kind::per_decade: return "per-decade:" + std::to_string(per_decade_);
            case Kind::explicit_list: break;
        }
        std::string s;
        for (std::int64_t m : explicit_) s += (s.empty() ? "" : ",") + std::to_string(m);
        return s;
    }

private:
    explicit TauGrid(Kind kind) : kind_(kind) {}

    static constexpr const char* expected =
        "expected octave, decade, all, per-decade:K, a list of positive integers m, or a list of times in seconds (10s,1e4s)";

    static bool is_keyword(const std::string& text) {
        return text == "octave" || text == "decade" || text == "all" || text.compare(0, 11, "per-decade:") == 0;
    }

    static std::string number_text(double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.12g", v);
        return buf;
    }

    // The comma-separated fields of a list; with `resolve`, seconds become m = τ/τ0.
    static std::vector<std::int64_t> parse_fields(const std::string& text, double tau0, bool resolve) {
        const bool seconds = in_seconds(text);
        std::vector<std::int64_t> m;
        std::size_t start = 0;
        while (start <= text.size()) {
            const std::size_t comma = std::min(text.find(',', start), text.size());
            const std::string field = text.substr(start, comma - start);
            const bool field_seconds = !field.empty() && field.back() == 's';
            if (field_seconds != seconds)
                detail::throw_invalid_argument("tau grid '" + text + "', column " + std::to_string(start + 1) + ": '" + field +
                                               "' mixes units: give every value in seconds (10s,20s) or every one as a cluster size m (10,20)");
            m.push_back(seconds ? parse_seconds(field, text, start, tau0, resolve) : parse_positive(field, text, start));
            start = comma + 1;
        }
        return m;
    }

    // One field `<τ>s`: τ > 0 finite; resolved, the integer m = τ/τ0 (within 1e-9 relative).
    static std::int64_t parse_seconds(const std::string& field, const std::string& text, std::size_t offset, double tau0, bool resolve) {
        const std::string where = "tau grid '" + text + "', column " + std::to_string(offset + 1);
        const std::string number = field.substr(0, field.size() - 1);
        double tau = 0;
        const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), tau);
        if (number.empty() || ec != std::errc() || end != number.data() + number.size() || !std::isfinite(tau) || !(tau > 0))
            detail::throw_invalid_argument(where + ": " + expected + ", got '" + field + "'");
        if (!resolve) return 1;
        const double ratio = tau / tau0;
        const double m = std::round(ratio);
        if (!(m >= 1) || std::abs(ratio - m) > 1e-9 * ratio)
            detail::throw_invalid_argument(where + ": " + number + " s is not a whole number of samples of tau0 = " + number_text(tau0) +
                                           " s (tau/tau0 = " + number_text(ratio) + ")");
        if (m > static_cast<double>(max_cluster_size))
            detail::throw_invalid_argument(where + ": " + number + " s is " + number_text(m) + " samples of tau0 = " + number_text(tau0) +
                                           " s, beyond the largest cluster size 2^53");
        return static_cast<std::int64_t>(m);
    }

    static std::int64_t parse_positive(const std::string& field, const std::string& text, std::size_t offset) {
        const std::string where = "tau grid '" + text + "', column " + std::to_string(offset + 1);
        const bool digits = !field.empty() && std::all_of(field.begin(), field.end(), [](char c) { return c >= '0' && c <= '9'; });
        std::int64_t v = 0;
        const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
        if (digits && ec == std::errc::result_out_of_range)
            detail::throw_invalid_argument(where + ": " + field + " is out of range (at most " +
                                           std::to_string(std::numeric_limits<std::int64_t>::max()) + ")");
        if (!digits || ec != std::errc() || end != field.data() + field.size() || v < 1)
            detail::throw_invalid_argument(where + ": " + expected + ", got '" + field + "'");
        return v;
    }

    Kind kind_;
    bool skip_out_of_range_ = false;
    int per_decade_ = 0;
    std::vector<std::int64_t> explicit_;
};

}  // namespace allan
