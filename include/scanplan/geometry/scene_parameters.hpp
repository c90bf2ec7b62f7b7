// The scanning and planning parameters of a scene (the spec's table), with
// their defaults and the validation that rejects nonsense values.
#pragma once

#include <scanplan/core/error.hpp>

#include <cmath>
#include <string>

namespace scanplan::geometry {

struct scene_parameters {
    double grid_size = 2.0;          ///< g [m]: spacing of the candidate grid
    double min_range = 1.0;          ///< d_min [m]
    double max_range = 60.0;         ///< d_max [m]
    double max_incidence_deg = 70;   ///< largest beam-to-normal angle [deg]
    double min_wall_overlap = 20.0;  ///< L_min [m]
    double min_floor_overlap = 20.0; ///< A_min [m^2]
    double clearance = 0.5;          ///< epsilon_buff [m]
    bool observe_floor = false;      ///< every floor face must be seen too
    double coverage_tolerance = 0.0; ///< t [m]: unobserved wall stretches shorter than t are allowed (0: exact)
};

/// Empty when the parameters make sense, else the reason (naming the parameter).
inline std::string check(const scene_parameters& p) {
    auto bad = [](const char* name, double v, const char* why) {
        return std::string(name) + " = " + std::to_string(v) + ": " + why;
    };
    const double values[] = {p.grid_size, p.min_range, p.max_range, p.max_incidence_deg,
                             p.min_wall_overlap, p.min_floor_overlap, p.clearance, p.coverage_tolerance};
    const char* names[] = {"grid_size", "min_range", "max_range", "max_incidence_deg",
                           "min_wall_overlap", "min_floor_overlap", "clearance", "coverage_tolerance"};
    for (int k = 0; k < 8; ++k)
        if (!std::isfinite(values[k])) return bad(names[k], values[k], "must be finite");
    if (!(p.grid_size > 0)) return bad("grid_size", p.grid_size, "must be positive");
    if (p.min_range < 0) return bad("min_range", p.min_range, "must not be negative");
    if (!(p.max_range > 0)) return bad("max_range", p.max_range, "must be positive");
    if (p.min_range >= p.max_range) return "min_range must be smaller than max_range";
    if (!(p.max_incidence_deg > 0 && p.max_incidence_deg < 90))
        return bad("max_incidence_deg", p.max_incidence_deg, "must lie in (0, 90)");
    if (p.min_wall_overlap < 0) return bad("min_wall_overlap", p.min_wall_overlap, "must not be negative");
    if (p.min_floor_overlap < 0) return bad("min_floor_overlap", p.min_floor_overlap, "must not be negative");
    if (p.clearance < 0) return bad("clearance", p.clearance, "must not be negative");
    if (p.coverage_tolerance < 0) return bad("coverage_tolerance", p.coverage_tolerance, "must not be negative");
    return {};
}

/// Throws scanplan::invalid_argument("geometry.bad_parameter") on nonsense.
inline void validate(const scene_parameters& p) {
    if (auto why = check(p); !why.empty()) throw invalid_argument("geometry.bad_parameter", why);
}

} // namespace scanplan::geometry
