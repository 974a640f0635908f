// TauGrid: the m sequences of docs/design.md §2 and the parser of the command's --taus.

#include <allan/curve.hpp>
#include <allan/tau_grid.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include <string>
#include <vector>

namespace {

using allan::TauGrid;
using M = std::vector<std::int64_t>;

TEST(TauGrid, Octave) { EXPECT_EQ(TauGrid::octave().cluster_sizes(100), (M{1, 2, 4, 8, 16, 32, 64})); }

TEST(TauGrid, DecadeMatchesStable32Spacing) {
    // Stable32's decade run on the GPS set: 1 2 4 10 20 40 100 … 40000.
    EXPECT_EQ(TauGrid::decade().cluster_sizes(40000),
              (M{1, 2, 4, 10, 20, 40, 100, 200, 400, 1000, 2000, 4000, 10000, 20000, 40000}));
    EXPECT_EQ(TauGrid::decade().cluster_sizes(39), (M{1, 2, 4, 10, 20}));
}

TEST(TauGrid, All) { EXPECT_EQ(TauGrid::all().cluster_sizes(5), (M{1, 2, 3, 4, 5})); }

TEST(TauGrid, PerDecadeIsLogSpacedAndDeduplicated) {
    // round(10^(j/5)): 1, 1.58→2, 2.51→3, 3.98→4, 6.31→6, 10, 15.8→16, 25.1→25, 39.8→40, 63.1→63, 100
    EXPECT_EQ(TauGrid::per_decade(5).cluster_sizes(100), (M{1, 2, 3, 4, 6, 10, 16, 25, 40, 63, 100}));
    // K = 20: the first values 1.12, 1.26, 1.41 all round to 1 and appear once.
    const M m = TauGrid::per_decade(20).cluster_sizes(10);
    EXPECT_EQ(m, (M{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
}

TEST(TauGrid, ExplicitListIsSortedAndReturnedWhole) {
    EXPECT_EQ(TauGrid::explicit_list({8, 2, 2, 5}).cluster_sizes(3), (M{2, 5, 8}));
}

TEST(TauGrid, ParseRoundTrips) {
    for (const char* text : {"octave", "decade", "all", "per-decade:7", "1,3,10"})
        EXPECT_EQ(TauGrid::parse(text).to_string(), text);
    EXPECT_EQ(TauGrid::parse("per-decade:3").cluster_sizes(10), (M{1, 2, 5, 10}));
    EXPECT_EQ(TauGrid::parse("4").cluster_sizes(1), (M{4}));
}

TEST(TauGrid, BadTextThrowsWithPosition) {
    for (const char* text : {"", "octaves", "per-decade:", "per-decade:0", "1,,2", "1,x", "-3", "2.5", "1,2,"})
        EXPECT_THROW(TauGrid::parse(text), allan::invalid_argument) << text;
    try {
        TauGrid::parse("1,2,x");
    } catch (const allan::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("column 5"), std::string::npos) << e.what();
    }
    EXPECT_THROW(TauGrid::per_decade(0), allan::invalid_argument);
    EXPECT_THROW(TauGrid::explicit_list({}), allan::invalid_argument);
    EXPECT_THROW(TauGrid::explicit_list({3, 0}), allan::invalid_argument);
}

// The message of a text TauGrid::parse refuses; "" when it is accepted.
std::string parse_error_of(const std::string& text) {
    try {
        TauGrid::parse(text);
    } catch (const allan::invalid_argument& e) {
        return e.what();
    }
    return "";
}

TEST(TauGrid, IntegersBeyondTheirRangeAreRefusedAsSuch) {
    // 2^31 must not wrap to −2147483648 on the way to int: the message names the value as written.
    const std::string k = parse_error_of("per-decade:2147483648");
    EXPECT_NE(k.find("2147483648"), std::string::npos) << k;
    EXPECT_EQ(k.find("-2147483648"), std::string::npos) << k;
    EXPECT_NE(parse_error_of("per-decade:10001").find("K <= 10000"), std::string::npos);
    EXPECT_EQ(parse_error_of("per-decade:10000"), "");
    EXPECT_THROW(TauGrid::per_decade(TauGrid::max_per_decade + 1), allan::invalid_argument);
    // 2^63 = 9223372036854775808 overflows std::int64_t by one; 2^63 − 1 parses but is no cluster size.
    EXPECT_NE(parse_error_of("1,9223372036854775808").find("out of range"), std::string::npos);
    EXPECT_NE(parse_error_of("99999999999999999999999").find("out of range"), std::string::npos);
    EXPECT_NE(parse_error_of("9223372036854775807").find("2^53"), std::string::npos);
    EXPECT_EQ(TauGrid::parse("9007199254740992").cluster_sizes(1), (M{std::int64_t(1) << 53}));
    EXPECT_NE(parse_error_of("9007199254740993").find("2^53"), std::string::npos);
}

TEST(TauGrid, ListsInSecondsAreConvertedWithTau0) {
    EXPECT_EQ(TauGrid::parse("10s,100s,1e4s", 1.0).cluster_sizes(1), (M{10, 100, 10000}));
    EXPECT_EQ(TauGrid::parse("1s,0.5s", 0.5).cluster_sizes(1), (M{1, 2}));
    // 0.3/0.1 = 2.9999999999999996 and 0.7/0.1 = 6.999999999999999 in double: within 1e-9 of 3 and 7.
    EXPECT_EQ(TauGrid::parse_list("0.7s,0.3s", 0.1), (M{7, 3}));  // as written: order kept
    EXPECT_TRUE(TauGrid::in_seconds("10s,20s"));
    EXPECT_FALSE(TauGrid::in_seconds("octave"));
    EXPECT_FALSE(TauGrid::in_seconds("10,20"));
}

TEST(TauGrid, SecondsThatAreNoWholeMultipleOrMixedAreRefused) {
    const auto error_of = [](const std::string& text, double tau0) -> std::string {
        try {
            TauGrid::parse(text, tau0);
        } catch (const allan::invalid_argument& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_NE(error_of("10s,15s", 2).find("column 5: 15 s is not a whole number of samples of tau0 = 2 s (tau/tau0 = 7.5)"),
              std::string::npos) << error_of("10s,15s", 2);
    EXPECT_NE(error_of("10s,20", 1).find("mixes units"), std::string::npos);
    EXPECT_NE(error_of("10,20s", 1).find("mixes units"), std::string::npos);
    EXPECT_NE(error_of("10s", std::nan("")).find("needs the sample interval"), std::string::npos);
    EXPECT_NE(error_of("0.4s", 1).find("not a whole number"), std::string::npos);  // m would be 0
    EXPECT_NE(error_of("1e300s", 1e-300).find("2^53"), std::string::npos);
    for (const char* text : {"s", "xs", "-1s", "0s", "infs", "nans", "1 s", "1e4s,"}) EXPECT_NE(error_of(text, 1), "") << text;
    // check() takes any tau0: the syntax only.
    EXPECT_NO_THROW(TauGrid::check("15s"));
    EXPECT_THROW(TauGrid::check("15s,x"), allan::invalid_argument);
    EXPECT_THROW(TauGrid::check("per-decade:0"), allan::invalid_argument);
}

TEST(TauGrid, SkipOutOfRangeIsAFlagOfTheGrid) {
    const TauGrid g = TauGrid::explicit_list({1, 5});
    EXPECT_FALSE(g.skips_out_of_range());
    EXPECT_TRUE(g.skip_out_of_range().skips_out_of_range());
    EXPECT_FALSE(g.skip_out_of_range().skip_out_of_range(false).skips_out_of_range());
    EXPECT_EQ(g.skip_out_of_range().cluster_sizes(3), (M{1, 5}));  // the statistic does the skipping
}

}  // namespace

// largest_cluster_size against the term counts of the definitions (NIST SP 1065 §5.2, over N phase
// points): the largest m whose count is at least 1, found by trying every m.
TEST(TauGrid, LargestClusterSizeIsTheLastMWithATerm) {
    using allan::Statistic;
    const auto terms = [](Statistic s, std::int64_t points, std::int64_t m) -> std::int64_t {
        switch (s) {
            case Statistic::adev:
            case Statistic::oadev:
            case Statistic::totdev: return points - 2 * m;      // x_{i+2m} − 2x_{i+m} + x_i
            case Statistic::mdev:
            case Statistic::tdev:
            case Statistic::mtotdev:
            case Statistic::ttotdev: return points - 3 * m + 1;  // m-point averages three apart
            case Statistic::hdev:
            case Statistic::ohdev:
            case Statistic::htotdev: return points - 3 * m;      // third differences
            default: return 0;
        }
    };
    for (Statistic s : {Statistic::adev, Statistic::oadev, Statistic::totdev, Statistic::mdev, Statistic::tdev, Statistic::mtotdev,
                        Statistic::ttotdev, Statistic::hdev, Statistic::ohdev, Statistic::htotdev})
        for (std::int64_t points : {3, 4, 7, 10, 11, 100, 1001}) {
            std::int64_t last = 0;
            for (std::int64_t m = 1; m <= points; ++m)
                if (terms(s, points, m) >= 1) last = m;
            EXPECT_EQ(allan::largest_cluster_size(s, points), last) << to_string(s) << ", " << points << " points";
        }
    EXPECT_EQ(allan::largest_cluster_size(Statistic::theo1, 1000), 0);  // its own grid
}
