// The model SPEC (docs/design.md §4): the paper's Table 3 read into the right fields, every way of writing a term,
// exact round trips (bit for bit, by the compiler's own reading of the literals as reference), and every
// error with its column.

#include <allan/model_spec.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

using allan::Model;
using allan::parse_model;
using allan::Term;

std::uint64_t bits(double v) {
    std::uint64_t b = 0;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

// The fields of a term in declaration order, written here independently of the library's own table.
std::vector<double> fields(const Term& t) {
    if (auto* w = std::get_if<allan::WhiteNoise>(&t)) return {w->N};
    if (auto* f = std::get_if<allan::FlickerNoise>(&t)) return {f->B};
    if (auto* k = std::get_if<allan::RandomWalk>(&t)) return {k->K};
    if (auto* g = std::get_if<allan::GaussMarkov>(&t)) return {g->tc, g->sigma};
    if (auto* q = std::get_if<allan::Quantization>(&t)) return {q->Q};
    if (auto* r = std::get_if<allan::RateRamp>(&t)) return {r->R};
    if (auto* g2 = std::get_if<allan::SecondOrderGaussMarkov>(&t)) return {g2->sigma, g2->w0, g2->zeta};
    const auto& s = std::get<allan::Sinusoid>(t);
    return {s.A, s.f0};
}

::testing::AssertionResult SameBits(const Model& a, const Model& b) {
    if (a.terms.size() != b.terms.size())
        return ::testing::AssertionFailure() << a.terms.size() << " terms vs " << b.terms.size();
    for (std::size_t i = 0; i < a.terms.size(); ++i) {
        if (a.terms[i].index() != b.terms[i].index())
            return ::testing::AssertionFailure() << "term " << i << ": type " << a.terms[i].index() << " vs " << b.terms[i].index();
        const auto fa = fields(a.terms[i]), fb = fields(b.terms[i]);
        for (std::size_t k = 0; k < fa.size(); ++k)
            if (bits(fa[k]) != bits(fb[k]))
                return ::testing::AssertionFailure() << "term " << i << " field " << k << ": " << fa[k] << " vs " << fb[k]
                                                     << " (bits " << std::hex << bits(fa[k]) << " vs " << bits(fb[k]) << ")";
    }
    return ::testing::AssertionSuccess();
}

void expect_round_trip(const Model& m) {
    const std::string text = allan::to_string(m);
    SCOPED_TRACE(text);
    EXPECT_TRUE(SameBits(parse_model(text), m));
    EXPECT_EQ(allan::to_string(parse_model(text)), text);  // canonical: printing again changes nothing
}

// format_shortest: the shortest text that reads back to the same double (what a SPEC writes).
TEST(ModelSpec, FormatShortestReadsBackExactlyAndIsShortest) {
    EXPECT_EQ(allan::format_shortest(0.1), "0.1");
    EXPECT_EQ(allan::format_shortest(5e-3), "0.005");
    EXPECT_EQ(allan::format_shortest(1e300), "1e+300");
    for (double v : {0.1 + 0.2, 1.0 / 3.0, 6.02214076e23, 4.9e-324, -2.5}) {
        const std::string text = allan::format_shortest(v);
        EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
        // One significant digit fewer no longer reads back (printf's %.*g of one precision less).
        std::string mantissa = text.substr(0, text.find_first_of("eE"));
        mantissa.erase(std::remove_if(mantissa.begin(), mantissa.end(), [](char c) { return c == '-' || c == '.'; }), mantissa.end());
        mantissa.erase(0, mantissa.find_first_not_of('0'));
        const int significant = static_cast<int>(mantissa.size());
        if (significant > 1) {
            char shorter[400];  // %g of a double: at most 309 digits and the exponent
            std::snprintf(shorter, sizeof shorter, "%.*g", significant - 1, v);
            EXPECT_NE(std::strtod(shorter, nullptr), v) << text << " vs " << shorter;
        }
    }
}

TEST(ModelSpec, PaperTable3UpAxis) {
    // Niu et al. 2013, Table 3, U: GM1 Tc 175.4 s, σ 9.1 mm; GM2 Tc 1240 s, σ 9.3 mm; white 3.9 mm/√Hz.
    const Model m = parse_model("white(N=3.9e-3) + gm(tc=175.4, sigma=9.1e-3) + gm(tc=1240, sigma=9.3e-3)");
    ASSERT_EQ(m.terms.size(), 3u);
    ASSERT_TRUE(std::holds_alternative<allan::WhiteNoise>(m.terms[0]));
    ASSERT_TRUE(std::holds_alternative<allan::GaussMarkov>(m.terms[1]));
    ASSERT_TRUE(std::holds_alternative<allan::GaussMarkov>(m.terms[2]));
    EXPECT_EQ(bits(std::get<allan::WhiteNoise>(m.terms[0]).N), bits(3.9e-3));
    EXPECT_EQ(bits(std::get<allan::GaussMarkov>(m.terms[1]).tc), bits(175.4));
    EXPECT_EQ(bits(std::get<allan::GaussMarkov>(m.terms[1]).sigma), bits(9.1e-3));
    EXPECT_EQ(bits(std::get<allan::GaussMarkov>(m.terms[2]).tc), bits(1240.0));
    EXPECT_EQ(bits(std::get<allan::GaussMarkov>(m.terms[2]).sigma), bits(9.3e-3));
    EXPECT_EQ(allan::to_string(m), "white(N=0.0039) + gm(tc=175.4, sigma=0.0091) + gm(tc=1240, sigma=0.0093)");
}

TEST(ModelSpec, EveryTermType) {
    const Model m = parse_model("quant(Q=1) + white(N=2) + flicker(B=3) + rw(K=4) + ramp(R=-5) + gm(tc=6, sigma=7) + sine(A=8, f=9)");
    ASSERT_EQ(m.terms.size(), 7u);
    EXPECT_EQ(std::get<allan::Quantization>(m.terms[0]).Q, 1.0);
    EXPECT_EQ(std::get<allan::WhiteNoise>(m.terms[1]).N, 2.0);
    EXPECT_EQ(std::get<allan::FlickerNoise>(m.terms[2]).B, 3.0);
    EXPECT_EQ(std::get<allan::RandomWalk>(m.terms[3]).K, 4.0);
    EXPECT_EQ(std::get<allan::RateRamp>(m.terms[4]).R, -5.0);
    EXPECT_EQ(std::get<allan::GaussMarkov>(m.terms[5]).tc, 6.0);
    EXPECT_EQ(std::get<allan::GaussMarkov>(m.terms[5]).sigma, 7.0);
    EXPECT_EQ(std::get<allan::Sinusoid>(m.terms[6]).A, 8.0);
    EXPECT_EQ(std::get<allan::Sinusoid>(m.terms[6]).f0, 9.0);
    EXPECT_EQ(allan::to_string(Term{allan::Sinusoid{0.5, 1e-3}}), "sine(A=0.5, f=0.001)");
}

TEST(ModelSpec, WhitespaceNamesPositionsAndOrder) {
    const Model ref{{allan::WhiteNoise{1.5}, allan::GaussMarkov{2.0, 0.25}}};
    for (const char* spec : {
             "white(N=1.5)+gm(tc=2,sigma=0.25)",
             "white(N=1.5) + gm(tc=2, sigma=0.25)",
             "  white ( N = 1.5 ) +\tgm(\n tc=2 , sigma = 0.25 )\r\n",
             "white(1.5) + gm(2, 0.25)",
             "white(1.5) + gm(2, sigma=0.25)",
             "white(N=1.5) + gm(sigma=0.25, tc=2)",
             "white(N=15e-1) + gm(tc=+2., sigma=.25)",
             "white(N=0.15E+1) + gm(tc=2000e-3, sigma=2.5e-1)",
         }) {
        SCOPED_TRACE(spec);
        EXPECT_TRUE(SameBits(parse_model(spec), ref));
    }
}

TEST(ModelSpec, RoundTripIsBitExact) {
    const double big = std::numeric_limits<double>::max();       // 1.7976931348623157e308
    const double tiny = std::numeric_limits<double>::denorm_min();  // 4.9e-324
    expect_round_trip(Model{{allan::WhiteNoise{3.9e-3}, allan::GaussMarkov{175.4, 9.1e-3}, allan::GaussMarkov{1240, 9.3e-3}}});
    expect_round_trip(Model{{allan::Quantization{1e-300}, allan::WhiteNoise{big}, allan::FlickerNoise{0.1},
                             allan::RandomWalk{1.0 / 3.0}, allan::RateRamp{-2.5e-7}, allan::GaussMarkov{1e-300, big},
                             allan::Sinusoid{3.141592653589793, 1.0 / 7.0}}});
    expect_round_trip(Model{{allan::WhiteNoise{0.0}, allan::RateRamp{-0.0}, allan::RateRamp{-big}, allan::Quantization{tiny},
                             allan::Sinusoid{2.2250738585072014e-308, tiny}, allan::RandomWalk{123456789012345678.0}}});
    EXPECT_EQ(allan::to_string(Model{{allan::RateRamp{-1e-300}, allan::WhiteNoise{big}}}),
              "ramp(R=-1e-300) + white(N=1.7976931348623157e+308)");

    // Random bit patterns: every finite double of either sign as a ramp, magnitudes in the other slots.
    std::mt19937_64 gen(20130801);
    int tried = 0;
    while (tried < 2000) {
        double v[3];
        for (double& x : v) {
            const std::uint64_t b = gen();
            std::memcpy(&x, &b, sizeof x);
        }
        if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]) || v[1] == 0) continue;
        ++tried;
        expect_round_trip(Model{{allan::RateRamp{v[0]}, allan::GaussMarkov{std::abs(v[1]), std::abs(v[2])},
                                 allan::Sinusoid{std::abs(v[2]), std::abs(v[1])}}});
        if (::testing::Test::HasFailure()) break;
    }
}

TEST(ModelSpec, ParseOfPrintOfParseIsParse) {
    for (const char* spec : {"white(N=3.9e-3) + gm(tc=175.4, sigma=9.1e-3) + gm(tc=1240, sigma=9.3e-3)",
                             "ramp(-1e-300) + sine(1e308, 4.9e-324)", "rw(K=0.1)+rw(K=0.2)+rw(0.30000000000000004)",
                             "quant(Q=1.7976931348623157e308) + flicker(B=2.2250738585072014e-308)"}) {
        SCOPED_TRACE(spec);
        const Model m = parse_model(spec);
        EXPECT_TRUE(SameBits(parse_model(allan::to_string(m)), m));
    }
}

struct BadSpec {
    const char* spec;
    std::size_t column;
    std::string message;  // expected after "column C: "
};

// A SPEC's error: a model_spec_error at the column, whose one-line message quotes the spec and says what.
void expect_spec_error(const BadSpec& c) {
    SCOPED_TRACE(c.spec);
    try {
        parse_model(c.spec);
        ADD_FAILURE() << "no error";
    } catch (const allan::model_spec_error& e) {
        EXPECT_EQ(e.column(), c.column);
        EXPECT_EQ(e.spec(), c.spec);
        const std::string what = e.what();
        EXPECT_NE(what.find(": column " + std::to_string(c.column) + ": " + c.message), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << "message is not one line: " << what;
        EXPECT_EQ(what.rfind("model spec \"", 0), 0u) << what;
    }
}

TEST(ModelSpec, ErrorsNameTheColumn) {
    const std::string terms = "(quant, white, flicker, rw, ramp, gm, sine or gm2)";
    const BadSpec cases[] = {
        {"", 1, "empty model spec"},
        {"   ", 4, "empty model spec"},
        {"foo(x=1)", 1, "unknown term 'foo' (expected quant, white, flicker, rw, ramp, gm, sine or gm2)"},
        {"White(N=1)", 1, "unknown term 'White' (names are case-sensitive: 'white')"},
        {"white N=1", 7, "expected '(' after 'white', got 'N'"},
        {"gm(tc 5, sigma=2)", 7, "expected '=' after 'tc', got '5'"},
        {"white(N=1) + gm(tc 5, sigma=2)", 20, "expected '=' after 'tc', got '5'"},
        {"gm(tc=1, sigma)", 15, "expected '=' after 'sigma', got ')'"},
        {"gm(tcx 5)", 4, "expected a number or name=value in gm(tc, sigma), got 'tcx'"},
        {"gm(tc=1, s=2)", 10, "unknown parameter 's' of gm (expected tc, sigma)"},
        {"gm(TC=1, sigma=2)", 4, "unknown parameter 'TC' of gm (expected tc, sigma; names are case-sensitive: 'tc')"},
        {"gm(tc=1)", 8, "gm is missing its parameter 'sigma'"},
        {"white()", 7, "white is missing its parameter 'N'"},
        {"gm(tc=1, tc=2, sigma=3)", 10, "duplicate parameter 'tc' of gm"},
        {"gm(1, tc=2)", 7, "duplicate parameter 'tc' of gm"},
        {"gm(tc=1, 2)", 10, "positional value after a named parameter of gm"},
        {"white(1, 2)", 10, "too many values for white (it takes N)"},
        {"white(N=abc)", 9, "bad number 'abc' for N of white"},
        {"white(N=1.2.3)", 9, "bad number '1.2.3' for N of white"},
        {"white(N=1e)", 9, "bad number '1e' for N of white"},
        {"white(N=0x10)", 9, "bad number '0x10' for N of white"},
        {"white(N=+-1)", 9, "bad number '+' for N of white"},
        {"white(N=)", 9, "expected a number for N of white, got ')'"},
        {"white(N=inf)", 9, "N of white must be finite, got 'inf'"},
        {"white(nan)", 7, "N of white must be finite, got 'nan'"},
        {"white(N=1e400)", 9, "number '1e400' for N of white is outside the range of double"},
        {"white(N=1e-400)", 9, "number '1e-400' for N of white is outside the range of double"},
        {"white(N=-1)", 9, "N of white must be >= 0, got '-1'"},
        {"gm(tc=0, sigma=1)", 7, "tc of gm must be > 0, got '0'"},
        {"gm(tc=1, sigma=-1e-3)", 16, "sigma of gm must be >= 0, got '-1e-3'"},
        {"sine(A=1, f=-2)", 13, "f of sine must be > 0, got '-2'"},
        {"sine(A=-1, f=2)", 8, "A of sine must be >= 0, got '-1'"},
        {"white(N=1) x", 12, "expected '+' or the end of the spec after a term, got 'x'"},
        {"white(N=1) gm(tc=1, sigma=2)", 12, "expected '+' or the end of the spec after a term, got 'gm'"},
        {"white(N=1) +", 13, "expected a term after '+', got the end of the spec"},
        {"+ white(N=1)", 1, "expected a term " + terms + ", got '+'"},
        {"white(N=1) + + rw(K=1)", 14, "expected a term " + terms + ", got '+'"},
        {"white(N=1", 10, "expected ',' or ')' to close 'white(' of column 6, got the end of the spec"},
        {"gm(tc=1, sigma=2", 17, "expected ',' or ')' to close 'gm(' of column 3, got the end of the spec"},
        {"white(N=1))", 11, "unmatched ')'"},
        {"white((N=1))", 7, "expected a number or name=value in white(N), got '('"},
        {"white(N=1,)", 11, "expected a value after ',', got ')'"},
        {"white(N=1 2)", 11, "expected ',' or ')' after a value of white, got '2'"},
        {"gm(tc=1 sigma=2)", 9, "expected ',' or ')' after a value of gm, got 'sigma'"},
        {"white(N=1;)", 10, "expected ',' or ')' after a value of white, got ';'"},
        {"white(N=1) \xc3\xa9", 12, "expected '+' or the end of the spec after a term, got byte 0xc3"},
        {"white(N=1)\n+ x(1)", 14, "unknown term 'x'"},
    };
    for (const BadSpec& c : cases) expect_spec_error(c);
}

TEST(ModelSpec, ErrorsAreInvalidArgumentWithTheSpecQuoted) {
    EXPECT_THROW(parse_model("gm(tc 5, sigma=2)"), allan::invalid_argument);
    EXPECT_THROW(parse_model("gm(tc 5, sigma=2)"), allan::error);
    try {
        parse_model("white(N=1)\t\"x\"");
        FAIL();
    } catch (const allan::invalid_argument& e) {
        EXPECT_STREQ(e.what(),
                     "model spec \"white(N=1)\\x09\\\"x\\\"\": column 12: expected '+' or the end of the spec after a term, got '\"'");
    }
}

// ---------------------------------------------------------------------------------------------------------
// The second-order Gauss–Markov term: an optional parameter with a default, printed only when it differs.

TEST(ModelSpecGm2, NamedPositionalAndDefaultZeta) {
    const double default_zeta = std::sqrt(0.5);  // 1/√2 correctly rounded
    const Model m = parse_model("gm2(sigma=30, w0=0.012) + gm2(1.5, 2, 0.2) + gm2(w0=3, zeta=0.95, sigma=4) + gm2(5, 6)");
    ASSERT_EQ(m.terms.size(), 4u);
    const auto& a = std::get<allan::SecondOrderGaussMarkov>(m.terms[0]);
    EXPECT_EQ(a.sigma, 30.0);
    EXPECT_EQ(a.w0, 0.012);
    EXPECT_EQ(bits(a.zeta), bits(default_zeta));
    EXPECT_EQ(fields(m.terms[1]), (std::vector<double>{1.5, 2.0, 0.2}));
    EXPECT_EQ(fields(m.terms[2]), (std::vector<double>{4.0, 3.0, 0.95}));
    EXPECT_EQ(bits(std::get<allan::SecondOrderGaussMarkov>(m.terms[3]).zeta), bits(default_zeta));
    EXPECT_EQ(allan::to_string(m), "gm2(sigma=30, w0=0.012) + gm2(sigma=1.5, w0=2, zeta=0.2) + gm2(sigma=4, w0=3, zeta=0.95) + "
                                   "gm2(sigma=5, w0=6)");
    // The default written out is the default: it prints without zeta and reads back bit for bit.
    EXPECT_EQ(allan::to_string(parse_model("gm2(1, 2, 0.70710678118654752)")), "gm2(sigma=1, w0=2)");
    // One ulp from the default is not the default.
    const double near = std::nextafter(default_zeta, 1.0);
    expect_round_trip(Model{{allan::SecondOrderGaussMarkov{1.0, 2.0, near}}});
    EXPECT_NE(allan::to_string(Model{{allan::SecondOrderGaussMarkov{1.0, 2.0, near}}}).find("zeta="), std::string::npos);
}

TEST(ModelSpecGm2, RoundTripIsBitExact) {
    std::mt19937_64 gen(19780405);
    int tried = 0;
    while (tried < 2000) {
        double v[3];
        for (double& x : v) {
            const std::uint64_t b = gen();
            std::memcpy(&x, &b, sizeof x);
        }
        const double zeta = std::ldexp(static_cast<double>(gen() >> 11), -53);  // [0, 1)
        if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || v[1] == 0 || zeta == 0) continue;
        ++tried;
        expect_round_trip(Model{{allan::SecondOrderGaussMarkov{std::abs(v[0]), std::abs(v[1]), zeta},
                                 allan::SecondOrderGaussMarkov{std::abs(v[1]), std::abs(v[0]) + 1.0}}});
        if (::testing::Test::HasFailure()) break;
    }
}

TEST(ModelSpecGm2, Errors) {
    const BadSpec cases[] = {
        {"gm2(sigma=1)", 12, "gm2 is missing its parameter 'w0'"},
        {"gm2(w0=1)", 9, "gm2 is missing its parameter 'sigma'"},
        {"gm2(1, 2, 0.5, 4)", 16, "too many values for gm2 (it takes sigma, w0, zeta)"},
        {"gm2(sigma=1, w0=2, zeta=1)", 25, "zeta of gm2 must be in (0, 1) (underdamped; a damping ratio >= 1 is a sum of "
                                           "first-order GMs: write gm terms), got '1'"},
        {"gm2(1, 2, 1.5)", 11, "zeta of gm2 must be in (0, 1)"},
        {"gm2(1, 2, 0)", 11, "zeta of gm2 must be in (0, 1)"},
        {"gm2(1, 2, -0.5)", 11, "zeta of gm2 must be in (0, 1)"},
        {"gm2(1, 0, 0.5)", 8, "w0 of gm2 must be > 0, got '0'"},
        {"gm2(-1, 2)", 5, "sigma of gm2 must be >= 0, got '-1'"},
        {"gm2(sigma=1, w=2)", 14, "unknown parameter 'w' of gm2 (expected sigma, w0, zeta)"},
        {"gm2(sigma=1, w0=2, zeta=0.5, zeta=0.6)", 30, "duplicate parameter 'zeta' of gm2"},
        {"GM2(1, 2)", 1, "unknown term 'GM2' (names are case-sensitive: 'gm2')"},
    };
    for (const BadSpec& c : cases) expect_spec_error(c);
}

TEST(ModelSpec, EmptyModelPrintsEmpty) { EXPECT_EQ(allan::to_string(Model{}), ""); }

}  // namespace
