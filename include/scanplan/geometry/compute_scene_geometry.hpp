// The geometry pipeline: scene description in, scene_geometry out (P,
// candidates, visibility, coverage segments, overlaps, registrability, routes).
#pragma once

#include "candidate_grid.hpp"
#include "coverage_segments.hpp"
#include "floor_faces.hpp"
#include "geometry_tolerances.hpp"
#include "overlaps.hpp"
#include "registrability.hpp"
#include "routing.hpp"
#include "scene_geometry.hpp"
#include "scene_region.hpp"
#include "visibility.hpp"

#include <scanplan/core/log.hpp>

#include <atomic>
#include <chrono>

namespace scanplan::geometry {

struct geometry_options {
    geometry_tolerances tol;
    unsigned threads = 0;   ///< visibility and overlap threads (0: all hardware threads)
    bool routes = true;     ///< compute the geodesic distance matrix
    logger log;             ///< warnings, and progress: a line per stage, and the share done of the long ones
    double progress_interval_s = 2.0; ///< least time between two progress lines of one stage
    const std::atomic<bool>* stop = nullptr; ///< checked between stages, and between candidates in visibility and overlaps
};

template <registrability_metric Metric>
scene_geometry compute_scene_geometry(const scene_description& scene, const geometry_options& opt, const Metric& metric) {
    using clock = std::chrono::steady_clock;
    auto since = [](clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); };
    const auto start = clock::now();
    validate(scene.parameters);
    const scene_parameters& par = scene.parameters;
    scene_geometry g;
    g.parameters = par;
    auto stopped = [&] {
        if (opt.stop && opt.stop->load(std::memory_order_relaxed)) g.interrupted = true;
        return g.interrupted;
    };
    const int stages = 6 + (par.observe_floor ? 1 : 0) + (opt.routes ? 1 : 0);
    int stage = 0;
    auto ended = [&](const char* name) { // the closing line of a stage without units of work
        detail::progress_meter(opt.log, ++stage, stages, name, 0, "", 0).finish();
    };
    auto t = clock::now();
    scene_region r = build_scene_region(scene);
    g.region = r.region, g.candidate_region = r.candidate_region, g.restricted = r.restricted, g.dropped = r.dropped;
    g.walls = r.walls, g.dropped_walls = r.dropped_walls, g.warnings = r.warnings;
    g.seconds.polygon = since(t);
    ended("polygon");

    if (stopped()) return g;
    t = clock::now();
    candidate_set cs = make_candidates(scene, r, par, opt.tol);
    g.candidates = cs.points, g.fixed = cs.fixed;
    g.warnings.insert(g.warnings.end(), cs.warnings.begin(), cs.warnings.end());
    g.seconds.candidates = since(t);
    ended("candidates");

    if (stopped()) return g;
    t = clock::now();
    {
        detail::progress_meter m(opt.log, ++stage, stages, "visibility", g.candidates.size(), "candidates", opt.progress_interval_s);
        compute_visibility(g.walls, g.candidates, par, g.visibility, g.observed, opt.threads, opt.tol, opt.stop, &m);
        m.finish();
    }
    g.seconds.visibility = since(t);

    if (stopped()) return g;
    t = clock::now();
    coverage_result cov = compute_coverage(g.walls, g.observed, opt.tol);
    g.segments = std::move(cov.segments), g.uncoverable = std::move(cov.uncoverable);
    g.wall_length = cov.wall_length, g.coverable_length = cov.coverable_length, g.uncoverable_length = cov.uncoverable_length;
    for (const auto& [a, b] : g.dropped_walls) {
        g.wall_length += distance(a, b);
        g.uncoverable_length += distance(a, b);
    }
    g.seconds.segments = since(t);
    ended("segments");

    if (stopped()) return g;
    t = clock::now();
    {
        detail::progress_meter m(opt.log, ++stage, stages, "overlaps", g.candidates.size(), "candidates", opt.progress_interval_s);
        g.overlaps = compute_overlaps(g.candidates, g.segments, floor_regions(g.candidates, g.visibility, par), par, opt.tol,
                                      opt.threads, opt.stop, &m);
        m.finish();
    }
    g.seconds.overlaps = since(t);
    if (stopped()) return g;

    t = clock::now();
    g.registrability = registrability_graph(g, metric);
    g.seconds.registrability = since(t);
    ended("registrability");

    if (par.observe_floor && !stopped()) {
        t = clock::now();
        floor_face_stats stats;
        g.floor_faces = compute_floor_faces(g.walls, g.candidates, par, opt.tol, {opt.threads, opt.stop}, &stats);
        g.floor_arrangement_faces = stats.seen_faces, g.floor_strips = stats.strips;
        g.seconds.floor = since(t);
        ended("floor");
    }
    if (stopped()) return g;
    if (opt.routes) {
        t = clock::now();
        g.routes = compute_routes(g.candidate_region, g.candidates, par.clearance, opt.tol);
        g.seconds.routing = since(t);
        ended("routing");
    }
    g.seconds.total = since(start);
    for (const auto& w : g.warnings) opt.log(log_level::info, "warning: " + w);
    return g;
}

inline scene_geometry compute_scene_geometry(const scene_description& scene, const geometry_options& opt = {}) {
    return compute_scene_geometry(scene, opt, overlap_threshold_metric::from(scene.parameters));
}

} // namespace scanplan::geometry
