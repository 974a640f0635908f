#pragma once
/// @file
/// The one exception family of allan (docs/design.md §2): every bad input throws a type derived from
/// allan::error, whose message says what is wrong and where.

#include <cassert>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

namespace allan {

/// Base of every exception the library throws.
class error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// An argument or a data value the function cannot work with (empty data, tau0 <= 0, ...).
class invalid_argument : public error {
public:
    using error::error;
};

/// A problem in an input file, located by file, line and column (1-based; 0 means "whole line/file").
class parse_error : public error {
public:
    parse_error(std::string file, std::int64_t line, std::int64_t column, const std::string& what)
        : error(format(file, line, column, what)), file_(std::move(file)), line_(line), column_(column) {}

    const std::string& file() const noexcept { return file_; }
    std::int64_t line() const noexcept { return line_; }
    std::int64_t column() const noexcept { return column_; }

private:
    static std::string format(const std::string& file, std::int64_t line, std::int64_t column,
                              const std::string& what) {
        std::string where = file;
        if (line > 0) where += ":" + std::to_string(line);
        if (line > 0 && column > 0) where += ":" + std::to_string(column);
        return where + ": " + what;
    }

    std::string file_;
    std::int64_t line_;
    std::int64_t column_;
};

namespace detail {

/// Cold, out-of-line throw so that the loops that check their input stay small.
[[noreturn]] inline void throw_invalid_argument(const std::string& what) { throw invalid_argument(what); }

}  // namespace detail

}  // namespace allan

/// Internal invariant check; compiles out when NDEBUG is defined (release builds).
#define ALLAN_ASSERT(cond) assert(cond)
