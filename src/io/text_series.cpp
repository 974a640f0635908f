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

// What the parse of a series needs to know: the selected fields, the separator, the number format.
struct Layout {
    std::vector<std::size_t> fields;  // 0-based field index of each selected column, in the order asked
    std::size_t widest = 0;           // fields needed on a row
    char separator = ',';
    bool decimal_comma = false;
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
    if (Field token{}; !layout.decimal_comma && decimal_comma_token(line, token))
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

// The parse of one input, fed its text in pieces that end at a line end (the last: at the input's end).
class SeriesParser {
public:
    SeriesParser(const std::string& source, const std::vector<int>& columns, const TextFormat& format, std::int64_t capacity)
        : source_(source), columns_(columns.size(), capacity), blocks_(kWave) {
        for (int c : columns) layout_.fields.push_back(static_cast<std::size_t>(c - 1));
        layout_.widest = *std::max_element(layout_.fields.begin(), layout_.fields.end()) + 1;
        layout_.separator = format.decimal_comma ? ';' : ',';
        layout_.decimal_comma = format.decimal_comma;
    }

    /// The input's first bytes (at least its first 64 KiB, or all of it): the binary check, the BOM.
    std::size_t start(std::string_view head) {
        if (std::optional<std::string> binary = binary_head(head)) pending_head_ = std::move(*binary);
        return head.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // a UTF-8 byte-order mark
    }

    /// Parses `text`, cut into blocks parsed kWave at a time on the library's threads.
    void feed(std::string_view text, bool final) {
        std::size_t at = 0;
        while (at < text.size()) {
            std::size_t ends[kWave];
            std::size_t count = 0, from = at;
            for (; count < kWave && from < text.size(); ++count)
                from = ends[count] = std::min(text.size(), cut_after(text, std::min(text.size(), from + kBlockBytes), final));
            const bool scan_only = error_line_ > 0 || pending_head_.has_value();
            allan::detail::parallel_for(static_cast<std::int64_t>(count), [&](std::int64_t b) {
                const std::size_t begin = b == 0 ? at : ends[b - 1];
                const auto i = static_cast<std::size_t>(b);
                parse_block(text.substr(begin, ends[i] - begin), layout_, scan_only, blocks_[i]);
            });
            for (std::size_t b = 0; b < count; ++b) take(blocks_[b], scan_only);
            at = ends[count - 1];
        }
    }

    /// Throws the input's first problem (a NUL byte before all, then the binary head, then the first bad
    /// row), or returns the series.
    TextSeries finish(const std::vector<int>& columns) {
        if (!pending_head_ && error_line_ > 0) throw parse_error(source_, error_line_, error_.column, error_.what);
        if (pending_head_) throw parse_error(source_, 0, 0, *pending_head_);
        if (columns_.rows() == 0) throw parse_error(source_, 0, 0, "no data rows");
        TextSeries out;
        out.columns = columns;
        out.rows = columns_.rows();
        out.values = columns_.take();
        out.maybe_solution = solution_like_;
        return out;
    }

private:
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
    Layout layout_;
    Columns columns_;
    std::vector<Block> blocks_;
    std::int64_t lines_ = 0;  // line ends before the next block
    std::int64_t error_line_ = 0;
    LineError error_{0, {}};
    std::optional<std::string> pending_head_;
    bool solution_like_ = false;
};

void check_columns(const std::vector<int>& columns) {
    if (columns.empty()) throw invalid_argument("no column selected");
    for (int c : columns)
        if (c < 1) throw invalid_argument("columns count from 1, got " + std::to_string(c));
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

TextSeries parse_text_series(const std::string& text, const std::string& source_name, const std::vector<int>& columns,
                             const TextFormat& format) {
    const std::string source = source_name == "-" ? "standard input" : source_name;
    check_columns(columns);
    SeriesParser parser(source, columns, format, std::min<std::int64_t>(static_cast<std::int64_t>(text.size() / 2 + 1), std::int64_t{1} << 27));
    const std::size_t bom = parser.start(text);
    parser.feed(std::string_view(text).substr(bom), true);
    return parser.finish(columns);
}

TextSeries read_text_series(const std::string& path, const std::vector<int>& columns, const TextFormat& format) {
    Input input(path);
    check_columns(columns);
    // A plain file of S bytes holds at most S/2 + 1 rows (a digit and a line end each): reserved, not touched.
    const std::int64_t capacity = input.size() >= 0 ? std::min<std::int64_t>(input.size() / 2 + 1, std::int64_t{1} << 27) : 1 << 16;
    SeriesParser parser(input.name(), columns, format, capacity);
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
    return parser.finish(columns);
}

}  // namespace allan::io
