// Definitions of <allan/io/imu_log.hpp>.

#include <allan/io/imu_log.hpp>

#include <allan/error.hpp>
#include <allan/io/file_text.hpp>
#include <allan/models.hpp>

#include "line_fields.hpp"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string_view>

namespace allan::io {

const char* to_string(ImuLayout layout) {
    switch (layout) {
        case ImuLayout::euroc: return "euroc";
        case ImuLayout::rostopic: return "rostopic";
        case ImuLayout::logger: return "logger";
        case ImuLayout::generic: return "generic";
    }
    return "?";
}

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Where the log's text comes from: a file (plain or gzip'd: zlib reads both) or text in memory.
struct Source {
    const std::string& name;   // the path, or the name messages give the text
    const std::string* text;   // null: read the file `name`
};

// The lines of the first 64 KiB, without line ends.
std::vector<std::string> first_lines(const Source& source) {
    std::string head;
    if (source.text) {
        head = source.text->substr(0, 64 * 1024);
    } else {
        gzFile file = gzopen(source.name.c_str(), "rb");
        if (!file) throw parse_error(source.name, 0, 0, std::string("cannot open: ") + std::strerror(errno));
        head.assign(64 * 1024, '\0');
        const int got = gzread(file, head.data(), static_cast<unsigned>(head.size()));
        gzclose(file);
        if (got < 0) throw parse_error(source.name, 0, 0, "cannot read");
        head.resize(static_cast<std::size_t>(got));
    }
    // Up to the last line end: the last, maybe cut, line is not needed.
    const std::size_t complete = head.find_last_of("\r\n");
    detail::TextLines text(std::string_view(head).substr(0, complete == std::string::npos ? 0 : complete + 1), true);
    std::vector<std::string> lines;
    for (std::string_view line; text.next(line);) lines.emplace_back(line);
    return lines;
}

std::string_view trimmed(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
}

std::vector<std::string> fields_of(std::string_view line) {
    std::vector<std::string> out;
    const char separator = line.find(',') != std::string_view::npos ? ',' : ' ';
    std::size_t start = 0;
    while (start <= line.size()) {
        std::size_t end = line.find(separator, start);
        if (end == std::string_view::npos) end = line.size();
        const std::string_view f = trimmed(line.substr(start, end - start));
        if (!f.empty() || separator == ',') out.emplace_back(f);
        start = end + 1;
    }
    return out;
}

std::optional<double> number_of(std::string_view f) {
    f = trimmed(f);
    double v = 0;
    const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
    if (ec != std::errc() || end != f.data() + f.size()) return std::nullopt;
    return v;
}

bool has_field(const std::vector<std::string>& fields, const std::string& name) {
    return std::find(fields.begin(), fields.end(), name) != fields.end();
}

// The first of `candidates` whose three names are all among `fields`.
std::vector<std::string> triple_among(const std::vector<std::string>& fields, const std::vector<std::vector<std::string>>& candidates) {
    for (const auto& c : candidates)
        if (std::all_of(c.begin(), c.end(), [&](const std::string& n) { return has_field(fields, n); })) return c;
    return {};
}

// A header's fields as names: lower case, a trailing unit in brackets and a leading '#' or '%' removed.
std::vector<std::string> names_of(std::string_view line) {
    if (!line.empty() && (line.front() == '#' || line.front() == '%')) line.remove_prefix(1);
    std::vector<std::string> names = fields_of(line);
    for (std::string& n : names) {
        if (const std::size_t bracket = n.find(" ["); bracket != std::string::npos) n.erase(bracket);
        n = std::string(trimmed(n));
    }
    return names;
}

struct Plan {
    ImuLayout layout = ImuLayout::generic;
    std::vector<std::string> gyro, accel;
    std::string time;
    double time_unit = 1;  // s per unit
    double rate = 0;       // [Hz] without time
    std::int64_t skip_rows = 0;
};

// The layout and the columns, from the first lines and the options.
Plan plan_of(const Source& source, const ImuLogOptions& o) {
    const std::string& path = source.name;
    const std::vector<std::string> lines = first_lines(source);
    std::size_t first = 0;
    while (first < lines.size() && trimmed(lines[first]).empty()) ++first;
    if (first == lines.size()) throw parse_error(path, 1, 1, "no IMU data: the file is empty");
    Plan p;
    const std::string_view head = trimmed(lines[first]);
    std::vector<std::string> names;
    std::size_t header_line = first;
    if (head.rfind("Fs", 0) == 0 && fields_of(head).size() == 2 && number_of(fields_of(head)[1])) {
        p.layout = ImuLayout::logger;
        p.rate = *number_of(fields_of(head)[1]);
        // The preamble's `key,value` lines end at the header: the first line none of whose fields is a number.
        for (header_line = first + 1; header_line < lines.size(); ++header_line) {
            const std::vector<std::string> f = fields_of(trimmed(lines[header_line]));
            if (!f.empty() && std::none_of(f.begin(), f.end(), [](const std::string& x) { return number_of(x).has_value(); })) break;
        }
        if (header_line == lines.size()) throw parse_error(path, static_cast<std::int64_t>(first + 1), 1, "a logger preamble (Fs,…) without a header line of column names");
        p.skip_rows = static_cast<std::int64_t>(header_line);
        names = names_of(trimmed(lines[header_line]));
    } else {
        names = names_of(head);
        if (head.rfind("#timestamp", 0) == 0 || has_field(names, "w_RS_S_x")) {
            p.layout = ImuLayout::euroc;
            p.time = "timestamp", p.time_unit = 1e-9;
            p.gyro = {"w_RS_S_x", "w_RS_S_y", "w_RS_S_z"}, p.accel = {"a_RS_S_x", "a_RS_S_y", "a_RS_S_z"};
        } else if (has_field(names, "field.angular_velocity.x")) {
            p.layout = ImuLayout::rostopic;
            p.time = has_field(names, "field.header.stamp") ? "field.header.stamp" : "time", p.time_unit = 1e-9;
            p.gyro = {"field.angular_velocity.x", "field.angular_velocity.y", "field.angular_velocity.z"};
            p.accel = {"field.linear_acceleration.x", "field.linear_acceleration.y", "field.linear_acceleration.z"};
        }
    }
    if (p.layout == ImuLayout::generic || p.layout == ImuLayout::logger) {
        std::vector<std::string> lower = names;
        for (std::string& n : lower)
            for (char& c : n) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        const auto pick = [&](const std::vector<std::vector<std::string>>& candidates) {
            const std::vector<std::string> found = triple_among(lower, candidates);
            std::vector<std::string> original;
            for (const std::string& n : found) original.push_back(names[static_cast<std::size_t>(std::find(lower.begin(), lower.end(), n) - lower.begin())]);
            return original;
        };
        p.gyro = pick({{"gx", "gy", "gz"}, {"gyro_x", "gyro_y", "gyro_z"}, {"wx", "wy", "wz"}, {"gyr_x", "gyr_y", "gyr_z"}});
        p.accel = pick({{"ax", "ay", "az"}, {"accel_x", "accel_y", "accel_z"}, {"acc_x", "acc_y", "acc_z"}});
        if (p.layout == ImuLayout::generic)
            for (const char* t : {"t", "time", "timestamp"})
                if (has_field(lower, t)) p.time = names[static_cast<std::size_t>(std::find(lower.begin(), lower.end(), t) - lower.begin())];
    }
    if (!o.gyro.empty()) p.gyro = o.gyro;
    if (!o.accel.empty()) p.accel = o.accel;
    if (!o.time.empty()) p.time = o.time;
    if (o.time_unit > 0) p.time_unit = o.time_unit;
    if (o.rate > 0) p.rate = o.rate, p.time = o.time;  // a rate given wins over a guessed time column
    if (p.gyro.size() != 3 || p.accel.size() != 3) {
        std::string listed;
        for (const std::string& n : names) listed += (listed.empty() ? "" : ", ") + n;
        throw parse_error(path, static_cast<std::int64_t>(header_line + 1), 1,
                          "no IMU layout recognised (EuRoC, rostopic echo -p, a logger's Fs preamble, or gx,gy,gz and "
                          "ax,ay,az): name the columns (--gyro gx,gy,gz --accel ax,ay,az); the first line's fields: " + listed);
    }
    if (p.time.empty() && !(p.rate > 0))
        throw invalid_argument(path + ": no time column and no rate: give --time COLUMN (and --time-unit) or --rate HZ");
    return p;
}

// Finds the file line of data row `row` (0-based) from the lines fed in order: the row-th line that is not
// blank, a comment, skipped or the header.
class RowLine {
public:
    RowLine(std::int64_t skip_rows, std::int64_t row) : skip_rows_(skip_rows), row_(row) {}
    /// Takes the next line; true once it is the row's.
    bool feed(std::string_view text) {
        ++line_;
        if (line_ <= skip_rows_) return false;
        const std::string_view t = trimmed(text);
        if (t.empty() || t.front() == '#' || t.front() == '%') return false;
        const std::vector<std::string> f = fields_of(t);
        if (!header_seen_ && std::none_of(f.begin(), f.end(), [](const std::string& x) { return number_of(x).has_value(); })) {
            header_seen_ = true;
            return false;
        }
        header_seen_ = true;
        return ++data_ == row_;
    }
    std::int64_t line() const { return line_; }

private:
    std::int64_t skip_rows_, row_, line_ = 0, data_ = -1;
    bool header_seen_ = false;
};

std::int64_t line_of_row(const Source& source, std::int64_t skip_rows, std::int64_t row) {
    RowLine finder(skip_rows, row);
    if (source.text) {
        detail::TextLines text(*source.text, true);
        for (std::string_view line; text.next(line);)
            if (finder.feed(line)) break;
        return finder.line();
    }
    gzFile file = gzopen(source.name.c_str(), "rb");
    if (!file) return 0;
    char buffer[1 << 16];
    while (gzgets(file, buffer, sizeof buffer))
        if (finder.feed(buffer)) break;
    gzclose(file);
    return finder.line();
}

void require_positive(double v, const char* what) {
    if (!(v > 0) || !std::isfinite(v)) throw invalid_argument(std::string(what) + " must be > 0, got " + format_number(v));
}

ImuLog read_log(const Source& source, const ImuLogOptions& o) {
    const std::string& path = source.name;
    require_positive(o.gyro_scale, "--gyro-scale");
    require_positive(o.accel_scale, "--accel-scale");
    require_positive(o.gyro_unit, "the gyroscope unit");
    require_positive(o.accel_unit, "the accelerometer unit");
    o.window.validate();
    const Plan p = plan_of(source, o);
    std::vector<std::string> names;
    if (!p.time.empty()) names.push_back(p.time);
    names.insert(names.end(), p.gyro.begin(), p.gyro.end());
    names.insert(names.end(), p.accel.begin(), p.accel.end());
    TextFormat format;
    format.skip_rows = p.skip_rows;
    TextSeries data = source.text ? parse_text_series(*source.text, path, names, format) : read_text_series(path, names, format);
    const std::size_t first_axis = p.time.empty() ? 0 : 1;
    const std::int64_t rows = data.rows;

    ImuLog log;
    log.layout = p.layout;
    for (std::size_t a = 0; a < 3; ++a) log.gyro_names[a] = p.gyro[a], log.accel_names[a] = p.accel[a];
    ImuTiming& timing = log.timing;

    // Each row's time [s] from the first row, and the rows the window keeps.
    std::vector<double> t(static_cast<std::size_t>(rows));
    if (!p.time.empty()) {
        const Eigen::VectorXd& raw = data.values[0];
        for (std::int64_t i = 0; i < rows; ++i) {
            if (!std::isfinite(raw[i])) throw parse_error(path, line_of_row(source, p.skip_rows, i), 1, "the time is missing (nan)");
            t[static_cast<std::size_t>(i)] = (raw[i] - raw[0]) * p.time_unit;
            if (i > 0 && !(t[static_cast<std::size_t>(i)] > t[static_cast<std::size_t>(i - 1)]))
                throw parse_error(path, line_of_row(source, p.skip_rows, i), 1,
                                  "the time does not increase (" + format_number(raw[i]) + " after " + format_number(raw[i - 1]) + ")");
        }
        data.values[0] = Eigen::VectorXd();  // the times are in t now
    } else {
        require_positive(p.rate, "the rate");
        for (std::int64_t i = 0; i < rows; ++i) t[static_cast<std::size_t>(i)] = static_cast<double>(i) / p.rate;
    }
    std::int64_t begin = 0, end = rows;
    const double tolerance = 1e-9;
    while (begin < end && !o.window.contains(t[static_cast<std::size_t>(begin)], tolerance)) ++begin;
    end = begin;
    while (end < rows && o.window.contains(t[static_cast<std::size_t>(end)], tolerance)) ++end;
    const std::int64_t n = end - begin;
    if (n < 2) throw invalid_argument(path + ": the window keeps " + std::to_string(n) + " sample(s) of " + std::to_string(rows) + "; at least 2 are needed");
    timing.samples = n;

    std::vector<std::int64_t> slot(static_cast<std::size_t>(n));
    const double t0 = t[static_cast<std::size_t>(begin)];
    if (p.time.empty()) {
        timing.tau0 = timing.median_step = 1.0 / p.rate;
        for (std::int64_t i = 0; i < n; ++i) slot[static_cast<std::size_t>(i)] = i;
    } else {
        timing.from_timestamps = true;
        std::vector<double> steps(static_cast<std::size_t>(n - 1));
        for (std::int64_t i = 1; i < n; ++i) steps[static_cast<std::size_t>(i - 1)] = t[static_cast<std::size_t>(begin + i)] - t[static_cast<std::size_t>(begin + i - 1)];
        const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
        std::nth_element(steps.begin(), middle, steps.end());
        timing.median_step = *middle;
        // The grid's step: the mean of the steps near the median (gaps left out). The median alone is one
        // step's value, off by the clock's resolution (256 ns for ns since 1970 read as doubles) or by a
        // jitter pattern, and that offset, times the slot count, would push samples into the wrong slots.
        double sum = 0;
        std::int64_t count = 0;
        for (double step : steps)
            if (step > 0.5 * timing.median_step && step < 1.5 * timing.median_step) sum += step, ++count;
        const double step = sum / static_cast<double>(count);
        for (std::int64_t i = 0; i < n; ++i) {
            const double at = (t[static_cast<std::size_t>(begin + i)] - t0) / step;
            // A grid mostly of gaps comes from a wrong timestamp, not from a log: refuse it (and its memory).
            if (at > 4.0 * static_cast<double>(n))
                throw parse_error(path, line_of_row(source, p.skip_rows, begin + i), 1,
                                  "the time jumps by " + format_number(t[static_cast<std::size_t>(begin + i)] - t[static_cast<std::size_t>(begin + i - 1)]) +
                                      " s: more than three quarters of the " + format_number(step) + " s grid would be gaps (a wrong timestamp?)");
            slot[static_cast<std::size_t>(i)] = std::llround(at);
            if (i > 0 && slot[static_cast<std::size_t>(i)] <= slot[static_cast<std::size_t>(i - 1)])
                throw parse_error(path, line_of_row(source, p.skip_rows, begin + i), 1,
                                  "two samples in one slot of the " + format_number(step) +
                                      " s grid: the timestamps jitter by more than half a step");
        }
        timing.tau0 = (t[static_cast<std::size_t>(end - 1)] - t0) / static_cast<double>(slot.back());
        // Jitter about the grid's best offset (the mean residual): the first sample's own jitter is not the grid's.
        std::vector<double> residual(static_cast<std::size_t>(n));
        double mean = 0;
        for (std::int64_t i = 0; i < n; ++i) {
            residual[static_cast<std::size_t>(i)] =
                t[static_cast<std::size_t>(begin + i)] - t0 - static_cast<double>(slot[static_cast<std::size_t>(i)]) * timing.tau0;
            mean += residual[static_cast<std::size_t>(i)] / static_cast<double>(n);
        }
        double squares = 0;
        for (double r : residual) {
            squares += (r - mean) * (r - mean);
            timing.jitter_max = std::max(timing.jitter_max, std::abs(r - mean));
        }
        timing.jitter_rms = std::sqrt(squares / static_cast<double>(n));
    }
    std::vector<double>().swap(t);  // the slots say where each sample goes
    timing.slots = slot.back() + 1;
    timing.missing = timing.slots - n;
    for (std::int64_t i = 1; i < n; ++i) {
        const std::int64_t jump = slot[static_cast<std::size_t>(i)] - slot[static_cast<std::size_t>(i - 1)] - 1;
        if (jump > 0) ++timing.gaps, timing.longest_gap = std::max(timing.longest_gap, jump);
    }
    const auto place = [&](const Eigen::VectorXd& raw, double factor) {
        Eigen::VectorXd out = Eigen::VectorXd::Constant(timing.slots, nan);
        for (std::int64_t i = 0; i < n; ++i) out[slot[static_cast<std::size_t>(i)]] = raw[begin + i] * factor;
        return out;
    };
    for (std::size_t a = 0; a < 3; ++a) {
        log.gyro[a] = place(data.values[first_axis + a], o.gyro_scale * o.gyro_unit);
        log.accel[a] = place(data.values[first_axis + 3 + a], o.accel_scale * o.accel_unit);
        data.values[first_axis + a] = Eigen::VectorXd();
        data.values[first_axis + 3 + a] = Eigen::VectorXd();
    }
    return log;
}

}  // namespace

ImuLog read_imu_log(const std::string& path, const ImuLogOptions& options) {
    if (path == "-") return parse_imu_log(read_file_text(path), path, options);  // standard input: read once, whole
    return read_log({path, nullptr}, options);
}

ImuLog parse_imu_log(const std::string& text, const std::string& source, const ImuLogOptions& options) {
    return read_log({source, &text}, options);
}

}  // namespace allan::io
