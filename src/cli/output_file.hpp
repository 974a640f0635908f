#pragma once
// Outputs that never harm an input (DESIGN §2): no output may be the same file as an input (device and
// inode, so symlinks and hard links count) or as another output; each is written to a temporary file in
// its own folder and renamed over its path only once complete, so a failed run leaves the old file.

#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace allan::cli {

/// A file a command reads or writes, with the option that names it: {"--input", "run.pos"}.
struct FileArgument {
    std::string option;
    std::string path;
};

/// Throws invalid_argument, naming both options and paths, when an output is the same file as an input,
/// or two outputs are one path or one file. Empty paths and "-" (a standard stream) are passed over; an
/// output that does not exist yet is fine (unless another output names the same path).
void require_distinct_files(const std::vector<FileArgument>& inputs, const std::vector<FileArgument>& outputs);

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

}  // namespace allan::cli
