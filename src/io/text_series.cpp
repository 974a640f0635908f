#include <allan/error.hpp>
#include <allan/io/text_series.hpp>

#include "file_text.hpp"
#include "line_fields.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string_view>

namespace allan::io {
namespace {

using detail::Field;
using detail::is_blank;
using detail::quoted;

// Splits a data line into fields separated by a run of blanks or by one `separator` with optional blanks.
// Returns the fields up to and including index `needed`, stopping early as soon as that one is found.
std::vector<Field> split_fields(std::string_view line, std::size_t needed, char separator, const std::string& source,
                                std::int64_t line_no) {
    std::vector<Field> fields;
    std::size_t i = 0;
    while (i < line.size() && is_blank(line[i])) ++i;
    bool after_separator = false;
    while (i < line.size() && fields.size() <= needed) {
        if (line[i] == separator) {
            if (fields.empty() || after_separator)
                throw parse_error(source, line_no, static_cast<std::int64_t>(i + 1),
                                  std::string("empty field before '") + separator + "'");
            after_separator = true;
            ++i;
        } else {
            const std::size_t start = i;
            while (i < line.size() && line[i] != separator && !is_blank(line[i])) ++i;
            fields.push_back({line.substr(start, i - start), static_cast<std::int64_t>(start + 1)});
            after_separator = false;
        }
        while (i < line.size() && is_blank(line[i])) ++i;
    }
    if (after_separator && fields.size() <= needed)
        throw parse_error(source, line_no, static_cast<std::int64_t>(line.size() + 1),
                          std::string("empty field after '") + separator + "'");
    return fields;
}

// Whether the commas of a line look like decimal marks (the header's rule): no '.', every comma between two
// digits, and at most one comma in each token delimited by blanks or ';'. Returns the token of the first.
bool decimal_comma_token(std::string_view line, Field& token) {
    if (line.find(',') == std::string_view::npos || line.find('.') != std::string_view::npos) return false;
    bool found = false;
    std::size_t start = 0;
    while (start < line.size()) {
        std::size_t end = start;
        while (end < line.size() && !is_blank(line[end]) && line[end] != ';') ++end;
        const std::string_view t = line.substr(start, end - start);
        const std::size_t comma = t.find(',');
        if (comma != std::string_view::npos) {
            if (t.find(',', comma + 1) != std::string_view::npos || comma == 0 || comma + 1 == t.size() ||
                !detail::is_digit(t[comma - 1]) || !detail::is_digit(t[comma + 1]))
                return false;
            if (!found) token = {t, static_cast<std::int64_t>(start + 1)};
            found = true;
        }
        start = end + 1;
    }
    return found;
}

double parse_number(const Field& f, bool decimal_comma, const std::string& source, std::int64_t line_no) {
    std::string_view t = f.text;
    std::string with_point;  // a decimal comma's number as from_chars reads it
    if (decimal_comma) {
        if (t.find('.') != std::string_view::npos)
            throw parse_error(source, line_no, f.column,
                              "not a number: " + quoted(f.text) + " (with --decimal-comma a number is written 1,5)");
        with_point.assign(t);
        std::replace(with_point.begin(), with_point.end(), ',', '.');
        t = with_point;
    }
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);  // from_chars does not take a leading '+'
    double v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec == std::errc::result_out_of_range)
        throw parse_error(source, line_no, f.column, "number out of range: " + quoted(f.text));
    if (ec != std::errc() || end != t.data() + t.size()) {
        const bool comma_hint = !decimal_comma && f.text.find(';') != std::string_view::npos;
        throw parse_error(source, line_no, f.column,
                          "not a number: " + quoted(f.text) + (comma_hint ? " (decimal comma? use --decimal-comma)" : ""));
    }
    if (std::isinf(v))
        throw parse_error(source, line_no, f.column,
                          "infinite value " + quoted(f.text) + " (write nan for a missing sample)");
    if (std::abs(v) > largest_series_value())
        throw parse_error(source, line_no, f.column,
                          "value " + quoted(f.text) + " is too large: its square overflows a double (|value| must not exceed 1.34e154)");
    return v;
}

// A byte that plain text does not hold: a control character other than the blanks and line ends.
bool is_control(unsigned char c) { return (c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\v' && c != '\f') || c == 0x7f; }

// The length of the valid UTF-8 sequence at text[i], or 0 when there is none.
std::size_t utf8_length(std::string_view text, std::size_t i) {
    const auto c = static_cast<unsigned char>(text[i]);
    const std::size_t n = c >= 0xf5 ? 0 : c >= 0xf0 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 ? 2 : 0;
    if (n == 0 || i + n > text.size()) return 0;
    for (std::size_t k = 1; k < n; ++k)
        if ((static_cast<unsigned char>(text[i + k]) & 0xc0) != 0x80) return 0;
    return n;
}

// The line (as TextLines counts them with CR line ends) of text[at].
std::int64_t line_of(std::string_view text, std::size_t at) {
    std::int64_t line = 1;
    for (std::size_t i = 0; i < at; ++i)
        line += text[i] == '\n' || (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n'));
    return line;
}

// Refuses binary input by what it is, before any of its bytes could reach a message: a NUL byte anywhere,
// or more than 10 % of the first 64 KiB in control characters or bytes that are not UTF-8.
void require_text_series(std::string_view text, const std::string& source) {
    const std::size_t nul = text.find('\0');
    if (nul != std::string_view::npos)
        throw parse_error(source, 0, 0, "binary data at line " + std::to_string(line_of(text, nul)) +
                                            " (a NUL byte): not a text series");
    const std::size_t head = std::min<std::size_t>(text.size(), 1 << 16);
    std::size_t bad = 0, first = head;
    for (std::size_t i = 0; i < head;) {
        const auto c = static_cast<unsigned char>(text[i]);
        std::size_t n = c < 0x80 ? 1 : utf8_length(text, i);
        if (is_control(c) || n == 0) {
            ++bad;
            first = std::min(first, i);
            n = 1;
        }
        i += n;
    }
    if (10 * bad > head)
        throw parse_error(source, 0, 0, "binary data at line " + std::to_string(line_of(text, first)) + " (" +
                                            std::to_string(bad) + " of its first " + std::to_string(head) +
                                            " bytes are not text): not a text series");
}

}  // namespace

double largest_series_value() { return std::sqrt(std::numeric_limits<double>::max()); }

TextSeries parse_text_series(const std::string& text, const std::string& source_name, const std::vector<int>& columns,
                             const TextFormat& format) {
    const std::string source = source_name == "-" ? "standard input" : source_name;
    if (columns.empty()) throw invalid_argument("no column selected");
    for (int c : columns)
        if (c < 1) throw invalid_argument("columns count from 1, got " + std::to_string(c));
    const auto widest = static_cast<std::size_t>(*std::max_element(columns.begin(), columns.end()));
    require_text_series(text, source);

    std::string_view body = text;
    if (body.substr(0, 3) == "\xEF\xBB\xBF") body.remove_prefix(3);  // a UTF-8 byte-order mark
    const char separator = format.decimal_comma ? ';' : ',';
    std::vector<std::vector<double>> values(columns.size());
    detail::TextLines lines(body, true);
    std::string_view line;
    while (lines.next(line)) {
        const std::int64_t line_no = lines.number();
        const std::size_t comment = line.find_first_of("#%");
        if (comment != std::string_view::npos) line = line.substr(0, comment);
        if (std::all_of(line.begin(), line.end(), is_blank)) continue;
        if (Field token{}; !format.decimal_comma && decimal_comma_token(line, token))
            throw parse_error(source, line_no, token.column, quoted(token.text) + ": decimal comma? use --decimal-comma");

        const std::vector<Field> fields = split_fields(line, widest - 1, separator, source, line_no);
        if (fields.size() < widest) {
            std::size_t end = line.size();
            while (end > 0 && is_blank(line[end - 1])) --end;
            throw parse_error(source, line_no, static_cast<std::int64_t>(end + 1),
                              "row has " + std::to_string(fields.size()) + " column(s), column " +
                                  std::to_string(widest) + " was asked for");
        }
        for (std::size_t j = 0; j < columns.size(); ++j)
            values[j].push_back(
                parse_number(fields[static_cast<std::size_t>(columns[j] - 1)], format.decimal_comma, source, line_no));
    }
    if (values.front().empty()) throw parse_error(source, 0, 0, "no data rows");

    TextSeries out;
    out.columns = columns;
    out.rows = static_cast<std::int64_t>(values.front().size());
    for (const auto& v : values)
        out.values.push_back(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
    return out;
}

TextSeries read_text_series(const std::string& path, const std::vector<int>& columns, const TextFormat& format) {
    return parse_text_series(read_file_text(path), path, columns, format);
}

}  // namespace allan::io
