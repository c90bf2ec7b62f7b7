// Pairwise overlaps of the candidates' scans: wall overlap L_pq (exact, from
// the coverage segments) and floor overlap A_pq (exact spans on raster rows).
#pragma once

#include "detail/floor_raster.hpp"
#include "geometry_tolerances.hpp"
#include "scene_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace scanplan::geometry {

/// Every candidate's range-limited visibility polygon on the floor raster:
/// exact x-spans on the row centre lines (for areas) and, when asked for,
/// cell masks (for the floor faces).
struct floor_masks {
    detail::floor_raster raster;
    std::vector<detail::floor_spans> spans;
    std::vector<detail::floor_mask> masks;
    double cell_area() const { return raster.cell() * raster.cell(); }
};

inline floor_masks rasterize_floor(const polygon& region, const std::vector<point>& candidates,
                                   const std::vector<ring>& visibility, const scene_parameters& par,
                                   const geometry_tolerances& tol = {}, bool with_masks = false) {
    floor_masks out;
    double minx = region.outer.empty() ? 0 : region.outer[0].x, miny = region.outer.empty() ? 0 : region.outer[0].y;
    for (const point& p : region.outer) minx = std::min(minx, p.x), miny = std::min(miny, p.y);
    double maxy = miny;
    for (const point& p : region.outer) maxy = std::max(maxy, p.y);
    out.raster = detail::floor_raster(minx, miny, tol.floor_cell);
    std::vector<double> breaks;
    auto add = [&](const ring& r) {
        for (const point& p : r) breaks.push_back(p.y);
    };
    add(region.outer);
    for (const ring& h : region.holes) add(h);
    for (const point& c : candidates) breaks.push_back(c.y);
    out.raster.set_bands(std::move(breaks), maxy, tol.floor_band);
    out.spans.reserve(candidates.size());
    for (std::size_t k = 0; k < candidates.size(); ++k)
        out.spans.push_back(out.raster.spans(visibility[k], candidates[k], par.min_range, par.max_range));
    if (with_masks)
        for (std::size_t k = 0; k < candidates.size(); ++k)
            out.masks.push_back(out.raster.rasterize(visibility[k], candidates[k], par.min_range, par.max_range));
    return out;
}

/// L_pq and A_pq for every pair p < q with |pq| <= 2 max_range.
inline std::vector<pair_overlap> compute_overlaps(const std::vector<point>& candidates,
                                                  const std::vector<wall_segment>& segments, const floor_masks& floor,
                                                  const scene_parameters& par) {
    const std::size_t n = candidates.size();
    std::vector<double> wall(n * n, 0.0);
    for (const wall_segment& s : segments) {
        const auto& o = s.observers;
        for (std::size_t i = 0; i < o.size(); ++i) {
            double* row = wall.data() + static_cast<std::size_t>(o[i]) * n;
            for (std::size_t j = i + 1; j < o.size(); ++j) row[o[j]] += s.length;
        }
    }
    // Candidates sorted by x for the 2 max_range window.
    std::vector<int> order(n);
    for (std::size_t k = 0; k < n; ++k) order[k] = static_cast<int>(k);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return candidates[a].x < candidates[b].x; });
    const double reach = 2 * par.max_range;
    std::vector<pair_overlap> out;
    for (std::size_t i = 0; i < n; ++i) {
        const int p = order[i];
        for (std::size_t j = i + 1; j < n && candidates[order[j]].x - candidates[p].x <= reach; ++j) {
            const int q = order[j];
            const double d = distance(candidates[p], candidates[q]);
            if (d > reach) continue;
            const int a = std::min(p, q), b = std::max(p, q);
            pair_overlap o;
            o.p = a, o.q = b, o.distance = d;
            o.wall = wall[static_cast<std::size_t>(a) * n + b];
            o.floor = floor.raster.common_area(floor.spans[a], floor.spans[b]);
            out.push_back(o);
        }
    }
    std::sort(out.begin(), out.end(), [](const pair_overlap& x, const pair_overlap& y) {
        return x.p != y.p ? x.p < y.p : x.q < y.q;
    });
    return out;
}

} // namespace scanplan::geometry
