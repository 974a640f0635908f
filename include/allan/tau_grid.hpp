#pragma once
/// @file
/// The cluster sizes m (τ = m·τ0) at which a statistic is evaluated (DESIGN §2).

#include <allan/error.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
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
    /// throws if one has no term.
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

    /// Parses the command's --taus text: `octave`, `decade`, `all`, `per-decade:K`, or `m1,m2,...`.
    static TauGrid parse(const std::string& text) {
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
        std::vector<std::int64_t> m;
        std::size_t start = 0;
        while (start <= text.size()) {
            const std::size_t comma = std::min(text.find(',', start), text.size());
            m.push_back(parse_positive(text.substr(start, comma - start), text, start));
            start = comma + 1;
        }
        return explicit_list(std::move(m));
    }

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

    static std::int64_t parse_positive(const std::string& field, const std::string& text, std::size_t offset) {
        const std::string where = "tau grid '" + text + "', column " + std::to_string(offset + 1);
        const bool digits = !field.empty() && std::all_of(field.begin(), field.end(), [](char c) { return c >= '0' && c <= '9'; });
        std::int64_t v = 0;
        const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
        if (digits && ec == std::errc::result_out_of_range)
            detail::throw_invalid_argument(where + ": " + field + " is out of range (at most " +
                                           std::to_string(std::numeric_limits<std::int64_t>::max()) + ")");
        if (!digits || ec != std::errc() || end != field.data() + field.size() || v < 1)
            detail::throw_invalid_argument(where + ": expected octave, decade, all, per-decade:K or a list of "
                                           "positive integers m, got '" + field + "'");
        return v;
    }

    Kind kind_;
    int per_decade_ = 0;
    std::vector<std::int64_t> explicit_;
};

}  // namespace allan
