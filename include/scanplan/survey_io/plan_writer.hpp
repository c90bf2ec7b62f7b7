// Plan writer: a scan::plan as the spec's plan GeoJSON FeatureCollection
// (standpoints, route, registration, candidates, uncoverable, conflict, summary),
// in the scene's own coordinates, with an atomic file variant. CGAL-free.
#pragma once

#include <scanplan/core/error.hpp>
#include <scanplan/core/status.hpp>
#include <scanplan/io/detail/atomic_file.hpp>
#include <scanplan/geometry/coverage_tolerance.hpp>
#include <scanplan/geometry/feasible_parameters.hpp>
#include <scanplan/geometry/registrability.hpp>
#include <scanplan/geometry/scene_geometry.hpp>
#include <scanplan/scan/plan.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <concepts>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <ostream>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace scanplan::io {

/// Maps a point of the local metric frame to the scene's own coordinates
/// (`scene::frame.to_scene`). An empty function means the identity.
using to_scene_fn = std::function<std::array<double, 2>(geometry::point)>;

/// Anything with `to_scene(point)` (io::coordinate_frame), or with a `frame`
/// that has one (io::scene): the writers accept those directly, so that this
/// header need not include the (CGAL) scene reader.
template <class F>
concept scene_frame = requires(const F& f, geometry::point p) {
    { f.to_scene(p) } -> std::convertible_to<std::array<double, 2>>;
};
template <class S>
concept scene_with_frame = requires(const S& s) {
    { s.frame } -> scene_frame;
};

template <class S>
    requires scene_frame<S> || scene_with_frame<S>
to_scene_fn to_scene_of(const S& s) {
    if constexpr (scene_with_frame<S>)
        return [&s](geometry::point p) { return std::array<double, 2>(s.frame.to_scene(p)); };
    else
        return [&s](geometry::point p) { return std::array<double, 2>(s.to_scene(p)); };
}

/// The spec's coordinate members of a file written from a scene with frame `f`
/// (io::coordinate_frame, or anything with `crs` and `geographic`): the scene's
/// "crs" unchanged, or "crs_units": "metres" for an unnamed local frame (a
/// lon/lat scene gets neither, RFC 7946). Frames without those members add nothing.
template <class F>
void add_crs_members(nlohmann::json& doc, const F& f) {
    if constexpr (requires { f.crs; f.geographic; }) {
        if (!f.crs.is_null()) doc["crs"] = f.crs;
        else if (!f.geographic) doc["crs_units"] = "metres";
    }
}

/// The frame of an io::scene (its `frame`) or the frame itself.
template <class S>
    requires scene_frame<S> || scene_with_frame<S>
const auto& frame_of(const S& s) {
    if constexpr (scene_with_frame<S>) return s.frame;
    else return s;
}

/// Why an infeasible scene has no plan, from its geometry alone: the
/// components of the registrability graph, the walls the best of them misses,
/// which rule splits the network, and the parameter values of the metric in
/// force at which one component would cover R.
struct infeasibility_diagnosis {
    struct component {
        std::vector<int> candidates; ///< sorted candidate ids
        double wall_length = 0;      ///< length of coverable wall some member observes [m]
        double floor_area = 0;       ///< with observe_floor: area of the floor faces some member sees [m^2]
    };
    std::vector<component> components;  ///< by wall_length, largest first
    std::vector<int> conflict_segments; ///< indices into geometry.segments the best component misses
    double conflict_length = 0;
    std::vector<int> conflict_floor_faces; ///< indices into geometry.floor_faces the best component misses
    double conflict_floor_area = 0;
    bool explained = false;             ///< no component covers R (and holds every fixed point)
    /// The overlap rule is in force, and t * (L_min, A_min), t < 1, makes the scene feasible:
    /// feasible_min_wall_overlap and feasible_min_floor_overlap (summary.feasible_overlaps).
    bool has_feasible_overlaps = false;
    double feasible_min_wall_overlap = 0, feasible_min_floor_overlap = 0;
    /// The search over the thresholds of the metric in force (summary.feasible_parameters).
    geometry::feasible_parameters parameters;
    std::size_t pairs_within_minima = 0; ///< pairs with L_pq >= L_min and A_pq >= A_min (scene parameters)
    std::size_t rejected_by_metric = 0;  ///< of those, the pairs that are not registrability edges
    bool minima_alone_cover = false;     ///< the pairs within the minima would give one component covering R
    std::string reason;                 ///< in words
};

namespace detail {

/// Concatenation without `"literal" + std::string&&` (GCC 12's false -Wrestrict).
inline std::string cat(std::initializer_list<std::string_view> parts) {
    std::string out;
    for (auto p : parts) out.append(p.data(), p.size());
    return out;
}

using geometry::detail::union_find;
using geometry::one_component_covers;

} // namespace detail

/// Diagnoses an infeasible scene (connectivity: redundancy 1) whose
/// registrability graph g.registrability `metric` gave. `explained` is
/// false when one registrability component does cover R; the cause then lies
/// elsewhere (redundancy, routes, limits). With `explained`, the search for
/// feasible values runs over the thresholds the metric declares
/// (geometry::search_feasible_parameters), with the metric in force.
template <geometry::registrability_metric Metric>
infeasibility_diagnosis diagnose_infeasible(const geometry::scene_geometry& g, const Metric& metric, int redundancy = 1) {
    infeasibility_diagnosis d;
    d.parameters.metric = geometry::metric_name(metric);
    const std::size_t n = g.candidates.size();
    std::vector<std::pair<int, int>> edges;
    for (const auto& e : g.registrability) edges.emplace_back(e.p, e.q);
    detail::union_find uf(n);
    for (const auto& [p, q] : edges) uf.unite(p, q);
    std::vector<int> index(n, -1);
    for (std::size_t c = 0; c < n; ++c) {
        const int r = uf.find(static_cast<int>(c));
        if (index[r] < 0) index[r] = static_cast<int>(d.components.size()), d.components.emplace_back();
        d.components[index[r]].candidates.push_back(static_cast<int>(c));
    }
    auto components_of = [&](const std::vector<int>& observers) { // sorted, each once
        std::vector<int> comps;
        for (int o : observers) comps.push_back(index[uf.find(o)]);
        std::sort(comps.begin(), comps.end());
        comps.erase(std::unique(comps.begin(), comps.end()), comps.end());
        return comps;
    };
    std::vector<std::vector<int>> seen_by(d.components.size()); // per component: segments observed
    for (std::size_t s = 0; s < g.segments.size(); ++s)
        for (int c : components_of(g.segments[s].observers))
            seen_by[c].push_back(static_cast<int>(s)), d.components[c].wall_length += g.segments[s].length;
    std::vector<std::vector<int>> sees_floor(d.components.size()); // per component: floor faces seen
    for (std::size_t f = 0; f < g.floor_faces.size(); ++f)
        for (int c : components_of(g.floor_faces[f].observers))
            sees_floor[c].push_back(static_cast<int>(f)), d.components[c].floor_area += g.floor_faces[f].area;
    std::vector<int> order(d.components.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        const auto &x = d.components[a], &y = d.components[b];
        return x.wall_length != y.wall_length ? x.wall_length > y.wall_length : x.floor_area > y.floor_area;
    });
    if (!order.empty()) {
        std::vector<char> covered(g.segments.size(), 0);
        for (int s : seen_by[order.front()]) covered[s] = 1;
        for (std::size_t s = 0; s < g.segments.size(); ++s)
            if (!covered[s]) d.conflict_segments.push_back(static_cast<int>(s)), d.conflict_length += g.segments[s].length;
        std::vector<char> seen(g.floor_faces.size(), 0);
        for (int f : sees_floor[order.front()]) seen[f] = 1;
        for (std::size_t f = 0; f < g.floor_faces.size(); ++f)
            if (!seen[f]) d.conflict_floor_faces.push_back(static_cast<int>(f)), d.conflict_floor_area += g.floor_faces[f].area;
    }
    std::vector<infeasibility_diagnosis::component> sorted;
    for (int c : order) sorted.push_back(std::move(d.components[c]));
    d.components = std::move(sorted);

    // Which rule splits the network: the pairs the overlap minima allow, and those the metric rejects.
    const double L = g.parameters.min_wall_overlap, A = g.parameters.min_floor_overlap;
    {
        std::vector<std::pair<int, int>> registrable = edges, within;
        for (auto& [p, q] : registrable)
            if (p > q) std::swap(p, q);
        std::sort(registrable.begin(), registrable.end());
        for (const auto& o : g.overlaps)
            if (o.wall >= L && o.floor >= A) {
                within.emplace_back(o.p, o.q);
                d.rejected_by_metric += !std::binary_search(registrable.begin(), registrable.end(),
                                                            std::pair<int, int>(std::min(o.p, o.q), std::max(o.p, o.q)));
            }
        d.pairs_within_minima = within.size();
        d.minima_alone_cover = detail::one_component_covers(g, within);
    }

    d.explained = !detail::one_component_covers(g, edges);
    if (!d.explained) {
        d.reason = detail::cat({"one registrability component covers every coverable wall",
                                g.floor_faces.empty() ? "" : " and floor face",
                                "; the plan is infeasible for another reason (redundancy, fixed standpoints or travel)"});
        d.parameters.note = "the registrability graph is not the cause: no parameter of the metric to suggest";
        return d;
    }
    char metres[32], floor[96] = "", minima[160];
    std::snprintf(metres, sizeof metres, "%.2f", d.conflict_length);
    if (!d.conflict_floor_faces.empty()) {
        const auto& largest = *std::max_element(d.conflict_floor_faces.begin(), d.conflict_floor_faces.end(), [&](int a, int b) {
            return g.floor_faces[a].area < g.floor_faces[b].area;
        });
        const geometry::point at = g.floor_faces[largest].representative;
        std::snprintf(floor, sizeof floor, " and %.2f m^2 of floor in %zu faces (the largest around x %.2f, y %.2f, local frame)",
                      d.conflict_floor_area, d.conflict_floor_faces.size(), at.x, at.y);
    }
    std::snprintf(minima, sizeof minima, "the overlap minima (L_min %g m, A_min %g m^2) allow %zu of the %zu pairs",
                  L, A, d.pairs_within_minima, g.overlaps.size());
    std::string split;
    if (d.rejected_by_metric == 0)
        split = detail::cat({minima, ", and they split the network"});
    else
        split = detail::cat({minima, d.minima_alone_cover ? " (one component of those would cover)" : " (those alone split the network too)",
                             "; the ", d.parameters.metric, " rule's further test rejects ", std::to_string(d.rejected_by_metric),
                             " of them", d.minima_alone_cover ? ", and that splits the network" : ""});
    d.reason = detail::cat({"no registrability component of the ", std::to_string(n), " candidates observes every wall",
                            g.floor_faces.empty() ? "" : " and floor face",
                            " (and holds every fixed standpoint): the best of ", std::to_string(d.components.size()),
                            " components misses ", metres, " m of wall", floor, "; ", split});

    d.parameters = geometry::search_feasible_parameters(g, metric, redundancy);
    // feasible_overlaps: the overlap rule's own hint, only when it is the rule in force.
    if (d.parameters.found && d.parameters.metric == "overlap" && d.parameters.suggested.size() == 2) {
        d.has_feasible_overlaps = true;
        d.feasible_min_wall_overlap = d.parameters.suggested[0];
        d.feasible_min_floor_overlap = d.parameters.suggested[1];
    }
    return d;
}

/// Diagnoses an infeasible scene under the spec's overlap rule at the scene's L_min and A_min.
inline infeasibility_diagnosis diagnose_infeasible(const geometry::scene_geometry& g, int redundancy = 1) {
    return diagnose_infeasible(g, geometry::overlap_threshold_metric::from(g.parameters), redundancy);
}

/// summary.feasible_parameters: the metric, its thresholds in force, the
/// suggestion (null when none), the thresholds lowered alone, and the note.
inline nlohmann::json feasible_parameters_json(const geometry::feasible_parameters& f) {
    nlohmann::json in_force = nlohmann::json::object(), alone = nlohmann::json::object();
    nlohmann::json suggested = f.found ? nlohmann::json::object() : nlohmann::json(nullptr);
    for (std::size_t i = 0; i < f.in_force.size(); ++i) {
        in_force[f.in_force[i].name] = f.in_force[i].value;
        if (f.found) suggested[f.in_force[i].name] = f.suggested[i];
        alone[f.in_force[i].name] = i < f.alone.size() && f.alone[i] ? nlohmann::json(*f.alone[i]) : nlohmann::json(nullptr);
    }
    return {{"registrability", f.metric},
            {"in_force", std::move(in_force)},
            {"suggested", std::move(suggested)},
            {"scale", f.found ? nlohmann::json(f.scale) : nlohmann::json(nullptr)},
            {"alone", std::move(alone)},
            {"note", f.note}};
}

namespace detail {

inline nlohmann::json position(const to_scene_fn& f, geometry::point p) {
    if (!f) return nlohmann::json::array({p.x, p.y});
    const auto q = f(p);
    return nlohmann::json::array({q[0], q[1]});
}

inline nlohmann::json feature(const nlohmann::json& geometry, nlohmann::json properties) {
    return {{"type", "Feature"}, {"geometry", geometry}, {"properties", std::move(properties)}};
}

/// Where standpoint k of the route stands: its candidate, or its refined position.
inline geometry::point standpoint_position(const scan::plan& p, const geometry::scene_geometry& g, std::size_t k) {
    if (p.refined && k < p.refined->positions.size()) return p.refined->positions[k];
    return g.candidates.at(static_cast<std::size_t>(p.standpoints.at(k)));
}

/// Where the standpoint with candidate id c stands (for registration edges).
inline geometry::point position_of(const scan::plan& p, const geometry::scene_geometry& g, int c) {
    const auto it = std::find(p.standpoints.begin(), p.standpoints.end(), c);
    if (it == p.standpoints.end()) return g.candidates.at(static_cast<std::size_t>(c));
    return standpoint_position(p, g, static_cast<std::size_t>(it - p.standpoints.begin()));
}

/// The route through the standpoints in order along the geodesic paths (the
/// refined legs when refined; a straight leg where no path is known), back
/// to the first when closed.
inline std::vector<geometry::point> route_polyline(const scan::plan& p, const geometry::scene_geometry& g) {
    std::vector<geometry::point> out;
    const auto& sp = p.standpoints;
    if (sp.empty()) return out;
    out.push_back(standpoint_position(p, g, 0));
    const std::size_t legs = p.closed_tour && sp.size() > 1 ? sp.size() : sp.size() - 1;
    const bool routed = g.routes.size() == g.candidates.size() && !g.routes.distance.empty();
    for (std::size_t k = 0; k < legs; ++k) {
        const int a = sp[k], b = sp[(k + 1) % sp.size()];
        std::vector<geometry::point> leg;
        if (p.refined && k < p.refined->legs.size()) leg = p.refined->legs[k];
        else if (routed) leg = g.routes.path(a, b);
        if (leg.size() < 2) leg = {standpoint_position(p, g, k), standpoint_position(p, g, (k + 1) % sp.size())};
        for (std::size_t i = 1; i < leg.size(); ++i)
            if (!(leg[i] == out.back())) out.push_back(leg[i]);
    }
    if (out.size() == 1) out.push_back(out.front()); // one standpoint: a degenerate LineString
    return out;
}

} // namespace detail

/// The top-level "summary" object of the spec (every key, plus `status`;
/// infeasible plans add `reason`, `feasible_overlaps` and `feasible_parameters`).
/// `diagnosis`: that of diagnose_infeasible(g, metric in force); without
/// one, diagnose_infeasible(g) (the overlap rule) is used.
inline nlohmann::json plan_summary(const scan::plan& p, const geometry::scene_geometry& g,
                                   const nlohmann::json& parameters_in_force,
                                   const infeasibility_diagnosis* diagnosis = nullptr) {
    const bool infeasible = p.status == termination::infeasible;
    nlohmann::json s;
    s["method"] = std::string(scan::to_string(p.method));
    s["standpoints"] = infeasible ? 0 : p.standpoints.size();
    s["tour_length"] = infeasible ? 0.0 : p.tour_length;
    s["optimal"] = !infeasible && p.optimal;
    s["gap"] = p.gap;
    s["bound_standpoints"] = p.bound_standpoints;
    s["bound_tour_length"] = p.bound_tour_length;
    s["redundancy"] = p.redundancy;
    s["candidates"] = g.candidates.size();
    s["registrability_edges"] = g.registrability.size();
    s["uncoverable_length"] = g.uncoverable_length;
    {   // the coverable wall the standpoints leave unobserved (< coverage_tolerance per stretch)
        const auto u = infeasible ? geometry::unobserved_stretches{}
                                  : geometry::unobserved(g.segments, g.candidates.size(), p.standpoints);
        s["longest_unobserved"] = u.longest;
        s["unobserved_length"] = u.total;
        s["unobserved_stretches"] = u.count;
    }
    s["time_s"] = p.time_s;
    s["nodes"] = p.nodes;
    s["parameters"] = parameters_in_force.is_null() ? nlohmann::json::object() : parameters_in_force;
    s["status"] = std::string(to_string(p.status));
    s["closed_tour"] = p.closed_tour;
    if (p.refined && !infeasible) s["tour_length_grid"] = p.refined->tour_length_grid;
    if (!p.stages.empty()) { // method auto: which stage produced the plan, and what each ran
        s["stage"] = p.stage;
        nlohmann::json stages = nlohmann::json::array();
        for (const auto& st : p.stages) {
            nlohmann::json j = {{"name", st.name}, {"ran", st.ran}, {"seconds", st.seconds},
                                {"status", std::string(to_string(st.status))}, {"standpoints", st.standpoints},
                                {"tour_length", st.tour_length}, {"produced", st.produced}};
            j["time_limit_s"] = std::isfinite(st.time_limit_s) ? nlohmann::json(st.time_limit_s) : nlohmann::json(nullptr);
            if (!st.note.empty()) j["note"] = st.note;
            stages.push_back(std::move(j));
        }
        s["stages"] = std::move(stages);
    }
    if (infeasible) {
        const auto d = diagnosis ? *diagnosis : diagnose_infeasible(g, p.redundancy);
        s["reason"] = p.reason.empty() ? d.reason : p.reason;
        s["feasible_overlaps"] = d.has_feasible_overlaps
                                     ? nlohmann::json{{"min_wall_overlap", d.feasible_min_wall_overlap},
                                                      {"min_floor_overlap", d.feasible_min_floor_overlap}}
                                     : nlohmann::json(nullptr);
        s["feasible_parameters"] = feasible_parameters_json(d.parameters);
    } else if (!p.reason.empty()) {
        s["reason"] = p.reason;
    }
    return s;
}

/// The plan as the spec's GeoJSON FeatureCollection (a JSON value);
/// `diagnosis` as for plan_summary.
inline nlohmann::json plan_geojson(const scan::plan& p, const geometry::scene_geometry& g, const to_scene_fn& to_scene,
                                   const nlohmann::json& parameters_in_force,
                                   const infeasibility_diagnosis* diagnosis = nullptr) {
    using nlohmann::json;
    const bool infeasible = p.status == termination::infeasible;
    auto pos = [&](geometry::point q) { return detail::position(to_scene, q); };
    json features = json::array();
    infeasibility_diagnosis d;
    if (infeasible) d = diagnosis ? *diagnosis : diagnose_infeasible(g);
    if (!infeasible) {
        for (std::size_t k = 0; k < p.standpoints.size(); ++k) {
            const int c = p.standpoints[k];
            const bool fixed = std::find(g.fixed.begin(), g.fixed.end(), c) != g.fixed.end();
            json props = {{"role", "standpoint"}, {"id", c}, {"order", k}, {"fixed", fixed}};
            if (p.refined) props["refined"] = k < p.refined->moved.size() && p.refined->moved[k] != 0;
            features.push_back(detail::feature({{"type", "Point"}, {"coordinates", pos(detail::standpoint_position(p, g, k))}},
                                               std::move(props)));
        }
        if (!p.standpoints.empty()) {
            json line = json::array();
            for (const auto& q : detail::route_polyline(p, g)) line.push_back(pos(q));
            features.push_back(detail::feature({{"type", "LineString"}, {"coordinates", std::move(line)}},
                                               {{"role", "route"}, {"length", p.tour_length}, {"closed", p.closed_tour}}));
        }
        for (const auto& l : p.registration)
            features.push_back(detail::feature(
                {{"type", "LineString"}, {"coordinates", json::array({pos(detail::position_of(p, g, l.a)), pos(detail::position_of(p, g, l.b))})}},
                {{"role", "registration"}, {"a", l.a}, {"b", l.b}, {"wall_overlap", l.wall_overlap}, {"floor_overlap", l.floor_overlap}}));
    }
    {
        json pts = json::array();
        for (const auto& c : g.candidates) pts.push_back(pos(c));
        features.push_back(detail::feature({{"type", "MultiPoint"}, {"coordinates", std::move(pts)}},
                                           {{"role", "candidate"}, {"count", g.candidates.size()}}));
    }
    if (!g.uncoverable.empty() || !g.dropped_walls.empty()) {
        json lines = json::array();
        for (const auto& s : g.uncoverable) lines.push_back(json::array({pos(s.a), pos(s.b)}));
        for (const auto& [a, b] : g.dropped_walls) lines.push_back(json::array({pos(a), pos(b)}));
        features.push_back(detail::feature({{"type", "MultiLineString"}, {"coordinates", std::move(lines)}},
                                           {{"role", "uncoverable"}, {"length", g.uncoverable_length}}));
    }
    if (infeasible) {
        json lines = json::array(), comps = json::array();
        for (int s : d.conflict_segments) lines.push_back(json::array({pos(g.segments[s].a), pos(g.segments[s].b)}));
        for (const auto& c : d.components) comps.push_back({{"candidates", c.candidates}, {"wall_length", c.wall_length}});
        features.push_back(detail::feature({{"type", "MultiLineString"}, {"coordinates", std::move(lines)}},
                                           {{"role", "conflict"}, {"length", d.conflict_length}, {"components", std::move(comps)}}));
    }
    return {{"type", "FeatureCollection"}, {"features", std::move(features)},
            {"summary", plan_summary(p, g, parameters_in_force, infeasible ? &d : nullptr)}};
}

/// Writes the plan FeatureCollection (one line of JSON and a newline).
inline void write_plan_geojson(std::ostream& os, const scan::plan& p, const geometry::scene_geometry& g,
                               const to_scene_fn& to_scene, const nlohmann::json& parameters_in_force,
                               const infeasibility_diagnosis* diagnosis = nullptr) {
    os << plan_geojson(p, g, to_scene, parameters_in_force, diagnosis).dump() << '\n';
}

/// Same, with the coordinates through `scn.frame.to_scene` (io::scene) or
/// `scn.to_scene` (io::coordinate_frame).
template <class S>
    requires scene_frame<S> || scene_with_frame<S>
void write_plan_geojson(std::ostream& os, const scan::plan& p, const geometry::scene_geometry& g, const S& scn,
                        const nlohmann::json& parameters_in_force, const infeasibility_diagnosis* diagnosis = nullptr) {
    nlohmann::json doc = plan_geojson(p, g, to_scene_of(scn), parameters_in_force, diagnosis);
    add_crs_members(doc, frame_of(scn));
    os << doc.dump() << '\n';
}

/// write_plan_geojson to `path` (via `path.tmp` and an atomic rename).
/// Throws scanplan::io_error("plan.write") on failure; no partial file is left.
inline void write_plan_file(const std::string& path, const scan::plan& p, const geometry::scene_geometry& g,
                            const to_scene_fn& to_scene, const nlohmann::json& parameters_in_force,
                            const infeasibility_diagnosis* diagnosis = nullptr) {
    const std::string text = plan_geojson(p, g, to_scene, parameters_in_force, diagnosis).dump() + "\n";
    detail::write_file_atomically(path, "plan.write", [&](std::ostream& os) { os << text; });
}

template <class S>
    requires scene_frame<S> || scene_with_frame<S>
void write_plan_file(const std::string& path, const scan::plan& p, const geometry::scene_geometry& g, const S& scn,
                     const nlohmann::json& parameters_in_force, const infeasibility_diagnosis* diagnosis = nullptr) {
    nlohmann::json doc = plan_geojson(p, g, to_scene_of(scn), parameters_in_force, diagnosis);
    add_crs_members(doc, frame_of(scn));
    const std::string text = doc.dump() + "\n";
    detail::write_file_atomically(path, "plan.write", [&](std::ostream& os) { os << text; });
}

} // namespace scanplan::io
