#pragma once
/// @file
/// Files written whole or not at all (docs/design.md §2, never harm an input; compiled, target allan::io): the
/// text goes to a temporary file beside the path and is renamed over it only once complete, so a failed
/// run leaves the old file. The command and write_svg (report/svg_plot.hpp) write through it.

#include <cstdio>
#include <string>
#include <string_view>

namespace allan::io {

/// A file written whole or not at all: the text goes to a temporary file beside the path (the target of
/// a symlink), which commit() renames over it; destroyed uncommitted (an exception on the way), the
/// temporary file is removed and the path keeps what it held. A new file gets the mode 0666 less the
/// umask, as std::ofstream would give it; a replaced one keeps its own mode.
class OutputFile {
public:
    /// Creates the temporary file. Throws invalid_argument ("PATH: cannot create a file in its folder: REASON").
    explicit OutputFile(const std::string& path);
    ~OutputFile();
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;

    /// Appends to the temporary file; a failure is reported by commit().
    void write(std::string_view text);

    /// Closes the temporary file and renames it over the path. Throws invalid_argument
    /// ("PATH: cannot write: REASON", "PATH: cannot replace: REASON"), leaving the path as it was.
    void commit();

private:
    std::string path_;       // as given, for messages
    std::string target_;     // the file to replace: the path, or the file its symlink points to
    std::string temporary_;  // beside target_
    std::FILE* file_ = nullptr;
    bool committed_ = false;
};

/// Writes `text` to `path` through an OutputFile.
void write_output(const std::string& path, std::string_view text);

}  // namespace allan::io
