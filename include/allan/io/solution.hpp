#pragma once
/// @file
/// A positioning solution file as the readers return it (compiled, target allan::io): one epoch per
/// solution, in the file's own position form (geodetic, ECEF or local e/n/u) and time system. The
/// readers keep what the file says; gridding, the reference point and the ENU errors come after
/// (gnss_errors.hpp).

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace allan::io {

/// How the positions of a file are given.
enum class PositionKind {
    geodetic,  ///< a = latitude [deg], b = longitude [deg], c = ellipsoidal height [m] (WGS84)
    ecef,      ///< a, b, c = x, y, z [m] (WGS84 ECEF)
    enu,       ///< a, b, c = east, north, up [m] from a base (RTKLIB e/n/u-baseline, PBO dE/dN/dU)
};

/// Which reader a solution file was read by (SolutionFile::source_format; `format` says it in words, with
/// the UBX message that gave the positions).
enum class SolutionFormat { rtklib_llh, rtklib_xyz, rtklib_enu, nmea, ubx, pbo, table };

/// The time system of the epochs' labels (RTKLIB writes GPST, UTC or JST; NMEA is UTC).
enum class TimeSystem { gpst, utc, jst };

inline const char* to_string(PositionKind k) {
    return k == PositionKind::geodetic ? "geodetic" : k == PositionKind::ecef ? "ecef" : "enu";
}
inline const char* to_string(TimeSystem t) { return t == TimeSystem::gpst ? "GPST" : t == TimeSystem::utc ? "UTC" : "JST"; }

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct SolutionEpoch {
    /// Seconds since 1980-01-06 00:00:00 in the file's time system (GPS week·604800 + time of week for
    /// GPST; the same count on the UTC or JST calendar otherwise).
    double time = 0;
    double a = 0, b = 0, c = 0;  ///< the position, as PositionKind says
    int quality = 0;             ///< RTKLIB Q (1 fix, 2 float, 3 SBAS, 4 DGPS, 5 single, 6 PPP), NMEA GGA quality; 0 if none
    int satellites = 0;          ///< satellites used; 0 if the format has none
    /// Standard deviations [m] as the file gives them, in its own order (RTKLIB: sdn sde sdu sdne sdeu sdun,
    /// or sdx sdy sdz sdxy sdyz sdzx; the off-diagonals are signed square roots of covariances); NaN if absent.
    std::array<double, 6> sd{kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
    std::int64_t line = 0;  ///< 1-based line of the file, for messages (UBX: 1-based byte offset of the epoch's first position frame)
};

/// One reason a reader passed over part of a file, and how many times (SolutionFile::skip_counts).
struct SkipCount {
    std::string reason;  ///< a plural phrase that reads after the count: "comment lines", "bad checksums"
    std::int64_t count = 0;
};

struct SolutionFile {
    std::string path;
    /// "rtklib-llh", "rtklib-xyz", "rtklib-enu", "nmea", "pbo", "table", or "ubx-nav-hpposllh",
    /// "ubx-nav-hpposecef", "ubx-nav-pvt", "ubx-nav-posllh", "ubx-nav-sol", "ubx-nav-posecef" (the UBX
    /// message that gave the positions; notes say when some epochs came from a lower-precision one)
    std::string format;
    SolutionFormat source_format = SolutionFormat::table;  ///< the same, as an enum
    PositionKind kind = PositionKind::geodetic;
    TimeSystem time_system = TimeSystem::gpst;
    std::vector<SolutionEpoch> epochs;
    /// A reference the file itself names (RTKLIB "ref pos", PBO "NEU Reference position"), geodetic
    /// latitude [deg], longitude [deg], ellipsoidal height [m].
    std::optional<std::array<double, 3>> reference_geodetic;
    /// Records that could have held a solution but were dropped on purpose: bad checksums, truncated
    /// sentences or frames, sentences and frames without a fix, repeated epochs. Counted per reason in
    /// skip_counts.
    std::int64_t skipped = 0;
    /// Every reason the reader passed over something, in the order first met: the `skipped` records and
    /// what holds no solution at all (comment lines, other text, binary frames, other sentence types).
    std::vector<SkipCount> skip_counts;
    /// What the reader decided that a user should know, one sentence each (e.g. that NMEA heights are
    /// the altitude because the geoid separation is empty); the command prints them with the header.
    std::vector<std::string> notes;
};

/// skip_counts as one line, "3 comment lines, 120 UBX frames, 2 bad checksums"; empty when nothing was
/// passed over.
inline std::string skipped_summary(const SolutionFile& f) {
    // The reasons are plural ("comment lines", "runs of binary data"): one of them reads in the singular.
    auto singular = [](std::string reason) {
        for (const char* noun : {"lines", "frames", "runs", "checksums", "sentences", "epochs", "polls"}) {
            const std::string word(noun);
            for (std::size_t at = reason.find(word); at != std::string::npos; at = reason.find(word, at + 1)) {
                const std::size_t end = at + word.size();
                if ((at == 0 || reason[at - 1] == ' ') && (end == reason.size() || reason[end] == ' '))
                    return reason.erase(end - 1, 1);
            }
        }
        return reason;
    };
    std::string out;
    for (const SkipCount& s : f.skip_counts) {
        if (!out.empty()) out += ", ";
        out += std::to_string(s.count) + " " + (s.count == 1 ? singular(s.reason) : s.reason);
    }
    return out;
}

/// Seconds since 1980-01-06 00:00:00 of a calendar date and time (proleptic Gregorian, no leap seconds):
/// the time label of an epoch. Throws nothing; the readers check the fields' ranges.
inline double seconds_since_gps_epoch(int year, int month, int day, int hour, int minute, double second) {
    // Days from 1970-01-01 (H. Hinnant's days_from_civil), then shifted to 1980-01-06 (day 3657).
    const int y = year - (month <= 2 ? 1 : 0);
    const int era = (y >= 0 ? y : y - 399) / 400;
    const int yoe = y - era * 400;
    const int doy = (153 * (month + (month > 2 ? -3 : 9)) + 2) / 5 + day - 1;
    const int doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    const long long days = static_cast<long long>(era) * 146097 + doe - 719468 - 3657;
    return static_cast<double>(days) * 86400.0 + hour * 3600.0 + minute * 60.0 + second;
}

}  // namespace allan::io
