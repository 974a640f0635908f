#include <allan/error.hpp>
#include <allan/io/nmea.hpp>

#include "file_text.hpp"
#include "line_fields.hpp"
#include "skip_counts.hpp"
#include "ubx_frame.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace allan::io {
namespace {

using detail::Field;
using detail::is_blank;
using detail::is_digit;
using detail::quoted;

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
        if (t.size() > 9) fail(f.column, std::string("bad ") + what + ": " + quoted(t));
        int v = 0;
        for (char c : t) {
            if (!is_digit(c)) fail(f.column, std::string("bad ") + what + ": " + quoted(t));
            v = v * 10 + (c - '0');
        }
        return v;
    }

    // hhmmss[.sss] → seconds of the day.
    double time_of_day(const Field& f) const {
        const std::string_view t = f.text;
        bool ok = t.size() >= 6 && (t.size() == 6 || (t[6] == '.'));
        for (std::size_t i = 0; ok && i < t.size(); ++i) ok = (i == 6) || is_digit(t[i]);
        if (!ok) fail(f.column, "bad UTC time (hhmmss.ss): " + quoted(t));
        const int hh = (t[0] - '0') * 10 + (t[1] - '0');
        const int mm = (t[2] - '0') * 10 + (t[3] - '0');
        double ss = 0;
        const std::string_view s = t.substr(4);
        std::from_chars(s.data(), s.data() + s.size(), ss, std::chars_format::fixed);
        if (hh > 23 || mm > 59 || !(ss < 61.0)) fail(f.column, "UTC time out of range: " + quoted(t));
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
        if (!ok) fail(value.column, std::string("bad ") + what + ": " + quoted(t));
        int degrees = 0;
        for (std::size_t i = 0; i + 2 < int_digits; ++i) degrees = degrees * 10 + (t[i] - '0');
        const std::string_view m = t.substr(int_digits - 2);
        double minutes = 0;
        std::from_chars(m.data(), m.data() + m.size(), minutes, std::chars_format::fixed);
        const double deg = degrees + minutes / 60.0;
        if (!(minutes < 60.0) || deg > (latitude ? 90.0 : 180.0))
            fail(value.column, std::string(what) + " out of range: " + quoted(t));
        const std::string_view h = hemisphere.text;
        const char positive = latitude ? 'N' : 'E', negative = latitude ? 'S' : 'W';
        if (h.size() != 1 || (h[0] != positive && h[0] != negative))
            fail(hemisphere.column, "bad hemisphere " + quoted(h) + ", expected " + positive +
                                        " or " + negative);
        return h[0] == negative ? -deg : deg;
    }

    void unit_metres(const Field& f, bool may_be_empty = false) const {
        if (f.text != "M" && !(may_be_empty && f.text.empty()))
            fail(f.column, "bad unit " + quoted(f.text) + ", expected M");
    }

    void require_fields(const std::vector<Field>& fields, std::size_t needed, std::int64_t end_column) const {
        if (fields.size() < needed + 1)
            fail(end_column, std::string(fields[0].text) + " has " + std::to_string(fields.size() - 1) +
                                 " field(s), at least " + std::to_string(needed) + " expected (truncated sentence?)");
    }

    std::int64_t line_no() const { return line_no_; }

};

constexpr double kDay = 86400.0;

using detail::count_skip;
using detail::Dropped;

// The day number (days since 1980-01-06) of a GGA at time of day `tod`, given an RMC's day and time of day:
// the same day unless the two times are more than 12 h apart (a midnight between them).
double day_of(double tod, double rmc_day, double rmc_tod) {
    if (tod - rmc_tod < -kDay / 2) return rmc_day + 1;
    if (tod - rmc_tod > kDay / 2) return rmc_day - 1;
    return rmc_day;
}

bool is_text_byte(char c) {
    const auto u = static_cast<unsigned char>(c);
    return u == '\t' || u == '\r' || (u >= 0x20 && u < 0x7F);
}
bool is_printable(char c) { return static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7F; }
bool is_address_char(char c) { return (c >= 'A' && c <= 'Z') || is_digit(c); }

bool is_calendar_date(int year, int month, int day) {
    static constexpr int kDays[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    const bool leap = year % 4 == 0 && (year % 100 != 0 || year % 400 == 0);
    return year >= 1980 && year <= 2099 && month >= 1 && month <= 12 && day >= 1 && day <= kDays[month - 1] &&
           !(month == 2 && day == 29 && !leap);
}

double day_number(int year, int month, int day) { return std::round(seconds_since_gps_epoch(year, month, day, 0, 0, 0) / kDay); }

// NmeaOptions::date, "YYYY-MM-DD", as a day number.
double date_option_day(const std::string& date) {
    bool ok = date.size() == 10 && date[4] == '-' && date[7] == '-';
    for (std::size_t i = 0; ok && i < date.size(); ++i) ok = i == 4 || i == 7 || is_digit(date[i]);
    const auto digits = [&](std::size_t at, std::size_t count) {
        int v = 0;
        for (std::size_t i = at; i < at + count; ++i) v = v * 10 + (date[i] - '0');
        return v;
    };
    if (!ok || !is_calendar_date(digits(0, 4), digits(5, 2), digits(8, 2)))
        throw invalid_argument("--date " + quoted(date) + ": expected a date YYYY-MM-DD (1980-2099)");
    return day_number(digits(0, 4), digits(5, 2), digits(8, 2));
}

// GNS mode indicators, one per constellation (NMEA 0183 v4.10, GNS field 6), as GGA quality codes: the best
// of them, 0 when every one is N (no fix); -1 for a character that is not a mode.
int gns_quality(std::string_view mode) {
    static constexpr std::string_view kBestFirst = "RFPDAEMS";  // RTK fixed, float, precise, differential, ...
    static constexpr int kQuality[] = {4, 5, 3, 2, 1, 6, 7, 8};
    std::size_t best = kBestFirst.size();
    for (char c : mode) {
        if (c == 'N') continue;
        const std::size_t k = kBestFirst.find(c);
        if (k == std::string_view::npos) return -1;
        best = std::min(best, k);
    }
    return best == kBestFirst.size() ? 0 : kQuality[best];
}

// One parse: a scan of the bytes for sentences, and the dating of the epochs.
class Reader {
public:
    Reader(std::string_view text, const std::string& source, const NmeaOptions& options) : text_(text), source_(source), p_(source) {
        out_.path = source;
        out_.format = "nmea";
        out_.source_format = SolutionFormat::nmea;
        out_.kind = PositionKind::geodetic;
        out_.time_system = TimeSystem::utc;
        if (!options.date.empty()) {
            fixed_date_ = true;
            fixed_day_ = date_option_day(options.date);
        }
    }

    SolutionFile run() {
        scan();
        finish();
        return std::move(out_);
    }

private:
    // Sentences wherever they start; comment lines, UBX frames and any other bytes passed over and counted.
    void scan() {
        const std::size_t n = text_.size();
        std::size_t pos = 0, line_start = 0;
        std::int64_t line_no = 1;
        bool line_used = false;  // the line has had something other than blanks
        while (pos < n) {
            const char c = text_[pos];
            if (c == '\n') {
                line_start = ++pos;
                ++line_no;
                line_used = false;
                continue;
            }
            if (is_blank(c)) {
                ++pos;
                continue;
            }
            const bool first_on_line = !line_used;
            line_used = true;
            if (c == '#' && first_on_line) {
                pos = std::min(text_.find('\n', pos), n);
                count_skip(out_, "comment lines", Dropped::no);
            } else if (is_sentence_start(pos)) {
                pos = sentence(pos, line_start, line_no);
            } else if (const std::size_t frame = detail::ubx_frame_at(text_, pos)) {
                for (std::size_t i = pos; i < pos + frame; ++i) {
                    if (text_[i] != '\n') continue;
                    line_start = i + 1;
                    ++line_no;
                }
                pos += frame;
                count_skip(out_, "UBX frames", Dropped::no);
            } else {
                pos = stray(pos);
            }
        }
    }

    bool is_sentence_start(std::size_t i) const {
        return (text_[i] == '$' || text_[i] == '!') && i + 1 < text_.size() && is_address_char(text_[i + 1]);
    }

    // Bytes up to the end of the line, the next sentence or the next UBX frame: one run of text or binary data.
    std::size_t stray(std::size_t pos) {
        bool binary = false;
        std::size_t i = pos;
        for (; i < text_.size() && text_[i] != '\n' && !is_sentence_start(i) && detail::ubx_frame_at(text_, i) == 0; ++i)
            binary = binary || !is_text_byte(text_[i]);
        count_skip(out_, binary ? "runs of binary data" : "lines of other text", Dropped::no);
        return i;
    }

    // The sentence starting at `pos`: its printable bytes up to the line end (or a byte that cuts it off).
    std::size_t sentence(std::size_t pos, std::size_t line_start, std::int64_t line_no) {
        std::size_t end = pos + 1;
        while (end < text_.size() && is_printable(text_[end]) && !is_sentence_start(end)) ++end;
        const bool whole = end == text_.size() || text_[end] == '\r' || text_[end] == '\n';
        std::size_t last = end;
        while (last > pos && is_blank(text_[last - 1])) --last;
        p_.set_line(line_no);
        line_no_ = line_no;
        handle(text_.substr(line_start, last - line_start), pos - line_start, whole);
        return end;
    }

    // line[start…] is one sentence ('$' or '!' at start); `whole` when it reaches the end of its line.
    void handle(std::string_view line, std::size_t start, bool whole) {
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
                count_skip(out_, "bad checksums", Dropped::yes);
                return;
            }
        } else if (!whole) {  // cut off by binary bytes or the next sentence, and no checksum to trust
            count_skip(out_, "truncated sentences", Dropped::yes);
            return;
        }
        if (line[start] == '!') {  // encapsulated sentences (AIS, ...) carry no position
            count_skip(out_, "other sentences", Dropped::no);
            return;
        }

        fields_.clear();
        for (std::size_t i = start + 1;;) {
            const std::size_t comma = line.find(',', i);
            const std::size_t end = comma == std::string_view::npos || comma > body_end ? body_end : comma;
            fields_.push_back({line.substr(i, end - i), static_cast<std::int64_t>(i + 1)});
            if (end == body_end) break;
            i = end + 1;
        }
        const std::string_view address = fields_[0].text;
        const std::string_view type = address.size() == 5 && address[0] != 'P' ? address.substr(2) : std::string_view();
        const auto end_column = static_cast<std::int64_t>(body_end + 1);
        if (type == "GGA" || type == "GNS")
            position(type == "GNS", end_column);
        else if (type == "RMC")
            rmc(end_column);
        else if (type == "ZDA")
            zda(end_column);
        else
            count_skip(out_, "other sentences", Dropped::no);
    }

    // GGA: time, lat, N/S, lon, E/W, quality, sats, hdop, alt, M, sep, M, ...;
    // GNS: time, lat, N/S, lon, E/W, mode, sats, hdop, alt, sep, ... (NMEA 0183 v4.10).
    void position(bool gns, std::int64_t end_column) {
        const std::vector<Field>& f = fields_;
        ++positions_seen_;
        p_.require_fields(f, gns ? 10 : 12, end_column);
        int quality = 0;
        if (gns) {
            if (f[6].text.empty()) p_.fail(f[6].column, "empty GNS mode");
            quality = gns_quality(f[6].text);
            if (quality < 0) p_.fail(f[6].column, "bad GNS mode " + quoted(f[6].text) + " (expected N, A, D, P, R, F, E, M or S each)");
        } else {
            quality = p_.integer(f[6], "GGA quality");
            if (quality > 9) p_.fail(f[6].column, "GGA quality " + std::to_string(quality) + " is not 0-9");
        }
        if (quality == 0) {  // no fix: no position to read
            count_skip(out_, "sentences without a fix", Dropped::yes);
            return;
        }
        SolutionEpoch e;
        const double tod = p_.time_of_day(f[1]);
        e.a = p_.angle(f[2], f[3], true);
        e.b = p_.angle(f[4], f[5], false);
        e.quality = quality;
        e.satellites = f[7].text.empty() ? 0 : p_.integer(f[7], gns ? "GNS satellite count" : "GGA satellite count");
        const double altitude = p_.number(f[9], gns ? "GNS altitude" : "GGA altitude");
        if (!gns) p_.unit_metres(f[10]);
        const Field& sep = f[gns ? 10 : 11];
        double separation = 0;
        if (sep.text.empty()) {
            note_empty_separation();
        } else {
            separation = p_.number(sep, gns ? "GNS geoid separation" : "GGA geoid separation");
        }
        if (!gns) p_.unit_metres(f[12], sep.text.empty());
        e.c = altitude + separation;
        e.line = line_no_;
        if (!tods_.empty() && tod == tods_.back()) {  // GGA and GNS (or two talkers) of one epoch: the first is kept
            count_skip(out_, "repeated epochs", Dropped::yes);
            return;
        }
        if (fixed_date_) {  // each epoch dated from the one before, the first by the option
            const double day = anchor_ ? day_of(tod, anchor_day_, anchor_tod_) : fixed_day_;
            anchor_ = true;
            anchor_day_ = day;
            anchor_tod_ = tod;
        }
        if (anchor_) {
            e.time = day_of(tod, anchor_day_, anchor_tod_) * kDay + tod;
            ++dated_;
        }
        out_.epochs.push_back(e);
        tods_.push_back(tod);
    }

    void note_empty_separation() {
        if (noted_separation_) return;
        noted_separation_ = true;
        out_.notes.push_back("the geoid separation of the NMEA positions is empty: their altitude is taken as the ellipsoidal height");
    }

    // A dated sentence: the date of the epochs around it (and of those before the first one).
    void set_anchor(double day, double tod) {
        anchor_day_ = day;
        anchor_tod_ = tod;
        if (anchor_) return;
        for (; dated_ < out_.epochs.size(); ++dated_) out_.epochs[dated_].time = day_of(tods_[dated_], day, tod) * kDay + tods_[dated_];
        anchor_ = true;
    }

    // RMC: time, status, lat, N/S, lon, E/W, speed, course, ddmmyy, ...
    void rmc(std::int64_t end_column) {
        if (fixed_date_) return;
        const std::vector<Field>& f = fields_;
        p_.require_fields(f, 9, end_column);
        const std::string_view status = f[2].text;
        if (status != "A" && status != "V") p_.fail(f[2].column, "bad RMC status " + quoted(status) + ", expected A or V");
        if (status == "V" && (f[1].text.empty() || f[9].text.empty())) return;  // no date
        const double tod = p_.time_of_day(f[1]);
        const Field& d = f[9];
        bool ok = d.text.size() == 6;
        for (std::size_t i = 0; ok && i < 6; ++i) ok = is_digit(d.text[i]);
        if (!ok) p_.fail(d.column, "bad RMC date (ddmmyy): " + quoted(d.text));
        const int day = (d.text[0] - '0') * 10 + (d.text[1] - '0');
        const int month = (d.text[2] - '0') * 10 + (d.text[3] - '0');
        const int yy = (d.text[4] - '0') * 10 + (d.text[5] - '0');
        const int year = yy >= 80 ? 1900 + yy : 2000 + yy;
        if (!is_calendar_date(year, month, day)) p_.fail(d.column, "RMC date out of range: " + quoted(d.text));
        set_anchor(day_number(year, month, day), tod);
    }

    // ZDA: time, dd, mm, yyyy, zone hours, zone minutes (the date is UTC's; the zone is only local time).
    void zda(std::int64_t end_column) {
        if (fixed_date_) return;
        const std::vector<Field>& f = fields_;
        p_.require_fields(f, 4, end_column);
        if (f[1].text.empty() || f[2].text.empty() || f[3].text.empty() || f[4].text.empty()) return;  // no date yet
        const double tod = p_.time_of_day(f[1]);
        const int day = p_.integer(f[2], "ZDA day");
        const int month = p_.integer(f[3], "ZDA month");
        const int year = p_.integer(f[4], "ZDA year");
        if (!is_calendar_date(year, month, day))
            p_.fail(f[2].column, "ZDA date out of range: '" + std::string(f[2].text) + "," + std::string(f[3].text) + "," +
                                     std::string(f[4].text) + "'");
        set_anchor(day_number(year, month, day), tod);
    }

    void finish() {
        if (out_.epochs.empty()) {
            const std::string summary = skipped_summary(out_);
            const std::string why = summary.empty() ? "" : " (skipped: " + summary + ")";
            if (positions_seen_ == 0 && out_.skipped == 0) throw parse_error(source_, 0, 0, "no GGA sentence, nor GNS" + why);
            throw parse_error(source_, 0, 0, "no GGA sentence with a fix, nor GNS" + why);
        }
        if (!anchor_)
            throw parse_error(source_, out_.epochs.front().line, 0,
                              "GGA without a date: the file has no RMC sentence with a date, nor ZDA; give the UTC date "
                              "of the first epoch (--date YYYY-MM-DD)");
    }

    std::string_view text_;
    const std::string& source_;
    Parser p_;
    SolutionFile out_;
    std::vector<Field> fields_;
    std::int64_t line_no_ = 0;
    std::vector<double> tods_;  // time of day of each epoch, until its date is known
    std::size_t dated_ = 0;     // epochs [0, dated_) have their full time
    bool anchor_ = false;       // a date is known: anchor_day_ at time of day anchor_tod_
    double anchor_day_ = 0, anchor_tod_ = 0;
    bool fixed_date_ = false;  // NmeaOptions::date given
    double fixed_day_ = 0;
    std::int64_t positions_seen_ = 0;
    bool noted_separation_ = false;
};

}  // namespace

SolutionFile parse_nmea(const std::string& text, const std::string& source, const NmeaOptions& options) {
    return Reader(text, source, options).run();
}

SolutionFile read_nmea(const std::string& path, const NmeaOptions& options) {
    return parse_nmea(read_file_text(path), path, options);
}

}  // namespace allan::io
