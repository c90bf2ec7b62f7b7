// Filling a plan from chosen standpoints in route order: the geodesic route
// length and the registration network (every registrable chosen pair).
#pragma once

#include "../../geometry/scene_geometry.hpp"
#include "../plan.hpp"

#include <algorithm>
#include <vector>

namespace scanplan::scan::detail {

/// Route length over the standpoints in order (closing the loop when closed).
inline double route_length(const geometry::scene_geometry& g, const std::vector<int>& order, bool closed) {
    double length = 0.0;
    for (std::size_t s = 0; s + 1 < order.size(); ++s) length += g.routes(order[s], order[s + 1]);
    if (closed && order.size() > 1) length += g.routes(order.back(), order.front());
    return length;
}

/// Sets standpoints, tour_length and registration from a route order.
inline void set_route(plan& out, const geometry::scene_geometry& g, std::vector<int> order) {
    out.standpoints = std::move(order);
    out.tour_length = route_length(g, out.standpoints, out.closed_tour);
    std::vector<char> on(g.candidates.size(), 0);
    for (int v : out.standpoints) on[v] = 1;
    out.registration.clear();
    for (const auto& e : g.registrability)
        if (on[e.p] && on[e.q])
            out.registration.push_back({std::min(e.p, e.q), std::max(e.p, e.q), e.wall_overlap, e.floor_overlap});
}

/// The registrability edges as pairs (a < b).
inline std::vector<std::pair<int, int>> registration_pairs(const geometry::scene_geometry& g) {
    std::vector<std::pair<int, int>> edges;
    edges.reserve(g.registrability.size());
    for (const auto& e : g.registrability) edges.emplace_back(std::min(e.p, e.q), std::max(e.p, e.q));
    return edges;
}

} // namespace scanplan::scan::detail
