#pragma once
// --decimal-comma, the option of the text series reader (io::TextFormat) on every command that reads one.

#include <allan/io/text_series.hpp>

#include <CLI/CLI.hpp>

namespace allan::cli {

/// Registers --decimal-comma on `cmd`, filling `format`.
inline void add_text_format_options(CLI::App& cmd, io::TextFormat& format) {
    cmd.add_flag("--decimal-comma", format.decimal_comma,
                 "a text series writes 1,5 for 1.5; its columns are then separated by blanks or ';'");
}

}  // namespace allan::cli
