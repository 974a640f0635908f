// `allan imu`: the noise model of a static six-axis IMU log, per axis (N, K, B, GM terms) in the units
// inertial engineers use, and the Kalibr / OpenVINS noise files a visual-inertial filter reads.

#include "commands.hpp"
#include "duration_text.hpp"
#include "io/json_pieces.hpp"
#include "output_file.hpp"
#include "series_input.hpp"

#include <allan/error.hpp>
#include <allan/imu.hpp>
#include <allan/io/imu_config.hpp>
#include <allan/io/imu_log.hpp>
#include <allan/model_spec.hpp>
#include <allan/report/analysis_plots.hpp>
#include <allan/report/svg_plot.hpp>
#include <allan/version.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace allan::cli {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;  // rad per degree
constexpr double kStandardGravity = 9.80665;                 // m/s² per g (CGPM 1901)
constexpr double kShortLog = 3 * 3600.0;                     // [s] below this a random walk is rarely seen

struct ImuOptions {
    std::string input, kalibr, openvins, plot, rostopic = "/imu0";
    std::vector<std::string> gyro, accel;
    std::string time, time_unit, gyro_unit = "rad/s", accel_unit = "m/s2", gyro_scale = "1", accel_scale = "1";
    std::string axis_policy = "worst";
    double rate = 0, inflate = 1;
    int bootstrap = -1;  // -1: auto (kAutoBootstrap replicas up to kAutoBootstrapSamples per axis, else none)
    std::uint64_t seed = 1;
    bool json = false;
    WindowOptions window;
};

// The default sd: a parametric bootstrap where it is affordable (about 0.3 s a replica per axis of 1.4 M
// samples on 2 cores), Gauss–Newton (understated, and said so) beyond, where the replicas would take minutes.
constexpr int kAutoBootstrap = 20;
constexpr std::int64_t kAutoBootstrapSamples = 2000000;

// "0.5", "1e-3" or "1/131" (a counts-per-unit convention): the factor, > 0.
double parse_scale(const std::string& text, const char* option) {
    const auto number = [&](std::string_view s) {
        double v = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (ec != std::errc() || end != s.data() + s.size() || !(v > 0) || !std::isfinite(v))
            throw invalid_argument(std::string(option) + " must be a number > 0 or a ratio such as 1/131, got '" + text + "'");
        return v;
    };
    const std::size_t slash = text.find('/');
    if (slash == std::string::npos) return number(text);
    return number(std::string_view(text).substr(0, slash)) / number(std::string_view(text).substr(slash + 1));
}

// The options' units in SI.
double time_unit_of(const std::string& u) {
    if (u.empty()) return 0;  // from the layout
    if (u == "s") return 1;
    if (u == "ms") return 1e-3;
    if (u == "us") return 1e-6;
    return 1e-9;  // ns (the option's check allows nothing else)
}

struct SensorUnits {
    const char* si;          // "rad/s"
    const char* density;     // N's unit
    const char* walk;        // K's unit
    const char* alt_density; // N in the field's other unit
    double alt_density_factor;
    const char* alt_bias;    // B in the field's other unit
    double alt_bias_factor;
};

const SensorUnits& units_of(ImuSensor s) {
    static const SensorUnits gyro{"rad/s", "rad/s/sqrt(Hz)", "rad/s^2/sqrt(Hz)", "deg/sqrt(h)", 60.0 / kDegree, "deg/h", 3600.0 / kDegree};
    static const SensorUnits accel{"m/s^2", "m/s^2/sqrt(Hz)", "m/s^3/sqrt(Hz)", "ug/sqrt(Hz)", 1e6 / kStandardGravity, "ug", 1e6 / kStandardGravity};
    return s == ImuSensor::gyroscope ? gyro : accel;
}

// −0.5 for white samples; nearer 0 (or positive) when the log was low-pass filtered before it was sampled or decimated.
double lag1_of_differences(const Eigen::VectorXd& y) {
    double sum = 0, squares = 0, lagged = 0;
    std::int64_t n = 0;
    double previous = std::numeric_limits<double>::quiet_NaN();
    for (Eigen::Index i = 1; i < y.size(); ++i) {
        const double d = y[i] - y[i - 1];
        if (std::isfinite(d)) {
            sum += d, squares += d * d, ++n;
            if (std::isfinite(previous)) lagged += d * previous;
        }
        previous = d;
    }
    if (n < 3 || squares <= 0) return -0.5;
    const double mean = sum / static_cast<double>(n);
    return (lagged / static_cast<double>(n) - mean * mean) / (squares / static_cast<double>(n) - mean * mean);
}

std::string g3(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", v);
    return text;
}

std::vector<std::string> log_notes(const io::ImuLog& log, const std::vector<ImuAxisNoise>& axes) {
    std::vector<std::string> notes;
    const io::ImuTiming& t = log.timing;
    const double duration = static_cast<double>(t.slots) * t.tau0;
    if (t.gaps > 0)
        notes.push_back(std::to_string(t.missing) + " missing samples in " + std::to_string(t.gaps) + " gaps (longest " +
                        std::to_string(t.longest_gap) + " samples): left as gaps, the strict rule");
    if (duration < kShortLog)
        notes.push_back("the log is " + duration_text(duration, 1) + " long: a random walk (K) needs about 3 h of a static log to show; "
                        "where the fit has none, K is given as an upper bound");
    std::array<const Eigen::VectorXd*, 6> all{&log.gyro[0], &log.gyro[1], &log.gyro[2], &log.accel[0], &log.accel[1], &log.accel[2]};
    for (std::size_t a = 0; a < 6; ++a) {
        const double r = lag1_of_differences(*all[a]);
        if (r > -0.35) {
            char text[64];
            std::snprintf(text, sizeof text, "%.2f", r);
            notes.push_back("axis " + axes[a].axis + ": successive differences correlate (lag-1 " + text +
                            ", white noise gives -0.50): the log was filtered or decimated, so N at short tau is not the sensor's");
        }
    }
    return notes;
}

// A value whose sd exceeds it is not identifiable from this log: marked '?'.
bool identifiable(const ValueWithSd& v) { return v.present() && std::isfinite(v.sd) && v.sd <= std::abs(v.value); }

nlohmann::json value_json(const ValueWithSd& v) {
    if (!v.present()) return nullptr;
    return {{"value", v.value}, {"sd", v.sd}, {"identifiable", identifiable(v)}};
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json axis_json(const ImuAxisNoise& a) {
    nlohmann::json gm = nlohmann::json::array();
    for (const GaussMarkov& g : a.gauss_markov) gm.push_back({{"tc", g.tc}, {"sigma", g.sigma}});
    return {{"axis", a.axis},
            {"sensor", to_string(a.sensor)},
            {"unit", units_of(a.sensor).si},
            {"N", value_json(a.N)},
            {"K", value_json(a.K)},
            {"K_upper", a.K_upper},
            {"B", value_json(a.B)},
            {"tau_min", a.tau_min},
            {"sigma_min", a.sigma_min},
            {"read_off", {{"N", finite_or_null(a.N_read)}, {"K", finite_or_null(a.K_read)}, {"B", finite_or_null(a.B_read)}}},
            {"gauss_markov", gm},
            {"model", to_string(a.fit.model)},
            {"verdict", io::json::verdict_json(a.fit.verdict)},
            {"uncertainty", a.fit.uncertainty},
            {"notes", a.notes}};
}

std::string cell(const ValueWithSd& v, double factor = 1) {
    if (!v.present()) return "            -            ";
    char text[48];
    std::snprintf(text, sizeof text, "%11.4e ± %-9.2e%s", v.value * factor, v.sd * factor, identifiable(v) ? " " : "?");
    return text;
}

void print_table(const ImuOptions& o, const io::ImuLog& log, const std::vector<ImuAxisNoise>& axes, const std::vector<std::string>& notes,
                 const KalibrNoise* kalibr) {
    const io::ImuTiming& t = log.timing;
    std::printf("# allan imu: %s (%s layout), %lld samples at %.6g Hz, %s\n", o.input.c_str(), io::to_string(log.layout),
                static_cast<long long>(t.samples), 1.0 / t.tau0, duration_text(static_cast<double>(t.slots) * t.tau0, 1).c_str());
    if (t.from_timestamps)
        std::printf("# timestamps: median step %.6g s, jitter rms %.3g s (max %.3g s), %lld gaps\n", t.median_step, t.jitter_rms, t.jitter_max,
                    static_cast<long long>(t.gaps));
    for (const std::string& n : notes) std::printf("# note: %s\n", n.c_str());
    for (ImuSensor sensor : {ImuSensor::gyroscope, ImuSensor::accelerometer}) {
        const SensorUnits& u = units_of(sensor);
        std::printf("#\n# %ss (%s); sd: %s; ? marks a value whose sd exceeds it (not identifiable from this log)\n", to_string(sensor), u.si,
                    axes.front().fit.uncertainty.c_str());
        std::printf("# %-10s %-25s %-14s %-25s %-25s %-14s %s\n", "axis", (std::string("N [") + u.density + "]").c_str(),
                    (std::string("N [") + u.alt_density + "]").c_str(), (std::string("K [") + u.walk + "]").c_str(),
                    (std::string("B [") + u.si + "]").c_str(), (std::string("B [") + u.alt_bias + "]").c_str(), "tau_min [s]");
        for (const ImuAxisNoise& a : axes) {
            if (a.sensor != sensor) continue;
            char alt_n[24] = "-", alt_b[24] = "-", k_text[40];
            if (a.N.present()) std::snprintf(alt_n, sizeof alt_n, "%.4g", a.N.value * u.alt_density_factor);
            if (a.B.present()) std::snprintf(alt_b, sizeof alt_b, "%.4g", a.B.value * u.alt_bias_factor);
            std::snprintf(k_text, sizeof k_text, "<= %11.4e", a.K_upper);
            std::printf("  %-10s %-25s %-14s %-25s %-25s %-14s %.4g\n", a.axis.c_str(), cell(a.N).c_str(), alt_n,
                        a.K.present() ? cell(a.K).c_str() : k_text, cell(a.B).c_str(), alt_b, a.tau_min);
        }
        for (const ImuAxisNoise& a : axes) {
            if (a.sensor != sensor) continue;
            std::printf("#   %s: %s\n", a.axis.c_str(), to_string(a.fit.model).c_str());
            for (const std::string& n : a.notes) std::printf("#     note: %s\n", n.c_str());
        }
    }
    if (kalibr)
        std::printf("#\n# kalibr (%s): gyroscope_noise_density %.6g, gyroscope_random_walk %.6g, accelerometer_noise_density %.6g, "
                    "accelerometer_random_walk %.6g, update_rate %.6g\n",
                    o.axis_policy.c_str(), kalibr->gyroscope_noise_density, kalibr->gyroscope_random_walk,
                    kalibr->accelerometer_noise_density, kalibr->accelerometer_random_walk, kalibr->update_rate);
}

// One panel per sensor: the three axes' curves with their models, and the fitted N (τ = 1 s), K (τ = 3 s)
// and B (σ_min at the minimum) marked.
std::vector<report::LogLogPlot> imu_panels(const std::vector<ImuAxisNoise>& axes, double tau0) {
    std::vector<report::LogLogPlot> panels;
    for (ImuSensor sensor : {ImuSensor::gyroscope, ImuSensor::accelerometer}) {
        const SensorUnits& u = units_of(sensor);
        std::vector<report::AxisCurve> curves;
        for (const ImuAxisNoise& a : axes)
            if (a.sensor == sensor) curves.push_back({a.axis, a.curve, a.fit.model});
        // The units once, in the title: the legend's labels stay short enough not to be cut.
        report::LogLogPlot plot = report::allan_deviation_plot(curves, tau0, u.si,
                                                               std::string(to_string(sensor)) + "s: N [" + u.density + "] at 1 s, K [" +
                                                                   u.walk + "] at 3 s, B and the minimum [" + u.si + "]");
        std::size_t k = 0;
        for (const ImuAxisNoise& a : axes) {
            if (a.sensor != sensor) continue;
            report::PlotSeries marks;
            marks.markers = true;
            marks.css_class = "read-off";
            marks.colour = report::palette_colour(k++);
            marks.label = a.axis + ":";
            if (a.N.present()) marks.x.push_back(1.0), marks.y.push_back(a.N.value), marks.label += " N=" + g3(a.N.value);
            if (a.K.present()) marks.x.push_back(3.0), marks.y.push_back(a.K.value), marks.label += " K=" + g3(a.K.value);
            marks.x.push_back(a.tau_min), marks.y.push_back(a.sigma_min);
            if (a.B.present()) marks.label += " B=" + g3(a.B.value);
            marks.label += ", min " + g3(a.sigma_min) + " at " + format_tau(a.tau_min) + " s";
            plot.series.push_back(marks);
        }
        plot.width = 960, plot.height = 640;
        panels.push_back(plot);
    }
    return panels;
}

void run(const ImuOptions& o) {
    io::ImuLogOptions read;
    read.gyro = o.gyro, read.accel = o.accel, read.time = o.time, read.time_unit = time_unit_of(o.time_unit), read.rate = o.rate;
    read.gyro_scale = parse_scale(o.gyro_scale, "--gyro-scale");
    read.accel_scale = parse_scale(o.accel_scale, "--accel-scale");
    read.gyro_unit = o.gyro_unit == "deg/s" ? kDegree : 1.0;
    read.accel_unit = o.accel_unit == "g" ? kStandardGravity : 1.0;
    read.window = o.window.window();
    if ((!o.kalibr.empty() || !o.openvins.empty()) && o.axis_policy == "per-axis")
        throw invalid_argument("--axis-policy per-axis: Kalibr's and OpenVINS' files take one value per sensor; give worst or mean "
                               "(the table and --json give every axis)");
    if (!(o.inflate > 0) || !std::isfinite(o.inflate)) throw invalid_argument("--inflate must be > 0, got " + std::to_string(o.inflate));
    require_distinct_files({{"--input", o.input}}, {{"--kalibr", o.kalibr}, {"--openvins", o.openvins}, {"--plot", o.plot}});

    if (o.bootstrap < -1) throw invalid_argument("--bootstrap must be >= 0, got " + std::to_string(o.bootstrap));
    const io::ImuLog log = io::read_imu_log(o.input, read);
    ImuAnalysisOptions analysis;
    analysis.bootstrap = o.bootstrap >= 0 ? o.bootstrap : log.timing.slots <= kAutoBootstrapSamples ? kAutoBootstrap : 0;
    analysis.seed = o.seed;
    std::vector<ImuAxisNoise> axes;
    for (ImuSensor sensor : {ImuSensor::gyroscope, ImuSensor::accelerometer})
        for (std::size_t a = 0; a < 3; ++a) {
            const std::string& name = sensor == ImuSensor::gyroscope ? log.gyro_names[a] : log.accel_names[a];
            try {
                axes.push_back(analyze_imu_axis(sensor == ImuSensor::gyroscope ? log.gyro[a] : log.accel[a], log.timing.tau0, sensor, name, analysis));
            } catch (const invalid_argument& e) {
                throw invalid_argument(o.input + ", axis " + name + ": " + e.what());
            }
        }
    std::vector<std::string> notes = log_notes(log, axes);
    if (o.bootstrap < 0 && analysis.bootstrap == 0)
        notes.push_back("the sd are Gauss-Newton's (understated): a bootstrap of " + std::to_string(log.timing.slots) +
                        " samples per axis takes minutes; --bootstrap 20 gives honest ones");
    // Kalibr's values: required for the files; for the table and JSON only where every axis has its N.
    std::unique_ptr<KalibrNoise> kalibr;
    const bool files = !o.kalibr.empty() || !o.openvins.empty();
    if (files || o.axis_policy != "per-axis") {
        try {
            kalibr = std::make_unique<KalibrNoise>(
                kalibr_noise(axes, log.timing.tau0, o.axis_policy == "mean" ? AxisPolicy::mean : AxisPolicy::worst, o.inflate));
        } catch (const invalid_argument& e) {
            if (files) throw invalid_argument(o.input + ": " + e.what());
        }
    }
    const std::vector<std::string> comments = {"made by allan imu (allan " + std::string(version()) + ") from " + o.input,
                                               "the per-axis values, their sd and the fitted models: allan imu --input " + o.input + " --json"};
    if (!o.kalibr.empty()) write_output(o.kalibr, io::kalibr_yaml(*kalibr, o.rostopic, comments));
    if (!o.openvins.empty()) write_output(o.openvins, io::openvins_yaml(*kalibr, o.rostopic, comments));
    if (!o.plot.empty()) report::write_svg(imu_panels(axes, log.timing.tau0), o.plot);

    if (!o.json) return print_table(o, log, axes, notes, kalibr.get());
    const io::ImuTiming& t = log.timing;
    nlohmann::json out = {{"input", o.input},
                          {"layout", io::to_string(log.layout)},
                          {"tau0", t.tau0},
                          {"timing",
                           {{"from_timestamps", t.from_timestamps}, {"median_step", t.median_step}, {"jitter_rms", t.jitter_rms},
                            {"jitter_max", t.jitter_max}, {"samples", t.samples}, {"slots", t.slots}, {"missing", t.missing},
                            {"gaps", t.gaps}, {"longest_gap", t.longest_gap}}},
                          {"notes", notes}};
    nlohmann::json list = nlohmann::json::array();
    for (const ImuAxisNoise& a : axes) list.push_back(axis_json(a));
    out["axes"] = list;
    if (kalibr)
        out["kalibr"] = {{"gyroscope_noise_density", kalibr->gyroscope_noise_density},
                         {"gyroscope_random_walk", kalibr->gyroscope_random_walk},
                         {"accelerometer_noise_density", kalibr->accelerometer_noise_density},
                         {"accelerometer_random_walk", kalibr->accelerometer_random_walk},
                         {"update_rate", kalibr->update_rate},
                         {"axis_policy", o.axis_policy},
                         {"inflate", kalibr->inflate},
                         {"gyroscope_walk_bounded", kalibr->gyroscope_walk_bounded},
                         {"accelerometer_walk_bounded", kalibr->accelerometer_walk_bounded}};
    std::cout << out.dump() << "\n";
}

}  // namespace

void add_imu_command(CLI::App& app) {
    auto o = std::make_shared<ImuOptions>();
    CLI::App* cmd = app.add_subcommand("imu", "noise model of a static six-axis IMU log: N, K, B per axis, Kalibr/OpenVINS files");
    cmd->add_option("--input", o->input, "IMU log: EuRoC CSV, rostopic echo -p CSV, a logger's Fs,… preamble, or CSV with named columns")
        ->required();
    cmd->add_option("--gyro", o->gyro, "gyroscope columns x,y,z by header name (default: from the layout, or gx,gy,gz)")->delimiter(',')->expected(3);
    cmd->add_option("--accel", o->accel, "accelerometer columns x,y,z by header name (default: from the layout, or ax,ay,az)")->delimiter(',')->expected(3);
    cmd->add_option("--time", o->time, "time column by header name (default: from the layout, or t/time/timestamp)");
    cmd->add_option("--time-unit", o->time_unit, "unit of the time column (default ns for EuRoC and rostopic, else s)")
        ->check(CLI::IsMember({"s", "ms", "us", "ns"}));
    cmd->add_option("--rate", o->rate, "sample rate [Hz] of a log without time column (overrides a logger's Fs)");
    cmd->add_option("--gyro-unit", o->gyro_unit, "unit of the gyroscope values after --gyro-scale (default rad/s)")->check(CLI::IsMember({"rad/s", "deg/s"}));
    cmd->add_option("--accel-unit", o->accel_unit, "unit of the accelerometer values after --accel-scale (default m/s2)")->check(CLI::IsMember({"m/s2", "g"}));
    cmd->add_option("--gyro-scale", o->gyro_scale, "multiply the gyroscope values by this (raw counts: e.g. 1/131 for deg/s)");
    cmd->add_option("--accel-scale", o->accel_scale, "multiply the accelerometer values by this (raw counts: e.g. 1/16384 for g)");
    add_window_options(*cmd, o->window, false,
                       "seconds from the first sample to leave out (a warm-up); the window applies to the timestamps before gridding");
    cmd->add_option("--kalibr", o->kalibr, "write Kalibr's imu.yaml here (never the input)");
    cmd->add_option("--openvins", o->openvins, "write OpenVINS' kalibr_imu_chain.yaml here (never the input)");
    cmd->add_option("--axis-policy", o->axis_policy, "the value of the yaml files from three axes: worst (default) or mean; per-axis: table and JSON only")
        ->check(CLI::IsMember({"worst", "mean", "per-axis"}));
    cmd->add_option("--inflate", o->inflate, "multiply the yaml values by this (default 1), recorded in a comment");
    cmd->add_option("--rostopic", o->rostopic, "the yaml's rostopic (default /imu0)");
    cmd->add_option("--plot", o->plot, "write the two-panel Allan deviation plot (SVG) here (never the input)");
    cmd->add_option("--bootstrap", o->bootstrap,
                    "parametric bootstrap replicas for the sd (default: 20 for logs up to 2 M samples per axis, else 0: "
                    "Gauss-Newton, understated, with a note)");
    cmd->add_option("--seed", o->seed, "seed of the bootstrap (default 1)");
    cmd->add_flag("--json", o->json, "print JSON instead of the table");
    cmd->callback([o] { run(*o); });
}

}  // namespace allan::cli
