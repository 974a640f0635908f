#include <allan/error.hpp>
#include <allan/io/geodesy.hpp>

#include <GeographicLib/Geocentric.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace allan::io {

Ecef to_ecef(const Geodetic& p) {
    Ecef e;
    GeographicLib::Geocentric::WGS84().Forward(p.lat, p.lon, p.h, e.x, e.y, e.z);
    return e;
}

Geodetic to_geodetic(const Ecef& p) {
    Geodetic g;
    GeographicLib::Geocentric::WGS84().Reverse(p.x, p.y, p.z, g.lat, g.lon, g.h);
    return g;
}

EnuFrame::EnuFrame(const Geodetic& origin) : origin_(origin) {
    if (!(std::isfinite(origin.lat) && std::isfinite(origin.lon) && std::isfinite(origin.h)) || std::abs(origin.lat) > 90)
        throw invalid_argument("reference point: latitude must lie in [-90, 90] and every coordinate be finite, got " +
                               std::to_string(origin.lat) + ", " + std::to_string(origin.lon) + ", " +
                               std::to_string(origin.h));
    // The rotation GeographicLib's LocalCartesian applies (Karney, GeographicLib Geocentric::Forward's M).
    std::vector<double> m(9);
    GeographicLib::Geocentric::WGS84().Forward(origin.lat, origin.lon, origin.h, origin_ecef_.x, origin_ecef_.y, origin_ecef_.z, m);
    std::copy(m.begin(), m.end(), rotation_.begin());
}

EnuFrame::~EnuFrame() = default;
EnuFrame::EnuFrame(EnuFrame&&) noexcept = default;
EnuFrame& EnuFrame::operator=(EnuFrame&&) noexcept = default;

Ecef EnuFrame::origin_ecef() const { return origin_ecef_; }

std::array<double, 3> EnuFrame::enu(const Ecef& p) const {
    return enu_of_difference({p.x - origin_ecef_.x, p.y - origin_ecef_.y, p.z - origin_ecef_.z});
}

Ecef EnuFrame::ecef(const std::array<double, 3>& enu) const {
    const std::array<double, 3> d = difference_of_enu(enu);
    return {origin_ecef_.x + d[0], origin_ecef_.y + d[1], origin_ecef_.z + d[2]};
}

}  // namespace allan::io
