// allan imu end to end, as a user runs it: a simulated six-axis log (white + random walk + a Gauss–Markov bias
// per axis, known values, 2 h at 200 Hz) written in each layout the reader knows (EuRoC, rostopic echo -p, a
// logger's Fs preamble, and named columns of raw counts with a time column in ms) must give every axis's
// noise density within 5 % and random walk within 35 % of the truth, and the same values from every layout;
// the Kalibr yaml must parse (yaml-cpp) with exactly Kalibr's keys and the JSON's values; the bundled
// MPU-6050 log gives its table, its densities near the datasheet's and the samples' own white level.

#include "support/command.hpp"
#include "support/scratch.hpp"

#include <allan/error.hpp>
#include <allan/imu.hpp>
#include <allan/io/imu_log.hpp>
#include <allan/model_spec.hpp>
#include <allan/simulate.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace allan::test;

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.80665;
constexpr double kRate = 200.0;
constexpr std::int64_t kSamples = 2 * 3600 * 200;  // 2 h at 200 Hz
constexpr std::int64_t kStartNs = 1403636579758555392;  // EuRoC's MH_01 start [ns]

std::string quoted(const std::string& path) { return "'" + path + "'"; }

// The truth of each axis: gyroscopes in rad/s (N rad/s/√Hz, K rad/s²/√Hz), accelerometers in m/s².
struct AxisTruth {
    double N, K, tc, sigma;
};
const std::array<AxisTruth, 6> kTruth = {{{1.7e-4, 1.9e-5, 5.0, 8e-5},
                                          {2.1e-4, 2.6e-5, 5.0, 9e-5},
                                          {1.5e-4, 1.6e-5, 5.0, 7e-5},
                                          {2.0e-3, 3.0e-4, 5.0, 1e-3},
                                          {2.4e-3, 4.0e-4, 5.0, 1.2e-3},
                                          {1.8e-3, 2.5e-4, 5.0, 9e-4}}};

struct SimulatedLog {
    std::array<Eigen::VectorXd, 6> axes;  // gx, gy, gz [rad/s], ax, ay, az [m/s²]
};

const SimulatedLog& simulated() {
    static const SimulatedLog log = [] {
        SimulatedLog s;
        for (std::size_t a = 0; a < 6; ++a) {
            const AxisTruth& t = kTruth[a];
            char spec[200];
            std::snprintf(spec, sizeof spec, "white(N=%.17g) + rw(K=%.17g) + gm(tc=%.17g, sigma=%.17g)", t.N, t.K, t.tc, t.sigma);
            s.axes[a] = allan::simulate(allan::parse_model(spec), 1.0 / kRate, kSamples, 100 + a);
            if (a == 5) s.axes[a].array() += kG;  // gravity on z: a constant the Allan variance does not see
        }
        return s;
    }();
    return log;
}

// Writes the scratch file `name`: `header`, then the simulated log's rows, `row(s, i, line)` appending row i.
template <class Row>
std::string written_log(const char* name, const std::string& header, Row row) {
    const std::string path = scratch_path(name);
    const SimulatedLog& s = simulated();
    std::FILE* f = std::fopen(path.c_str(), "w");
    EXPECT_NE(f, nullptr) << path;
    if (!f) return path;
    std::fputs(header.c_str(), f);
    std::string line;
    for (std::int64_t i = 0; i < kSamples; ++i) {
        line.clear();
        row(s, i, line);
        std::fputs(line.c_str(), f);
    }
    std::fclose(f);
    return path;
}

void append(std::string& line, double v, const char* after = ",") {
    char text[40];
    std::snprintf(text, sizeof text, "%.12g%s", v, after);
    line += text;
}

nlohmann::json imu_json(const std::string& args) {
    const CommandResult r = run_allan("imu " + args + " --json");
    EXPECT_EQ(r.status, 0) << args << ": " << r.err;
    return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
}

// Each layout's file, written once, when first asked for.
const std::string& euroc_file() {
    static const std::string path = written_log(
        "imu_euroc.csv",
        "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],"
        "a_RS_S_z [m s^-2]\n",
        [](const SimulatedLog& s, std::int64_t i, std::string& line) {
            line += std::to_string(kStartNs + i * 5000000) + ",";
            for (std::size_t a = 0; a < 6; ++a) append(line, s.axes[a][i], a == 5 ? "\n" : ",");
        });
    return path;
}

const std::string& rostopic_file() {
    static const std::string path = written_log(
        "imu_rostopic.csv",
        "%time,field.header.seq,field.header.stamp,field.header.frame_id,field.orientation.x,field.orientation.y,"
        "field.orientation.z,field.orientation.w,field.angular_velocity.x,field.angular_velocity.y,"
        "field.angular_velocity.z,field.linear_acceleration.x,field.linear_acceleration.y,field.linear_acceleration.z\n",
        [](const SimulatedLog& s, std::int64_t i, std::string& line) {
            // The recording time lags the sensor's stamp by a varying delay: the stamp is read.
            line += std::to_string(kStartNs + i * 5000000 + 300000 + (i % 7) * 100000) + "," + std::to_string(i) + "," +
                    std::to_string(kStartNs + i * 5000000) + ",imu_link,0,0,0,1,";
            for (std::size_t a = 0; a < 6; ++a) append(line, s.axes[a][i], a == 5 ? "\n" : ",");
        });
    return path;
}

// A logger: Fs preamble, accelerometers first, in g and deg/s.
const std::string& logger_file() {
    static const std::string path = written_log(
        "imu_logger.csv", "Fs,200\nLogging Type,1\nInitialization time,-1\nWaiting time,-1\nax,ay,az,gx,gy,gz\n",
        [](const SimulatedLog& s, std::int64_t i, std::string& line) {
            for (std::size_t a = 3; a < 6; ++a) append(line, s.axes[a][i] / kG);
            for (std::size_t a = 0; a < 3; ++a) append(line, s.axes[a][i] * 180 / kPi, a == 2 ? "\n" : ",");
        });
    return path;
}

// Named columns of raw counts (131 LSB per deg/s, 16384 LSB per g) with a time column in ms.
const std::string& counts_file() {
    static const std::string path = written_log(
        "imu_counts.csv", "t_ms,acc1,acc2,acc3,rot1,rot2,rot3\n", [](const SimulatedLog& s, std::int64_t i, std::string& line) {
            append(line, static_cast<double>(i) * 5.0);
            for (std::size_t a = 3; a < 6; ++a) append(line, s.axes[a][i] / kG * 16384);
            for (std::size_t a = 0; a < 3; ++a) append(line, s.axes[a][i] * 180 / kPi * 131, a == 2 ? "\n" : ",");
        });
    return path;
}

const std::string kCountsOptions =
    " --time t_ms --time-unit ms --gyro rot1,rot2,rot3 --accel acc1,acc2,acc3 --gyro-scale 1/131 --gyro-unit deg/s"
    " --accel-scale 1/16384 --accel-unit g";

TEST(CliImu, EveryLayoutGivesTheSimulatedDensitiesAndWalks) {
    const std::vector<std::pair<std::string, std::string>> runs = {{"euroc", quoted(euroc_file())},
                                                                   {"rostopic", quoted(rostopic_file())},
                                                                   {"logger", quoted(logger_file()) + " --gyro-unit deg/s --accel-unit g"},
                                                                   {"generic", quoted(counts_file()) + kCountsOptions}};
    // The values only (the sd's bootstrap, the default at this length, is the MPU-6050 test's): no replicas.
    std::vector<nlohmann::json> results;
    for (const auto& [layout, args] : runs) {
        SCOPED_TRACE(layout);
        const nlohmann::json j = imu_json("--input " + args + " --bootstrap 0");
        ASSERT_FALSE(j.is_null());
        EXPECT_EQ(j["layout"], layout);
        EXPECT_NEAR(j["tau0"].get<double>(), 1 / kRate, 1e-12);
        EXPECT_EQ(j["timing"]["slots"], kSamples);
        EXPECT_EQ(j["timing"]["missing"], 0);
        ASSERT_EQ(j["axes"].size(), 6u);
        for (std::size_t a = 0; a < 6; ++a) {
            const nlohmann::json& axis = j["axes"][a];
            SCOPED_TRACE(axis["axis"].get<std::string>());
            EXPECT_EQ(axis["sensor"], a < 3 ? "gyroscope" : "accelerometer");
            ASSERT_TRUE(axis["N"].is_object()) << axis["model"];
            ASSERT_TRUE(axis["K"].is_object()) << axis["model"];
            EXPECT_NEAR(axis["N"]["value"].get<double>() / kTruth[a].N, 1.0, 0.05) << axis["model"];
            EXPECT_NEAR(axis["K"]["value"].get<double>() / kTruth[a].K, 1.0, 0.35) << axis["model"];
        }
        results.push_back(j);
    }
    // The same samples (to the 12 digits written) give the same model in every layout.
    for (std::size_t r = 1; r < results.size(); ++r)
        for (std::size_t a = 0; a < 6; ++a)
            for (const char* value : {"N", "K"}) {
                const double first = results[0]["axes"][a][value]["value"], other = results[r]["axes"][a][value]["value"];
                EXPECT_NEAR(other / first, 1.0, 1e-6) << runs[r].first << " axis " << a << " " << value;
            }
}

TEST(CliImu, KalibrYamlHasExactlyKalibrsKeysAndTheJsonsValues) {
    const std::string yaml = scratch_path("imu.yaml"), openvins = scratch_path("kalibr_imu_chain.yaml"), plot = scratch_path("imu.svg");
    const nlohmann::json j = imu_json("--input " + quoted(euroc_file()) + " --kalibr " + quoted(yaml) + " --openvins " +
                                      quoted(openvins) + " --plot " + quoted(plot) + " --inflate 2 --bootstrap 0");
    ASSERT_FALSE(j.is_null());
    const YAML::Node k = YAML::LoadFile(yaml);
    std::set<std::string> keys;
    for (const auto& entry : k) keys.insert(entry.first.as<std::string>());
    EXPECT_EQ(keys, (std::set<std::string>{"accelerometer_noise_density", "accelerometer_random_walk", "gyroscope_noise_density",
                                           "gyroscope_random_walk", "rostopic", "update_rate"}));
    for (const char* key : {"accelerometer_noise_density", "accelerometer_random_walk", "gyroscope_noise_density", "gyroscope_random_walk"})
        EXPECT_NEAR(k[key].as<double>() / j["kalibr"][key].get<double>(), 1.0, 1e-5) << key;  // 6 digits written
    EXPECT_EQ(k["update_rate"].as<double>(), 200.0);
    EXPECT_EQ(k["rostopic"].as<std::string>(), "/imu0");
    // Worst axis, inflated twice: the largest gyroscope N of the axes, times 2.
    double worst = 0;
    for (std::size_t a = 0; a < 3; ++a) worst = std::max(worst, j["axes"][a]["N"]["value"].get<double>());
    EXPECT_NEAR(j["kalibr"]["gyroscope_noise_density"].get<double>(), 2 * worst, 1e-15);
    // OpenVINS: its %YAML:1.0 line (OpenCV's), then YAML with the same values under imu0.
    std::string text = slurp(openvins);
    ASSERT_EQ(text.rfind("%YAML:1.0\n", 0), 0u);
    const YAML::Node o = YAML::Load(text.substr(text.find('\n')))["imu0"];
    EXPECT_EQ(o["gyroscope_noise_density"].as<double>(), k["gyroscope_noise_density"].as<double>());
    EXPECT_EQ(o["accelerometer_random_walk"].as<double>(), k["accelerometer_random_walk"].as<double>());
    EXPECT_EQ(o["T_i_b"].size(), 4u);
    EXPECT_EQ(o["model"].as<std::string>(), "kalibr");
    // The plot: two panels, each with its three axes' data.
    const std::string svg = slurp(plot);
    std::size_t panels = 0;
    for (std::size_t at = svg.find("class=\"panel\""); at != std::string::npos; at = svg.find("class=\"panel\"", at + 1)) ++panels;
    EXPECT_EQ(panels, 2u);
    for (const char* axis : {"w_RS_S_x", "w_RS_S_z", "a_RS_S_y"}) EXPECT_NE(svg.find(std::string("data-label=\"") + axis + "\""), std::string::npos) << axis;
}

// --axis-policy mean takes the mean of the axes; --skip and --duration keep the window's samples only.
TEST(CliImu, MeanPolicyAndTimeWindow) {
    const nlohmann::json j = imu_json("--input " + quoted(euroc_file()) + " --axis-policy mean --skip 600 --duration 3600 --bootstrap 0");
    ASSERT_FALSE(j.is_null());
    EXPECT_EQ(j["timing"]["samples"], 3600 * 200);  // [600 s, 4200 s), as every window
    double mean = 0;
    for (std::size_t a = 3; a < 6; ++a) mean += j["axes"][a]["N"]["value"].get<double>() / 3;
    EXPECT_NEAR(j["kalibr"]["accelerometer_noise_density"].get<double>(), mean, 1e-15);
    EXPECT_EQ(j["kalibr"]["axis_policy"], "mean");
    for (std::size_t a = 0; a < 6; ++a) EXPECT_NEAR(j["axes"][a]["N"]["value"].get<double>() / kTruth[a].N, 1.0, 0.05);
}

// The MPU-6050 datasheet (InvenSense PS-MPU-6000A-00 rev. 3.4, Tables 6.1–6.2): rate noise spectral density
// 0.005 °/s/√Hz, accelerometer power spectral density 400 µg/√Hz.
TEST(CliImu, TheBundledMpu6050LogGivesItsTable) {
    const std::string log = std::string(ALLAN_TEST_DATA_DIR) + "/imu/mpu6050_static_100hz.csv.gz";
    const std::string options = " --gyro-scale 1/131 --gyro-unit deg/s --accel-scale 1/16384 --accel-unit g";
    const CommandResult table = run_allan("imu --input " + quoted(log) + options);
    ASSERT_EQ(table.status, 0) << table.err;
    EXPECT_NE(table.out.find("(logger layout), 44930 samples at 100 Hz, 7.5 min"), std::string::npos) << table.out;
    EXPECT_NE(table.out.find("random walk (K) needs about 3 h"), std::string::npos);
    for (const char* axis : {"gx", "gy", "gz", "ax", "ay", "az"}) EXPECT_NE(table.out.find(std::string("\n  ") + axis + " "), std::string::npos) << axis;
    // The table's field units: N in deg/sqrt(h) = N [rad/s/sqrt(Hz)] * 60 * 180/pi (1 deg/s/sqrt(Hz) = 60 deg/sqrt(h)),
    // and in ug/sqrt(Hz) = N [m/s^2/sqrt(Hz)] / 9.80665e-6; the row's third field.
    const auto third_field = [&](const std::string& axis) {
        const std::size_t row = table.out.find("\n  " + axis + " ");
        std::istringstream fields(table.out.substr(row, table.out.find('\n', row + 1) - row));
        std::string name, value, pm, sd, alternative;
        fields >> name >> value >> pm >> sd >> alternative;
        return std::stod(alternative);
    };

    const nlohmann::json j = imu_json("--input " + quoted(log) + options);
    ASSERT_FALSE(j.is_null());
    // Standard input gives the same (gzip'd there too).
    EXPECT_EQ(imu_json("--input - < " + quoted(log) + options)["axes"], j["axes"]);
    // The default sd at this length: a bootstrap of 20 replicas, not the understated Gauss-Newton one.
    EXPECT_EQ(j["axes"][0]["uncertainty"], "bootstrap 20");
    // The samples' own white level, independent of the fit: sd of the first differences / √2, times √τ0.
    const allan::io::ImuLog raw = allan::io::read_imu_log(
        log, [] {
            allan::io::ImuLogOptions o;
            o.gyro_scale = 1.0 / 131, o.gyro_unit = kPi / 180, o.accel_scale = 1.0 / 16384, o.accel_unit = kG;
            return o;
        }());
    for (std::size_t a = 0; a < 6; ++a) {
        const nlohmann::json& axis = j["axes"][a];
        SCOPED_TRACE(axis["axis"].get<std::string>());
        ASSERT_TRUE(axis["N"].is_object());
        const double n = axis["N"]["value"];
        const Eigen::VectorXd& y = a < 3 ? raw.gyro[a] : raw.accel[a - 3];
        const Eigen::ArrayXd d = y.tail(y.size() - 1).array() - y.head(y.size() - 1).array();
        const double white = std::sqrt((d - d.mean()).square().mean() / 2) * std::sqrt(0.01);
        EXPECT_NEAR(n / white, 1.0, 0.10);
        const double datasheet = a < 3 ? 0.005 * kPi / 180 : 400e-6 * kG;
        const double field_unit = a < 3 ? n * 60 * 180 / kPi : n / (kG * 1e-6);
        EXPECT_NEAR(third_field(axis["axis"].get<std::string>()) / field_unit, 1.0, 1e-3);  // 4 digits printed
        EXPECT_GT(n, datasheet / 3);
        EXPECT_LT(n, datasheet * 3);
    }
}

TEST(CliImu, BadLogsAndOptionsFailInOneLine) {
    const std::string unknown = scratch_path("imu_unknown.csv"), backwards = scratch_path("imu_backwards.csv"),
                      jump = scratch_path("imu_jump.csv");
    std::ofstream(unknown) << "a,b,c\n1,2,3\n4,5,6\n";
    std::ofstream(jump) << "t,gx,gy,gz,ax,ay,az\n0,1,1,1,1,1,1\n0.01,1,1,1,1,1,1\n0.02,1,1,1,1,1,1\n1e12,1,1,1,1,1,1\n";
    std::ofstream(backwards) << "t,gx,gy,gz,ax,ay,az\n0,1,1,1,1,1,1\n0.01,1,1,1,1,1,1\n0.005,1,1,1,1,1,1\n";
    expect_one_line_failure("imu --input " + quoted(unknown), unknown + ":1:1: no IMU layout recognised");
    expect_one_line_failure("imu --input " + quoted(backwards), backwards + ":4:1: the time does not increase");
    expect_one_line_failure("imu --input " + quoted(jump), jump + ":5:1: the time jumps by 1e+12 s");
    // Options are checked before the log is read.
    expect_one_line_failure("imu --input " + quoted(backwards) + " --gyro-scale 0", "--gyro-scale");
    expect_one_line_failure("imu --input " + quoted(backwards) + " --gyro-scale 1/x", "--gyro-scale");
    expect_one_line_failure("imu --input " + quoted(backwards) + " --kalibr " + quoted(backwards), "--kalibr");
    expect_one_line_failure("imu --input " + quoted(backwards) + " --axis-policy per-axis --kalibr " + quoted(scratch_path("x.yaml")),
                            "one value per sensor");
}

// A log low-pass filtered before it was written (a 4-sample moving average of white noise, as a decimating
// driver leaves it): successive differences no longer anticorrelate (lag-1 0 instead of -0.5), which the notes say; an
// unfiltered white log of the same length gets no such note.
TEST(CliImu, AFilteredLogIsFlagged) {
    const Eigen::VectorXd w = allan::simulate(allan::parse_model("white(N=1e-3)"), 0.01, 40003, 7);
    for (bool filtered : {true, false}) {
        const std::string path = scratch_path(filtered ? "imu_filtered.csv" : "imu_white.csv");
        {
            std::FILE* f = std::fopen(path.c_str(), "w");
            std::fputs("t,gx,gy,gz,ax,ay,az\n", f);
            for (int i = 0; i < 40000; ++i) {
                const double v = filtered ? (w[i] + w[i + 1] + w[i + 2] + w[i + 3]) / 4 : w[i];
                std::fprintf(f, "%.3f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", i * 0.01, v, v, v, v, v, v);
            }
            std::fclose(f);
        }
        const nlohmann::json j = imu_json("--input " + quoted(path));
        ASSERT_FALSE(j.is_null());
        std::size_t flagged = 0;
        for (const auto& note : j["notes"]) flagged += note.get<std::string>().find("filtered or decimated") != std::string::npos;
        EXPECT_EQ(flagged, filtered ? 6u : 0u) << j["notes"];
    }
}

// A Gauss–Markov bias far longer than the log (Tc = 20 000 s in 2 h) is, over the log, a random walk of the
// driving density q = σ√(2/Tc) (AVAR q²τ/3 for τ ≪ Tc): whichever the fit takes, K must be that q (within
// the 35 % of the random-walk goal). Seeds 11 and 12: the fit takes a walk; 17: a GM of Tc ≈ 700 s (its hump
// at 1300 s, beyond a tenth of the log), which must be counted as the walk, not listed as a GM.
TEST(ImuAxis, ABiasLongerThanTheLogIsItsRandomWalk) {
    const double tc = 20000, sigma = 2e-3, q = sigma * std::sqrt(2 / tc);
    for (std::uint64_t seed : {11u, 12u, 17u}) {
        const Eigen::VectorXd y = allan::simulate(allan::parse_model("white(N=2e-4) + gm(tc=20000, sigma=2e-3)"), 0.02, 360000, seed);
        const allan::ImuAxisNoise a = allan::analyze_imu_axis(y, 0.02, allan::ImuSensor::gyroscope, "gz");
        ASSERT_TRUE(a.K.present()) << to_string(a.fit.model);
        EXPECT_NEAR(a.K.value / q, 1.0, 0.35) << "seed " << seed << ": " << to_string(a.fit.model);
        for (const allan::GaussMarkov& g : a.gauss_markov) EXPECT_LT(g.tc, 100) << to_string(a.fit.model);
        EXPECT_NEAR(a.N.value / 2e-4, 1.0, 0.05);
    }
}

// Timestamps: a gap of 10 missing rows becomes 10 NaN slots; jitter below half a step keeps every sample.
TEST(ImuLog, GapsBecomeEmptySlotsAndJitterIsMeasured) {
    const std::string path = scratch_path("imu_gaps.csv");
    {
        std::ofstream f(path);
        f.precision(12);
        f << "time,gx,gy,gz,ax,ay,az\n";
        for (int i = 0; i < 1000; ++i) {
            if (i >= 300 && i < 310) continue;
            const double jitter = (i % 3 - 1) * 1e-4;  // ±0.1 ms at a 10 ms step
            f << 12.5 + i * 0.01 + jitter << "," << i << ",0,0,0,0," << 9.8 << "\n";
        }
    }
    const allan::io::ImuLog log = allan::io::read_imu_log(path);
    EXPECT_EQ(log.layout, allan::io::ImuLayout::generic);
    EXPECT_EQ(log.timing.slots, 1000);
    EXPECT_EQ(log.timing.missing, 10);
    EXPECT_EQ(log.timing.gaps, 1);
    EXPECT_EQ(log.timing.longest_gap, 10);
    EXPECT_NEAR(log.timing.tau0, 0.01, 1e-9);
    EXPECT_NEAR(log.timing.jitter_max, 1e-4, 2e-6);
    EXPECT_TRUE(std::isnan(log.gyro[0][305]));
    EXPECT_EQ(log.gyro[0][310], 310.0);
    EXPECT_EQ(log.accel[2][0], 9.8);
    // The same text in memory gives the same log, and the same errors at the same lines.
    const allan::io::ImuLog again = allan::io::parse_imu_log(slurp(path), path);
    EXPECT_EQ(again.timing.slots, log.timing.slots);
    EXPECT_EQ(again.timing.tau0, log.timing.tau0);
    for (std::size_t a = 0; a < 3; ++a) {
        EXPECT_EQ(again.gyro[a].cwiseEqual(log.gyro[a]).count(), log.gyro[a].size() - 10);  // all but the 10 NaN gaps
        EXPECT_EQ(again.accel[a].array().isNaN().count(), 10);
    }
    try {
        allan::io::parse_imu_log("t,gx,gy,gz,ax,ay,az\r\n# a comment\r\n0,1,1,1,1,1,1\r\n0.01,1,1,1,1,1,1\r\n0.01,1,1,1,1,1,1\r\n", "mem.csv");
        ADD_FAILURE() << "a repeated time was accepted";
    } catch (const allan::parse_error& e) {
        EXPECT_EQ(e.line(), 5) << e.what();
    }
}

}  // namespace
