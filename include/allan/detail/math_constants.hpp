#pragma once
/// @file
/// The library's one π (and ln 2): the double nearest each, as std::numbers gives them in C++20.

namespace allan::detail {

inline constexpr double pi = 3.141592653589793238462643383279502884;
inline constexpr double ln2 = 0.693147180559945309417232121458176568;

}  // namespace allan::detail
