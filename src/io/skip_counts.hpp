#pragma once
// Internal to allan::io: counting what a reader passes over (SolutionFile::skip_counts, ::skipped).

#include <allan/io/solution.hpp>

#include <cstdint>
#include <string>

namespace allan::io::detail {

/// Whether something passed over could have held a solution (counted in SolutionFile::skipped too).
enum class Dropped { no, yes };

/// Counts `n` more of `reason` in f.skip_counts (and in f.skipped when `dropped`).
inline void count_skip(SolutionFile& f, const char* reason, Dropped dropped, std::int64_t n = 1) {
    if (dropped == Dropped::yes) f.skipped += n;
    for (SkipCount& s : f.skip_counts)
        if (s.reason == reason) {
            s.count += n;
            return;
        }
    f.skip_counts.push_back({reason, n});
}

}  // namespace allan::io::detail
