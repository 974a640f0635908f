#pragma once
// Internal to allan::io: the whole text of a file (public, allan/io/file_text.hpp), and the checks every
// reader shares.

#include <allan/io/file_text.hpp>

#include <string>
#include <string_view>

namespace allan::io::detail {

/// Throws parse_error naming the line of the first NUL byte: the readers take text, not binary files.
void require_text(std::string_view text, const std::string& source);

}  // namespace allan::io::detail
