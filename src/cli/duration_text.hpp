#pragma once
// A length of time as the tables and messages write it: "45 s", "7.5 min", "38 h", "3 days".

#include <cstdio>
#include <string>

namespace allan::cli {

/// Seconds under 120 as seconds, then minutes, hours (under 48 h) or days; `decimals` digits after the point
/// for the minutes, twice as many for hours and days (a log's length: "7.5 min", "2.00 h"), 0 for an estimate
/// ("about 38 h").
inline std::string duration_text(double seconds, int decimals = 0) {
    char text[64];
    if (seconds < 120)
        std::snprintf(text, sizeof text, "%.0f s", seconds);
    else if (seconds < 7200)
        std::snprintf(text, sizeof text, "%.*f min", decimals, seconds / 60);
    else if (seconds < 172800)
        std::snprintf(text, sizeof text, "%.*f h", 2 * decimals, seconds / 3600);
    else
        std::snprintf(text, sizeof text, "%.*f days", 2 * decimals, seconds / 86400);
    return text;
}

}  // namespace allan::cli
