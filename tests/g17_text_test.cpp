// format_g17 (g17_text.hpp) against std::to_chars(general, 17) byte for byte, and against printf's %.17g
// on a sample: random bit patterns of every exponent, random values in the fast range, the powers of ten
// and their neighbours, exact ties (18 significant digits ending in 5), carries into a new decade, the
// edges of the fast range, and the special values.

#include <allan/io/g17_text.hpp>

#include <gtest/gtest.h>

#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

namespace {

using allan::io::format_g17;
using allan::io::g17_max_chars;

std::string reference(double v) {
    char text[64];
    const auto r = std::to_chars(text, text + sizeof text, v, std::chars_format::general, 17);
    return std::string(text, r.ptr);
}

std::string formatted(double v) {
    char text[g17_max_chars];
    return std::string(text, format_g17(text, v));
}

double from_bits(std::uint64_t bits) {
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
}

// Counts the values whose text differs from std::to_chars's, printing the first few.
class Comparison {
public:
    void check(double v) {
        const std::string want = reference(v), got = formatted(v);
        ++checked_;
        if (got == want) return;
        if (++differ_ <= 10) ADD_FAILURE() << std::hexfloat << v << ": format_g17 \"" << got << "\", to_chars \"" << want << "\"";
    }
    void check_both_signs(double v) {
        check(v);
        check(-v);
    }
    std::int64_t differ() const { return differ_; }
    std::int64_t checked() const { return checked_; }

private:
    std::int64_t differ_ = 0, checked_ = 0;
};

TEST(FormatG17, RandomBitPatternsOfEveryExponent) {
    std::mt19937_64 bits(20261218);
    Comparison c;
    for (int k = 0; k < 20'000'000; ++k) c.check(from_bits(bits()));
    EXPECT_EQ(c.differ(), 0);
}

TEST(FormatG17, RandomValuesInTheFastRange) {
    // Normal deviates times 10^U(-12, 17): simulate's values, and every decade of the fast path.
    std::mt19937_64 random(7);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> decade(-12.0, 17.0);
    Comparison c;
    for (int k = 0; k < 20'000'000; ++k) c.check(normal(random) * std::pow(10.0, decade(random)));
    EXPECT_EQ(c.differ(), 0);
}

TEST(FormatG17, EveryBinaryExponentNearTheFastRange) {
    // Random mantissas at each exponent 2^-140 .. 2^64, across both edges of the fast path (2^-121, 2^54).
    std::mt19937_64 random(11);
    Comparison c;
    for (int e = -140; e <= 64; ++e)
        for (int k = 0; k < 20000; ++k) {
            const std::uint64_t mantissa = random() & ((std::uint64_t(1) << 52) - 1);
            c.check_both_signs(from_bits((static_cast<std::uint64_t>(e + 1023) << 52) | mantissa));
        }
    for (int e : {-122, -121, -120, 53, 54, 55}) {
        const double p = std::ldexp(1.0, e);
        for (double v : {p, std::nextafter(p, 0.0), std::nextafter(p, HUGE_VAL)}) c.check_both_signs(v);
    }
    EXPECT_EQ(c.differ(), 0);
}

TEST(FormatG17, PowersOfTenAndTheirNeighbours) {
    // The double nearest 10^j (strtod rounds correctly), two steps either way; from 1e-45 to 1e30.
    Comparison c;
    int carries = 0;  // rounded up into a new decade: 18 digits (%.17e) start 9.99..., 17 (%.16e) are 1.00...
    for (int j = -45; j <= 30; ++j) {
        const std::string power = "1e" + std::to_string(j);
        double v = std::nextafter(std::nextafter(std::strtod(power.c_str(), nullptr), 0.0), 0.0);
        for (int step = 0; step < 5; ++step, v = std::nextafter(v, HUGE_VAL)) {
            c.check_both_signs(v);
            char e17[40], e16[40];
            std::snprintf(e17, sizeof e17, "%.17e", v);
            std::snprintf(e16, sizeof e16, "%.16e", v);
            carries += e17[0] == '9' && e16[0] == '1';
        }
    }
    EXPECT_EQ(c.differ(), 0);
    EXPECT_GT(carries, 0) << "no value here rounds up into a new decade";
}

TEST(FormatG17, RoundingCarriesIntoANewDecade) {
    // The largest doubles below 1, 10, 1e-5 ... printed as 0.99999999999999989 and the like, and the
    // doubles just below a power of ten whose 17 digits round up to it (at every decade that has one).
    Comparison c;
    for (int j = -40; j <= 20; ++j) {
        double v = std::pow(10.0, j);
        for (int step = 0; step < 4; ++step) c.check_both_signs(v = std::nextafter(v, 0.0));
    }
    // The doubles nearest 9.99999999999999996 × 10^j and two below: within 5e-18 of 10^(j+1) (relative) the
    // 17 digits carry to 10^(j+1), where a double lies there.
    for (int j = -39; j <= 16; ++j) {
        const std::string text = "9.99999999999999996e" + std::to_string(j);
        double v = std::strtod(text.c_str(), nullptr);
        for (int step = 0; step < 3; ++step, v = std::nextafter(v, 0.0)) c.check_both_signs(v);
    }
    EXPECT_EQ(c.differ(), 0);
}

TEST(FormatG17, ExactTiesRoundToEven) {
    // N·2^-j with N odd has exactly the digits of N·5^j; where these are 18, the last is a 5 and the 17-digit
    // rounding is an exact tie (printf rounds it to even). Every j that has such N < 2^53: 2 .. 25.
    std::mt19937_64 random(3);
    Comparison c;
    int ties = 0;
    for (int j = 2; j <= 25; ++j) {
        const double five_j = std::pow(5.0, j);
        const auto lowest = static_cast<std::uint64_t>(std::ceil(1e17 / five_j));
        const auto highest = std::min<std::uint64_t>((std::uint64_t(1) << 53) - 1, static_cast<std::uint64_t>(std::floor(1e18 / five_j)));
        if (lowest >= highest) continue;
        std::uniform_int_distribution<std::uint64_t> pick(lowest, highest);
        for (int k = 0; k < 20000; ++k) {
            const std::uint64_t n = pick(random) | 1;
            if (n > highest) continue;
            const double v = std::ldexp(static_cast<double>(n), -j);
            char g18[40];
            std::snprintf(g18, sizeof g18, "%.18e", v);  // 19 digits: the 18th is 5, the 19th 0 for a tie
            const std::string digits = std::string(g18, 1) + std::string(g18 + 2, 18);
            if (digits[17] != '5' || digits[18] != '0') continue;
            ++ties;
            c.check_both_signs(v);
            c.check_both_signs(std::nextafter(v, 0.0));
            c.check_both_signs(std::nextafter(v, HUGE_VAL));
        }
    }
    // Known ties: 1234567890123456.25 and .75 (ulp 1/4 there), to even: ...56.2 and ...56.8.
    EXPECT_EQ(formatted(1234567890123456.25), "1234567890123456.2");
    EXPECT_EQ(formatted(1234567890123456.75), "1234567890123456.8");
    EXPECT_EQ(c.differ(), 0);
    EXPECT_GT(ties, 100000);
}

TEST(FormatG17, SpecialAndExtremeValues) {
    const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
    const double denorm_min = std::numeric_limits<double>::denorm_min();
    Comparison c;
    for (double v : {0.0, DBL_MIN, DBL_MAX, denorm_min, std::nextafter(DBL_MIN, 0.0), std::nextafter(DBL_MIN, 1.0),
                     std::nextafter(DBL_MAX, 0.0), 0.1, 0.5, 1.0, 2.0, 1e16, 1e17, 9007199254740992.0, 0.0001, 0.00001})
        c.check_both_signs(v);
    std::mt19937_64 random(5);
    for (int k = 0; k < 100000; ++k) c.check_both_signs(from_bits(random() & ((std::uint64_t(1) << 52) - 1)));  // subnormals
    c.check_both_signs(inf);
    c.check_both_signs(nan);
    EXPECT_EQ(c.differ(), 0);
    EXPECT_EQ(formatted(-0.0), "-0");
    EXPECT_EQ(formatted(0.0), "0");
    EXPECT_EQ(formatted(DBL_MAX), "1.7976931348623157e+308");
    EXPECT_EQ(formatted(-denorm_min), "-4.9406564584124654e-324");
    EXPECT_EQ(formatted(inf), "inf");
}

TEST(FormatG17, TheLayoutOfPrintfsPercent17g) {
    // Hand-written %.17g texts (C11 7.21.6.1p8): fixed from 1e-4 up to 1e17, trailing zeros and point
    // dropped, at least two exponent digits.
    EXPECT_EQ(formatted(1.0), "1");
    EXPECT_EQ(formatted(-2.5), "-2.5");
    EXPECT_EQ(formatted(0.1), "0.10000000000000001");
    EXPECT_EQ(formatted(0.0001), "0.0001");
    EXPECT_EQ(formatted(0.00001), "1.0000000000000001e-05");
    EXPECT_EQ(formatted(123456.0), "123456");
    EXPECT_EQ(formatted(1e16), "10000000000000000");
    EXPECT_EQ(formatted(1e-12), "9.9999999999999998e-13");
    EXPECT_EQ(formatted(std::ldexp(1.0, -20)), "9.5367431640625e-07");
    EXPECT_EQ(formatted(std::nextafter(1.0, 0.0)), "0.99999999999999989");
    // The double nearest 1e-14 lies below it (%.18g: 9.99999999999999999e-15): 17 digits carry to 1e-14.
    EXPECT_EQ(formatted(1e-14), "1e-14");
    EXPECT_EQ(formatted(std::nextafter(1e-14, 0.0)), "9.9999999999999984e-15");
}

#if defined(ALLAN_G17_FAST_PATH)
TEST(FormatG17, DigitConversionsMatchPrintf) {
    // The 16-digit conversion the fast path uses (SSE2 here, SWAR elsewhere) and the SWAR 8-digit one, against
    // %016llu / %08u: every four-digit group in every place, and a sample of the rest.
    namespace g = allan::io::detail::g17;
    const auto sixteen = [](std::uint64_t x) {
        const g::SixteenDigits d = g::sixteen_digits(x);
        char text[16];
        std::memcpy(text, &d.first8, 8);
        std::memcpy(text + 8, &d.last8, 8);
        return std::string(text, 16);
    };
    const auto eight = [](std::uint32_t x) {
        const std::uint64_t word = g::eight_digits(x);
        char text[8];
        std::memcpy(text, &word, 8);
        return std::string(text, 8);
    };
    int differ = 0;
    const auto expect = [&differ](const std::string& got, const char* format, unsigned long long x) {
        char want[32];
        std::snprintf(want, sizeof want, format, x);
        if (got != want && ++differ <= 10) ADD_FAILURE() << x << ": \"" << got << "\", printf \"" << want << "\"";
    };
    for (std::uint64_t group = 0; group < 10000; ++group) {
        for (std::uint64_t place : {1ULL, 10000ULL, 100000000ULL, 1000000000000ULL, 1000100010001ULL})
            expect(sixteen(group * place), "%016llu", group * place);
        expect(eight(static_cast<std::uint32_t>(group)), "%08llu", group);
        expect(eight(static_cast<std::uint32_t>(group * 10000)), "%08llu", group * 10000);
        expect(eight(static_cast<std::uint32_t>(group * 10001)), "%08llu", group * 10001);
    }
    std::mt19937_64 random(17);
    for (int k = 0; k < 1000000; ++k) {
        const std::uint64_t x = random() % 10000000000000000ULL;
        expect(sixteen(x), "%016llu", x);
        expect(eight(static_cast<std::uint32_t>(x % 100000000)), "%08llu", x % 100000000);
    }
    EXPECT_EQ(differ, 0);
}
#endif

TEST(FormatG17, MatchesPrintf) {
    // docs/design.md §4's 17 significant digits are printf's %.17g: the same bytes as snprintf on a sample of both kinds of values.
    std::mt19937_64 random(13);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> decade(-40.0, 20.0);
    int differ = 0;
    for (int k = 0; k < 200000; ++k) {
        const double v = k % 2 ? from_bits(random()) : normal(random) * std::pow(10.0, decade(random));
        char want[64];
        std::snprintf(want, sizeof want, "%.17g", v);
        if (formatted(v) != want && ++differ <= 10) ADD_FAILURE() << std::hexfloat << v << ": \"" << formatted(v) << "\", printf \"" << want << "\"";
    }
    EXPECT_EQ(differ, 0);
}

}  // namespace
