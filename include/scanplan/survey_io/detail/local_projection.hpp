// Longitude/latitude to a local metric frame and back: a spherical oblique
// stereographic projection centred on the scene (scale error ~1e-5 at 0.5 deg).
#pragma once

#include <cmath>
#include <numbers>
#include <utility>

namespace scanplan::io::detail {

struct stereographic {
    double lon0 = 0, lat0 = 0;        ///< centre [deg]
    double radius = 6371008.8;        ///< mean Earth radius [m]

    std::pair<double, double> forward(double lon, double lat) const {
        const double d = std::numbers::pi / 180;
        const double f = lat * d, f0 = lat0 * d, dl = (lon - lon0) * d;
        const double k = 2 * radius / (1 + std::sin(f0) * std::sin(f) + std::cos(f0) * std::cos(f) * std::cos(dl));
        return {k * std::cos(f) * std::sin(dl), k * (std::cos(f0) * std::sin(f) - std::sin(f0) * std::cos(f) * std::cos(dl))};
    }
    std::pair<double, double> inverse(double x, double y) const {
        const double d = std::numbers::pi / 180;
        const double f0 = lat0 * d;
        const double rho = std::hypot(x, y);
        if (rho == 0) return {lon0, lat0};
        const double c = 2 * std::atan(rho / (2 * radius));
        const double f = std::asin(std::cos(c) * std::sin(f0) + y * std::sin(c) * std::cos(f0) / rho);
        const double l = std::atan2(x * std::sin(c), rho * std::cos(f0) * std::cos(c) - y * std::sin(f0) * std::sin(c));
        return {lon0 + l / d, f / d};
    }
};

} // namespace scanplan::io::detail
