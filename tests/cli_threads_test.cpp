// The global `--threads N` option: before or after the subcommand, it changes no byte of
// any output (the bootstrap and predictive-check replicas keep their seeds and slots, parallel.hpp), and a
// bad count is refused in one line.

#include "support/command.hpp"
#include "support/reference.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

using namespace allan::test;

const std::string kPpp =
    "'" + example_data_path("madoca_malib_tsukuba_2024/MALIB_OSS_data_obsnav_240822-1100.pp.pos") + "'";

// `allan analyze` of the bundled MADOCA PPP file with its default bootstrap (100 replicas) and a predictive
// check, with `threads` placed as given.
CommandResult analyze_with(const std::string& threads_before, const std::string& threads_after) {
    return run_allan(threads_before + " analyze --input " + kPpp + " --check 20 --json " + threads_after);
}

TEST(CliThreads, AnalyzeJsonIsByteIdenticalForOneTwoAndThreeThreads) {
    const CommandResult one = analyze_with("", "--threads 1");
    ASSERT_EQ(one.status, 0) << one.err;
    ASSERT_NE(one.out.find("\"uncertainty\":\"bootstrap 100"), std::string::npos) << "the default bootstrap ran";
    ASSERT_NE(one.out.find("\"check\":{"), std::string::npos) << "the predictive check ran";
    const CommandResult two = analyze_with("", "--threads 2");
    ASSERT_EQ(two.status, 0) << two.err;
    EXPECT_EQ(two.out, one.out);
    EXPECT_EQ(two.err, one.err);
    const CommandResult three = analyze_with("--threads 3", "");  // before the subcommand
    ASSERT_EQ(three.status, 0) << three.err;
    EXPECT_EQ(three.out, one.out);
    const CommandResult hardware = analyze_with("", "--threads 0");
    ASSERT_EQ(hardware.status, 0) << hardware.err;
    EXPECT_EQ(hardware.out, one.out);
}

TEST(CliThreads, FitWithBootstrapIsByteIdenticalForAnyThreadCount) {
    const std::string fit = " fit --input " + kPpp + " --model 'white(N=0.01) + gm(tc=100, sigma=0.01)' --bootstrap 30 --check 20 --json";
    const CommandResult one = run_allan("--threads 1" + fit);
    ASSERT_EQ(one.status, 0) << one.err;
    ASSERT_NE(one.out.find("\"uncertainty\":\"bootstrap 30"), std::string::npos) << one.out.substr(0, 400);
    for (const char* n : {"2", "3", "5"}) {
        const CommandResult other = run_allan(fit + " --threads " + n);
        ASSERT_EQ(other.status, 0) << other.err;
        EXPECT_EQ(other.out, one.out) << "--threads " << n;
    }
}

TEST(CliThreads, EveryCommandTakesTheOption) {
    // The option belongs to the app, so a subcommand without replicas takes it too and prints the same.
    const std::string dev = " dev --input " + kPpp + " --json";
    const CommandResult one = run_allan(dev + " --threads 1");
    ASSERT_EQ(one.status, 0) << one.err;
    EXPECT_EQ(run_allan(dev + " --threads 2").out, one.out);
    EXPECT_EQ(run_allan("--threads=2" + dev).out, one.out);
    const CommandResult help = run_allan("--help");
    EXPECT_EQ(help.status, 0);
    EXPECT_NE(help.out.find("--threads"), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("hardware concurrency"), std::string::npos) << help.out;
    for (const char* sub : {"analyze", "fit", "dev", "simulate"}) {
        const CommandResult sub_help = run_allan(std::string(sub) + " --help");
        EXPECT_EQ(sub_help.status, 0) << sub;
        EXPECT_NE(sub_help.out.find("--threads N"), std::string::npos) << sub << ": " << sub_help.out;
    }
}

TEST(CliThreads, BadCountsAreRefusedInOneLine) {
    const std::string dev = " dev --input " + kPpp;
    expect_one_line_failure(dev + " --threads -1", "--threads");
    expect_one_line_failure(dev + " --threads -1", "not a non-negative decimal integer");
    expect_one_line_failure(dev + " --threads two", "--threads");
    expect_one_line_failure(dev + " --threads 1.5", "--threads");
    expect_one_line_failure(dev + " --threads 010", "--threads");
    expect_one_line_failure(dev + " --threads 4097", "--threads");
    expect_one_line_failure(dev + " --threads 99999999999999999999", "out of range");
    expect_one_line_failure(dev + " --threads", "--threads");
    expect_one_line_failure("--threads x" + dev, "--threads");
}

}  // namespace
