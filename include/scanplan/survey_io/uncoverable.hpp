// The uncoverable-wall diagnosis (`--strict` of inspect and plan): wall parts that no
// candidate observes, named in the scene's own coordinates, as an error.
#pragma once

#include "scene.hpp"

#include <scanplan/core/error.hpp>
#include <scanplan/geometry/scene_geometry.hpp>

#include <cstddef>
#include <cstdio>
#include <string>

namespace scanplan::io {

/// Throws error "scene.uncoverable" when some observed wall cannot be
/// covered; the message lists up to `shown` parts in the scene's coordinates.
inline void require_coverable(const io::scene& scene, const geometry::scene_geometry& g, std::size_t shown = 8) {
    const std::size_t parts = g.uncoverable.size() + g.dropped_walls.size();
    if (parts == 0) return;
    auto at = [&](geometry::point p) {
        const auto xy = scene.frame.to_scene(p);
        char buf[96];
        std::snprintf(buf, sizeof buf, scene.frame.geographic ? "(%.7f, %.7f)" : "(%.3f, %.3f)", xy[0], xy[1]);
        return std::string(buf);
    };
    char head[160];
    std::snprintf(head, sizeof head, "%zu wall part%s (%.2f m) observed by no candidate (--strict):", parts,
                  parts == 1 ? "" : "s", g.uncoverable_length);
    std::string message = scene.file;
    message.append(": ").append(head);
    std::size_t listed = 0;
    for (const geometry::wall_segment& s : g.uncoverable) {
        if (listed == shown) break;
        ++listed;
        const geometry::wall& w = g.walls[static_cast<std::size_t>(s.wall)];
        char len[48];
        std::snprintf(len, sizeof len, ", %.2f m", s.length);
        message.append(listed == 1 ? " " : "; ").append(w.feature >= 0 ? "feature " + std::to_string(w.feature) : std::string("boundary"))
            .append(" from ").append(at(s.a)).append(" to ").append(at(s.b)).append(len);
    }
    for (const auto& [a, b] : g.dropped_walls) {
        if (listed == shown) break;
        ++listed;
        message.append(listed == 1 ? " " : "; ").append("a wall of a piece of P cut off from the rest, from ").append(at(a)).append(" to ").append(at(b));
    }
    if (parts > shown) message.append("; and ").append(std::to_string(parts - shown)).append(" more");
    message.append(" (grow --max-range, --max-incidence or shrink --grid-size, or drop --strict to plan without them)");
    throw invalid_argument("scene.uncoverable", message);
}

} // namespace scanplan::io
