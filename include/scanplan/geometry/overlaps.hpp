// Pairwise overlaps of the candidates' scans: wall overlap L_pq (exact, from
// the coverage segments) and floor overlap A_pq (exact, Green's theorem on V(p) ∩ V(q)).
#pragma once

#include "detail/floor_overlap.hpp"
#include "detail/progress.hpp"
#include "detail/run_on_threads.hpp"
#include "geometry_tolerances.hpp"
#include "scene_geometry.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

namespace scanplan::geometry {

/// Every candidate's V(p) as the oriented boundary pieces of the exact floor overlap.
inline std::vector<detail::floor_region> floor_regions(const std::vector<point>& candidates, const std::vector<ring>& visibility,
                                                       const scene_parameters& par) {
    std::vector<detail::floor_region> out;
    out.reserve(candidates.size());
    for (std::size_t k = 0; k < candidates.size(); ++k)
        out.push_back(detail::make_floor_region(candidates[k], visibility[k], par.min_range, par.max_range));
    return out;
}

/// L_pq and A_pq (exact, `detail::floor_overlap`) for every pair p < q with
/// |pq| <= 2 max_range, on up to `threads` threads (0: all hardware threads).
inline std::vector<pair_overlap> compute_overlaps(const std::vector<point>& candidates,
                                                  const std::vector<wall_segment>& segments,
                                                  const std::vector<detail::floor_region>& floor, const scene_parameters& par,
                                                  const geometry_tolerances& tol = {}, unsigned threads = 0,
                                                  const std::atomic<bool>* stop = nullptr,
                                                  detail::progress_meter* progress = nullptr) {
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
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    threads = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(threads, n / 16 + 1)));
    std::vector<std::vector<pair_overlap>> part(threads);
    std::atomic<std::size_t> next{0};
    auto work = [&](unsigned t) {
        for (;;) {
            const std::size_t i = next.fetch_add(1, std::memory_order_relaxed);
            if (i >= n || (stop && stop->load(std::memory_order_relaxed))) break; // a stop leaves the pairs partial
            const int p = order[i];
            for (std::size_t j = i + 1; j < n && candidates[order[j]].x - candidates[p].x <= reach; ++j) {
                const int q = order[j];
                const double d = distance(candidates[p], candidates[q]);
                if (d > reach) continue;
                const int a = std::min(p, q), b = std::max(p, q);
                pair_overlap o;
                o.p = a, o.q = b, o.distance = d;
                o.wall = wall[static_cast<std::size_t>(a) * n + b];
                o.floor = detail::floor_overlap(floor[a], floor[b], tol.floor_boundary);
                part[t].push_back(o);
            }
            if (progress) progress->tick();
        }
    };
    detail::run_on_threads(threads, work);
    std::vector<pair_overlap> out;
    for (auto& v : part) out.insert(out.end(), v.begin(), v.end());
    std::sort(out.begin(), out.end(), [](const pair_overlap& x, const pair_overlap& y) {
        return x.p != y.p ? x.p < y.p : x.q < y.q;
    });
    return out;
}

} // namespace scanplan::geometry
