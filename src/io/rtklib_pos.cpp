// RTKLIB .pos reader; the layouts are those of RTKLIB 2.4.3 src/solution.c (outsolhead, outpos,
// outecef, outenu, decode_solopt, decode_soltime).

#include <allan/error.hpp>
#include <allan/io/rtklib_pos.hpp>
#include <allan/parallel.hpp>

#include "file_text.hpp"
#include "line_fields.hpp"

#include <GeographicLib/Geocentric.hpp>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace allan::io {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }

// Fields are made of these bytes only; anything else in a data row is reported where it is.
struct Token {
    std::string_view text;
    std::size_t column;  // 1-based column of its first character
};

enum class Layout { llh_deg, llh_dms, xyz, enu };

[[noreturn]] void fail(const std::string& source, std::int64_t line, std::size_t column, const std::string& what) {
    throw parse_error(source, line, static_cast<std::int64_t>(column), what);
}

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

// A finite double filling the whole token (a leading '+' allowed).
double to_double(const Token& t, const std::string& source, std::int64_t line, const char* what) {
    std::string_view s = t.text;
    if (s.size() > 1 && s.front() == '+' && s[1] != '-') s.remove_prefix(1);
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v))
        fail(source, line, t.column, std::string("garbled ") + what + ": " + quoted(t.text));
    return v;
}

// An unsigned decimal integer filling the whole token, in [lo, hi].
int to_int(const Token& t, int lo, int hi, const std::string& source, std::int64_t line, const char* what) {
    int v = 0;
    const char* first = t.text.data();
    const char* last = first + t.text.size();
    const auto [end, ec] = std::from_chars(first, last, v);
    if (t.text.empty() || t.text.front() == '-' || ec == std::errc::invalid_argument || end != last)
        fail(source, line, t.column, std::string("garbled ") + what + ": " + quoted(t.text));
    if (ec == std::errc::result_out_of_range || v < lo || v > hi)
        fail(source, line, t.column,
             std::string(what) + " " + quoted(t.text) + " out of range " + std::to_string(lo) + ".." + std::to_string(hi));
    return v;
}

// The parts of `t` between the `delim` characters, with their columns.
std::vector<Token> split_on(const Token& t, char delim) {
    std::vector<Token> parts;
    std::size_t start = 0;
    for (std::size_t i = 0; i <= t.text.size(); ++i)
        if (i == t.text.size() || t.text[i] == delim) {
            parts.push_back({t.text.substr(start, i - start), t.column + start});
            start = i + 1;
        }
    return parts;
}

// Splits a data row. A blank separator means runs of blanks (RTKLIB pads its %14.9f fields with
// spaces whatever the separator). Otherwise fields lie between separators, with blanks trimmed, and
// the first one (the time) splits further at blanks: `yyyy/mm/dd hh:mm:ss` always has a space.
void split_row(std::string_view line, char sep, std::vector<Token>& out, const std::string& source,
               std::int64_t line_no) {
    out.clear();
    if (is_blank(sep)) {
        std::size_t i = 0;
        while (i < line.size()) {
            while (i < line.size() && is_blank(line[i])) ++i;
            const std::size_t start = i;
            while (i < line.size() && !is_blank(line[i])) ++i;
            if (i > start) out.push_back({line.substr(start, i - start), start + 1});
        }
        return;
    }
    std::size_t start = 0;
    bool first = true;
    while (true) {
        std::size_t end = line.find(sep, start);
        const bool last = end == std::string_view::npos;
        if (last) end = line.size();
        std::size_t a = start, b = end;
        while (a < b && is_blank(line[a])) ++a;
        while (b > a && is_blank(line[b - 1])) --b;
        if (a == b) fail(source, line_no, a + 1, std::string("empty field (separator '") + sep + "')");
        if (first) {
            std::size_t i = a;
            while (i < b) {
                const std::size_t s = i;
                while (i < b && !is_blank(line[i])) ++i;
                out.push_back({line.substr(s, i - s), s + 1});
                while (i < b && is_blank(line[i])) ++i;
            }
            first = false;
        } else {
            out.push_back({line.substr(a, b - a), a + 1});
        }
        if (last) break;
        start = end + 1;
    }
}

bool leap_year(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

int days_in_month(int y, int m) {
    static constexpr int days[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    return m == 2 && leap_year(y) ? 29 : days[m - 1];
}

// `yyyy/mm/dd` and `hh:mm:ss[.sss]` as RTKLIB's time2str writes them.
double calendar_time(const Token& date, const Token& clock, const std::string& source, std::int64_t line) {
    const std::vector<Token> d = split_on(date, '/');
    if (d.size() != 3) fail(source, line, date.column, "garbled date (yyyy/mm/dd expected): " + quoted(date.text));
    const int year = to_int(d[0], 1980, 2099, source, line, "year");
    const int month = to_int(d[1], 1, 12, source, line, "month");
    const int day = to_int(d[2], 1, days_in_month(year, month), source, line, "day");
    const std::vector<Token> t = split_on(clock, ':');
    if (t.size() != 3) fail(source, line, clock.column, "garbled time of day (hh:mm:ss expected): " + quoted(clock.text));
    const int hour = to_int(t[0], 0, 23, source, line, "hour");
    const int minute = to_int(t[1], 0, 59, source, line, "minute");
    if (t[2].text.empty() || !(t[2].text.front() >= '0' && t[2].text.front() <= '9'))
        fail(source, line, t[2].column, "garbled second: " + quoted(t[2].text));
    const double second = to_double(t[2], source, line, "second");
    if (!(second < 60.0)) fail(source, line, t[2].column, "second " + quoted(t[2].text) + " out of range 0..<60");
    return seconds_since_gps_epoch(year, month, day, hour, minute, second);
}

// `week tow`, accepted as RTKLIB's decode_soltime does: 0 <= week <= 3000, 0 <= tow < 604800.
double week_time(const Token& week, const Token& tow, const std::string& source, std::int64_t line) {
    const int w = to_int(week, 0, 3000, source, line, "GPS week");
    const double s = to_double(tow, source, line, "time of week");
    if (!(s >= 0.0 && s < 604800.0))
        fail(source, line, tow.column, "time of week " + quoted(tow.text) + " out of range 0..<604800");
    return w * 604800.0 + s;
}

// Degrees, minutes, seconds written by RTKLIB's deg2dms and "%4.0f %02.0f %08.5f": the sign is the
// degrees field's text (deg2dms writes -0 for -0.5°, which RTKLIB's own dms2deg reads as +0.5°).
double dms_angle(const Token& deg, const Token& min, const Token& sec, double max_deg, const std::string& source,
                 std::int64_t line, const char* what) {
    const double d = to_double(deg, source, line, what);
    if (d != std::floor(d)) fail(source, line, deg.column, std::string("degrees of ") + what + " not whole: " + quoted(deg.text));
    const double m = to_double(min, source, line, "minutes");
    if (!(m >= 0 && m < 60 && m == std::floor(m)))
        fail(source, line, min.column, "minutes " + quoted(min.text) + " out of range 0..59");
    const double s = to_double(sec, source, line, "seconds");
    if (!(s >= 0 && s < 60)) fail(source, line, sec.column, "seconds " + quoted(sec.text) + " out of range 0..<60");
    const double sign = deg.text.front() == '-' ? -1.0 : 1.0;
    const double v = sign * (std::fabs(d) + m / 60.0 + s / 3600.0);
    if (!(std::fabs(v) <= max_deg))
        fail(source, line, deg.column, std::string(what) + " " + quoted(deg.text) + " " + std::string(min.text) + " " +
                                           std::string(sec.text) + " beyond ±" + std::to_string(static_cast<int>(max_deg)) + "°");
    return v;
}

void check_latitude(double lat, const Token& t, const std::string& source, std::int64_t line) {
    if (!(std::fabs(lat) <= 90.0)) fail(source, line, t.column, "latitude " + quoted(t.text) + " beyond ±90°");
}

void check_longitude(double lon, const Token& t, const std::string& source, std::int64_t line) {
    if (!(lon >= -180.0 && lon <= 360.0)) fail(source, line, t.column, "longitude " + quoted(t.text) + " outside -180..360°");
}

// The title line's form, in decode_solopt's order, and the separator: the character after the title.
struct Title {
    Layout layout;
    char sep;
    std::size_t column;  // of the title substring
};

std::optional<Title> find_title(std::string_view line) {
    struct Name {
        std::string_view text;
        Layout layout;
    };
    static constexpr Name names[] = {{"x-ecef(m)", Layout::xyz},
                                     {"latitude(d'\")", Layout::llh_dms},
                                     {"latitude(deg)", Layout::llh_deg},
                                     {"e-baseline(m)", Layout::enu}};
    for (const Name& n : names) {
        const std::size_t p = line.find(n.text);
        if (p == std::string_view::npos) continue;
        const std::size_t after = p + n.text.size();
        return Title{n.layout, after < line.size() ? line[after] : ' ', p + 1};
    }
    return std::nullopt;
}

struct Header {
    bool have_title = false;
    std::int64_t title_line = 0;
    Layout layout = Layout::llh_deg;
    char sep = ' ';
    TimeSystem time_system = TimeSystem::gpst;
    std::int64_t ref_line = 0;
};

TimeSystem title_time_system(std::string_view line, std::size_t title_column, const std::string& source,
                             std::int64_t line_no) {
    std::size_t i = line.find('%') + 1;
    while (i < line.size() && is_blank(line[i])) ++i;
    std::size_t e = i;
    while (e < line.size() && !is_blank(line[e])) ++e;
    const std::string_view word = line.substr(i, e - i);
    if (word == "GPST") return TimeSystem::gpst;
    if (word == "UTC") return TimeSystem::utc;
    if (word == "JST") return TimeSystem::jst;
    if (i + 1 == title_column) return TimeSystem::gpst;  // no label at all: RTKLIB's default
    fail(source, line_no, i + 1, "unknown time system " + quoted(word) + " in the column titles (GPST, UTC or JST)");
}

// `% ref pos : ...`: the numbers in sequence (from_chars stops at the '-' of a run-together pair).
std::optional<std::array<double, 3>> parse_ref_pos(std::string_view line, std::size_t colon, char sep,
                                                   const std::string& source, std::int64_t line_no) {
    std::vector<Token> nums;
    std::vector<double> v;
    std::size_t i = colon + 1;
    while (true) {
        while (i < line.size() && (is_blank(line[i]) || line[i] == sep || line[i] == ',' || line[i] == ';' || line[i] == '|'))
            ++i;
        if (i >= line.size()) break;
        const std::size_t start = i;
        std::size_t skip = (line[i] == '+') ? 1 : 0;
        double x = 0;
        const auto [end, ec] = std::from_chars(line.data() + i + skip, line.data() + line.size(), x);
        if (ec != std::errc() || !std::isfinite(x))
            fail(source, line_no, start + 1, "garbled number in ref pos: " + quoted(line.substr(start)));
        i = static_cast<std::size_t>(end - line.data());
        nums.push_back({line.substr(start, i - start), start + 1});
        v.push_back(x);
    }
    if (v.empty()) return std::nullopt;  // RTKLIB left it empty: no reference
    if (v.size() == 3) {
        if (std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) > 1.0e6) {  // x, y, z of an xyz file
            double lat = 0, lon = 0, h = 0;
            GeographicLib::Geocentric::WGS84().Reverse(v[0], v[1], v[2], lat, lon, h);
            return std::array<double, 3>{lat, lon, h};
        }
        check_latitude(v[0], nums[0], source, line_no);
        check_longitude(v[1], nums[1], source, line_no);
        return std::array<double, 3>{v[0], v[1], v[2]};
    }
    if (v.size() == 7) {
        const double lat = dms_angle(nums[0], nums[1], nums[2], 90.0, source, line_no, "latitude");
        const double lon = dms_angle(nums[3], nums[4], nums[5], 360.0, source, line_no, "longitude");
        check_longitude(lon, nums[3], source, line_no);
        return std::array<double, 3>{lat, lon, v[6]};
    }
    fail(source, line_no, nums[0].column,
         "ref pos has " + std::to_string(v.size()) + " numbers; 3 (lat lon h, or x y z) or 7 (d m s d m s h) expected");
}

const char* layout_name(Layout l) {
    switch (l) {
        case Layout::llh_deg: return "latitude(deg)";
        case Layout::llh_dms: return "latitude(d'\")";
        case Layout::xyz: return "x-ecef(m)";
        case Layout::enu: return "e-baseline(m)";
    }
    return "";
}

std::string separator_name(char c) {
    if (c == '\t') return "tab";
    if (c == ' ') return "space";
    return std::string("'") + c + "'";
}

const char* format_name(Layout l) {
    return l == Layout::xyz ? "rtklib-xyz" : l == Layout::enu ? "rtklib-enu" : "rtklib-llh";
}

// A format the caller names must agree with the file's column titles: an override that read degrees as
// metres would give nonsense without a word.
void check_named_format(RtklibFormat format, std::string_view line, const std::string& source, std::int64_t line_no) {
    const std::optional<Title> t = find_title(line);
    if (format == RtklibFormat::detect || !t) return;
    const Layout named = format == RtklibFormat::xyz ? Layout::xyz : format == RtklibFormat::enu ? Layout::enu : Layout::llh_deg;
    if (std::string_view(format_name(named)) == format_name(t->layout)) return;
    fail(source, line_no, t->column,
         std::string("format ") + format_name(named) + " was named, but the column titles say " + layout_name(t->layout) +
             " (" + format_name(t->layout) + ")");
}

// Handles one `%` line: the column titles and the ref pos; everything else is a comment.
void header_line(std::string_view line, Header& h, SolutionFile& out, const std::string& source, std::int64_t line_no) {
    if (const std::optional<Title> t = find_title(line)) {
        const char sep = is_blank(t->sep) ? ' ' : t->sep;
        if ((sep >= '0' && sep <= '9') || (sep >= 'a' && sep <= 'z') || (sep >= 'A' && sep <= 'Z') || sep == '.' ||
            sep == '+' || sep == '-' || sep == '/' || sep == ':')
            fail(source, line_no, t->column, "unusable separator " + quoted(std::string_view(&t->sep, 1)) + " after " +
                                                 layout_name(t->layout));
        const TimeSystem ts = title_time_system(line, t->column, source, line_no);
        if (!h.have_title) {
            h = Header{true, line_no, t->layout, sep, ts, h.ref_line};
        } else if (t->layout != h.layout || sep != h.sep || ts != h.time_system) {
            fail(source, line_no, t->column,
                 std::string("column titles (") + layout_name(t->layout) + ", " + to_string(ts) + ", separator " +
                     separator_name(sep) + ") differ from those of line " + std::to_string(h.title_line) + " (" +
                     layout_name(h.layout) + ", " + to_string(h.time_system) + ", separator " + separator_name(h.sep) + ")");
        }
        return;
    }
    std::size_t i = line.find('%') + 1;
    while (i < line.size() && is_blank(line[i])) ++i;
    if (line.substr(i, 7) != "ref pos") return;
    const std::size_t colon = line.find(':', i);
    if (colon == std::string_view::npos) return;
    const std::optional<std::array<double, 3>> ref = parse_ref_pos(line, colon, h.sep, source, line_no);
    if (!ref) return;
    std::size_t ref_column = colon + 1;
    while (ref_column < line.size() && is_blank(line[ref_column])) ++ref_column;
    ++ref_column;  // 1-based column of its first number
    if (out.reference_geodetic && *out.reference_geodetic != *ref)
        fail(source, line_no, ref_column, "ref pos differs from that of line " + std::to_string(h.ref_line));
    out.reference_geodetic = ref;
    h.ref_line = line_no;
}

// One data row (`first`: its first non-blank column, 0-based) under the header read so far.
SolutionEpoch data_row(std::string_view line, std::size_t first, const Header& h, RtklibFormat format, std::vector<Token>& tok,
                       const std::string& source, std::int64_t line_no) {
    // A data row: its layout.
    if (format == RtklibFormat::detect && !h.have_title) {
        if (line.substr(first, 9) == "+SITE/INF")
            fail(source, line_no, first + 1, "a GSI F-format coordinate file (+SITE/INF), not an RTKLIB solution");
        fail(source, line_no, 0,
             "data row before any column-title line naming an RTKLIB position format (x-ecef(m), latitude(deg), "
             "latitude(d'\"), e-baseline(m)); give the format explicitly");
    }
    const char sep = h.sep;
    split_row(line, sep, tok, source, line_no);
    std::size_t end = line.size();
    while (end > 0 && is_blank(line[end - 1])) --end;
    const std::size_t end_column = end + 1;
    if (tok.size() < 2) fail(source, line_no, end_column, "truncated row: no complete time");
    const std::size_t n = tok.size() - 2;

    Layout layout = h.layout;
    if (format == RtklibFormat::xyz) layout = Layout::xyz;
    if (format == RtklibFormat::enu) layout = Layout::enu;
    if (format == RtklibFormat::llh && !(h.have_title && (h.layout == Layout::llh_deg || h.layout == Layout::llh_dms)))
        layout = (n == 17 || n == 26) ? Layout::llh_dms : Layout::llh_deg;
    const std::size_t base = layout == Layout::llh_dms ? 17 : 13;
    if (n < base)
        fail(source, line_no, end_column,
             "truncated row: " + std::to_string(n) + " fields after the time, " + std::to_string(base) + " expected");
    if (n > base && n < base + 9)
        fail(source, line_no, end_column,
             "truncated velocity columns: " + std::to_string(n - base) + " of 9 after the ratio");
    if (n > base + 9)
        fail(source, line_no, tok[2 + base + 9].column,
             "unexpected field: more than the " + std::to_string(base + 9) + " fields RTKLIB writes after the time");

    SolutionEpoch e;
    e.line = line_no;
    const bool calendar = tok[0].text.find('/') != std::string_view::npos;
    e.time = calendar ? calendar_time(tok[0], tok[1], source, line_no) : week_time(tok[0], tok[1], source, line_no);
    const Token* f = tok.data() + 2;
    std::size_t k = 0;
    if (layout == Layout::llh_dms) {
        e.a = dms_angle(f[0], f[1], f[2], 90.0, source, line_no, "latitude");
        e.b = dms_angle(f[3], f[4], f[5], 360.0, source, line_no, "longitude");
        check_longitude(e.b, f[3], source, line_no);
        e.c = to_double(f[6], source, line_no, "height");
        k = 7;
    } else {
        const bool llh = layout == Layout::llh_deg;
        e.a = to_double(f[0], source, line_no, llh ? "latitude" : layout == Layout::xyz ? "x" : "east");
        e.b = to_double(f[1], source, line_no, llh ? "longitude" : layout == Layout::xyz ? "y" : "north");
        e.c = to_double(f[2], source, line_no, llh ? "height" : layout == Layout::xyz ? "z" : "up");
        if (llh) {
            check_latitude(e.a, f[0], source, line_no);
            check_longitude(e.b, f[1], source, line_no);
        }
        k = 3;
    }
    e.quality = to_int(f[k], 0, 7, source, line_no, "Q");
    e.satellites = to_int(f[k + 1], 0, 255, source, line_no, "ns");
    k += 2;
    for (std::size_t j = 0; j < 6; ++j) e.sd[j] = to_double(f[k + j], source, line_no, "sd");
    k += 6;
    to_double(f[k], source, line_no, "age");
    to_double(f[k + 1], source, line_no, "ratio");
    for (std::size_t j = k + 2; j < n; ++j) to_double(f[j], source, line_no, "velocity");
    return e;
}

// The format and time system of a parsed file, once its epochs are in.
void finish(SolutionFile& out, const Header& h, RtklibFormat format, const std::string& source) {
    if (out.epochs.empty()) throw parse_error(source, 0, 0, "no solution epochs");

    Layout layout = h.layout;
    if (format == RtklibFormat::llh) layout = Layout::llh_deg;
    if (format == RtklibFormat::xyz) layout = Layout::xyz;
    if (format == RtklibFormat::enu) layout = Layout::enu;
    switch (layout) {
        case Layout::llh_deg:
        case Layout::llh_dms:
            out.format = "rtklib-llh";
            out.source_format = SolutionFormat::rtklib_llh;
            out.kind = PositionKind::geodetic;
            break;
        case Layout::xyz:
            out.format = "rtklib-xyz";
            out.source_format = SolutionFormat::rtklib_xyz;
            out.kind = PositionKind::ecef;
            break;
        case Layout::enu:
            out.format = "rtklib-enu";
            out.source_format = SolutionFormat::rtklib_enu;
            out.kind = PositionKind::enu;
            break;
    }
    out.time_system = h.time_system;
}

// Drops a line's '\r' (CRLF files) and returns where its content starts: line.size() for a blank line.
std::size_t content_start(std::string_view& line) {
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::size_t first = 0;
    while (first < line.size() && is_blank(line[first])) ++first;
    return first;
}

// The file line by line: the reference for parse_in_chunks(), and what reports a bad file's first error.
SolutionFile parse_serially(const std::string& text, const std::string& source, RtklibFormat format) {
    SolutionFile out;
    out.path = source;
    Header h;
    std::vector<Token> tok;
    detail::TextLines lines(text);
    std::string_view line;
    while (lines.next(line)) {
        const std::int64_t line_no = lines.number();
        const std::size_t first = content_start(line);
        if (first == line.size()) continue;
        if (line[first] == '%') {
            header_line(line, h, out, source, line_no);
            check_named_format(format, line, source, line_no);
            continue;
        }
        out.epochs.push_back(data_row(line, first, h, format, tok, source, line_no));
    }
    finish(out, h, format, source);
    return out;
}

// What one chunk of parse_in_chunks() found: its epochs (line numbers counted from the chunk's first line),
// its `%` lines, and how many lines it has.
struct Chunk {
    std::vector<SolutionEpoch> epochs;
    std::vector<std::pair<std::int64_t, std::string_view>> headers;
    std::int64_t lines = 0;
};

constexpr std::size_t kChunkBytes = std::size_t{1} << 20;  // fixed, so the chunks never depend on the thread count

// The same file as parse_serially() gives, its data rows parsed in fixed chunks on the library's threads
// (parallel.hpp) and joined in order; nothing when the file is small, has no column titles before its first
// data row (later titles could then change the rows' layout), or has any error: parse_serially() then
// reports the first error where the file has it.
std::optional<SolutionFile> parse_in_chunks(const std::string& text, const std::string& source, RtklibFormat format) {
    try {
        SolutionFile out;
        out.path = source;
        Header h;
        detail::TextLines lines(text);
        std::string_view line;
        std::size_t rows_from = text.size();
        std::int64_t first_row_line = 0;
        while (lines.next(line)) {  // the header up to the first data row
            const std::int64_t line_no = lines.number();
            std::string_view trimmed = line;
            const std::size_t first = content_start(trimmed);
            if (first == trimmed.size()) continue;
            if (trimmed[first] != '%') {
                rows_from = static_cast<std::size_t>(line.data() - text.data());
                first_row_line = line_no;
                break;
            }
            header_line(trimmed, h, out, source, line_no);
            check_named_format(format, trimmed, source, line_no);
        }
        if (!h.have_title || text.size() - rows_from < 2 * kChunkBytes) return std::nullopt;
        std::vector<std::size_t> bounds = {rows_from};  // each chunk ends after a '\n'
        while (bounds.back() < text.size()) {
            const std::size_t eol = text.size() - bounds.back() > kChunkBytes ? text.find('\n', bounds.back() + kChunkBytes) : std::string::npos;
            bounds.push_back(eol == std::string::npos ? text.size() : eol + 1);
        }
        std::vector<Chunk> chunks(bounds.size() - 1);
        allan::parallel_for(static_cast<std::int64_t>(chunks.size()), [&](std::int64_t k) {
            Chunk& c = chunks[static_cast<std::size_t>(k)];
            const std::string_view piece(text.data() + bounds[static_cast<std::size_t>(k)],
                                         bounds[static_cast<std::size_t>(k) + 1] - bounds[static_cast<std::size_t>(k)]);
            c.epochs.reserve(piece.size() / 64);  // an RTKLIB row is well over 64 bytes
            std::vector<Token> tok;
            detail::TextLines piece_lines(piece);
            std::string_view l;
            while (piece_lines.next(l)) {
                const std::int64_t line_no = piece_lines.number();
                const std::size_t first = content_start(l);
                if (first == l.size()) continue;
                if (l[first] == '%') c.headers.emplace_back(line_no, l);
                else c.epochs.push_back(data_row(l, first, h, format, tok, source, line_no));
            }
            c.lines = piece_lines.number();
        });
        std::size_t epochs = 0;
        for (const Chunk& c : chunks) epochs += c.epochs.size();
        out.epochs.reserve(epochs);
        std::int64_t before = first_row_line - 1;  // lines before the chunk
        for (const Chunk& c : chunks) {
            for (const auto& [line_no, l] : c.headers) {  // in file order; they cannot change how a row reads
                header_line(l, h, out, source, before + line_no);
                check_named_format(format, l, source, before + line_no);
            }
            for (SolutionEpoch e : c.epochs) {
                e.line += before;
                out.epochs.push_back(e);
            }
            before += c.lines;
        }
        finish(out, h, format, source);
        return out;
    } catch (...) {
        return std::nullopt;
    }
}

}  // namespace

SolutionFile parse_rtklib_pos(const std::string& text, const std::string& source, RtklibFormat format) {
    detail::require_text(text, source);
    if (std::optional<SolutionFile> out = parse_in_chunks(text, source, format)) return std::move(*out);
    return parse_serially(text, source, format);
}

SolutionFile read_rtklib_pos(const std::string& path, RtklibFormat format) {
    return parse_rtklib_pos(read_file_text(path), path, format);
}

}  // namespace allan::io
