#pragma once
// Running the allan command as a user runs it (from a shell), capturing its status, stdout and stderr.

#include "support/scratch.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace allan::test {

struct CommandResult {
    int status;
    std::string out, err;
};

inline std::string slurp(const std::string& path) {
    std::ifstream f(path);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

/// Runs ALLAN_EXECUTABLE with `args` (shell words, quoted by the caller).
inline CommandResult run_allan(const std::string& args) {
    const std::string out = scratch_path("cli.out"), err = scratch_path("cli.err");
    const std::string cmd = std::string("'") + ALLAN_EXECUTABLE + "' " + args + " >'" + out + "' 2>'" + err + "'";
    const int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
}

/// The command fails as docs/design.md §2 asks: a non-zero status, nothing on stdout, and on stderr exactly one
/// line, "allan: …", that contains `fragment` (what is wrong, or where).
inline void expect_one_line_failure(const std::string& args, const std::string& fragment) {
    const CommandResult r = run_allan(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_EQ(r.out, "") << args;
    ASSERT_FALSE(r.err.empty()) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": not one line: " << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << args << ": not one line: " << r.err;
    EXPECT_EQ(r.err.rfind("allan: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << args << ": " << r.err;
}

}  // namespace allan::test
