#pragma once
// Internal to allan::io: what the line-oriented readers share — the lines of a text with their numbers,
// fields located by column, splitting on blanks, and a parser base whose errors name source:line:column.

#include <allan/error.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace allan::io::detail {

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
inline bool is_digit(char c) { return c >= '0' && c <= '9'; }

/// The lines of a text, in order, each without its '\n' (a '\r' before it is kept), numbered from 1.
/// With `cr_ends_line`, a lone '\r' (old Mac files) ends a line too, and "\r\n" is one line end.
class TextLines {
public:
    explicit TextLines(std::string_view text, bool cr_ends_line = false) : text_(text), cr_ends_line_(cr_ends_line) {}

    /// The next line into `line`; false after the last one.
    bool next(std::string_view& line) {
        if (pos_ >= text_.size()) return false;
        std::size_t eol = cr_ends_line_ ? text_.find_first_of("\r\n", pos_) : text_.find('\n', pos_);
        if (eol == std::string_view::npos) eol = text_.size();
        line = text_.substr(pos_, eol - pos_);
        pos_ = eol + 1;
        if (cr_ends_line_ && eol + 1 < text_.size() && text_[eol] == '\r' && text_[eol + 1] == '\n') ++pos_;
        ++number_;
        return true;
    }
    /// 1-based number of the line next() gave last.
    std::int64_t number() const { return number_; }

private:
    std::string_view text_;
    bool cr_ends_line_ = false;
    std::size_t pos_ = 0;
    std::int64_t number_ = 0;
};

/// A token for an error message, quoted: at most 60 characters of it, each byte outside printable ASCII
/// as \xNN; a longer token is cut and its length in bytes given (a 1 MB token must not flood a terminal).
inline std::string quoted(std::string_view token) {
    constexpr std::size_t shown = 60;
    static const char hex[] = "0123456789ABCDEF";
    std::string body;
    std::size_t i = 0;
    for (; i < token.size(); ++i) {
        const auto c = static_cast<unsigned char>(token[i]);
        const bool printable = c >= 0x20 && c < 0x7f;
        if (body.size() + (printable ? 1 : 4) > shown) break;
        if (printable) body += token[i];
        else body += {'\\', 'x', hex[c >> 4], hex[c & 15]};
    }
    if (i < token.size()) return "'" + body + "'... (" + std::to_string(token.size()) + " bytes)";
    return "'" + body + "'";
}

struct Field {
    std::string_view text;
    std::int64_t column;  // 1-based column of its first character in the line
};

/// The blank-separated fields of line[from…].
inline void split_blanks(std::string_view line, std::size_t from, std::vector<Field>& fields) {
    fields.clear();
    std::size_t i = from;
    for (;;) {
        while (i < line.size() && is_blank(line[i])) ++i;
        if (i == line.size()) return;
        const std::size_t start = i;
        while (i < line.size() && !is_blank(line[i])) ++i;
        fields.push_back({line.substr(start, i - start), static_cast<std::int64_t>(start + 1)});
    }
}

/// The current line of one parse and its error helper; readers derive their field parsers from it.
class LineParser {
public:
    explicit LineParser(const std::string& source) : source_(source) {}

    [[noreturn]] void fail(std::int64_t column, const std::string& what) const {
        throw parse_error(source_, line_no_, column, what);
    }
    void set_line(std::int64_t n) { line_no_ = n; }

    /// A finite decimal number with an optional sign (`format`: fixed refuses exponents).
    double number(const Field& f, const char* what, std::chars_format format = std::chars_format::general) const {
        std::string_view t = f.text;
        if (t.empty()) fail(f.column, std::string("empty ") + what);
        if (t.front() == '+') t.remove_prefix(1);
        double v = 0;
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v, format);
        if (ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v))
            fail(f.column, std::string("bad ") + what + ": " + quoted(f.text));
        return v;
    }

protected:
    const std::string& source_;
    std::int64_t line_no_ = 0;
};

}  // namespace allan::io::detail
