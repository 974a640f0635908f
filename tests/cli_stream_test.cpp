// `allan dev --stream`: the same points as `allan dev` on the same file for every
// m <= 4096 (text, standard input, raw .f64 and .f32, mapped in windows or piped), the same table layout,
// and one-line failures on bad input.

#include "support/command.hpp"
#include "support/matchers.hpp"
#include "support/scratch.hpp"

#include <allan/simulate.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace {

using namespace allan::test;

Eigen::VectorXd white(std::int64_t n, std::uint64_t seed) {
    return allan::simulate(allan::WhiteNoise::from_sample_std(1.0, 1.0), 1.0, n, seed).array() + 12.5;
}

std::string write_text(const std::string& name, const Eigen::VectorXd& v, bool crlf = false) {
    const std::string path = scratch_path(name);
    std::FILE* f = std::fopen(path.c_str(), "wb");
    EXPECT_NE(f, nullptr) << path;
    std::fprintf(f, "# a comment line\n");
    for (Eigen::Index i = 0; i < v.size(); ++i) std::fprintf(f, "%.17g%s", v(i), crlf ? "\r\n" : "\n");
    std::fclose(f);
    return path;
}

nlohmann::json json_of(const std::string& args) {
    const CommandResult r = run_allan(args);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
    return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

// Every point m <= 4096 of `stream` equals the in-memory one: dev to 1e-9, n, α and EDF-based bounds.
void expect_same_exact_points(const nlohmann::json& stream, const nlohmann::json& whole) {
    const auto& sp = stream["series"][0]["points"];
    const auto& wp = whole["series"][0]["points"];
    std::size_t compared = 0;
    for (const auto& w : wp) {
        if (w["m"].get<std::int64_t>() > 4096) continue;
        ASSERT_LT(compared, sp.size());
        const auto& s = sp[compared++];
        EXPECT_EQ(s["m"], w["m"]);
        EXPECT_EQ(s["n"], w["n"]);
        EXPECT_REL_NEAR(s["dev"].get<double>(), w["dev"].get<double>(), 1e-9);
        EXPECT_EQ(s["alpha"], w["alpha"]) << "m = " << w["m"];
        EXPECT_REL_NEAR(s["ci_lo"].get<double>(), w["ci_lo"].get<double>(), 1e-9);
    }
    EXPECT_GE(compared, 10u);
    EXPECT_EQ(stream["series"][0]["samples"], whole["series"][0]["samples"]);
}

TEST(CliStream, TextFileAndStandardInputEqualTheInMemoryCurve) {
    const std::string path = write_text("stream.txt", white(20000, 3));
    const nlohmann::json whole = json_of("dev --gaps strict --json --input '" + path + "'");
    expect_same_exact_points(json_of("dev --stream --json --input '" + path + "'"), whole);
    expect_same_exact_points(json_of("dev --stream --json --input - < '" + path + "'"), whole);
    // CRLF line ends read the same.
    const std::string crlf = write_text("stream_crlf.txt", white(20000, 3), true);
    expect_same_exact_points(json_of("dev --stream --json --input '" + crlf + "'"), whole);
}

TEST(CliStream, RawF64EqualsTheTextCurveAndTheTableHasItsRows) {
    const Eigen::VectorXd y = white(30000, 4);
    const std::string raw = scratch_path("stream.f64");
    std::FILE* f = std::fopen(raw.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fwrite(y.data(), sizeof(double), static_cast<std::size_t>(y.size()), f);
    std::fclose(f);
    const std::string text = write_text("stream_f64.txt", y);
    expect_same_exact_points(json_of("dev --stream --json --input '" + raw + "'"),
                             json_of("dev --gaps strict --json --input '" + text + "'"));
    const CommandResult table = run_allan("dev --stream --input '" + raw + "'");
    EXPECT_EQ(table.status, 0) << table.err;
    EXPECT_NE(table.out.find("# series 1: 30000 samples, 0 missing"), std::string::npos) << table.out;
    EXPECT_NE(table.out.find("lag1_acf"), std::string::npos) << table.out;
}

template <class Value>
std::string write_raw(const std::string& name, const Eigen::VectorXd& y) {
    const std::string path = scratch_path(name);
    std::FILE* f = std::fopen(path.c_str(), "wb");
    EXPECT_NE(f, nullptr) << path;
    for (Eigen::Index i = 0; i < y.size(); ++i) {
        const auto v = static_cast<Value>(y(i));
        std::fwrite(&v, sizeof v, 1, f);
    }
    std::fclose(f);
    return path;
}

// A file longer than the reader's 8 MiB mapping window, mapped and read from standard input, .f64 and
// .f32: the in-memory curve of the same values (read by the in-memory .f64 reader, a different one).
TEST(CliStream, RawFilesAcrossMappingWindowsAndFromStandardInput) {
    Eigen::VectorXd y = white(1300000, 6);
    y(1100000) = std::nan("");  // a missing sample in the second window
    const std::string f64 = write_raw<double>("stream_long.f64", y);
    const nlohmann::json whole = json_of("dev --gaps strict --json --input '" + f64 + "'");
    expect_same_exact_points(json_of("dev --stream --json --input '" + f64 + "'"), whole);
    expect_same_exact_points(json_of("dev --stream --json --format f64 --input - < '" + f64 + "'"), whole);
    const Eigen::VectorXd narrow = y.cast<float>().cast<double>();
    const std::string f32 = write_raw<float>("stream_long.f32", narrow);
    expect_same_exact_points(json_of("dev --stream --json --input '" + f32 + "'"),
                             json_of("dev --gaps strict --json --input '" + write_raw<double>("stream_narrow.f64", narrow) + "'"));
    // A bad value far into the file is named by its index, mapped or piped.
    y(1200001) = std::numeric_limits<double>::infinity();
    const std::string bad = write_raw<double>("stream_inf.f64", y);
    expect_one_line_failure("dev --stream --input '" + bad + "'", "value 1200001 (0-based) is infinite");
    expect_one_line_failure("dev --stream --format f64 --input - < '" + bad + "'", "value 1200001 (0-based) is infinite");
    y(1200001) = 1e200;
    expect_one_line_failure("dev --stream --input '" + write_raw<double>("stream_big.f64", y) + "'", "value 1200001 (0-based) is too large");
}

TEST(CliStream, MissingSamplesFollowTheStrictRule) {
    Eigen::VectorXd y = white(10000, 5);
    y(17) = y(4000) = std::nan("");
    const std::string path = write_text("stream_gaps.txt", y);
    expect_same_exact_points(json_of("dev --stream --json --input '" + path + "'"),
                             json_of("dev --gaps strict --json --input '" + path + "'"));
}

TEST(CliStream, BadInputFailsInOneLine) {
    const std::string path = scratch_path("stream_bad.txt");
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fprintf(f, "1.0\n2.0\n  abc\n4.0\n");
    std::fclose(f);
    expect_one_line_failure("dev --stream --input '" + path + "'", ":3:3");
    expect_one_line_failure("dev --stream --stat mdev --input '" + path + "'", "oadev only");
    const std::string odd = scratch_path("stream_odd.f64");
    f = std::fopen(odd.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fwrite("1234567890", 1, 10, f);
    std::fclose(f);
    expect_one_line_failure("dev --stream --input '" + odd + "'", "whole number");
}

}  // namespace
