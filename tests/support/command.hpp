#pragma once
// Running the allan command as a user runs it (from a shell), capturing its status, stdout and stderr.

#include "support/scratch.hpp"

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

}  // namespace allan::test
