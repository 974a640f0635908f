#include "series_input.hpp"

#include <allan/error.hpp>
#include <allan/io/binary_series.hpp>
#include <allan/io/file_text.hpp>
#include <allan/io/solution_reader.hpp>
#include <allan/io/text_series.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <string>

namespace allan::cli {
namespace {

// Seconds as a user writes them: 600, 0.5, 1e+06.
std::string seconds(double s) {
    char text[32];
    std::snprintf(text, sizeof text, "%.10g", s);
    return text;
}

// "--skip 600 s --duration 3000 s", as the options were given.
std::string window_options_text(const io::TimeWindow& w) {
    return "--skip " + seconds(w.skip) + " s" + (std::isinf(w.duration) ? "" : " --duration " + seconds(w.duration) + " s");
}

// x rounded up to two significant digits: 573 → 580, a --skip that reads as chosen by hand.
double round_up_two_digits(double x) {
    if (!(x > 0)) return 0;
    const double unit = std::pow(10.0, std::floor(std::log10(x)) - 1);
    return std::ceil(x / unit * (1 - 1e-12)) * unit;
}

// Samples [first, end) of a text series at `tau0` inside the window: sample k lies at k·tau0 (to 1e-6·tau0,
// as TimeWindow::contains), so that --skip 600 at 1 s keeps sample 600 on.
std::pair<Eigen::Index, Eigen::Index> window_range(const io::TimeWindow& w, double tau0, Eigen::Index n) {
    const auto index = [&](double t) {
        return static_cast<Eigen::Index>(std::clamp(std::ceil(t / tau0 - 1e-6), 0.0, static_cast<double>(n)));
    };
    const Eigen::Index first = index(w.skip);
    return {first, std::isinf(w.duration) ? n : std::max(first, index(w.skip + w.duration))};
}

// The chosen columns' window; throws with the numbers when fewer than 2 samples are left.
WindowReport window_text_series(const SeriesRequest& r, std::vector<NamedSeries>& series) {
    const io::TimeWindow w = r.window.window();
    const Eigen::Index n = series.front().values.size();
    if (!(std::isfinite(r.tau0) && r.tau0 > 0)) throw invalid_argument("--tau0 must be finite and positive to place --skip and --duration");
    const auto [first, end] = window_range(w, r.tau0, n);
    if (end - first < 2)
        throw invalid_argument(r.input + ": " + window_options_text(w) + " leaves " + std::to_string(end - first) + " of " +
                               std::to_string(n) + " samples (sample k at k·tau0, tau0 " + seconds(r.tau0) +
                               " s: the series spans " + seconds(static_cast<double>(std::max<Eigen::Index>(n - 1, 0)) * r.tau0) +
                               " s): at least 2 are needed");
    for (NamedSeries& s : series) {  // in place: no second copy of a long series
        if (first > 0) std::copy(s.values.data() + first, s.values.data() + end, s.values.data());
        s.values.conservativeResize(end - first);
    }
    WindowReport report;
    report.window = w;
    report.start = static_cast<double>(first) * r.tau0;
    report.first_sample = first;
    report.samples = end - first;
    report.of = n;
    return report;
}

}  // namespace

io::TimeWindow WindowOptions::window() const {
    io::TimeWindow w;
    if (skip) w.skip = *skip;
    if (duration) {
        if (std::isinf(*duration)) throw invalid_argument("--duration " + seconds(*duration) + ": must be a finite number of seconds > 0");
        w.duration = *duration;
    }
    w.validate();
    return w;
}

void add_window_options(CLI::App& cmd, WindowOptions& o, bool solution_only, const std::string& skip_help) {
    const std::string where = solution_only ? "the first epoch" : "the first epoch (a text series: sample k lies at k*tau0)";
    const std::string when = " The window applies to a solution's epochs before gridding and before the mean reference.";
    cmd.add_option("--skip", o.skip, !skip_help.empty() ? skip_help : "seconds from " + where + " to leave out (e.g. a receiver's convergence)." + when);
    cmd.add_option("--duration", o.duration, "seconds to keep after the --skip (default: to the end)");
}

nlohmann::json window_json(const WindowReport& r) {
    nlohmann::json j = {{"skip", r.window.skip},
                        {"duration", std::isinf(r.window.duration) ? nlohmann::json(nullptr) : nlohmann::json(r.window.duration)},
                        {"start", r.start},
                        {"samples", r.samples}};
    if (r.first_epoch) {
        j["first_epoch"] = *r.first_epoch;
        j["epochs"] = r.epochs;
    } else {
        j["first_sample"] = r.first_sample;
    }
    return j;
}

std::string window_text(const WindowReport& r) {
    const std::string kept = r.first_epoch ? std::to_string(r.epochs) + " of " + std::to_string(r.of) + " epochs"
                                           : std::to_string(r.samples) + " of " + std::to_string(r.of) + " samples";
    return "window: " + window_options_text(r.window) + ": " + kept + ", from " + seconds(r.start) + " s after the first";
}

WindowReport solution_window(const io::TimeWindow& window, const io::SolutionFile& whole, const io::SolutionFile& kept,
                             const io::ErrorSeries& errors) {
    WindowReport r;
    r.window = window;
    r.start = kept.epochs.front().time - whole.epochs.front().time;
    r.first_epoch = kept.epochs.front().time;
    r.samples = errors.grid.slots;
    r.of = static_cast<std::int64_t>(whole.epochs.size());
    r.epochs = static_cast<std::int64_t>(kept.epochs.size());
    return r;
}

std::vector<std::string> convergence_notes(const std::vector<NamedSeries>& axes, double tau0, double skip) {
    std::vector<std::string> notes;
    for (const NamedSeries& a : axes) {
        const io::Convergence c = io::detect_convergence(a.values, tau0);
        if (!c.found) continue;
        char text[200];
        std::snprintf(text, sizeof text, "the first 10 %% of %s has an sd %.1f\u00d7 the rest (convergence?): consider --skip %s",
                      a.name.c_str(), c.ratio, seconds(round_up_two_digits(skip + c.settled)).c_str());
        notes.emplace_back(text);
    }
    return notes;
}

void print_notes(const std::string& command, const std::vector<std::string>& notes) {
    for (const std::string& note : notes) std::cerr << "allan " << command << ": note: " << note << "\n";
}

std::string resolution_text(const std::string& name, const Resolution& r, const std::string& unit) {
    if (!r.detected()) return "";
    char step[32];
    std::snprintf(step, sizeof step, "%.6g", r.quantum);
    return "resolution: " + name + " is quantised in steps of " + step + (unit.empty() ? "" : " " + unit);
}

nlohmann::json resolution_json(const Resolution& r) { return r.detected() ? nlohmann::json(r.quantum) : nlohmann::json(nullptr); }

ColumnChoice parse_column_choice(const std::vector<std::string>& given, const std::string& option) {
    ColumnChoice choice;
    for (const std::string& item : given) {
        const std::size_t first = item.find_first_not_of(" \t");
        const std::string text = first == std::string::npos ? "" : item.substr(first, item.find_last_not_of(" \t") - first + 1);
        if (text.empty()) throw invalid_argument(option + ": an empty column");
        long long number = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), number);
        const bool numeric = ec == std::errc() && end == text.data() + text.size();
        if (numeric) {
            if (number < 1 || number > std::numeric_limits<int>::max())
                throw invalid_argument(option + " " + text + ": columns count from 1");
            choice.numbers.push_back(static_cast<int>(number));
        } else {
            choice.names.push_back(text);
        }
        if (!choice.numbers.empty() && !choice.names.empty())
            throw invalid_argument(option + ": give column numbers or header names, not both (" +
                                   std::to_string(choice.numbers.front()) + " and '" + choice.names.front() + "')");
    }
    if (choice.numbers.empty() && choice.names.empty()) choice.numbers = {1};
    return choice;
}

std::vector<std::string> SeriesOptions::chosen_columns() const { return columns.empty() ? std::vector<std::string>{column} : columns; }

bool SeriesOptions::tau0_given() const { return tau0_option && tau0_option->count() > 0; }

bool SeriesOptions::columns_given() const {
    return (column_option && column_option->count() > 0) || (columns_option && columns_option->count() > 0);
}

bool SeriesOptions::kind_given() const { return kind_option && kind_option->count() > 0; }

SeriesRequest SeriesOptions::request(const std::string& input, bool in_place) const {
    return {input, chosen_columns(), tau0, tau0_given(), columns_given(), kind_given(), window, text_format, in_place, format};
}

void add_series_options(CLI::App& cmd, SeriesOptions& o, const SeriesOptionsHelp& help) {
    CLI::Option* input = cmd.add_option("--input", o.inputs, help.input)->required();
    if (!help.several_inputs) input->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::Throw);
    CLI::Option* column = cmd.add_option("--column", o.column, "column to read: its number, counting from 1 (default 1), or its header name");
    o.column_option = column;
    o.columns_option = cmd.add_option("--columns", o.columns,
                                      "several columns, comma-separated: numbers counting from 1 (2,3) or header names (gx,gy)")
                           ->delimiter(',')
                           ->excludes(column);
    if (help.kind)
        o.kind_option = cmd.add_option("--kind", o.kind,
                                       "rate (default: samples averaged over clusters - fractional frequency for clocks, position "
                                       "error for GNSS) or phase (Stable32's phase data x in s)")
                            ->check(CLI::IsMember({"rate", "phase"}));
    o.tau0_option = cmd.add_option("--tau0", o.tau0, help.tau0);
    cmd.add_option("--format", o.format,
                   "how the input series is written: text, f64 or f32 (raw little-endian values) or npy (NumPy .npy, "
                   "1-D or 2-D: columns as for text); default: from the extension (.f64, .f32, .npy), else text")
        ->check(CLI::IsMember({"text", "f64", "f32", "npy"}));
    add_window_options(cmd, o.window);
    cmd.add_flag("--decimal-comma", o.text_format.decimal_comma,
                 "a text series writes 1,5 for 1.5; its columns are then separated by blanks or ';'");
    cmd.add_option("--skip-rows", o.text_format.skip_rows,
                   "lines to ignore at the start of a text series, whatever they hold (a logger's preamble); line numbers in "
                   "messages stay the file's")
        ->check(CLI::Validator(
            [](std::string& n) {
                return !n.empty() && n.find_first_not_of("0123456789") == std::string::npos ? std::string()
                                                                                               : "must be a whole number >= 0, got '" + n + "'";
            },
            "N>=0"));
}

LoadedSeries load_series(const SeriesRequest& r) {
    const std::string& format_name = r.format;
    LoadedSeries out;
    const io::TimeWindow window = r.window.window();  // a bad window fails before the file is read
    const ColumnChoice choice = parse_column_choice(r.columns, "--column/--columns");
    const std::vector<int>& columns = choice.numbers;
    const bool by_name = !choice.names.empty();
    const io::SeriesFormat format = format_name.empty() ? io::format_from_extension(r.input) : io::parse_series_format(format_name);
    // A named column is labelled by its name, a numbered one by its number.
    const auto take = [&](std::vector<Eigen::VectorXd>& values) {
        out.tau0 = r.tau0;
        for (std::size_t j = 0; j < values.size(); ++j)
            out.series.push_back({by_name ? choice.names[j] : std::to_string(columns[j]), std::move(values[j])});
        if (r.window.given()) out.window = window_text_series(r, out.series);
    };
    const auto read_text = [&]() { return by_name ? io::read_text_series(r.input, choice.names, r.text_format) : io::read_text_series(r.input, columns, r.text_format); };
    const auto parse_text = [&](const std::string& text) {
        return by_name ? io::parse_text_series(text, r.input, choice.names, r.text_format) : io::parse_text_series(text, r.input, columns, r.text_format);
    };
    if (format != io::SeriesFormat::text) {
        const std::string what = "a ." + std::string(io::to_string(format)) + " file";
        if (r.text_format.decimal_comma) throw invalid_argument("--decimal-comma is for a text series, not " + what);
        if (r.text_format.skip_rows > 0) throw invalid_argument("--skip-rows is for a text series, not " + what);
        if (by_name) throw invalid_argument(r.input + ": " + what + " has no column names: select its columns by number (--columns 1,2)");
        if (r.in_place && !r.window.given()) {
            if (std::optional<std::vector<io::MappedColumn>> mapped = io::map_binary_columns(r.input, format, columns)) {
                out.tau0 = r.tau0;
                for (std::size_t j = 0; j < columns.size(); ++j)
                    out.series.push_back({std::to_string(columns[j]), Eigen::VectorXd(), std::move((*mapped)[j])});
                return out;
            }
        }
        io::BinarySeries data = io::read_binary_series(r.input, format, columns);
        take(data.values);
        return out;
    }
    // A file is read as a series in blocks first (no copy of its text); the whole text only when that fails
    // or when the file may be a solution file, which is then recognised and read as before.
    if (r.input != "-") {
        std::optional<io::TextSeries> data;
        try {
            data = read_text();
        } catch (const parse_error&) {
        }
        if (data && !data->maybe_solution) {
            take(data->values);
            return out;
        }
    }
    const std::string text = io::read_file_text(r.input);  // once: detection, then the solution or text parser
    if (const std::optional<io::SolutionFile> file = io::parse_solution_if_recognised(text, r.input)) {
        if (r.columns_given || r.kind_given)
            throw invalid_argument(r.input + " is a solution file: its series are E, N, U (no --column, --columns or --kind)");
        if (r.text_format.skip_rows > 0)
            throw invalid_argument(r.input + " is a solution file: --skip-rows is for a text series (--skip S leaves out its first seconds)");
        const io::SolutionFile kept = io::apply_window(*file, window);
        const io::ErrorSeries s = io::gnss_errors(kept, io::ReferenceChoice::mean());
        if (r.tau0_given && std::abs(r.tau0 - s.grid.tau0) > 1e-9 * s.grid.tau0)
            throw invalid_argument(r.input + ": --tau0 " + std::to_string(r.tau0) + " s disagrees with the epochs' interval " +
                                   std::to_string(s.grid.tau0) + " s");
        out.tau0 = s.grid.tau0;
        out.from_solution = true;
        out.series = {{"E", s.e}, {"N", s.n}, {"U", s.u}};
        if (r.window.given()) out.window = solution_window(window, *file, kept, s);
        out.notes = convergence_notes(out.series, out.tau0, window.skip);
        return out;
    }
    io::TextSeries data = parse_text(text);
    take(data.values);
    return out;
}

}  // namespace allan::cli
