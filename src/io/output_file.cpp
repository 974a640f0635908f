#include <allan/error.hpp>
#include <allan/io/output_file.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace allan::io {
namespace {

namespace fs = std::filesystem;

std::string reason() { return std::strerror(errno); }

// The file that replacing `path` must replace: a symlink's target, so the link keeps pointing at it.
std::string target_of(const std::string& path) {
    std::error_code ec;
    if (fs::is_symlink(fs::symlink_status(path, ec))) {
        const fs::path t = fs::canonical(path, ec);
        if (!ec) return t.string();
    }
    return path;
}

// The mode a new file gets from open(2) with 0666 (std::ofstream's), or the replaced file's own.
mode_t mode_for(const std::string& target) {
    struct stat s {};
    if (::stat(target.c_str(), &s) == 0) return s.st_mode & 07777;
    const mode_t mask = ::umask(0);
    ::umask(mask);
    return 0666 & ~mask;
}

}  // namespace

OutputFile::OutputFile(const std::string& path) : path_(path), target_(target_of(path)) {
    const fs::path target(target_);
    const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::string name = (folder / ("." + target.filename().string() + ".XXXXXX")).string();
    const int fd = ::mkstemp(name.data());
    if (fd < 0) throw invalid_argument(path_ + ": cannot create a file in its folder: " + reason());
    temporary_ = name;
    if (::fchmod(fd, mode_for(target_)) != 0 || !(file_ = ::fdopen(fd, "wb"))) {
        const std::string why = reason();
        ::close(fd);
        ::unlink(temporary_.c_str());
        throw invalid_argument(path_ + ": cannot create a file in its folder: " + why);
    }
}

OutputFile::~OutputFile() {
    if (file_) std::fclose(file_);
    if (!committed_) ::unlink(temporary_.c_str());
}

void OutputFile::write(std::string_view text) {
    if (!text.empty()) std::fwrite(text.data(), 1, text.size(), file_);
}

void OutputFile::commit() {
    errno = 0;
    const bool written = !std::ferror(file_) && std::fflush(file_) == 0;
    const std::string why = errno ? reason() : "write failed";
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!written || !closed) throw invalid_argument(path_ + ": cannot write: " + (written ? reason() : why));
    if (std::rename(temporary_.c_str(), target_.c_str()) != 0) throw invalid_argument(path_ + ": cannot replace: " + reason());
    committed_ = true;
}

void write_output(const std::string& path, std::string_view text) {
    OutputFile file(path);
    file.write(text);
    file.commit();
}

}  // namespace allan::io
