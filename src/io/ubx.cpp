#include <allan/error.hpp>
#include <allan/io/geodesy.hpp>
#include <allan/io/ubx.hpp>

#include "file_text.hpp"
#include "skip_counts.hpp"
#include "ubx_frame.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace allan::io {
namespace {

using detail::count_skip;
using detail::Dropped;

constexpr double kWeek = 604800.0;
constexpr std::int64_t kHalfWeekMs = 302400000;

// The position messages, most precise first (the order of the file comment).
enum Source : std::size_t { hpposllh, hpposecef, pvt, posllh, sol, posecef, kSources };
constexpr const char* kFormat[kSources] = {"ubx-nav-hpposllh", "ubx-nav-hpposecef", "ubx-nav-pvt",
                                           "ubx-nav-posllh",   "ubx-nav-sol",       "ubx-nav-posecef"};
constexpr const char* kName[kSources] = {"NAV-HPPOSLLH", "NAV-HPPOSECEF", "NAV-PVT", "NAV-POSLLH", "NAV-SOL", "NAV-POSECEF"};
constexpr unsigned char kId[kSources] = {0x14, 0x13, 0x07, 0x02, 0x06, 0x01};
constexpr std::size_t kMinLength[kSources] = {36, 28, 84, 28, 52, 20};  // NAV-PVT: 84 before protocol 15, 92 since
constexpr unsigned char kNavClass = 0x01, kTimeGpsId = 0x20;
constexpr std::size_t kTimeGpsLength = 16;

bool is_geodetic(std::size_t s) { return s == hpposllh || s == pvt || s == posllh; }

// Little-endian fields of a payload.
std::uint32_t u4(const unsigned char* p) {
    return std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[3]} << 24);
}
std::int32_t i4(const unsigned char* p) { return static_cast<std::int32_t>(u4(p)); }
std::int16_t i2(const unsigned char* p) { return static_cast<std::int16_t>(static_cast<std::uint16_t>(p[0] | (p[1] << 8))); }
std::int8_t i1(const unsigned char* p) { return static_cast<std::int8_t>(p[0]); }

std::optional<std::size_t> position_source(unsigned char cls, unsigned char id) {
    if (cls != kNavClass) return std::nullopt;
    for (std::size_t s = 0; s < kSources; ++s)
        if (kId[s] == id) return s;
    return std::nullopt;
}

struct Position {
    bool have = false;
    double a = 0, b = 0, c = 0;  // lat [deg], lon [deg], h [m] for geodetic sources, else x, y, z [m]
};

// What the frames of one navigation epoch (one iTOW) say.
struct Epoch {
    std::uint32_t itow = 0;
    std::int64_t offset = 0;  // of its first frame
    std::array<Position, kSources> positions;
    bool have_status = false, status_from_pvt = false, fix_ok = false;
    int quality = 0, satellites = 0;
};

// A GPS week known at an iTOW, and where the frame that said so is.
struct WeekAnchor {
    std::int64_t offset;
    std::uint32_t itow;
    int week;
};

struct Kept {
    std::uint32_t itow;
    std::int64_t offset;
    std::size_t source;
    Position position;
    int quality, satellites;
};

class Reader {
public:
    Reader(std::string_view bytes, const std::string& source) : bytes_(bytes), source_(source) {
        out_.path = source;
        out_.time_system = TimeSystem::gpst;
    }

    SolutionFile run() {
        scan();
        flush();
        finish();
        return std::move(out_);
    }

private:
    [[noreturn]] void fail(std::int64_t offset, const std::string& what) const {
        throw parse_error(source_, 0, 0, "byte " + std::to_string(offset + 1) + ": " + what);
    }

    void scan() {
        const std::size_t n = bytes_.size();
        std::size_t pos = 0;
        bool damaged = false;  // the bytes that follow belong to a frame that was skipped
        while (pos < n) {
            if (detail::is_ubx_sync(bytes_, pos)) {
                const bool complete = pos + detail::kUbxOverhead <= n &&
                                      detail::ubx_payload_length(bytes_, pos) <= n - pos - detail::kUbxOverhead;
                if (!complete || !detail::ubx_checksum_ok(bytes_, pos, detail::ubx_payload_length(bytes_, pos))) {
                    count_skip(out_, complete ? "UBX frames with a bad checksum" : "truncated UBX frames", Dropped::yes);
                    pos += 2;
                    damaged = true;
                    continue;
                }
                const std::size_t length = detail::ubx_payload_length(bytes_, pos);
                frame(pos, length);
                pos += length + detail::kUbxOverhead;
                damaged = false;
                continue;
            }
            std::size_t next = pos + 1;
            while (next < n && !detail::is_ubx_sync(bytes_, next)) ++next;
            between(bytes_.substr(pos, next - pos), damaged);
            damaged = false;
            pos = next;
        }
    }

    // Bytes between frames, line by line: NMEA sentences and other data, counted. After a skipped frame,
    // its first line is taken to be that frame's.
    void between(std::string_view run, bool damaged) {
        for (std::size_t start = 0; start < run.size();) {
            std::size_t end = run.find('\n', start);
            if (end == std::string_view::npos) end = run.size();
            std::string_view line = run.substr(start, end - start);
            start = end + 1;
            if (damaged) {
                damaged = false;
                continue;
            }
            while (!line.empty() && (line.front() == ' ' || line.front() == '\t' || line.front() == '\r')) line.remove_prefix(1);
            while (!line.empty() && (line.back() == ' ' || line.back() == '\t' || line.back() == '\r')) line.remove_suffix(1);
            if (line.empty()) continue;
            if (line.front() == '$' && line.size() > 6) {
                count_skip(out_, "NMEA sentences", Dropped::no);
                const std::string_view type = line.substr(3, 4);
                if (type == "GGA," || type == "GNS,") ++nmea_positions_;
            } else {
                count_skip(out_, "runs of other data", Dropped::no);
            }
        }
    }

    // One complete frame with a correct checksum at `pos`.
    void frame(std::size_t pos, std::size_t length) {
        const auto cls = static_cast<unsigned char>(bytes_[pos + 2]);
        const auto id = static_cast<unsigned char>(bytes_[pos + 3]);
        const auto* p = reinterpret_cast<const unsigned char*>(bytes_.data() + pos + 6);
        const auto offset = static_cast<std::int64_t>(pos);
        if (cls == kNavClass && id == kTimeGpsId) {
            if (length < kTimeGpsLength) fail(offset, "NAV-TIMEGPS frame of " + std::to_string(length) + " bytes, 16 expected");
            if (p[11] & 0x02) anchors_.push_back({offset, u4(p), i2(p + 8)});  // valid.weekValid
            return;
        }
        const std::optional<std::size_t> s = position_source(cls, id);
        if (s && length == 0) {  // a poll request (a host's command, logged by u-center and others)
            count_skip(out_, "UBX polls", Dropped::no);
            return;
        }
        if (!s) {
            count_skip(out_, "other UBX frames", Dropped::no);
            return;
        }
        if (length < kMinLength[*s])
            fail(offset, std::string(kName[*s]) + " frame of " + std::to_string(length) + " bytes, at least " +
                             std::to_string(kMinLength[*s]) + " expected");
        const std::uint32_t itow = (*s == hpposllh || *s == hpposecef) ? u4(p + 4) : u4(p);
        if (!current_ || current_->itow != itow) {
            flush();
            current_ = Epoch{};
            current_->itow = itow;
            current_->offset = offset;
        }
        read_position(*current_, *s, p, length, offset);
    }

    void read_position(Epoch& e, std::size_t s, const unsigned char* p, std::size_t length, std::int64_t offset) {
        Position& pos = e.positions[s];
        switch (s) {
            case hpposllh:  // lon, lat 1e-7 deg + lonHp, latHp 1e-9 deg; height mm + heightHp 0.1 mm
                pos = {(p[3] & 0x01) == 0, i4(p + 12) * 1e-7 + i1(p + 25) * 1e-9, i4(p + 8) * 1e-7 + i1(p + 24) * 1e-9,
                       i4(p + 16) * 1e-3 + i1(p + 26) * 1e-4};
                break;
            case hpposecef:  // x, y, z cm + xHp, yHp, zHp 0.1 mm
                pos = {(p[23] & 0x01) == 0, i4(p + 8) * 1e-2 + i1(p + 20) * 1e-4, i4(p + 12) * 1e-2 + i1(p + 21) * 1e-4,
                       i4(p + 16) * 1e-2 + i1(p + 22) * 1e-4};
                break;
            case pvt: {
                const bool invalid_llh = length >= 80 && (p[78] & 0x01);  // flags3.invalidLlh
                pos = {!invalid_llh, i4(p + 28) * 1e-7, i4(p + 24) * 1e-7, i4(p + 32) * 1e-3};
                set_status(e, true, p[20], p[21], p[23]);
                pvt_week(p, offset);
                break;
            }
            case posllh: pos = {true, i4(p + 8) * 1e-7, i4(p + 4) * 1e-7, i4(p + 12) * 1e-3}; break;
            case sol:
                pos = {true, i4(p + 12) * 1e-2, i4(p + 16) * 1e-2, i4(p + 20) * 1e-2};
                set_status(e, false, p[10], static_cast<unsigned char>(p[11] & 0x03), p[47]);  // no carrSoln bits
                if (p[11] & 0x04) anchors_.push_back({offset, u4(p), i2(p + 8)});  // flags.wknSet
                break;
            case posecef: pos = {true, i4(p + 4) * 1e-2, i4(p + 8) * 1e-2, i4(p + 12) * 1e-2}; break;
            default: break;
        }
    }

    // Fix type and flags (bit 0 gnssFixOK, bit 1 diffSoln, bits 6-7 carrSoln) → RTKLIB-like quality.
    static void set_status(Epoch& e, bool from_pvt, unsigned fix_type, unsigned flags, unsigned satellites) {
        if (e.status_from_pvt && !from_pvt) return;  // NAV-PVT's flags say more (carrSoln)
        e.have_status = true;
        e.status_from_pvt = from_pvt;
        e.fix_ok = (flags & 0x01) != 0 && fix_type >= 2 && fix_type <= 4;
        const unsigned carrier = (flags >> 6) & 0x03;
        e.quality = carrier == 2 ? 1 : carrier == 1 ? 2 : (flags & 0x02) ? 4 : 5;
        e.satellites = static_cast<int>(satellites);
    }

    // The week from NAV-PVT's UTC date and time (valid bits validDate, validTime), when it is a real date.
    void pvt_week(const unsigned char* p, std::int64_t offset) {
        if ((p[11] & 0x03) != 0x03) return;
        const int year = p[4] | (p[5] << 8), month = p[6], day = p[7], hour = p[8], minute = p[9], second = p[10];
        if (year < 1980 || year > 2099 || month < 1 || month > 12 || day < 1 || day > 31 || hour > 23 || minute > 59 || second > 60)
            return;
        const double utc = seconds_since_gps_epoch(year, month, day, hour, minute, second);
        const double week = std::round((utc - u4(p) * 1e-3) / kWeek);
        pvt_anchors_.push_back({offset, u4(p), static_cast<int>(week)});
    }

    // The epoch so far becomes a kept one (its best valid position), or is counted as without a fix.
    void flush() {
        if (!current_) return;
        const Epoch& e = *current_;
        current_.reset();
        std::size_t best = kSources;
        for (std::size_t s = 0; s < kSources && best == kSources; ++s)
            if (e.positions[s].have) best = s;
        if ((e.have_status && !e.fix_ok) || best == kSources) {
            count_skip(out_, "epochs without a fix", Dropped::yes);
            return;
        }
        const Position& p = e.positions[best];
        if (is_geodetic(best) && (!(std::abs(p.a) <= 90.0) || !(std::abs(p.b) <= 180.0)))
            fail(e.offset, std::string(kName[best]) + " position out of range: latitude " + std::to_string(p.a) +
                               ", longitude " + std::to_string(p.b));
        kept_.push_back({e.itow, e.offset, best, p, e.have_status ? e.quality : 0, e.satellites});
    }

    // The week of an epoch at `itow` and `offset`, from the latest anchor before it (else the first).
    static int week_of(std::uint32_t itow, std::int64_t offset, const std::vector<WeekAnchor>& anchors) {
        const WeekAnchor* a = &anchors.front();
        for (const WeekAnchor& x : anchors) {
            if (x.offset > offset) break;
            a = &x;
        }
        const std::int64_t d = static_cast<std::int64_t>(itow) - static_cast<std::int64_t>(a->itow);
        return a->week + (d < -kHalfWeekMs ? 1 : d > kHalfWeekMs ? -1 : 0);
    }

    void finish() {
        if (kept_.empty()) {
            const std::string summary = skipped_summary(out_);
            const std::string why = summary.empty() ? "" : " (skipped: " + summary + ")";
            if (out_.skipped == 0)
                throw parse_error(source_, 0, 0,
                                  "no UBX position frame (NAV-PVT, NAV-HPPOSLLH, NAV-HPPOSECEF, NAV-SOL, NAV-POSECEF or "
                                  "NAV-POSLLH)" + why);
            throw parse_error(source_, 0, 0, "no UBX epoch with a fix" + why);
        }
        const std::vector<WeekAnchor>& anchors = anchors_.empty() ? pvt_anchors_ : anchors_;
        if (anchors.empty())
            fail(kept_.front().offset,
                 "UBX positions without a GPS week: no NAV-SOL or NAV-TIMEGPS week, and no NAV-PVT with a valid UTC date");

        std::size_t best = kSources;
        for (const Kept& k : kept_) best = std::min(best, k.source);
        out_.format = kFormat[best];
        out_.source_format = SolutionFormat::ubx;
        out_.kind = is_geodetic(best) ? PositionKind::geodetic : PositionKind::ecef;
        std::array<std::int64_t, kSources> from{};
        for (const Kept& k : kept_) {
            ++from[k.source];
            SolutionEpoch e;
            e.time = week_of(k.itow, k.offset, anchors) * kWeek + k.itow * 1e-3;
            Position p = k.position;
            if (is_geodetic(k.source) && !is_geodetic(best)) {
                const Ecef x = to_ecef(Geodetic{p.a, p.b, p.c});
                p = {true, x.x, x.y, x.z};
            } else if (!is_geodetic(k.source) && is_geodetic(best)) {
                const Geodetic g = to_geodetic(Ecef{p.a, p.b, p.c});
                p = {true, g.lat, g.lon, g.h};
            }
            e.a = p.a;
            e.b = p.b;
            e.c = p.c;
            e.quality = k.quality;
            e.satellites = k.satellites;
            e.line = k.offset + 1;
            out_.epochs.push_back(e);
        }
        for (std::size_t s = best + 1; s < kSources; ++s)
            if (from[s] > 0)
                out_.notes.push_back(std::to_string(from[s]) + " epoch(s) have no " + kName[best] + " frame: their positions are " +
                                     kName[s] + "'s, which are less precise");
        if (nmea_positions_ > 0)
            out_.notes.push_back("the file also holds " + std::to_string(nmea_positions_) +
                                 " NMEA GGA/GNS sentence(s): the UBX positions are used (--format nmea reads the NMEA)");
        if (anchors_.empty())
            out_.notes.push_back("no NAV-SOL or NAV-TIMEGPS week: GPS weeks are from the NAV-PVT UTC dates");
    }

    std::string_view bytes_;
    const std::string& source_;
    SolutionFile out_;
    std::optional<Epoch> current_;
    std::vector<Kept> kept_;
    std::vector<WeekAnchor> anchors_, pvt_anchors_;
    std::int64_t nmea_positions_ = 0;
};

}  // namespace

SolutionFile parse_ubx(const std::string& bytes, const std::string& source) { return Reader(bytes, source).run(); }

SolutionFile read_ubx(const std::string& path) { return parse_ubx(read_file_text(path), path); }

// The message classes of the u-blox 8 / M8 and F9 protocols (NAV, RXM, INF, ACK, CFG, UPD, MON, AID, TIM,
// ESF, MGA, LOG, SEC, HNR): a checksum that happens to match in other binary data rarely has one.
bool is_ubx_class(unsigned char cls) {
    static constexpr unsigned char kClasses[] = {0x01, 0x02, 0x04, 0x05, 0x06, 0x09, 0x0A, 0x0B, 0x0D, 0x10, 0x13, 0x21, 0x27, 0x28};
    for (const unsigned char c : kClasses)
        if (c == cls) return true;
    return false;
}

bool has_ubx_frame(std::string_view bytes) {
    for (std::size_t at = bytes.find('\xB5'); at != std::string_view::npos; at = bytes.find('\xB5', at + 1))
        if (detail::ubx_frame_at(bytes, at) != 0 && is_ubx_class(static_cast<unsigned char>(bytes[at + 2]))) return true;
    return false;
}

bool has_ubx_positions(std::string_view bytes) {
    for (std::size_t at = bytes.find('\xB5'); at != std::string_view::npos;) {
        const std::size_t length = detail::ubx_frame_at(bytes, at);
        if (length == 0) {
            at = bytes.find('\xB5', at + 1);
            continue;
        }
        if (position_source(static_cast<unsigned char>(bytes[at + 2]), static_cast<unsigned char>(bytes[at + 3]))) return true;
        at = bytes.find('\xB5', at + length);
    }
    return false;
}

}  // namespace allan::io
