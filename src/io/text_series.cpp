#include <allan/error.hpp>
#include <allan/io/text_series.hpp>
#include <allan/parallel.hpp>

#include "file_text.hpp"
#include "line_fields.hpp"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace allan::io {
namespace {

using detail::Field;
using detail::is_blank;
using detail::quoted;

// The text is parsed in blocks of about kBlockBytes, each cut just after a line end, kWave blocks at a time
// on the library's threads; a file is read kWave·kBlockBytes at a time. Fixed sizes: the cut (and so every
// result) does not depend on the thread count.
constexpr std::size_t kBlockBytes = std::size_t{1} << 20;
constexpr std::size_t kWave = 16;
constexpr std::size_t kHeadBytes = std::size_t{1} << 16;  // the binary check looks at this much of the start

// A problem on one line, before the line's number in the whole text is known.
struct LineError {
    std::int64_t column;
    std::string what;
};

[[noreturn]] void fail(std::int64_t column, std::string what) { throw LineError{column, std::move(what)}; }

// Splits a data line into fields separated by a run of blanks or by one `separator` with optional blanks,
// into `fields` (reused from line to line: no allocation per line). Stops once field index `needed` is found.
void split_fields(std::string_view line, std::size_t needed, char separator, std::vector<Field>& fields) {
    fields.clear();
    std::size_t i = 0;
    while (i < line.size() && is_blank(line[i])) ++i;
    bool after_separator = false;
    while (i < line.size() && fields.size() <= needed) {
        if (line[i] == separator) {
            if (fields.empty() || after_separator)
                fail(static_cast<std::int64_t>(i + 1), std::string("empty field before '") + separator + "'");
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
        fail(static_cast<std::int64_t>(line.size() + 1), std::string("empty field after '") + separator + "'");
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

double parse_number(const Field& f, bool decimal_comma) {
    std::string_view t = f.text;
    std::string with_point;  // a decimal comma's number as from_chars reads it
    if (decimal_comma) {
        if (t.find('.') != std::string_view::npos)
            fail(f.column, "not a number: " + quoted(f.text) + " (with --decimal-comma a number is written 1,5)");
        with_point.assign(t);
        std::replace(with_point.begin(), with_point.end(), ',', '.');
        t = with_point;
    }
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);  // from_chars does not take a leading '+'
    double v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec == std::errc::result_out_of_range) fail(f.column, "number out of range: " + quoted(f.text));
    if (ec != std::errc() || end != t.data() + t.size()) {
        const bool comma_hint = !decimal_comma && f.text.find(';') != std::string_view::npos;
        fail(f.column, "not a number: " + quoted(f.text) + (comma_hint ? " (decimal comma? use --decimal-comma)" : ""));
    }
    if (std::isinf(v)) fail(f.column, "infinite value " + quoted(f.text) + " (write nan for a missing sample)");
    if (std::abs(v) > largest_series_value())
        fail(f.column, "value " + quoted(f.text) + " is too large: its square overflows a double (|value| must not exceed 1.34e154)");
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

// The line ends in text[0, at) as TextLines counts them: LF, CRLF, and a CR alone (also as text's last byte).
std::int64_t line_ends(std::string_view text, std::size_t at) {
    const char* p = text.data();
    if (std::memchr(p, '\r', at) == nullptr) return std::count(p, p + at, '\n');
    std::int64_t ends = 0;
    for (std::size_t i = 0; i < at; ++i)
        ends += p[i] == '\n' || (p[i] == '\r' && (i + 1 == text.size() || p[i + 1] != '\n'));
    return ends;
}

// The binary check on the head of the input (its first 64 KiB): more than 10 % of it in control
// characters or bytes that are not UTF-8. Returns the message, or nothing.
std::optional<std::string> binary_head(std::string_view text) {
    const std::size_t head = std::min(text.size(), kHeadBytes);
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
    if (10 * bad <= head) return std::nullopt;
    return "binary data at line " + std::to_string(1 + line_ends(text, first)) + " (" + std::to_string(bad) + " of its first " +
           std::to_string(head) + " bytes are not text): not a text series";
}

std::string nul_message(std::int64_t line) { return "binary data at line " + std::to_string(line) + " (a NUL byte): not a text series"; }

// Whether a line holds text that a solution-file detector (solution_reader.hpp) may look for: '$' (NMEA),
// '(' (RTKLIB's column titles), "Reference position" (PBO's header), a UBX sync byte; in a comment, or in a
// column that is not read.
bool solution_like(std::string_view line) {
    return line.find_first_of("$(\xB5") != std::string_view::npos || line.find("Reference position") != std::string_view::npos;
}

// --- the header (text_series.hpp's file comment): fields, numbers, names -------------------------------

std::string_view trimmed(std::string_view t) {
    while (!t.empty() && is_blank(t.front())) t.remove_prefix(1);
    while (!t.empty() && is_blank(t.back())) t.remove_suffix(1);
    return t;
}

// A header's fields: split at `separator` when the text holds one (names may hold blanks: `gx [rad s^-1]`),
// else at blanks; each trimmed, with its 1-based column in the line.
std::vector<Field> header_fields(std::string_view text, std::size_t offset, char separator) {
    std::vector<Field> fields;
    if (text.find(separator) == std::string_view::npos) {
        detail::split_blanks(text, 0, fields);
    } else {
        for (std::size_t start = 0;;) {
            const std::size_t end = std::min(text.find(separator, start), text.size());
            const std::string_view raw = text.substr(start, end - start);
            const std::string_view t = trimmed(raw);
            fields.push_back({t, static_cast<std::int64_t>(start + (t.empty() ? 0 : static_cast<std::size_t>(t.data() - raw.data())) + 1)});
            if (end == text.size()) break;
            start = end + 1;
        }
    }
    for (Field& f : fields) f.column += static_cast<std::int64_t>(offset);
    return fields;
}

// Whether a field is a number for the header rule: it parses as one (nan, inf included) or begins like one.
bool is_number_like(std::string_view t, bool decimal_comma) {
    std::size_t i = t.size() > 0 && (t[0] == '+' || t[0] == '-') ? 1 : 0;
    if (i < t.size() && (detail::is_digit(t[i]) || ((t[i] == '.' || (decimal_comma && t[i] == ',')) && i + 1 < t.size() && detail::is_digit(t[i + 1]))))
        return true;
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    double v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    return !t.empty() && end == t.data() + t.size() && (ec == std::errc() || ec == std::errc::result_out_of_range);
}

// The fields of a data row as the data rule splits it (runs of blanks, or one separator), without its checks.
std::size_t data_field_count(std::string_view line, char separator) {
    std::size_t count = 0;
    for (std::size_t i = 0; i < line.size();) {
        if (is_blank(line[i]) || line[i] == separator) {
            ++i;
            continue;
        }
        ++count;
        while (i < line.size() && !is_blank(line[i]) && line[i] != separator) ++i;
    }
    return count;
}

// A header field without a trailing unit in brackets: `w_RS_S_x [rad s^-1]` → `w_RS_S_x`.
std::string_view without_unit(std::string_view field) {
    if (field.empty() || field.back() != ']') return field;
    const std::size_t open = field.rfind('[');
    return open == std::string_view::npos ? field : trimmed(field.substr(0, open));
}

// "'a', 'b', … (N fields)": at most 10 of a header's fields, for a message.
std::string fields_text(const std::vector<std::string>& fields) {
    constexpr std::size_t shown = 10;
    std::string out;
    for (std::size_t k = 0; k < std::min(fields.size(), shown); ++k) out += (k > 0 ? ", " : "") + quoted(fields[k]);
    if (fields.size() > shown) out += ", … (" + std::to_string(fields.size()) + " fields)";
    return out;
}

// The columns asked for: numbers (1-based), or header names resolved once the header is read.
struct Selection {
    std::vector<int> numbers;
    std::vector<std::string> names;
    std::size_t size() const { return names.empty() ? numbers.size() : names.size(); }
};

// What the parse of a series needs to know: the selected fields, the separator, the number format.
struct Layout {
    std::vector<std::size_t> fields;  // 0-based field index of each selected column, in the order asked
    std::size_t widest = 0;           // fields needed on a row
    char separator = ',';
    bool decimal_comma = false;
    // A header split at commas says the file's columns are: then `12,15` is two columns, not a decimal comma.
    bool comma_separated = false;
};

// The result of one block: its values row by row, its line ends, its first problem.
struct Block {
    std::vector<double> values;  // row-major: one value per selected column per data row
    std::int64_t ends = 0;       // line ends in the block
    std::int64_t nul_line = 0;   // line (in the block, from 1) of its first NUL byte; 0: none
    std::int64_t error_line = 0; // line (in the block, from 1) of its first bad row; 0: none
    LineError error{0, {}};
    bool solution_like = false;
};

// One line, its comment cut: appends its values to `out`, or does nothing for a blank line.
void parse_line(std::string_view line, const Layout& layout, std::vector<Field>& fields, Block& out) {
    // The common row first: one number, perhaps after blanks, alone on its line.
    if (layout.widest == 1 && !layout.decimal_comma) {
        const char* p = line.data();
        const char* end = p + line.size();
        while (p < end && is_blank(*p)) ++p;
        if (p < end) {
            double v = 0;
            const char* start = p + (*p == '+');
            const auto [stop, ec] = std::from_chars(start, end, v);
            const char* rest = stop;
            while (rest < end && is_blank(*rest)) ++rest;
            if (ec == std::errc() && rest == end && stop > start && !std::isinf(v) && !(std::abs(v) > largest_series_value())) {
                for (std::size_t j = 0; j < layout.fields.size(); ++j) out.values.push_back(v);
                return;
            }
        }
    }
    out.solution_like = out.solution_like || solution_like(line);  // (a number alone on its line never is)
    const std::size_t comment = line.find_first_of("#%");
    if (comment != std::string_view::npos) line = line.substr(0, comment);
    if (std::all_of(line.begin(), line.end(), is_blank)) return;
    if (Field token{}; !layout.decimal_comma && !layout.comma_separated && decimal_comma_token(line, token))
        fail(token.column, quoted(token.text) + ": decimal comma? use --decimal-comma");
    split_fields(line, layout.widest - 1, layout.separator, fields);
    if (fields.size() < layout.widest) {
        std::size_t end = line.size();
        while (end > 0 && is_blank(line[end - 1])) --end;
        fail(static_cast<std::int64_t>(end + 1), "row has " + std::to_string(fields.size()) + " column(s), column " +
                                                     std::to_string(layout.widest) + " was asked for");
    }
    for (std::size_t f : layout.fields) out.values.push_back(parse_number(fields[f], layout.decimal_comma));
}

// Parses `text` (whole lines; the last may lack its end only at the end of the input) into `out`. With
// `scan_only`, only counts line ends and looks for a NUL byte (a problem is known already).
void parse_block(std::string_view text, const Layout& layout, bool scan_only, Block& out) {
    out.values.clear();
    out.ends = 0;
    out.nul_line = out.error_line = 0;
    out.solution_like = false;
    if (const void* nul = std::memchr(text.data(), '\0', text.size())) {
        out.nul_line = 1 + line_ends(text, static_cast<std::size_t>(static_cast<const char*>(nul) - text.data()));
        scan_only = true;
    }
    const bool cr = std::memchr(text.data(), '\r', text.size()) != nullptr;
    if (scan_only) {
        out.ends = cr ? line_ends(text, text.size()) : std::count(text.begin(), text.end(), '\n');
        return;
    }
    std::vector<Field> fields;
    fields.reserve(layout.widest + 1);
    const char* p = text.data();
    const char* end = p + text.size();
    std::int64_t line_no = 0;
    while (p < end) {
        const char* eol;
        const char* next;
        if (!cr) {
            eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
            if (eol == nullptr) eol = end;
            next = eol + (eol < end);
        } else {
            eol = p;
            while (eol < end && *eol != '\n' && *eol != '\r') ++eol;
            next = eol + (eol < end);
            if (eol < end && *eol == '\r' && next < end && *next == '\n') ++next;
        }
        ++line_no;
        try {
            parse_line(std::string_view(p, static_cast<std::size_t>(eol - p)), layout, fields, out);
        } catch (LineError& e) {
            out.error_line = line_no;
            out.error = std::move(e);
            out.ends = line_ends(text, text.size());
            return;
        }
        out.ends += eol < end;
        p = next;
    }
}

// Where to cut `text` at or after `from`: just after the first line end there (CRLF kept whole), or
// text.size(). `final`: the text ends the input (a CR as its last byte is a line end).
std::size_t cut_after(std::string_view text, std::size_t from, bool final) {
    for (std::size_t i = from; i < text.size(); ++i) {
        if (text[i] == '\n') return i + 1;
        if (text[i] == '\r') {
            if (i + 1 < text.size()) return text[i + 1] == '\n' ? i + 2 : i + 1;
            return final ? i + 1 : text.size() + 1;  // a CR at the end of what is read: its LF may follow
        }
    }
    return text.size() + 1;  // no line end
}

// The selected columns as they fill, grown by doubling through realloc (Eigen's conservativeResize, which
// remaps the pages of a large block rather than copying them), trimmed to size at the end.
class Columns {
public:
    Columns(std::size_t count, std::int64_t capacity) : values_(count), capacity_(std::max<std::int64_t>(capacity, 1024)) {
        for (Eigen::VectorXd& v : values_) v.resize(capacity_);  // uninitialised: pages are touched as they fill
    }
    void append(const std::vector<double>& rows) {
        const std::size_t k = values_.size();
        const auto added = static_cast<std::int64_t>(rows.size() / k);
        if (rows_ + added > capacity_) {
            while (rows_ + added > capacity_) capacity_ *= 2;
            for (Eigen::VectorXd& v : values_) v.conservativeResize(capacity_);
        }
        if (k == 1) {
            std::copy(rows.begin(), rows.end(), values_[0].data() + rows_);
        } else {
            for (std::size_t j = 0; j < k; ++j) {
                double* to = values_[j].data() + rows_;
                for (std::int64_t r = 0; r < added; ++r) to[r] = rows[static_cast<std::size_t>(r) * k + j];
            }
        }
        rows_ += added;
    }
    std::int64_t rows() const { return rows_; }
    std::vector<Eigen::VectorXd> take() {
        for (Eigen::VectorXd& v : values_) v.conservativeResize(rows_);
        return std::move(values_);
    }

private:
    std::vector<Eigen::VectorXd> values_;
    std::int64_t capacity_;
    std::int64_t rows_ = 0;
};

// The parse of one input, fed its text in pieces that end at a line end (the last: at the input's end). The
// start of the input (the skipped rows, comments, a header: its prelude) is read line by line up to the first
// data row; the rest in blocks.
class SeriesParser {
public:
    SeriesParser(const std::string& source, Selection selection, const TextFormat& format, std::int64_t capacity)
        : source_(source), selection_(std::move(selection)), columns_(selection_.size(), capacity), blocks_(kWave),
          skip_left_(format.skip_rows) {
        layout_.separator = format.decimal_comma ? ';' : ',';
        layout_.decimal_comma = format.decimal_comma;
        if (selection_.names.empty()) set_fields(selection_.numbers);
    }

    /// The input's first bytes (at least its first 64 KiB, or all of it): the binary check, the BOM.
    std::size_t start(std::string_view head) {
        if (std::optional<std::string> binary = binary_head(head)) pending_head_ = std::move(*binary);
        return head.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // a UTF-8 byte-order mark
    }

    /// Parses `text`: its prelude line by line, the rest cut into blocks parsed kWave at a time on the
    /// library's threads.
    void feed(std::string_view text, bool final) {
        std::size_t at = 0;
        if (!data_started_) {
            at = prelude(text);
            if (!data_started_) return;
        }
        while (at < text.size()) {
            std::size_t ends[kWave];
            std::size_t count = 0, from = at;
            for (; count < kWave && from < text.size(); ++count)
                from = ends[count] = std::min(text.size(), cut_after(text, std::min(text.size(), from + kBlockBytes), final));
            const bool scan_only = error_line_ > 0 || pending_head_.has_value();
            allan::parallel_for(static_cast<std::int64_t>(count), [&](std::int64_t b) {
                const std::size_t begin = b == 0 ? at : ends[b - 1];
                const auto i = static_cast<std::size_t>(b);
                parse_block(text.substr(begin, ends[i] - begin), layout_, scan_only, blocks_[i]);
            });
            for (std::size_t b = 0; b < count; ++b) take(blocks_[b], scan_only);
            at = ends[count - 1];
        }
    }

    /// Throws the input's first problem (a NUL byte before all, then the binary head, then the first bad
    /// row or the header's), or returns the series.
    TextSeries finish() {
        if (!pending_head_ && !data_started_) resolve_names();  // a header and no data rows
        if (!pending_head_ && error_line_ > 0) throw parse_error(source_, error_line_, error_.column, error_.what);
        if (pending_head_) throw parse_error(source_, 0, 0, *pending_head_);
        if (columns_.rows() == 0 && !header_.empty() && !header_from_comment_)
            throw parse_error(source_, header_line_, header_column_,
                              selection_.names.empty() ? "not a number: " + quoted(header_.front()) + " (read as a header line: no data rows follow)"
                                                       : "a header line, and no data rows follow");
        if (columns_.rows() == 0) throw parse_error(source_, 0, 0, "no data rows");
        TextSeries out;
        for (std::size_t f : layout_.fields) out.columns.push_back(static_cast<int>(f + 1));
        if (!header_.empty())
            for (std::size_t f : layout_.fields) out.names.push_back(f < header_.size() ? header_[f] : std::string());
        out.rows = columns_.rows();
        out.values = columns_.take();
        out.maybe_solution = solution_like_;
        return out;
    }

private:
    void set_fields(const std::vector<int>& numbers) {
        layout_.fields.clear();
        for (int c : numbers) layout_.fields.push_back(static_cast<std::size_t>(c - 1));
        layout_.widest = *std::max_element(layout_.fields.begin(), layout_.fields.end()) + 1;
    }

    // Reads the prelude's lines of `text`: returns where the first data row starts (data_started_), or
    // text.size() when the prelude goes on in the next piece.
    std::size_t prelude(std::string_view text) {
        if (pending_head_) {  // binary: nothing to read, the error is known
            data_started_ = true;
            return 0;
        }
        std::size_t pos = 0;
        while (pos < text.size()) {
            std::size_t eol = pos;
            while (eol < text.size() && text[eol] != '\n' && text[eol] != '\r') ++eol;
            std::size_t next = eol + (eol < text.size());
            if (eol < text.size() && text[eol] == '\r' && next < text.size() && text[next] == '\n') ++next;
            const std::string_view line = text.substr(pos, eol - pos);
            if (!prelude_line(line, lines_ + 1)) {
                data_started_ = true;
                resolve_names();
                return pos;
            }
            lines_ += eol < text.size();
            pos = next;
        }
        return text.size();
    }

    // One line of the prelude: false when it is the first data row (or holds a NUL byte, which the block
    // parse reports).
    bool prelude_line(std::string_view line, std::int64_t line_no) {
        if (std::memchr(line.data(), '\0', line.size()) != nullptr) return false;
        solution_like_ = solution_like_ || solution_like(line);
        if (skip_left_ > 0) {
            --skip_left_;
            return true;
        }
        const std::size_t comment = line.find_first_of("#%");
        const std::string_view content = line.substr(0, comment == std::string_view::npos ? line.size() : comment);
        if (std::all_of(content.begin(), content.end(), is_blank)) {
            if (comment != std::string_view::npos) {  // a comment line: the last one may be the header
                comment_.assign(line.substr(comment + 1));
                comment_line_ = line_no;
                comment_column_ = static_cast<std::int64_t>(comment + 2);
            }
            return true;
        }
        if (!content_seen_) {
            content_seen_ = true;
            const std::vector<Field> fields = header_fields(content, 0, layout_.separator);
            if (std::none_of(fields.begin(), fields.end(), [&](const Field& f) { return is_number_like(f.text, layout_.decimal_comma); })) {
                take_header(fields, line_no, content);
                header_column_ = fields.front().column;
                return true;
            }
        }
        // The first data row: with names and no header line, the last comment line may be the header.
        if (!selection_.names.empty() && header_.empty() && comment_line_ > 0) {
            const std::vector<Field> fields = header_fields(comment_, static_cast<std::size_t>(comment_column_ - 1), layout_.separator);
            if (fields.size() == data_field_count(content, layout_.separator)) {
                take_header(fields, comment_line_, comment_);
                header_from_comment_ = true;
            }
        }
        first_data_line_ = line_no;
        return false;
    }

    void take_header(const std::vector<Field>& fields, std::int64_t line_no, std::string_view text) {
        layout_.comma_separated = !layout_.decimal_comma && fields.size() >= 2 && text.find(',') != std::string_view::npos;
        header_.clear();
        for (const Field& f : fields) header_.emplace_back(f.text);
        header_line_ = line_no;
    }

    // Names → field numbers, once the header is known (at the first data row, or at the end); a problem
    // becomes the input's first bad row, so that later blocks are only scanned for NUL bytes.
    void resolve_names() {
        if (selection_.names.empty() || error_line_ > 0 || !layout_.fields.empty()) return;
        const auto problem = [&](std::int64_t line, std::string what) {
            error_line_ = line;
            error_ = {0, std::move(what)};
        };
        if (header_.empty()) {
            if (first_data_line_ == 0) return;  // no data rows at all: said as such
            return problem(first_data_line_, "column " + quoted(selection_.names.front()) +
                                                 " asked for by name, but no header line precedes the first data row (a line of "
                                                 "names, or a comment line of as many fields as the data just before it; "
                                                 "lines before the header: --skip-rows)");
        }
        std::vector<int> numbers;
        for (const std::string& name : selection_.names) {
            std::vector<std::size_t> hits;
            for (std::size_t f = 0; f < header_.size(); ++f)
                if (header_[f] == name || without_unit(header_[f]) == name) hits.push_back(f);
            if (hits.empty())
                return problem(header_line_, "no column " + quoted(name) + " in the header; its fields: " + fields_text(header_));
            if (hits.size() > 1)
                return problem(header_line_, "column name " + quoted(name) + " is ambiguous: fields " + std::to_string(hits[0] + 1) + " (" +
                                                 quoted(header_[hits[0]]) + ") and " + std::to_string(hits[1] + 1) + " (" +
                                                 quoted(header_[hits[1]]) + ") both match");
            for (std::size_t k = 0; k < numbers.size(); ++k)
                if (numbers[k] == static_cast<int>(hits[0] + 1))
                    return problem(header_line_, "column names " + quoted(selection_.names[k]) + " and " + quoted(name) +
                                                     " both select field " + std::to_string(hits[0] + 1) + " (" + quoted(header_[hits[0]]) + ")");
            numbers.push_back(static_cast<int>(hits[0] + 1));
        }
        set_fields(numbers);
    }

    void take(Block& b, bool scanned_only) {
        if (b.nul_line > 0) throw parse_error(source_, 0, 0, nul_message(lines_ + b.nul_line));
        if (!scanned_only && error_line_ == 0) {
            if (b.error_line > 0) {
                error_line_ = lines_ + b.error_line;
                error_ = std::move(b.error);
            } else {
                columns_.append(b.values);
                solution_like_ = solution_like_ || b.solution_like;
            }
        }
        lines_ += b.ends;
    }

    const std::string& source_;
    Selection selection_;
    Layout layout_;
    Columns columns_;
    std::vector<Block> blocks_;
    std::int64_t lines_ = 0;  // line ends before the next block
    std::int64_t error_line_ = 0;
    LineError error_{0, {}};
    std::optional<std::string> pending_head_;
    bool solution_like_ = false;
    // The prelude.
    std::int64_t skip_left_ = 0;
    bool data_started_ = false, content_seen_ = false, header_from_comment_ = false;
    std::string comment_;  // the last comment line's text after its '#' or '%'
    std::int64_t comment_line_ = 0, comment_column_ = 0;
    std::vector<std::string> header_;
    std::int64_t header_line_ = 0, header_column_ = 0, first_data_line_ = 0;
};

void check_columns(const std::vector<int>& columns) {
    if (columns.empty()) throw invalid_argument("no column selected");
    for (int c : columns)
        if (c < 1) throw invalid_argument("columns count from 1, got " + std::to_string(c));
}

void check_names(const std::vector<std::string>& names) {
    if (names.empty()) throw invalid_argument("no column selected");
    for (std::size_t k = 0; k < names.size(); ++k) {
        if (trimmed(names[k]).empty()) throw invalid_argument("an empty column name");
        for (std::size_t j = 0; j < k; ++j)
            if (names[j] == names[k]) throw invalid_argument("column " + quoted(names[k]) + " is asked for twice");
    }
}

void check_selection(const Selection& selection) {
    if (selection.names.empty()) check_columns(selection.numbers);
    else check_names(selection.names);
}

void check_format(const TextFormat& format) {
    if (format.skip_rows < 0) throw invalid_argument("skip_rows must be >= 0, got " + std::to_string(format.skip_rows));
}

// An input read in pieces: a plain file by read(2), a gzip'd one or standard input through zlib.
class Input {
public:
    explicit Input(const std::string& path) : name_(path == "-" ? "standard input" : path) {
        errno = 0;
        const int fd = path == "-" ? dup(STDIN_FILENO) : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) throw parse_error(name_, 0, 0, std::string("cannot open: ") + std::strerror(errno));
        struct stat st {};
        unsigned char magic[2] = {0, 0};
        const bool regular = path != "-" && fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
        if (regular && pread(fd, magic, 2, 0) == 2 && magic[0] == 0x1f && magic[1] == 0x8b) {
            gz_ = gzdopen(fd, "rb");
        } else if (regular) {
            fd_ = fd;
            size_ = static_cast<std::int64_t>(st.st_size);
        } else {
            gz_ = gzdopen(fd, "rb");  // zlib passes plain bytes through, so standard input may be gzip'd too
        }
        if (fd_ < 0 && gz_ == nullptr) {
            ::close(fd);
            throw parse_error(name_, 0, 0, "cannot open: gzdopen failed");
        }
    }
    ~Input() {
        if (fd_ >= 0) ::close(fd_);
        if (gz_ != nullptr) gzclose(gz_);
    }
    Input(const Input&) = delete;
    Input& operator=(const Input&) = delete;

    const std::string& name() const { return name_; }
    /// The size of a plain file; -1 when unknown (gzip, standard input).
    std::int64_t size() const { return size_; }

    /// Reads up to `n` bytes; 0 at the end. Throws parse_error ("cannot read: ...").
    std::size_t read(char* to, std::size_t n) {
        std::size_t got = 0;
        while (got < n) {
            std::int64_t r;
            if (fd_ >= 0) {
                r = ::read(fd_, to + got, n - got);
                if (r < 0 && errno == EINTR) continue;
                if (r < 0) throw parse_error(name_, 0, 0, std::string("cannot read: ") + std::strerror(errno));
            } else {
                r = gzread(gz_, to + got, static_cast<unsigned>(std::min<std::size_t>(n - got, 1u << 30)));
                if (r < 0) {
                    int code = 0;
                    throw parse_error(name_, 0, 0, std::string("cannot read: ") + gzerror(gz_, &code));
                }
            }
            if (r == 0) break;
            got += static_cast<std::size_t>(r);
        }
        return got;
    }

private:
    std::string name_;
    int fd_ = -1;
    gzFile gz_ = nullptr;
    std::int64_t size_ = -1;
};

}  // namespace

double largest_series_value() { return std::sqrt(std::numeric_limits<double>::max()); }

namespace {

TextSeries parse_selection(const std::string& text, const std::string& source_name, Selection selection, const TextFormat& format) {
    const std::string source = source_name == "-" ? "standard input" : source_name;
    check_selection(selection);
    check_format(format);
    SeriesParser parser(source, std::move(selection), format,
                        std::min<std::int64_t>(static_cast<std::int64_t>(text.size() / 2 + 1), std::int64_t{1} << 27));
    const std::size_t bom = parser.start(text);
    parser.feed(std::string_view(text).substr(bom), true);
    return parser.finish();
}

TextSeries read_selection(const std::string& path, Selection selection, const TextFormat& format) {
    Input input(path);  // a file that cannot be read is named before a bad selection
    check_selection(selection);
    check_format(format);
    // A plain file of S bytes holds at most S/2 + 1 rows (a digit and a line end each): reserved, not touched.
    const std::int64_t capacity = input.size() >= 0 ? std::min<std::int64_t>(input.size() / 2 + 1, std::int64_t{1} << 27) : 1 << 16;
    SeriesParser parser(input.name(), std::move(selection), format, capacity);
    std::size_t size = kWave * kBlockBytes;
    std::unique_ptr<char[]> buffer(new char[size]);
    std::size_t held = 0;  // bytes in the buffer: the unparsed end of the last read, then the new ones
    bool first = true, final = false;
    while (!final) {
        const std::size_t got = input.read(buffer.get() + held, size - held);
        held += got;
        final = held < size;  // read stops short only at the end of the input
        std::string_view text(buffer.get(), held);
        std::size_t from = 0;
        if (first) {
            from = parser.start(text);
            first = false;
        }
        // Up to the last line end read; a line longer than the buffer doubles it.
        std::size_t cut = held;
        if (!final) {
            // (A CR as the last byte read is no line end yet: its LF may follow.)
            cut = from;
            for (std::size_t i = held; i-- > from;)
                if (buffer[i] == '\n' || (buffer[i] == '\r' && i + 1 < held)) {
                    cut = i + 1;
                    break;
                }
            if (cut <= from) {
                std::unique_ptr<char[]> larger(new char[2 * size]);
                std::memcpy(larger.get(), buffer.get(), held);
                buffer = std::move(larger);
                size *= 2;
                if (from > 0) {  // the BOM: drop it so that `from` is 0 again
                    std::memmove(buffer.get(), buffer.get() + from, held - from);
                    held -= from;
                }
                continue;
            }
        }
        parser.feed(text.substr(from, cut - from), final);
        std::memmove(buffer.get(), buffer.get() + cut, held - cut);
        held -= cut;
    }
    return parser.finish();
}

}  // namespace

TextSeries parse_text_series(const std::string& text, const std::string& source, const std::vector<int>& columns, const TextFormat& format) {
    return parse_selection(text, source, {columns, {}}, format);
}

TextSeries parse_text_series(const std::string& text, const std::string& source, const std::vector<std::string>& names,
                             const TextFormat& format) {
    return parse_selection(text, source, {{}, names}, format);
}

TextSeries read_text_series(const std::string& path, const std::vector<int>& columns, const TextFormat& format) {
    return read_selection(path, {columns, {}}, format);
}

TextSeries read_text_series(const std::string& path, const std::vector<std::string>& names, const TextFormat& format) {
    return read_selection(path, {{}, names}, format);
}

}  // namespace allan::io
