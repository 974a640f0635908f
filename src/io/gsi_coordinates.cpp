#include <allan/error.hpp>
#include <allan/io/gsi_coordinates.hpp>
#include <allan/io/solution.hpp>

#include "file_text.hpp"
#include "line_fields.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string_view>

namespace allan::io {
namespace {

using detail::Field;
using detail::is_blank;
using detail::is_digit;
using detail::split_blanks;

bool valid_date(int year, int month, int day) {
    static constexpr int kDays[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    const bool leap = year % 4 == 0 && (year % 100 != 0 || year % 400 == 0);
    return year >= 1900 && month >= 1 && month <= 12 && day >= 1 && day <= kDays[month - 1] &&
           !(month == 2 && day == 29 && !leap);
}

class Parser : public detail::LineParser {
public:
    using LineParser::LineParser;

    // 1 to 4 decimal digits.
    int digits(std::string_view t, std::int64_t column, const char* what) const {
        if (t.empty() || t.size() > 4) fail(column, std::string("bad ") + what + ": '" + std::string(t) + "'");
        int v = 0;
        for (char c : t) {
            if (!is_digit(c)) fail(column, std::string("bad ") + what + ": '" + std::string(t) + "'");
            v = v * 10 + (c - '0');
        }
        return v;
    }

};

constexpr std::size_t kRowFields = 10;

}  // namespace

std::vector<StationCoordinates> parse_gsi_coordinates(const std::string& text, const std::string& source) {
    detail::require_text(text, source);
    Parser p(source);
    std::vector<StationCoordinates> rows;
    std::vector<Field> f;
    std::string block;  // the open block's name, empty outside blocks
    std::int64_t block_line = 0;
    bool saw_data = false;
    std::string e_name, id;

    detail::TextLines lines(text);
    std::string_view line;
    while (lines.next(line)) {
        const std::int64_t line_no = lines.number();
        p.set_line(line_no);
        while (!line.empty() && is_blank(line.back())) line.remove_suffix(1);
        if (line.empty()) continue;

        if (line.front() == '+') {
            if (!block.empty())
                p.fail(1, "block '" + std::string(line) + "' opened inside +" + block + " (line " +
                              std::to_string(block_line) + ")");
            block = std::string(line.substr(1));
            block_line = line_no;
            if (block.empty()) p.fail(2, "block without a name after '+'");
            if (block == "DATA") saw_data = true;
            continue;
        }
        if (line.front() == '-') {
            if (block.empty() || line.substr(1) != block)
                p.fail(1, "'" + std::string(line) + "' closes " + (block.empty() ? "no open block" : "+" + block));
            block.clear();
            continue;
        }
        if (block.empty()) p.fail(1, "text outside a +BLOCK ... -BLOCK");

        if (block == "SITE/INF") {
            split_blanks(line, 0, f);
            if (f.size() >= 2 && (f[0].text == "E_NAME" || f[0].text == "ID")) {
                const auto from = static_cast<std::size_t>(f[1].column - 1);
                (f[0].text == "E_NAME" ? e_name : id) = std::string(line.substr(from));
            }
            continue;
        }
        if (block != "DATA" || line.front() == '*') continue;

        split_blanks(line, 0, f);
        if (f.size() != kRowFields) {
            const std::int64_t column = f.size() < kRowFields ? static_cast<std::int64_t>(line.size() + 1)
                                                              : f[kRowFields].column;
            p.fail(column, "row has " + std::to_string(f.size()) +
                               " fields, 10 expected (yyyy mm dd HH:MM:SS X Y Z lat lon h)");
        }
        if (f[0].text.size() != 4) p.fail(f[0].column, "bad year: '" + std::string(f[0].text) + "'");
        const int year = p.digits(f[0].text, f[0].column, "year");
        const int month = p.digits(f[1].text, f[1].column, "month");
        const int day = p.digits(f[2].text, f[2].column, "day");
        if (!valid_date(year, month, day))
            p.fail(f[0].column, "date out of range: " + std::string(f[0].text) + " " + std::string(f[1].text) + " " +
                                    std::string(f[2].text));
        const std::string_view t = f[3].text;
        if (t.size() != 8 || t[2] != ':' || t[5] != ':') p.fail(f[3].column, "bad time (HH:MM:SS): '" + std::string(t) + "'");
        const int hh = p.digits(t.substr(0, 2), f[3].column, "time (HH:MM:SS)");
        const int mm = p.digits(t.substr(3, 2), f[3].column, "time (HH:MM:SS)");
        const int ss = p.digits(t.substr(6, 2), f[3].column, "time (HH:MM:SS)");
        if (hh > 23 || mm > 59 || ss > 60) p.fail(f[3].column, "time out of range: '" + std::string(t) + "'");

        StationCoordinates r{};
        r.x = p.number(f[4], "X");
        r.y = p.number(f[5], "Y");
        r.z = p.number(f[6], "Z");
        r.lat = p.number(f[7], "latitude");
        r.lon = p.number(f[8], "longitude");
        r.h = p.number(f[9], "height");
        if (std::abs(r.lat) > 90) p.fail(f[7].column, "latitude out of [-90, 90]");
        if (r.lon <= -180 || r.lon > 360) p.fail(f[8].column, "longitude out of (-180, 360]");
        if (r.lon > 180) r.lon -= 360;
        r.time = seconds_since_gps_epoch(year, month, day, hh, mm, ss);
        r.line = line_no;
        rows.push_back(std::move(r));
    }
    if (!block.empty())
        throw parse_error(source, block_line, 1, "+" + block + " is not closed by -" + block);
    if (!saw_data) throw parse_error(source, 0, 0, "no +DATA block: not a GSI coordinate file");
    if (rows.empty()) throw parse_error(source, 0, 0, "no coordinate rows in the +DATA block");
    const std::string& name = !e_name.empty() ? e_name : id;
    for (auto& r : rows) r.name = name;
    return rows;
}

std::vector<StationCoordinates> read_gsi_coordinates(const std::string& path) {
    return parse_gsi_coordinates(read_file_text(path), path);
}

StationCoordinates gsi_coordinates_at(const std::vector<StationCoordinates>& rows, int year, int month, int day) {
    const double start = seconds_since_gps_epoch(year, month, day, 0, 0, 0);
    for (const auto& r : rows)
        if (r.time >= start && r.time < start + 86400.0) return r;
    char date[32];
    std::snprintf(date, sizeof date, "%04d-%02d-%02d", year, month, day);
    allan::detail::throw_invalid_argument(std::string("no GSI coordinates for ") + date +
                                   (rows.empty() ? std::string() : " (station " + rows.front().name + ")"));
}

}  // namespace allan::io
