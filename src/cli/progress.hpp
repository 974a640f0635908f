#pragma once
// A one-line progress report on stderr, shown only when stderr is a terminal (so pipes, logs and tests
// see nothing extra). Each update rewrites the line; the destructor clears it.

#include <unistd.h>

#include <cstdio>
#include <string>
#include <utility>

namespace allan::cli {

class Progress {
public:
    explicit Progress(std::string command) : command_(std::move(command)), shown_(isatty(STDERR_FILENO) == 1) {}
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;
    ~Progress() { clear(); }

    /// Replaces the line with "COMMAND: WHAT".
    void update(const std::string& what) {
        if (!shown_) return;
        std::fprintf(stderr, "\r\033[K%s: %s", command_.c_str(), what.c_str());
        std::fflush(stderr);
        written_ = true;
    }

    /// Erases the line; call it before printing results, so they don't start after the progress text.
    void clear() {
        if (shown_ && written_) std::fprintf(stderr, "\r\033[K");
        written_ = false;
    }

private:
    std::string command_;
    bool shown_;
    bool written_ = false;
};

}  // namespace allan::cli
