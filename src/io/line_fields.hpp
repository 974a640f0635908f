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
class TextLines {
public:
    explicit TextLines(std::string_view text) : text_(text) {}

    /// The next line into `line`; false after the last one.
    bool next(std::string_view& line) {
        if (pos_ >= text_.size()) return false;
        std::size_t eol = text_.find('\n', pos_);
        if (eol == std::string_view::npos) eol = text_.size();
        line = text_.substr(pos_, eol - pos_);
        pos_ = eol + 1;
        ++number_;
        return true;
    }
    /// 1-based number of the line next() gave last.
    std::int64_t number() const { return number_; }

private:
    std::string_view text_;
    std::size_t pos_ = 0;
    std::int64_t number_ = 0;
};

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
            fail(f.column, std::string("bad ") + what + ": '" + std::string(f.text) + "'");
        return v;
    }

protected:
    const std::string& source_;
    std::int64_t line_no_ = 0;
};

}  // namespace allan::io::detail
