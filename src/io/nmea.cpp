#include <allan/error.hpp>
#include <allan/io/nmea.hpp>

#include "file_text.hpp"
#include "line_fields.hpp"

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

int hex_value(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

// The state and the error helper of one parse.
class Parser : public detail::LineParser {
public:
    using LineParser::LineParser;

    // NMEA numbers are plain decimals: no exponents.
    double number(const Field& f, const char* what) const { return LineParser::number(f, what, std::chars_format::fixed); }

    // A non-negative integer of at most 9 digits.
    int integer(const Field& f, const char* what) const {
        const std::string_view t = f.text;
        if (t.empty()) fail(f.column, std::string("empty ") + what);
        if (t.size() > 9) fail(f.column, std::string("bad ") + what + ": '" + std::string(t) + "'");
        int v = 0;
        for (char c : t) {
            if (!is_digit(c)) fail(f.column, std::string("bad ") + what + ": '" + std::string(t) + "'");
            v = v * 10 + (c - '0');
        }
        return v;
    }

    // hhmmss[.sss] → seconds of the day.
    double time_of_day(const Field& f) const {
        const std::string_view t = f.text;
        bool ok = t.size() >= 6 && (t.size() == 6 || (t[6] == '.'));
        for (std::size_t i = 0; ok && i < t.size(); ++i) ok = (i == 6) || is_digit(t[i]);
        if (!ok) fail(f.column, "bad UTC time (hhmmss.ss): '" + std::string(t) + "'");
        const int hh = (t[0] - '0') * 10 + (t[1] - '0');
        const int mm = (t[2] - '0') * 10 + (t[3] - '0');
        double ss = 0;
        const std::string_view s = t.substr(4);
        std::from_chars(s.data(), s.data() + s.size(), ss, std::chars_format::fixed);
        if (hh > 23 || mm > 59 || !(ss < 61.0)) fail(f.column, "UTC time out of range: '" + std::string(t) + "'");
        return hh * 3600.0 + mm * 60.0 + ss;
    }

    // ddmm.mmmm (latitude) or dddmm.mmmm (longitude) with its hemisphere → signed degrees.
    double angle(const Field& value, const Field& hemisphere, bool latitude) const {
        const char* what = latitude ? "latitude (ddmm.mmmm)" : "longitude (dddmm.mmmm)";
        const std::string_view t = value.text;
        const std::size_t dot = t.find('.');
        const std::size_t int_digits = dot == std::string_view::npos ? t.size() : dot;
        bool ok = int_digits >= 3 && int_digits <= (latitude ? 4u : 5u);
        for (std::size_t i = 0; ok && i < t.size(); ++i) ok = (i == dot) || is_digit(t[i]);
        if (!ok) fail(value.column, std::string("bad ") + what + ": '" + std::string(t) + "'");
        int degrees = 0;
        for (std::size_t i = 0; i + 2 < int_digits; ++i) degrees = degrees * 10 + (t[i] - '0');
        const std::string_view m = t.substr(int_digits - 2);
        double minutes = 0;
        std::from_chars(m.data(), m.data() + m.size(), minutes, std::chars_format::fixed);
        const double deg = degrees + minutes / 60.0;
        if (!(minutes < 60.0) || deg > (latitude ? 90.0 : 180.0))
            fail(value.column, std::string(what) + " out of range: '" + std::string(t) + "'");
        const std::string_view h = hemisphere.text;
        const char positive = latitude ? 'N' : 'E', negative = latitude ? 'S' : 'W';
        if (h.size() != 1 || (h[0] != positive && h[0] != negative))
            fail(hemisphere.column, std::string("bad hemisphere '") + std::string(h) + "', expected " + positive +
                                        " or " + negative);
        return h[0] == negative ? -deg : deg;
    }

    void unit_metres(const Field& f) const {
        if (f.text != "M") fail(f.column, "bad unit '" + std::string(f.text) + "', expected M");
    }

    void require_fields(const std::vector<Field>& fields, std::size_t needed, std::int64_t end_column) const {
        if (fields.size() < needed + 1)
            fail(end_column, std::string(fields[0].text) + " has " + std::to_string(fields.size() - 1) +
                                 " field(s), at least " + std::to_string(needed) + " expected (truncated sentence?)");
    }

    std::int64_t line_no() const { return line_no_; }

};

constexpr double kDay = 86400.0;

// The day number (days since 1980-01-06) of a GGA at time of day `tod`, given an RMC's day and time of day:
// the same day unless the two times are more than 12 h apart (a midnight between them).
double day_of(double tod, double rmc_day, double rmc_tod) {
    if (tod - rmc_tod < -kDay / 2) return rmc_day + 1;
    if (tod - rmc_tod > kDay / 2) return rmc_day - 1;
    return rmc_day;
}

}  // namespace

SolutionFile parse_nmea(const std::string& text, const std::string& source) {
    detail::require_text(text, source);
    SolutionFile out;
    out.path = source;
    out.format = "nmea";
    out.kind = PositionKind::geodetic;
    out.time_system = TimeSystem::utc;

    Parser p(source);
    std::vector<Field> fields;
    std::vector<double> tods;  // time of day of each epoch, until its date is known
    std::size_t dated = 0;     // epochs [0, dated) have their full time
    bool have_rmc = false;
    double rmc_day = 0, rmc_tod = 0;
    std::int64_t gga_seen = 0;

    detail::TextLines lines(text);
    std::string_view line;
    while (lines.next(line)) {
        const std::int64_t line_no = lines.number();
        p.set_line(line_no);
        while (!line.empty() && is_blank(line.back())) line.remove_suffix(1);
        std::size_t start = 0;
        while (start < line.size() && is_blank(line[start])) ++start;
        if (start == line.size()) continue;
        if (line[start] != '$' && line[start] != '!')
            p.fail(static_cast<std::int64_t>(start + 1), "not an NMEA sentence (expected '$')");

        // Checksum: XOR of the bytes between '$' and '*'.
        const std::size_t star = line.find('*', start);
        const std::size_t body_end = star == std::string_view::npos ? line.size() : star;
        if (star != std::string_view::npos) {
            unsigned sum = 0;
            for (std::size_t i = start + 1; i < star; ++i) sum ^= static_cast<unsigned char>(line[i]);
            const std::string_view given = line.substr(star + 1);
            const int hi = given.size() == 2 ? hex_value(given[0]) : -1;
            const int lo = given.size() == 2 ? hex_value(given[1]) : -1;
            if (hi < 0 || lo < 0 || static_cast<unsigned>(hi * 16 + lo) != sum) {
                ++out.skipped;
                continue;
            }
        }
        if (line[start] == '!') continue;  // encapsulated sentences (AIS, ...) carry no position

        fields.clear();
        for (std::size_t i = start + 1;;) {
            const std::size_t comma = line.find(',', i);
            const std::size_t end = comma == std::string_view::npos || comma > body_end ? body_end : comma;
            fields.push_back({line.substr(i, end - i), static_cast<std::int64_t>(i + 1)});
            if (end == body_end) break;
            i = end + 1;
        }
        const std::string_view address = fields[0].text;
        const bool gga = address.size() == 5 && address.substr(2) == "GGA" && address[0] != 'P';
        const bool rmc = address.size() == 5 && address.substr(2) == "RMC" && address[0] != 'P';
        const auto end_column = static_cast<std::int64_t>(body_end + 1);

        if (gga) {
            ++gga_seen;
            p.require_fields(fields, 12, end_column);
            const int quality = p.integer(fields[6], "GGA quality");
            if (quality > 9) p.fail(fields[6].column, "GGA quality " + std::to_string(quality) + " is not 0-9");
            if (quality == 0) {  // no fix: no position to read
                ++out.skipped;
                continue;
            }
            SolutionEpoch e;
            const double tod = p.time_of_day(fields[1]);
            e.a = p.angle(fields[2], fields[3], true);
            e.b = p.angle(fields[4], fields[5], false);
            e.quality = quality;
            e.satellites = fields[7].text.empty() ? 0 : p.integer(fields[7], "GGA satellite count");
            const double altitude = p.number(fields[9], "GGA altitude");
            p.unit_metres(fields[10]);
            const double separation = p.number(fields[11], "GGA geoid separation");
            p.unit_metres(fields[12]);
            e.c = altitude + separation;
            e.line = line_no;
            if (have_rmc) {
                e.time = day_of(tod, rmc_day, rmc_tod) * kDay + tod;
                ++dated;
            }
            out.epochs.push_back(e);
            tods.push_back(tod);
        } else if (rmc) {
            p.require_fields(fields, 9, end_column);
            const std::string_view status = fields[2].text;
            if (status != "A" && status != "V")
                p.fail(fields[2].column, "bad RMC status '" + std::string(status) + "', expected A or V");
            if (status == "V" && (fields[1].text.empty() || fields[9].text.empty())) continue;  // no date
            const double tod = p.time_of_day(fields[1]);
            const Field& d = fields[9];
            bool ok = d.text.size() == 6;
            for (std::size_t i = 0; ok && i < 6; ++i) ok = is_digit(d.text[i]);
            if (!ok) p.fail(d.column, "bad RMC date (ddmmyy): '" + std::string(d.text) + "'");
            const int day = (d.text[0] - '0') * 10 + (d.text[1] - '0');
            const int month = (d.text[2] - '0') * 10 + (d.text[3] - '0');
            const int yy = (d.text[4] - '0') * 10 + (d.text[5] - '0');
            const int year = yy >= 80 ? 1900 + yy : 2000 + yy;
            static constexpr int kDays[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
            const bool leap = year % 4 == 0 && (year % 100 != 0 || year % 400 == 0);
            if (month < 1 || month > 12 || day < 1 || day > kDays[month - 1] || (month == 2 && day == 29 && !leap))
                p.fail(d.column, "RMC date out of range: '" + std::string(d.text) + "'");
            rmc_day = std::round(seconds_since_gps_epoch(year, month, day, 0, 0, 0) / kDay);
            rmc_tod = tod;
            if (!have_rmc) {  // the GGAs before the first RMC take its date
                for (; dated < out.epochs.size(); ++dated)
                    out.epochs[dated].time = day_of(tods[dated], rmc_day, rmc_tod) * kDay + tods[dated];
                have_rmc = true;
            }
        }
    }

    if (out.epochs.empty()) {
        if (gga_seen == 0 && out.skipped == 0) throw parse_error(source, 0, 0, "no GGA sentence");
        throw parse_error(source, 0, 0,
                          "no GGA sentence with a fix (" + std::to_string(out.skipped) +
                              " sentence(s) skipped: quality 0 or bad checksum)");
    }
    if (!have_rmc)
        throw parse_error(source, out.epochs.front().line, 0,
                          "GGA without a date: the file has no RMC sentence with a date");
    return out;
}

SolutionFile read_nmea(const std::string& path) { return parse_nmea(read_file_text(path), path); }

}  // namespace allan::io
