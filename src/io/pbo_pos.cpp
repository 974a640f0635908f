#include <allan/error.hpp>
#include <allan/io/pbo_pos.hpp>

#include "file_text.hpp"
#include "line_fields.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <vector>

namespace allan::io {
namespace {

using detail::Field;
using detail::is_blank;
using detail::is_digit;
using detail::split_blanks;

constexpr std::size_t kRowFields = 25;
constexpr double kMjdOfGpsEpoch = 44244.0;  // 1980-01-06 00:00
constexpr std::string_view kNeuLabel = "NEU Reference position";

class Parser : public detail::LineParser {
public:
    using LineParser::LineParser;

    // A field of exactly `digits` decimal digits, split into two-digit groups from the right (the
    // leading group takes the rest): YYYYMMDD → {YYYY, MM, DD}, HHMMSS → {HH, MM, SS}.
    std::array<int, 3> digit_groups(const Field& f, std::size_t digits, const char* what) const {
        bool ok = f.text.size() == digits;
        for (std::size_t i = 0; ok && i < digits; ++i) ok = is_digit(f.text[i]);
        if (!ok) fail(f.column, std::string("bad ") + what + ": '" + std::string(f.text) + "'");
        std::array<int, 3> g{0, 0, 0};
        for (std::size_t i = 0; i < digits; ++i) {
            const std::size_t k = i < digits - 4 ? 0 : i < digits - 2 ? 1 : 2;
            g[k] = g[k] * 10 + (f.text[i] - '0');
        }
        return g;
    }

};

bool valid_date(int year, int month, int day) {
    static constexpr int kDays[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    const bool leap = year % 4 == 0 && (year % 100 != 0 || year % 400 == 0);
    return year >= 1900 && month >= 1 && month <= 12 && day >= 1 && day <= kDays[month - 1] &&
           !(month == 2 && day == 29 && !leap);
}

// Signed square root of a covariance from a correlation and two standard deviations (RTKLIB's convention).
double signed_sqrt_cov(double r, double s1, double s2) {
    const double c = r * s1 * s2;
    return c < 0 ? -std::sqrt(-c) : std::sqrt(c);
}

}  // namespace

SolutionFile parse_pbo_pos(const std::string& text, const std::string& source) {
    detail::require_text(text, source);
    SolutionFile out;
    out.path = source;
    out.format = "pbo";
    out.source_format = SolutionFormat::pbo;
    out.kind = PositionKind::enu;
    out.time_system = TimeSystem::gpst;

    Parser p(source);
    std::vector<Field> f;
    bool in_rows = false;
    detail::TextLines lines(text);
    std::string_view line;
    while (lines.next(line)) {
        const std::int64_t line_no = lines.number();
        p.set_line(line_no);
        while (!line.empty() && is_blank(line.back())) line.remove_suffix(1);

        if (!in_rows) {
            if (line.substr(0, kNeuLabel.size()) == kNeuLabel) {
                const std::size_t colon = line.find(':');
                if (colon == std::string_view::npos)
                    p.fail(static_cast<std::int64_t>(kNeuLabel.size() + 1), "expected ':' after " + std::string(kNeuLabel));
                split_blanks(line, colon + 1, f);
                if (f.size() < 3 || (f.size() > 3 && f[3].text.front() != '('))
                    p.fail(static_cast<std::int64_t>(colon + 2),
                           "expected latitude, longitude and height (and a frame in parentheses)");
                const double lat = p.number(f[0], "reference latitude");
                double lon = p.number(f[1], "reference longitude");
                const double h = p.number(f[2], "reference height");
                if (std::abs(lat) > 90) p.fail(f[0].column, "reference latitude out of [-90, 90]");
                if (lon <= -180 || lon > 360) p.fail(f[1].column, "reference longitude out of (-180, 360]");
                if (lon > 180) lon -= 360;  // 0–360° E → (−180, 180]
                out.reference_geodetic = std::array<double, 3>{lat, lon, h};
            } else if (line.substr(0, 9) == "*YYYYMMDD") {
                if (!out.reference_geodetic)
                    p.fail(1, "title line before any '" + std::string(kNeuLabel) + "' line: not a PBO .pos header");
                in_rows = true;
            }
            continue;
        }

        split_blanks(line, 0, f);
        if (f.empty()) continue;
        if (f.size() != kRowFields) {
            const std::int64_t column = f.size() < kRowFields ? static_cast<std::int64_t>(line.size() + 1)
                                                              : f[kRowFields].column;
            p.fail(column, "row has " + std::to_string(f.size()) + " fields, " + std::to_string(kRowFields) +
                               " expected (date time MJD X Y Z Sx Sy Sz Rxy Rxz Ryz NLat Elong Height dN dE dU "
                               "Sn Se Su Rne Rnu Reu Soln)");
        }
        const auto date = p.digit_groups(f[0], 8, "date (YYYYMMDD)");
        if (!valid_date(date[0], date[1], date[2])) p.fail(f[0].column, "date out of range: '" + std::string(f[0].text) + "'");
        const auto hms = p.digit_groups(f[1], 6, "time (HHMMSS)");
        if (hms[0] > 23 || hms[1] > 59 || hms[2] > 60) p.fail(f[1].column, "time out of range: '" + std::string(f[1].text) + "'");

        SolutionEpoch e;
        e.time = seconds_since_gps_epoch(date[0], date[1], date[2], hms[0], hms[1], hms[2]);
        const double mjd = p.number(f[2], "MJD");
        if (std::abs(mjd - (e.time / 86400.0 + kMjdOfGpsEpoch)) > 1e-3)
            p.fail(f[2].column, "MJD " + std::string(f[2].text) + " disagrees with the date and time");
        static const char* const kNames[] = {"X", "Y", "Z", "Sx", "Sy", "Sz", "Rxy", "Rxz", "Ryz", "NLat", "Elong",
                                             "Height", "dN", "dE", "dU", "Sn", "Se", "Su", "Rne", "Rnu", "Reu"};
        double v[21];
        for (std::size_t k = 0; k < 21; ++k) v[k] = p.number(f[3 + k], kNames[k]);
        for (std::size_t k : {3u, 4u, 5u, 15u, 16u, 17u})
            if (v[k] < 0) p.fail(f[3 + k].column, std::string("negative standard deviation ") + kNames[k]);
        for (std::size_t k : {6u, 7u, 8u, 18u, 19u, 20u})
            if (std::abs(v[k]) > 1) p.fail(f[3 + k].column, std::string("correlation ") + kNames[k] + " out of [-1, 1]");
        const double dn = v[12], de = v[13], du = v[14], sn = v[15], se = v[16], su = v[17];
        const double rne = v[18], rnu = v[19], reu = v[20];
        e.a = de;
        e.b = dn;
        e.c = du;
        e.sd = {se, sn, su, signed_sqrt_cov(rne, se, sn), signed_sqrt_cov(rnu, sn, su), signed_sqrt_cov(reu, su, se)};
        e.line = line_no;
        out.epochs.push_back(e);
    }
    if (!in_rows)
        throw parse_error(source, 0, 0, "no '*YYYYMMDD HHMMSS ...' title line: not a PBO .pos file");
    if (out.epochs.empty()) throw parse_error(source, 0, 0, "no data rows after the title line");
    return out;
}

SolutionFile read_pbo_pos(const std::string& path) { return parse_pbo_pos(read_file_text(path), path); }

}  // namespace allan::io
