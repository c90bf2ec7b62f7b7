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
#include <mutex>
#include <thread>
#include <unordered_map>
#include <vector>

namespace scanplan::geometry {

struct floor_face_stats {
    std::size_t seen_faces = 0; ///< faces of the strips' arrangements seen by some candidate
    std::size_t kept_faces = 0; ///< of those, the ones whose row is not implied by a neighbour's
    std::size_t strips = 0;     ///< vertical strips the arrangement was cut into
};

struct floor_face_options {
    unsigned threads = 0;                    ///< region and strip threads (0: all hardware threads)
    const std::atomic<bool>* stop = nullptr; ///< checked between candidates and between strips
    /// Region curves per vertical strip (at least one strip per thread). A
    /// strip's arrangement is built, walked and freed before the next, so
    /// this bounds the memory: CGAL needs about 3 KB per face. With 500 the
    /// shipped scenes of up to 660 candidates peak under 250 MB, delft_oldtown
    /// at 0.7 GB and mlstruct_848 at 1.1 GB (bench/geometry --observe-floor).
    std::size_t strip_curves = 500;
};

/// The floor faces of the arrangement of the regions V(p) = vis(p) ∩
/// {min_range <= |x - p| <= max_range} in P (bounded by `walls`), exact:
/// CGAL's circle-segment arrangement over the exact visibility polygons, cut
/// into vertical strips at exact lines (faces on a cut are split; their
/// pieces keep the face's observers). Every point of a face is seen by the
/// same candidates. A face whose observers include all of a neighbouring
/// face's is left out: covering the neighbour covers it. Kept faces with the
/// same observers are one `floor_face` (areas summed, the largest piece's
/// interior point as representative). Sorted by representative.
inline std::vector<floor_face> compute_floor_faces(const std::vector<wall>& walls, const std::vector<point>& candidates,
                                                   const scene_parameters& par, const geometry_tolerances& tol = {},
                                                   const floor_face_options& opt = {}, floor_face_stats* stats = nullptr) {
    namespace fa = detail::floor_arrangement;
    const std::size_t n = candidates.size();
    if (n == 0 || walls.empty()) return {};
    const std::atomic<bool>* stop = opt.stop;
    const unsigned threads = opt.threads ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
    const unsigned workers = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(threads, n / 8 + 1)));
    auto stopped = [&] { return stop && stop->load(std::memory_order_relaxed); };
    // Each candidate's region boundary.
    std::vector<std::vector<fa::x_curve>> region(n);
    {
        const double cell = visibility_cell(walls, tol);
        std::atomic<std::size_t> next{0};
        detail::run_on_threads(workers, [&](unsigned) {
            const visibility_engine engine(walls, cell, tol);
            for (std::size_t k; (k = next.fetch_add(1, std::memory_order_relaxed)) < n && !stopped();)
                fa::region_boundary(engine.compute_exact(to_exact(candidates[k])), candidates[k], par.min_range,
                                    par.max_range, static_cast<int>(k), region[k]);
        });
    }
    if (stopped()) return {};
    // Strip lines at quantiles of the curves' x (equal curve counts per strip).
    std::vector<double> xs;
    for (const auto& r : region)
        for (const auto& cv : r) xs.push_back(0.5 * (fa::approx(cv.left()).x + fa::approx(cv.right()).x));
    std::sort(xs.begin(), xs.end());
    const std::size_t per_strip = std::max<std::size_t>(1, opt.strip_curves);
    std::size_t strip_count = (xs.size() + per_strip - 1) / per_strip;
    if (xs.size() > 2000) strip_count = std::max<std::size_t>(strip_count, workers);
    strip_count = std::max<std::size_t>(1, std::min<std::size_t>(strip_count, 1024));
    std::vector<double> cuts;
    for (std::size_t s = 1; s < strip_count; ++s) {
        const double c = xs[s * xs.size() / strip_count];
        if (cuts.empty() || c > cuts.back()) cuts.push_back(c);
    }
    xs = {};
    const std::size_t strips = cuts.size() + 1;
    struct split {
        std::vector<std::vector<fa::x_curve>> curves;
        std::vector<std::vector<fa::line_piece>> left, right;
    };
    std::vector<split> part(workers);
    for (auto& p : part) p.curves.resize(strips), p.left.resize(strips), p.right.resize(strips);
    {
        std::atomic<std::size_t> next{0};
        detail::run_on_threads(workers, [&](unsigned t) {
            for (std::size_t k; (k = next.fetch_add(1, std::memory_order_relaxed)) < n && !stopped();) {
                fa::split_region(region[k], cuts, static_cast<int>(k), part[t].curves, part[t].left, part[t].right);
                region[k] = {};
            }
        });
    }
    region = {};
    if (stopped()) return {};
    // Each strip's arrangement, walked for its needed faces.
    std::vector<fa::face> faces;
    std::size_t seen_faces = 0;
    {
        std::mutex m;
        std::atomic<std::size_t> next{0};
        detail::run_on_threads(workers, [&](unsigned) {
            for (std::size_t s; (s = next.fetch_add(1, std::memory_order_relaxed)) < strips && !stopped();) {
                std::vector<fa::x_curve> curves;
                std::vector<fa::line_piece> on_left, on_right;
                for (auto& p : part) {
                    for (auto& cv : p.curves[s]) curves.push_back(std::move(cv));
                    on_left.insert(on_left.end(), p.left[s].begin(), p.left[s].end());
                    on_right.insert(on_right.end(), p.right[s].begin(), p.right[s].end());
                    p.curves[s] = {}, p.left[s] = {}, p.right[s] = {};
                }
                if (s > 0) fa::merge_line_pieces(cuts[s - 1], on_left, curves);
                if (s + 1 < strips) fa::merge_line_pieces(cuts[s], on_right, curves);
                std::size_t seen = 0;
                std::vector<fa::face> got = fa::needed_faces(curves, n, seen, stop);
                std::lock_guard<std::mutex> lock(m);
                seen_faces += seen;
                faces.insert(faces.end(), std::make_move_iterator(got.begin()), std::make_move_iterator(got.end()));
            }
        });
    }
    if (stopped()) return {};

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
    if (stats) stats->seen_faces = seen_faces, stats->kept_faces = faces.size(), stats->strips = strips;
    std::sort(out.begin(), out.end(), [](const floor_face& a, const floor_face& b) {
        return a.representative.y != b.representative.y ? a.representative.y < b.representative.y
                                                         : a.representative.x < b.representative.x;
    });
    return out;
}

} // namespace scanplan::geometry
