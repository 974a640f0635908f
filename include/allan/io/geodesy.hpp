#pragma once
/// @file
/// WGS84 geodesy for the GNSS error series (compiled, target allan::io), by GeographicLib (Karney):
/// geodetic ↔ ECEF, and a local East/North/Up frame about a reference point.

#include <array>

namespace allan::io {

/// Latitude [deg], longitude [deg], ellipsoidal height [m] (WGS84).
struct Geodetic {
    double lat = 0, lon = 0, h = 0;
};

/// Earth-centred, Earth-fixed x, y, z [m] (WGS84).
struct Ecef {
    double x = 0, y = 0, z = 0;
};

Ecef to_ecef(const Geodetic& p);
Geodetic to_geodetic(const Ecef& p);

/// The local tangent frame at a reference point: east, north, up [m] of any point from the reference.
/// A point's ENU is the rotation of its ECEF difference from the origin, R(origin)ᵀ·(X − X₀), so only the
/// origin needs geodesy; the difference form keeps every digit of points close to it.
class EnuFrame {
public:
    /// @throws allan::invalid_argument for a latitude beyond ±90° or a non-finite coordinate.
    explicit EnuFrame(const Geodetic& origin);
    ~EnuFrame();
    EnuFrame(EnuFrame&&) noexcept;
    EnuFrame& operator=(EnuFrame&&) noexcept;

    const Geodetic& origin() const { return origin_; }
    Ecef origin_ecef() const;
    /// East, north, up [m] of p from the origin.
    std::array<double, 3> enu(const Ecef& p) const;
    /// The point at east, north, up [m] from the origin.
    Ecef ecef(const std::array<double, 3>& enu) const;
    /// East, north, up [m] of the point whose ECEF coordinates exceed the origin's by `d` [m]: R(origin)ᵀ·d.
    std::array<double, 3> enu_of_difference(const std::array<double, 3>& d) const {
        const auto& r = rotation_;
        return {r[0] * d[0] + r[3] * d[1] + r[6] * d[2], r[1] * d[0] + r[4] * d[1] + r[7] * d[2],
                r[2] * d[0] + r[5] * d[1] + r[8] * d[2]};
    }
    /// The ECEF difference [m] from the origin of the point at east, north, up `enu` [m]: R(origin)·enu.
    std::array<double, 3> difference_of_enu(const std::array<double, 3>& enu) const {
        const auto& r = rotation_;
        return {r[0] * enu[0] + r[1] * enu[1] + r[2] * enu[2], r[3] * enu[0] + r[4] * enu[1] + r[5] * enu[2],
                r[6] * enu[0] + r[7] * enu[1] + r[8] * enu[2]};
    }

private:
    Geodetic origin_;
    Ecef origin_ecef_;
    std::array<double, 9> rotation_{};  // row-major R: ECEF = R·ENU (GeographicLib's Geocentric M)
};

}  // namespace allan::io
