#pragma once
// The series a command analyses: the chosen columns of a text series, or the E, N, U errors of a GNSS
// solution file (about its mean position, at the epochs' own interval); the time window of it that the
// command keeps (--skip, --duration), the notes on it (a convergence period), and each series' resolution.

#include <allan/io/binary_series.hpp>
#include <allan/io/gnss_errors.hpp>
#include <allan/io/solution.hpp>
#include <allan/io/text_series.hpp>
#include <allan/resolution.hpp>
#include <allan/curve.hpp>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace allan::cli {

/// --skip and --duration as given; unset when not given.
struct WindowOptions {
    std::optional<double> skip, duration;  ///< [s]

    bool given() const { return skip || duration; }
    /// The window asked for. Throws invalid_argument naming --skip or --duration for a bad value.
    io::TimeWindow window() const;
};

/// Registers --skip S and --duration S on `cmd`; `solution_only`: the command reads solution files only;
/// `skip_help`, when given, is --skip's help instead.
void add_window_options(CLI::App& cmd, WindowOptions& options, bool solution_only = false, const std::string& skip_help = "");

/// What a window kept, for the table header and the JSON.
struct WindowReport {
    io::TimeWindow window;
    double start = 0;                   ///< [s] from the input's first sample (epoch) to the window's first
    std::int64_t first_sample = 0;      ///< a text series: index (0-based) of the first sample kept
    std::optional<double> first_epoch;  ///< a solution: time of the first epoch kept, as SolutionEpoch::time
    std::int64_t samples = 0;           ///< samples kept (a solution: slots of its grid)
    std::int64_t of = 0;                ///< samples (a solution: epochs) of the whole input
    std::int64_t epochs = 0;            ///< a solution: epochs kept
};

/// {"skip", "duration" (null: to the end), "start", "samples", and "first_sample" (a text series) or
/// "first_epoch" and "epochs" (a solution)}.
nlohmann::json window_json(const WindowReport& report);

/// The table's header line, without '#': "window: --skip 600 s --duration 3000 s: 3000 of 3600 samples,
/// from 600 s after the first".
std::string window_text(const WindowReport& report);

/// The report of a window on a solution file: `whole` before io::apply_window, `kept` after, and the
/// error series made from `kept`.
WindowReport solution_window(const io::TimeWindow& window, const io::SolutionFile& whole, const io::SolutionFile& kept,
                             const io::ErrorSeries& errors);

struct NamedSeries {
    std::string name;  ///< the column number, the column's name when asked for by name, or "E", "N", "U"
    Eigen::VectorXd values;  ///< empty when `mapped` holds the samples
    std::optional<io::MappedColumn> mapped = std::nullopt;  ///< a binary column read in place (SeriesRequest::in_place)

    /// The samples, wherever they are.
    Eigen::Ref<const Eigen::VectorXd> samples() const {
        if (mapped) return mapped->values();
        return values;
    }
};

/// One note per axis of a solution with a convergence period (io::detect_convergence): "the first 10 % of
/// U has an sd 7.2× the rest (convergence?): consider --skip 600". The suggested skip counts from the
/// file's first epoch (`skip` seconds are left out already) and is rounded up to two significant digits.
std::vector<std::string> convergence_notes(const std::vector<NamedSeries>& axes, double tau0, double skip);

/// Prints each note on stderr as "allan COMMAND: note: NOTE" (the tables' way; JSON carries them in "notes").
void print_notes(const std::string& command, const std::vector<std::string>& notes);

/// The table's line on a quantised series, without '#': "resolution: U is quantised in steps of 0.1 m"
/// (`unit` may be empty); "" when the series is not quantised.
std::string resolution_text(const std::string& name, const Resolution& resolution, const std::string& unit);

/// The JSON value: the step, or null when the series is not quantised.
nlohmann::json resolution_json(const Resolution& resolution);

/// --column/--columns: 1-based numbers, or names of a text series' header; never both.
struct ColumnChoice {
    std::vector<int> numbers;
    std::vector<std::string> names;
};

/// The column list as given (each item trimmed): all numbers (each >= 1) or all names. Empty: column 1.
/// Throws invalid_argument naming `option` for a mix, a number below 1, or an empty item.
ColumnChoice parse_column_choice(const std::vector<std::string>& given, const std::string& option = "--columns");

struct SeriesRequest {
    std::string input;
    std::vector<std::string> columns;  ///< as given: 1-based numbers or header names (parse_column_choice); empty: column 1
    double tau0 = 1.0;
    bool tau0_given = false, columns_given = false, kind_given = false;
    WindowOptions window;
    io::TextFormat text_format;  ///< how a text series writes its numbers (--decimal-comma), rows to skip (--skip-rows)
    /// A binary file's float64 columns may be read in place (NamedSeries::mapped) rather than copied, when
    /// no window is asked for; for a command that only reads the samples.
    bool in_place = false;
    std::string format;  ///< --format: text, f64, f32 or npy; empty: from the extension
};

/// The options of every command that reads a series (dev, fit, psd), registered by add_series_options:
/// --input, --column/--columns, --kind (where the command takes phase data), --tau0, --format, --skip,
/// --duration, --decimal-comma and --skip-rows.
struct SeriesOptions {
    std::vector<std::string> inputs;   ///< one, or several where the command takes several
    std::string column = "1";          ///< --column: a number or a header name
    std::vector<std::string> columns;  ///< --columns: numbers or names; wins over --column when given
    std::string kind = "rate";
    double tau0 = 1.0;
    std::string format;
    WindowOptions window;
    io::TextFormat text_format;
    /// The registered options, to tell a default from a value given (null before add_series_options).
    const CLI::Option *tau0_option = nullptr, *column_option = nullptr, *columns_option = nullptr, *kind_option = nullptr;

    /// The input of a command that takes one.
    const std::string& input() const { return inputs.front(); }
    /// --columns when given, else --column.
    std::vector<std::string> chosen_columns() const;
    DataKind data_kind() const { return kind == "phase" ? DataKind::phase : DataKind::rate; }
    bool tau0_given() const;
    bool columns_given() const;
    bool kind_given() const;
    /// What load_series reads from `input` (one of `inputs`).
    SeriesRequest request(const std::string& input, bool in_place = false) const;
};

/// How a command shows its series options in --help.
struct SeriesOptionsHelp {
    std::string input;             ///< what --input reads
    bool several_inputs = false;   ///< --input takes several files
    bool kind = true;              ///< the command takes --kind (phase data)
    std::string tau0 = "sample interval in seconds (default 1; a solution file gives its own)";
};

/// Registers the series options on `cmd`, filling `options` (which must outlive `cmd`'s parsing).
void add_series_options(CLI::App& cmd, SeriesOptions& options, const SeriesOptionsHelp& help);

struct LoadedSeries {
    std::vector<NamedSeries> series;
    double tau0 = 1.0;        ///< the request's, or the solution file's epoch interval
    bool from_solution = false;
    std::optional<WindowReport> window;  ///< when --skip or --duration was given
    std::vector<std::string> notes;      ///< convergence notes (solutions)
};

/// Throws allan::error with the file named for what cannot be read or does not fit the request, and for
/// a window that leaves fewer than 2 samples. A solution's window applies to its epochs before gridding
/// and before the mean reference; a text series' sample k lies at k·tau0. A .f64, .f32 or .npy file (or
/// the request's `format`) is read as binary (binary_series.hpp); a text file is read in blocks
/// (text_series.hpp), its whole text only when it may be a solution file. Column names and --skip-rows are
/// for text series: refused for binary and solution files.
LoadedSeries load_series(const SeriesRequest& request);

}  // namespace allan::cli
