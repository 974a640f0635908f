#include "file_text.hpp"

#include <allan/error.hpp>

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>

#include <sys/stat.h>
#include <unistd.h>

namespace allan::io {

std::string read_file_text(const std::string& path_or_dash) {
    const bool standard_input = path_or_dash == "-";
    const std::string path = standard_input ? "standard input" : path_or_dash;
    errno = 0;
    // zlib reads plain bytes through unchanged, so standard input may be gzip'd too; gzclose closes the dup.
    gzFile opened = standard_input ? gzdopen(dup(STDIN_FILENO), "rb") : gzopen(path.c_str(), "rb");
    std::unique_ptr<gzFile_s, int (*)(gzFile)> file(opened, gzclose);
    if (!file) throw parse_error(path, 0, 0, std::string("cannot open: ") + (errno ? std::strerror(errno) : "gzopen failed"));
    // Read straight into the string (zlib copies a plain file's large reads without its own buffer), sized
    // from the file's length: one pass over the bytes, not a copy per 64 KiB and a regrowth per doubling.
    struct stat info {};
    const bool sized = !standard_input && stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode);
    std::string text;
    text.resize(std::max<std::size_t>(sized ? static_cast<std::size_t>(info.st_size) + 1 : 0, std::size_t{1} << 16));
    std::size_t filled = 0;
    for (;;) {
        if (filled == text.size()) text.resize(2 * text.size());  // a .gz file, standard input, or a growing file
        constexpr std::size_t most = std::size_t{1} << 30;         // gzread takes an unsigned count
        const int got = gzread(file.get(), &text[filled], static_cast<unsigned>(std::min(text.size() - filled, most)));
        if (got < 0) {
            int code = 0;
            throw parse_error(path, 0, 0, std::string("cannot read: ") + gzerror(file.get(), &code));
        }
        if (got == 0) break;
        filled += static_cast<std::size_t>(got);
    }
    text.resize(filled);
    return text;
}

namespace detail {

void require_text(std::string_view text, const std::string& source) {
    const std::size_t nul = text.find('\0');
    if (nul == std::string_view::npos) return;
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
    throw parse_error(source, line, 0, "binary data (a NUL byte): not a text file");
}

}  // namespace detail

}  // namespace allan::io
