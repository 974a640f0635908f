#pragma once
// --decimal-comma and --skip-rows, the options of the text series reader (io::TextFormat) on every command that reads one.

#include <allan/io/text_series.hpp>

#include <CLI/CLI.hpp>

#include <string>

namespace allan::cli {

/// Registers --decimal-comma and --skip-rows on `cmd`, filling `format`.
inline void add_text_format_options(CLI::App& cmd, io::TextFormat& format) {
    cmd.add_flag("--decimal-comma", format.decimal_comma,
                 "a text series writes 1,5 for 1.5; its columns are then separated by blanks or ';'");
    cmd.add_option("--skip-rows", format.skip_rows,
                   "lines to ignore at the start of a text series, whatever they hold (a logger's preamble); line numbers in "
                   "messages stay the file's")
        ->check(CLI::Validator(
            [](std::string& n) {
                return !n.empty() && n.find_first_not_of("0123456789") == std::string::npos ? std::string()
                                                                                               : "must be a whole number >= 0, got '" + n + "'";
            },
            "N>=0"));
}

}  // namespace allan::cli
