// Floor faces for `observe_floor`: the faces of the exact arrangement of the
// range-limited visibility regions V(p), one representative point each.
#pragma once

#include "detail/floor_arrangement.hpp"
#include "detail/run_on_threads.hpp"
#include "geometry_tolerances.hpp"
#include "scene_geometry.hpp"
#include "visibility.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <thread>
#include <unordered_map>
#include <vector>

namespace scanplan::geometry {

struct floor_face_stats {
    std::size_t seen_faces = 0; ///< faces of the arrangement seen by some candidate
    std::size_t kept_faces = 0; ///< of those, the ones whose row is not implied by a neighbour's
};

/// The floor faces of the arrangement of the regions V(p) = vis(p) ∩
/// {min_range <= |x - p| <= max_range} in P (bounded by `walls`), exact:
/// CGAL's circle-segment arrangement over the exact visibility polygons. Every point of a face is
/// seen by the same candidates. A face whose observers include all of a
/// neighbouring face's is left out: covering the neighbour covers it. Kept
/// faces with the same observers are one `floor_face` (areas summed, the
/// largest face's interior point as representative). Sorted by representative.
inline std::vector<floor_face> compute_floor_faces(const std::vector<wall>& walls, const std::vector<point>& candidates,
                                                   const scene_parameters& par, const geometry_tolerances& tol = {},
                                                   unsigned threads = 0, const std::atomic<bool>* stop = nullptr,
                                                   floor_face_stats* stats = nullptr) {
    namespace fa = detail::floor_arrangement;
    const std::size_t n = candidates.size();
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    threads = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(threads, n / 8 + 1)));
    std::vector<std::vector<fa::x_curve>> part(threads);
    std::atomic<std::size_t> next{0};
    if (n == 0 || walls.empty()) return {};
    const double cell = visibility_cell(walls, tol);
    detail::run_on_threads(threads, [&](unsigned t) {
        const visibility_engine engine(walls, cell, tol);
        for (;;) {
            const std::size_t k = next.fetch_add(1, std::memory_order_relaxed);
            if (k >= n || (stop && stop->load(std::memory_order_relaxed))) break;
            const exact_point c = to_exact(candidates[k]);
            fa::region_boundary(engine.compute_exact(c), c, par.min_range, par.max_range, static_cast<int>(k), part[t]);
        }
    });
    std::vector<fa::x_curve> curves;
    for (auto& p : part) {
        curves.insert(curves.end(), std::make_move_iterator(p.begin()), std::make_move_iterator(p.end()));
        p.clear();
    }
    if (stop && stop->load(std::memory_order_relaxed)) return {};
    std::size_t seen_faces = 0;
    std::vector<fa::face> faces = fa::needed_faces(curves, n, seen_faces, stop);

    // Kept faces grouped by their observer sets (exact comparison after a hash).
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> by_hash;
    std::vector<floor_face> out;
    std::vector<double> largest;
    std::vector<const fa::bitset*> set_of;
    for (const fa::face& f : faces) {
        std::uint64_t h = 0x9e3779b97f4a7c15ULL;
        for (std::uint64_t w : f.seen.words) h = (h ^ w) * 0x100000001b3ULL + (h >> 29);
        auto& bucket = by_hash[h];
        std::size_t group = out.size();
        for (std::size_t g : bucket)
            if (*set_of[g] == f.seen) group = g;
        if (group == out.size()) {
            bucket.push_back(group);
            set_of.push_back(&f.seen);
            floor_face ff;
            for (std::size_t k = 0; k < n; ++k)
                if (f.seen.test(static_cast<int>(k))) ff.observers.push_back(static_cast<int>(k));
            out.push_back(std::move(ff));
            largest.push_back(-1);
        }
        out[group].area += f.area;
        if (f.area > largest[group]) largest[group] = f.area, out[group].representative = f.inside;
    }
    if (stats) stats->seen_faces = seen_faces, stats->kept_faces = faces.size();
    std::sort(out.begin(), out.end(), [](const floor_face& a, const floor_face& b) {
        return a.representative.y != b.representative.y ? a.representative.y < b.representative.y
                                                         : a.representative.x < b.representative.x;
    });
    return out;
}

} // namespace scanplan::geometry
