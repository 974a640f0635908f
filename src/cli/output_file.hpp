#pragma once
// Outputs that never harm an input (docs/design.md §2): no output may be the same file as an input (device and
// inode, so symlinks and hard links count) or as another output; each is written to a temporary file in
// its own folder and renamed over its path only once complete, so a failed run leaves the old file.

#include <allan/io/output_file.hpp>

#include <string>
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

/// Outputs are written through io::OutputFile (allan/io/output_file.hpp).
using io::OutputFile;
using io::write_output;

}  // namespace allan::cli
