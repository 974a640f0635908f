// A corpus of bad inputs run through the command: each must fail with a non-zero status,
// exactly one line on stderr that says what is wrong (a fragment of it is given), nothing on stdout, and
// leave every input file byte for byte as it was.
//
// Cases with `awaits` set name the check of the command they exercise (never harm an input, psd of too
// short a series, forced formats, reference points), printed with the case.

#include "support/command.hpp"
#include "support/reference.hpp"
#include "support/scratch.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <unistd.h>
#include <utility>
#include <vector>

namespace {

using namespace allan::test;

struct BadInput {
    const char* name;      // the test's name
    std::string args;      // shell words; {x} is the scratch file x of `files`, {phase} and {pos} bundled data
    std::vector<std::pair<std::string, std::string>> files;  // scratch files made first (x.gz: gzip'd)
    std::string fragment;  // part of the one stderr line; {x} as in args
    const char* awaits = nullptr;  // the check of the command the case exercises, printed with it
};

const std::string kSpp = "white(N=1)";
const std::string kBig(1 << 20, '7');

// A text series of 64 values around 1, for cases that need a valid file.
std::string good_series() {
    std::string s;
    for (int k = 0; k < 64; ++k) s += std::to_string(1 + 0.01 * ((k * 37) % 17)) + "\n";
    return s;
}

std::string repeated(const std::string& line, int times) {
    std::string s;
    for (int k = 0; k < times; ++k) s += line;
    return s;
}

// Bytes that are not text: a NUL-free run of control and non-UTF-8 bytes after one good line.
std::string noise() {
    std::string s = "1.5\n";
    for (int i = 0; i < 512; ++i) s += static_cast<char>(i % 2 ? 0x80 + (i * 37) % 64 : 1 + (i * 7) % 8);
    return s;
}

// An RTKLIB file with a latitude/longitude header and rows (for a forced xyz format).
std::string llh_pos() {
    std::string s = "%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   sdu(m)  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio\n";
    for (int k = 0; k < 8; ++k)
        s += "2015/12/14 17:25:0" + std::to_string(k) + ".000   40.086179918 -105.206044414  1575.6355   1  14   0.0040   0.0030   0.0100   0.0000   0.0000   0.0000   0.00    0.0\n";
    return s;
}

std::vector<BadInput> corpus() {
    const std::string pos = "{pos}";
    const std::string phase = "{phase}";
    const std::vector<std::pair<std::string, std::string>> none;
    return {
        // --- the refusals of cli_test.cpp and tests/cli/CMakeLists.txt ---
        {"no_subcommand", "", none, "subcommand"},
        {"unknown_subcommand", "frobnicate", none, "frobnicate"},
        {"dev_without_input", "dev", none, "--input"},
        {"dev_bad_stat", "dev --input " + phase + " --stat xdev", none, "xdev"},
        {"dev_bad_kind", "dev --input " + phase + " --kind frequency", none, "frequency"},
        {"dev_per_decade_0", "dev --input " + phase + " --taus per-decade:0", none, "per-decade"},
        {"dev_taus_0", "dev --input " + phase + " --taus 0", none, "'0'"},
        {"dev_negative_tau0", "dev --input " + phase + " --tau0 -1", none, "tau0"},
        {"dev_m_without_terms", "dev --input " + phase + " --taus 1,999 --strict-taus", none, "m = 999"},  // skipped without the flag
        {"dev_taus_seconds_off_grid", "dev --input " + phase + " --tau0 2 --taus 3s", none, "3 s is not a whole number of samples of tau0 = 2 s"},
        {"dev_missing_column", "dev --input " + phase + " --column 2", none, "PHASE.DAT:3:"},
        {"dev_missing_file", "dev --input /nonexistent.txt", none, "/nonexistent.txt: cannot open"},
        {"dev_ci_above_1", "dev --input " + phase + " --ci 1.5", none, "--ci"},
        {"dev_ci_1", "dev --input " + phase + " --ci 1", none, "--ci"},
        {"dev_ci_0", "dev --input " + phase + " --ci 0", none, "--ci"},
        {"dev_alpha_minus_3", "dev --input " + phase + " --alpha -3", none, "--alpha"},
        {"dev_alpha_3", "dev --input " + phase + " --alpha 3", none, "--alpha"},
        {"dev_columns_0", "dev --input " + phase + " --columns 0", none, "--columns"},
        {"dev_not_a_number", "dev --input {bad}", {{"bad", "1.0\n2.0\n3.O\n"}}, "{bad}:3:1: not a number: '3.O'"},
        {"model_without_model", "model", none, "--model"},
        {"model_bad_spec", "model --model 'white(N=1) + gm(tc 5, sigma=2)'", none, "column 20"},
        {"model_discrete_without_tau0", "model --model 'white(N=1)' --discrete", none, "--tau0"},
        {"fit_sine", "fit --input " + phase + " --kind phase --model 'sine(A=1, f=0.1)'", none, "sine"},
        {"fit_negative_bootstrap", "fit --input " + phase + " --bootstrap -1", none, "--bootstrap"},
        {"fit_negative_check", "fit --input " + phase + " --check -1", none, "--check"},
        {"fit_too_few_checks", "fit --input " + phase + " --check 5", none, "--check 5: predictive check: 5 replicas are too few"},
        {"psd_short_segment", "psd --input " + phase + " --segment 4", none, "segment"},
        {"simulate_n_0", "simulate --model '" + kSpp + "' --tau0 1 --n 0 --seed 1", none, "count"},
        {"simulate_negative_tau0", "simulate --model '" + kSpp + "' --tau0 -1 --n 5 --seed 1", none, "tau0"},
        {"simulate_without_seed", "simulate --model '" + kSpp + "' --tau0 1 --n 5", none, "--seed"},
        {"simulate_output_in_missing_dir", "simulate --model '" + kSpp + "' --tau0 1 --n 5 --seed 1 --output /nonexistent/dir/x", none,
         "/nonexistent/dir/x"},
        {"kalman_without_dt", "kalman --model 'gm(tc=1, sigma=1)'", none, "--dt"},
        {"kalman_without_model", "kalman --dt 1", none, "--model"},
        {"kalman_bad_spec", "kalman --model 'gm(tc=1 sigma=1)' --dt 1", none, "column"},
        {"kalman_dt_0", "kalman --model 'white(N=1)' --dt 0", none, "dt"},
        {"kalman_negative_dt", "kalman --model 'white(N=1)' --dt -1", none, "dt"},
        {"kalman_trailing_plus", "kalman --model 'white(N=1)+' --dt 1", none, "column"},
        {"kalman_flicker_narrow_band", "kalman --model 'flicker(B=1)' --dt 1 --band 1,10", none, "two decades"},
        {"kalman_band_one_value", "kalman --model 'flicker(B=1)' --dt 1 --band 1", none, "--band"},
        {"errors_truncated_row", "errors --input {trunc}", {{"trunc", "@truncated"}}, "{trunc}:"},
        {"errors_empty_file", "errors --input {empty}", {{"empty", ""}}, "{empty}"},
        {"errors_missing_file", "errors --input /nonexistent/solution.pos", none, "/nonexistent/solution.pos"},
        {"errors_ref_two_values", "errors --input " + pos + " --ref 1,2", none, "--ref"},
        {"errors_ref_ecef_not_a_number", "errors --input " + pos + " --ref-ecef 1,2,x", none, "--ref-ecef"},
        {"errors_unknown_format", "errors --input " + pos + " --format gpx", none, "gpx"},

        // --- numbers ---
        {"decimal_comma_one_column", "dev --input {dc}", {{"dc", "1,288185\n1,301002\n1,296433\n"}},
         "{dc}:1:1: '1,288185': decimal comma? use --decimal-comma"},
        {"decimal_comma_semicolon_columns", "dev --input {dc} --column 2", {{"dc", "1,2;3,4\n5,6;7,8\n"}},
         "{dc}:1:1: '1,2': decimal comma? use --decimal-comma"},
        {"decimal_comma_in_fit", "fit --input {dc}", {{"dc", "1,288185\n1,301002\n"}}, "decimal comma? use --decimal-comma"},
        {"decimal_comma_in_psd", "psd --input {dc}", {{"dc", "1,288185\n1,301002\n"}}, "decimal comma? use --decimal-comma"},
        {"decimal_comma_option_refuses_a_point", "dev --input {dc} --decimal-comma", {{"dc", "1,5\n2.5\n"}},
         "{dc}:2:1: not a number: '2.5' (with --decimal-comma"},
        {"semicolon_without_option", "dev --input {sc}", {{"sc", "1.5;2.5\n"}}, "decimal comma? use --decimal-comma"},
        {"megabyte_token", "dev --input {big}", {{"big", "1\n" + kBig + "x\n"}}, "'... (1048577 bytes)"},
        {"control_bytes_escaped", "dev --input {ctl}", {{"ctl", "# " + std::string(200, '-') + "\n1\n2\x01\x7f\n"}},
         "{ctl}:3:1: not a number: '2\\x01\\x7F'"},
        {"binary_nul", "dev --input {bin}", {{"bin", std::string("1.5\n2.5\n\0\0\x01\x02", 12)}},
         "{bin}: binary data at line 3 (a NUL byte): not a text series"},
        {"binary_noise", "dev --input {bin}", {{"bin", noise()}}, "{bin}: binary data at line 2"},
        {"binary_in_fit", "fit --input {bin}", {{"bin", noise()}}, "not a text series"},
        {"square_overflows", "dev --input {huge}", {{"huge", "1\n2\n1e308\n"}}, "{huge}:3:1: value '1e308' is too large"},
        {"square_overflows_negative", "dev --input {huge}", {{"huge", "1\n-1.35e154\n2\n"}}, "{huge}:2:1: value '-1.35e154' is too large"},
        {"out_of_double_range", "dev --input {huge}", {{"huge", "1\n1e999\n"}}, "{huge}:2:1: number out of range"},
        {"infinity", "dev --input {inf}", {{"inf", "1\ninf\n"}}, "{inf}:2:1: infinite value"},
        {"stdin_bad_number", "dev --input - < {bad}", {{"bad", "1.5\nx\n"}}, "standard input:2:1: not a number: 'x'"},
        {"stdin_gzip_bad_number", "dev --input - < {bad.gz}", {{"bad.gz", "1.5\n2.5\ny\n"}}, "standard input:3:1: not a number: 'y'"},
        {"stdin_decimal_comma", "fit --input - < {dc}", {{"dc", "1,5\n"}}, "standard input:1:1: '1,5': decimal comma?"},
        {"empty_series", "dev --input {empty}", {{"empty", ""}}, "{empty}: no data rows"},
        {"only_comments", "dev --input {c}", {{"c", "# nothing\n% here\n"}}, "no data rows"},
        {"too_few_columns", "dev --input {s} --columns 1,2", {{"s", good_series()}}, "{s}:1:"},
        {"input_is_a_directory", "dev --input /", none, "/: cannot read"},
        {"constant_series_fit", "fit --input {flat}", {{"flat", repeated("1.288185\n", 200)}},
         "the series is constant (every value is 1.288185)"},
        {"constant_series_fit_spec", "fit --input {flat} --model 'white(N=1)'", {{"flat", "2\n2\n2\n2\n2\n2\n2\n2\n2\n2\n2\n2\n"}},
         "the series is constant (every value is 2)"},
        {"denormal_series_fit", "fit --input {tiny}", {{"tiny", "0\n1e-310\n0\n1e-310\n0\n1e-310\n0\n1e-310\n"}}, "rescale"},

        // --- integer options, checked before use ---
        {"simulate_n_beyond_memory", "simulate --model '" + kSpp + "' --tau0 1 --n 1000000000000 --seed 1", none,
         "--n 1000000000000: the series would need about"},
        {"simulate_negative_n", "simulate --model '" + kSpp + "' --tau0 1 --n -5 --seed 1", none, "--n (the sample count) must be at least 1, got -5"},
        {"simulate_n_overflows_int64", "simulate --model '" + kSpp + "' --tau0 1 --n 99999999999999999999 --seed 1", none, "out of range"},
        {"simulate_n_hex", "simulate --model '" + kSpp + "' --tau0 1 --n 0x10 --seed 1", none, "--n"},
        {"simulate_negative_seed", "simulate --model '" + kSpp + "' --tau0 1 --n 5 --seed -1", none, "not a non-negative decimal integer"},
        {"simulate_seed_overflows_uint64", "simulate --model '" + kSpp + "' --tau0 1 --n 5 --seed 18446744073709551616", none,
         "18446744073709551616' is out of range"},
        {"per_decade_beyond_int", "dev --input " + phase + " --taus per-decade:2147483648", none, "K <= 10000 (use all for every m), got 2147483648"},
        {"m_list_overflows_int64", "dev --input " + phase + " --taus 1,9223372036854775808", none, "9223372036854775808 is out of range"},
        {"column_beyond_int", "dev --input " + phase + " --column 99999999999", none, "--column"},
        {"column_0", "dev --input " + phase + " --column 0", none, "--column"},
        {"columns_negative", "dev --input " + phase + " --columns 1,-2", none, "--columns"},
        {"bins_per_decade_beyond_int", "psd --input " + phase + " --bins-per-decade 99999999999", none, "--bins-per-decade"},
        {"check_beyond_int", "fit --input " + phase + " --check 99999999999", none, "--check"},
        {"bootstrap_beyond_int", "fit --input " + phase + " --bootstrap 99999999999", none, "--bootstrap"},
        {"fit_negative_seed", "fit --input " + phase + " --seed -1", none, "--seed"},

        // --- never harm an input, too short a series, forced formats, reference points ---
        {"errors_output_is_input", "errors --input {p} --output {p}", {{"p", "@pos"}}, "{p}", "never harm an input"},
        {"errors_output_is_input_by_symlink", "errors --input {p} --output {link}", {{"p", "@pos"}, {"link", "@symlink p"}}, "--output",
         "never harm an input"},
        {"analyze_plot_is_input", "analyze --input {p} --plot {p}", {{"p", "@pos"}}, "--plot", "never harm an input"},
        {"analyze_psd_plot_is_input", "analyze --input {p} --psd-plot {p}", {{"p", "@pos"}}, "--psd-plot", "never harm an input"},
        {"analyze_plot_is_psd_plot", "analyze --input {p} --plot {x.svg} --psd-plot {x.svg}", {{"p", "@pos"}}, "--psd-plot",
         "never harm an input"},
        {"psd_of_3_samples", "psd --input {three}", {{"three", "1\n2\n4\n"}}, "samples", "psd of too short a series"},
        {"rtklib_xyz_on_latitude_header", "errors --input {llh} --format rtklib-xyz", {{"llh", llh_pos()}}, "lat",
         "a forced RTKLIB format whose header contradicts it"},
        {"ref_ecef_at_the_centre", "errors --input " + pos + " --ref-ecef 0,0,0", none, "--ref-ecef",
         "a reference point far below the surface"},
        {"ref_200_km_below", "errors --input " + pos + " --ref 40.08,-105.2,-200000", none, "--ref",
         "a reference point far below the surface"},
    };
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
    return s;
}

std::string bytes_of(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

void write_gzip(const std::string& path, const std::string& text) {
    gzFile f = gzopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr) << path;
    ASSERT_EQ(gzwrite(f, text.data(), static_cast<unsigned>(text.size())), static_cast<int>(text.size()));
    gzclose(f);
}

// The bundled demo file's text, and a copy of it truncated in its second row (cli_test's case).
std::string demo_pos() { return bytes_of(data_path("gnss/rtklib_demo1_out.pos")); }
std::string truncated_pos() {
    const std::string good = demo_pos();
    const std::size_t row = good.find("\n2015/12/14 17:24:58") + 1;
    return good.substr(0, row + 40) + "\n" + good.substr(good.find('\n', row) + 1);
}

class BadInputCorpus : public testing::TestWithParam<BadInput> {};

TEST_P(BadInputCorpus, FailsWithOneLineAndLeavesEveryInputAlone) {
    const BadInput& c = GetParam();
    if (c.awaits) std::printf("(checks: %s)\n", c.awaits);
    std::map<std::string, std::string> paths = {{"{phase}", data_path("stable32/PHASE.DAT")},
                                                {"{pos}", data_path("gnss/rtklib_demo1_out.pos")},
                                                {"{x.svg}", scratch_path(std::string(c.name) + "_x.svg")}};
    std::vector<std::string> inputs = {data_path("stable32/PHASE.DAT"), data_path("gnss/rtklib_demo1_out.pos")};
    for (const auto& [name, text] : c.files) {
        const std::string path = scratch_path(std::string(c.name) + "_" + name);
        std::remove(path.c_str());
        if (text.rfind("@symlink ", 0) == 0) {
            ASSERT_EQ(symlink(scratch_path(std::string(c.name) + "_" + text.substr(9)).c_str(), path.c_str()), 0);
        } else if (name.size() > 3 && name.substr(name.size() - 3) == ".gz") {
            write_gzip(path, text);
        } else {
            std::ofstream(path, std::ios::binary) << (text == "@pos" ? demo_pos() : text == "@truncated" ? truncated_pos() : text);
        }
        paths["{" + name + "}"] = path;
        inputs.push_back(path);
    }
    auto expand = [&](std::string s, bool quote) {  // quoted as shell words in the arguments, bare in the fragment
        for (const auto& [key, path] : paths) s = replace_all(s, key, quote ? "'" + path + "'" : path);
        return s;
    };
    std::map<std::string, std::string> before;
    for (const std::string& path : inputs) before[path] = bytes_of(path);

    expect_one_line_failure(expand(c.args, true), expand(c.fragment, false));
    const CommandResult r = run_allan(expand(c.args, true));
    EXPECT_LT(r.err.size(), 400u) << "a message that floods the terminal: " << r.err.substr(0, 400);

    for (const std::string& path : inputs) EXPECT_EQ(bytes_of(path), before[path]) << path << " was changed";
    for (const auto& [name, text] : c.files) std::remove(scratch_path(std::string(c.name) + "_" + name).c_str());
    std::remove(paths["{x.svg}"].c_str());
}

INSTANTIATE_TEST_SUITE_P(Issue14, BadInputCorpus, testing::ValuesIn(corpus()),
                         [](const testing::TestParamInfo<BadInput>& param) { return std::string(param.param.name); });

TEST(BadInputCorpus, HasAtLeastSixtyCasesWithUniqueNames) {
    const std::vector<BadInput> all = corpus();
    EXPECT_GE(all.size(), 60u);
    std::map<std::string, int> seen;
    for (const BadInput& c : all) EXPECT_EQ(seen[c.name]++, 0) << c.name;
}

// Not failures, but about numbers too: the ENU table has no geodetic reference line of NaNs, and --help says
// how columns are counted.
TEST(Issue14Numbers, EnuTableWithoutABasePrintsNoNanReference) {
    std::string text = demo_pos();
    const std::size_t ref = text.find("% ref pos");
    ASSERT_NE(ref, std::string::npos);
    text.erase(ref, text.find('\n', ref) + 1 - ref);
    const std::string path = scratch_path("no_base.pos");
    std::ofstream(path, std::ios::binary) << text;
    const CommandResult r = run_allan("errors --input '" + path + "'");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out.substr(0, 600);
    EXPECT_NE(r.out.find("# e: mean"), std::string::npos) << r.out.substr(0, 600);
    std::remove(path.c_str());
}

// dev of a constant series is no error: every deviation is 0, and so are its interval's bounds (no NaN).
TEST(Issue14Numbers, DevOfAConstantSeriesIsZeroWithZeroIntervals) {
    const std::string path = scratch_path("flat.txt");
    std::ofstream(path) << repeated("1.288185\n", 300);
    const CommandResult r = run_allan("dev --input '" + path + "' --json");
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char* field : {"\"dev\":", "\"ci_lo\":", "\"ci_hi\":"})  // NaN would be null in the JSON
        for (std::size_t at = r.out.find(field); at != std::string::npos; at = r.out.find(field, at + 1))
            EXPECT_EQ(r.out.compare(at + std::string(field).size(), 3, "0.0"), 0) << r.out.substr(at, 30);
    EXPECT_NE(r.out.find("\"dev\":0.0"), std::string::npos) << r.out;
    std::remove(path.c_str());
}

TEST(Issue14Numbers, HelpSaysColumnsCountFromOne) {
    for (const char* command : {"dev", "fit", "psd"}) {
        const CommandResult r = run_allan(std::string(command) + " --help");
        EXPECT_EQ(r.status, 0) << command;
        EXPECT_NE(r.out.find("counting from 1"), std::string::npos) << command << ": " << r.out;
        EXPECT_NE(r.out.find("--decimal-comma"), std::string::npos) << command;
    }
}

TEST(Issue14Numbers, DecimalCommaOptionAndStandardInputReadTheSameSeries) {
    const std::string dot = scratch_path("dot.txt"), comma = scratch_path("comma.txt"), gz = scratch_path("dot.txt.gz");
    std::string dots = good_series(), commas = replace_all(good_series(), ".", ",");
    std::ofstream(dot) << dots;
    std::ofstream(comma) << commas;
    write_gzip(gz, dots);
    const CommandResult a = run_allan("dev --input '" + dot + "' --json");
    ASSERT_EQ(a.status, 0) << a.err;
    const CommandResult b = run_allan("dev --input '" + comma + "' --decimal-comma --json");
    ASSERT_EQ(b.status, 0) << b.err;
    EXPECT_EQ(a.out, b.out);
    const CommandResult c = run_allan("dev --input - --json < '" + gz + "'");
    ASSERT_EQ(c.status, 0) << c.err;
    EXPECT_EQ(a.out, c.out);
    for (const std::string& p : {dot, comma, gz}) std::remove(p.c_str());
}

}  // namespace
