#include <allan/error.hpp>
#include <allan/io/gsi_coordinates.hpp>
#include <allan/io/nmea.hpp>
#include <allan/io/pbo_pos.hpp>
#include <allan/io/rtklib_pos.hpp>
#include <allan/io/solution_reader.hpp>
#include <allan/io/text_series.hpp>
#include <allan/io/ubx.hpp>

#include "file_text.hpp"

#include <charconv>
#include <cmath>
#include <string_view>
#include <vector>

namespace allan::io {
namespace {

bool has_rtklib_title(std::string_view text) {
    for (const char* title : {"x-ecef(m)", "latitude(d'\")", "latitude(deg)", "e-baseline(m)"})
        if (text.find(title) != std::string_view::npos) return true;
    return false;
}

// A GGA or GNS sentence of any talker anywhere (also after binary bytes): "$xxGGA," or "$xxGNS,".
bool has_nmea(std::string_view text) {
    for (std::size_t at = text.find('$'); at != std::string_view::npos; at = text.find('$', at + 1)) {
        const std::string_view type = text.substr(at + 3, 4);
        if (type == "GGA," || type == "GNS,") return true;
    }
    return false;
}

bool has_pbo_header(std::string_view text) {
    return text.find("NEU Reference position") != std::string_view::npos &&
           text.find("XYZ Reference position") != std::string_view::npos;
}

// "table:KIND:T,A,B,C" → a SolutionFile from four numeric columns.
SolutionFile read_table(const std::string& path, const std::string& spec) {
    const std::string rest = spec.substr(6);
    const std::size_t colon = rest.find(':');
    const std::string kind = rest.substr(0, colon);
    if (colon == std::string::npos || (kind != "llh" && kind != "xyz" && kind != "enu"))
        throw invalid_argument("--format '" + spec + "': expected table:llh|xyz|enu:T,A,B,C");
    std::vector<int> columns;
    std::string_view list(rest.c_str() + colon + 1);
    while (!list.empty()) {
        const std::size_t comma = list.find(',');
        const std::string_view field = list.substr(0, comma);
        int c = 0;
        const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), c);
        if (ec != std::errc() || ptr != field.data() + field.size() || c < 1)
            throw invalid_argument("--format '" + spec + "': '" + std::string(field) + "' is not a 1-based column");
        columns.push_back(c);
        list = comma == std::string_view::npos ? std::string_view() : list.substr(comma + 1);
    }
    if (columns.size() != 4) throw invalid_argument("--format '" + spec + "': four columns are needed (time and three coordinates)");
    const TextSeries t = read_text_series(path, columns);
    SolutionFile f;
    f.path = path;
    f.format = "table";
    f.source_format = SolutionFormat::table;
    f.kind = kind == "llh" ? PositionKind::geodetic : kind == "xyz" ? PositionKind::ecef : PositionKind::enu;
    for (Eigen::Index i = 0; i < t.rows; ++i) {
        SolutionEpoch e;
        e.time = t.values[0](i);
        e.a = t.values[1](i);
        e.b = t.values[2](i);
        e.c = t.values[3](i);
        e.line = i + 1;  // data row (the text-series reader skips comments)
        if (std::isnan(e.time) || std::isnan(e.a) || std::isnan(e.b) || std::isnan(e.c))
            throw parse_error(path, 0, 0, "data row " + std::to_string(i + 1) + ": a table of solutions cannot have missing values");
        f.epochs.push_back(e);
    }
    return f;
}

// Civil date of a day count from 1970-01-01 (H. Hinnant's civil_from_days).
void civil_from_days(long long z, int& year, int& month, int& day) {
    z += 719468;
    const long long era = (z >= 0 ? z : z - 146096) / 146097;
    const auto doe = static_cast<unsigned>(z - era * 146097);
    const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    const unsigned mp = (5 * doy + 2) / 153;
    day = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
    month = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
    year = static_cast<int>(static_cast<long long>(yoe) + era * 400 + (month <= 2 ? 1 : 0));
}

// A text that looks_like_solution, by its format: UBX positions before NMEA (a u-blox log holds both;
// the UBX reader notes the NMEA it passes over), UBX frames alone give the UBX reader's error.
SolutionFile parse_recognised(const std::string& text, const std::string& path, const SolutionReadOptions& options) {
    if (has_rtklib_title(text)) return parse_rtklib_pos(text, path);
    if (has_pbo_header(text)) return parse_pbo_pos(text, path);
    if (has_ubx_positions(text) || !has_nmea(text)) return parse_ubx(text, path);
    return parse_nmea(text, path, NmeaOptions{options.date});
}

}  // namespace

bool looks_like_solution(const std::string& text) {
    return has_rtklib_title(text) || has_pbo_header(text) || has_nmea(text) || has_ubx_frame(text);
}

bool is_solution_file(const std::string& path) { return looks_like_solution(read_file_text(path)); }

std::optional<SolutionFile> read_solution_if_recognised(const std::string& path, const SolutionReadOptions& options) {
    return parse_solution_if_recognised(read_file_text(path), path, options);
}

std::optional<SolutionFile> parse_solution_if_recognised(const std::string& text, const std::string& source,
                                                         const SolutionReadOptions& options) {
    if (!looks_like_solution(text)) return std::nullopt;
    return parse_recognised(text, source, options);  // each reader checks for binary bytes as its format allows
}

SolutionFile read_solution(const std::string& path, const std::string& format, const SolutionReadOptions& options) {
    if (format.rfind("table:", 0) == 0) return read_table(path, format);
    if (format == "rtklib") return read_rtklib_pos(path);
    if (format == "rtklib-llh") return read_rtklib_pos(path, RtklibFormat::llh);
    if (format == "rtklib-xyz") return read_rtklib_pos(path, RtklibFormat::xyz);
    if (format == "rtklib-enu") return read_rtklib_pos(path, RtklibFormat::enu);
    if (format == "nmea") return read_nmea(path, NmeaOptions{options.date});
    if (format == "ubx") return read_ubx(path);
    if (format == "pbo") return read_pbo_pos(path);
    if (format != "auto")
        throw invalid_argument("unknown --format '" + format +
                               "' (expected auto, rtklib, rtklib-llh, rtklib-xyz, rtklib-enu, nmea, ubx, pbo or table:KIND:T,A,B,C)");
    const std::string text = read_file_text(path);
    if (looks_like_solution(text)) return parse_recognised(text, path, options);
    detail::require_text(text, path);
    if (text.find("+SITE/INF") != std::string::npos)
        throw parse_error(path, 0, 0, "a GSI station-coordinate file, not solutions: give it as --ref-file");
    throw parse_error(path, 0, 0,
                      "not a recognised solution file (no RTKLIB column titles, NMEA GGA/GNS sentences, UBX frames or PBO header); "
                      "name the format with --format");
}

Geodetic read_reference_file(const std::string& path, double time) {
    const std::string text = read_file_text(path);
    if (has_pbo_header(text)) {
        const SolutionFile f = parse_pbo_pos(text, path);
        const auto& r = *f.reference_geodetic;
        return {r[0], r[1], r[2]};
    }
    int year = 0, month = 0, day = 0;
    civil_from_days(static_cast<long long>(std::floor(time / 86400.0)) + 3657, year, month, day);
    const StationCoordinates c = gsi_coordinates_at(parse_gsi_coordinates(text, path), year, month, day);
    return {c.lat, c.lon, c.h};
}

}  // namespace allan::io
