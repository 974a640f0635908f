// The commands' gap options (src/cli/gap_options.hpp): tolerant by default for rate data, --gaps strict,
// --min-valid, --fill linear for phase data, checked against the library called directly and against the
// gap-free series the gaps were cut from.

#include "support/command.hpp"
#include "support/matchers.hpp"
#include "support/random.hpp"
#include "support/scratch.hpp"

#include <allan/gaps.hpp>
#include <allan/variance.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

namespace {

using namespace allan::test;

// A white series of 22 000 samples with 3 missing every 900 (a Garmin log's gap pattern), as a text file
// with "nan" for the missing ones; returns the series with NaN.
Eigen::VectorXd write_gapped_series(const std::string& path) {
    Eigen::VectorXd y = gaussian_white(22000, 17, 0.01);
    for (Eigen::Index k = 450; k + 3 <= y.size(); k += 900) y.segment(k, 3).setConstant(std::nan(""));
    std::ofstream f(path);
    char line[64];
    for (Eigen::Index k = 0; k < y.size(); ++k) {
        if (std::isnan(y(k))) {
            f << "nan\n";
        } else {
            std::snprintf(line, sizeof line, "%.17g\n", y(k));
            f << line;
        }
    }
    return y;
}

TEST(CliGaps, DevIsTolerantByDefaultAndStrictOnRequest) {
    const std::string path = scratch_path("gapped.txt");
    const Eigen::VectorXd y = write_gapped_series(path);
    const CommandResult tolerant = run_allan("dev --input '" + path + "' --json");
    ASSERT_EQ(tolerant.status, 0) << tolerant.err;
    const auto s = nlohmann::json::parse(tolerant.out).at("series")[0];
    EXPECT_EQ(s.at("gaps"), 72);
    EXPECT_EQ(s.at("gap_rule").at("policy"), "tolerant");
    EXPECT_EQ(s.at("gap_rule").at("min_valid"), 0.9);
    EXPECT_GE(s.at("points").back().at("m").get<std::int64_t>(), 22000 / 8);
    // The same numbers as the library's tolerant curve, to the 17 digits the file holds.
    const allan::Curve expected = allan::overlapping_avar(y, 1.0, allan::TauGrid::octave(), allan::DataKind::rate,
                                                          allan::IntervalOptions::at(0.683), allan::GapOptions::tolerant());
    ASSERT_EQ(s.at("points").size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
        EXPECT_EQ(s.at("points")[i].at("n").get<std::int64_t>(), expected[i].n);
        EXPECT_REL_NEAR(s.at("points")[i].at("dev").get<double>(), expected[i].dev(), 1e-12);
        EXPECT_REL_NEAR(s.at("points")[i].at("edf").get<double>(), expected[i].edf, 1e-12);
    }

    const CommandResult strict = run_allan("dev --input '" + path + "' --gaps strict --json");
    ASSERT_EQ(strict.status, 0) << strict.err;
    const auto t = nlohmann::json::parse(strict.out).at("series")[0];
    EXPECT_EQ(t.at("gap_rule").at("policy"), "strict");
    EXPECT_LT(t.at("points").back().at("m").get<std::int64_t>(), 1024);  // what the user saw before

    const CommandResult table = run_allan("dev --input '" + path + "'");
    ASSERT_EQ(table.status, 0) << table.err;
    EXPECT_NE(table.out.find("72 missing, gaps tolerant (min-valid 0.9)"), std::string::npos) << table.out;
    std::remove(path.c_str());
}

TEST(CliGaps, MinValidOutsideZeroToOneAndFillOnRateDataAreRefused) {
    const std::string path = scratch_path("gapped_refused.txt");
    write_gapped_series(path);
    expect_one_line_failure("dev --input '" + path + "' --min-valid 0", "--min-valid must lie in (0, 1]");
    expect_one_line_failure("dev --input '" + path + "' --min-valid 1.5", "--min-valid must lie in (0, 1]");
    expect_one_line_failure("dev --input '" + path + "' --fill linear", "--fill linear is for phase data");
    expect_one_line_failure("dev --input '" + path + "' --gaps loose", "--gaps");
    std::remove(path.c_str());
}

TEST(CliGaps, FillLinearOnPhaseDataIsCountedAndEqualsTheFilledSeries) {
    // Phase of white FM with two missing points: strict without --fill, the filled series with it.
    const Eigen::VectorXd y = gaussian_white(3000, 23, 1e-9);
    Eigen::VectorXd x(3000);
    x(0) = 0;
    for (Eigen::Index k = 1; k < x.size(); ++k) x(k) = x(k - 1) + y(k);
    x(1000) = x(2000) = std::nan("");
    const std::string path = scratch_path("phase_gaps.txt");
    {
        std::ofstream f(path);
        char line[64];
        for (Eigen::Index k = 0; k < x.size(); ++k) {
            std::snprintf(line, sizeof line, "%.17g\n", x(k));
            f << (std::isnan(x(k)) ? std::string("nan\n") : std::string(line));
        }
    }
    const CommandResult r = run_allan("dev --input '" + path + "' --kind phase --fill linear --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto s = nlohmann::json::parse(r.out).at("series")[0];
    EXPECT_EQ(s.at("gap_rule").at("filled"), 2);
    EXPECT_EQ(s.at("gap_rule").at("policy"), "strict");
    Eigen::VectorXd filled = x;
    ASSERT_EQ(allan::fill_linear(filled), 2);
    const allan::Curve expected = allan::overlapping_avar(filled, 1.0, allan::TauGrid::octave(), allan::DataKind::phase);
    ASSERT_EQ(s.at("points").size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
        EXPECT_EQ(s.at("points")[i].at("n").get<std::int64_t>(), expected[i].n);
        EXPECT_REL_NEAR(s.at("points")[i].at("dev").get<double>(), expected[i].dev(), 1e-12);
    }
    std::remove(path.c_str());
}

}  // namespace
