// Internal: what a standpoint off the grid observes, in the pipeline's terms:
// coverage of the wall segments, and the pair observations a registrability metric reads.
#pragma once

#include <scanplan/geometry/overlaps.hpp>
#include <scanplan/geometry/registrability.hpp>
#include <scanplan/geometry/scene_geometry.hpp>

#include <algorithm>
#include <functional>
#include <span>
#include <vector>

namespace scanplan::refine::detail {

struct pair_verdict {
    bool registrable = false;
    double wall = 0, floor = 0; ///< L_pq [m], A_pq [m^2]
};

/// Observations of standpoints at arbitrary positions over one scene_geometry.
class observation_builder {
public:
    explicit observation_builder(const geometry::scene_geometry& g, const geometry::geometry_tolerances& tol = {})
        : g_(g), tol_(tol.length), floor_tol_(tol.floor_boundary), on_wall_(g.walls.size()) {
        for (std::size_t s = 0; s < g.segments.size(); ++s) on_wall_[static_cast<std::size_t>(g.segments[s].wall)].push_back(static_cast<int>(s));
        for (auto& list : on_wall_)
            std::sort(list.begin(), list.end(), [&](int a, int b) { return g.segments[a].t0 < g.segments[b].t0; });
    }

    /// V(p) within the scanner's range, for floor overlaps.
    geometry::detail::floor_region floor_region(geometry::point p, const geometry::ring& vis) const {
        return geometry::detail::make_floor_region(p, vis, g_.parameters.min_range, g_.parameters.max_range);
    }

    /// Does one observed part hold the whole segment?
    bool observes(const std::vector<geometry::wall_part>& parts, const geometry::wall_segment& s) const {
        for (const geometry::wall_part& w : parts)
            if (w.wall == s.wall && w.t0 <= s.t0 + tol_ && w.t1 >= s.t1 - tol_) return true;
        return false;
    }

    /// Do the parts of all lists together hold the whole segment?
    bool observed_together(const std::vector<const std::vector<geometry::wall_part>*>& lists,
                           const geometry::wall_segment& s) const {
        std::vector<std::pair<double, double>> cover;
        for (const auto* parts : lists)
            for (const geometry::wall_part& w : *parts)
                if (w.wall == s.wall && w.t1 > s.t0 && w.t0 < s.t1) cover.emplace_back(w.t0, w.t1);
        std::sort(cover.begin(), cover.end());
        double reached = s.t0;
        for (const auto& [a, b] : cover) {
            if (a > reached + tol_) return false;
            reached = std::max(reached, b);
            if (reached >= s.t1 - tol_) return true;
        }
        return reached >= s.t1 - tol_;
    }

    /// The pair p < q (ids as the pipeline numbers them) observed from the
    /// given positions: shared wall pieces, L_pq, A_pq and the metric's verdict.
    pair_verdict pair(geometry::point p, const std::vector<geometry::wall_part>& p_parts,
                      const geometry::detail::floor_region& p_floor, geometry::point q,
                      const std::vector<geometry::wall_part>& q_parts, const geometry::detail::floor_region& q_floor,
                      int p_id, int q_id, const std::function<bool(const geometry::pair_observations&)>& registrable) const {
        std::vector<geometry::shared_wall> shared;
        double wall = 0;
        std::size_t i = 0, j = 0;
        while (i < p_parts.size() && j < q_parts.size()) {
            const auto& a = p_parts[i];
            const auto& b = q_parts[j];
            if (a.wall != b.wall) {
                (a.wall < b.wall ? i : j) += 1;
                continue;
            }
            const double t0 = std::max(a.t0, b.t0), t1 = std::min(a.t1, b.t1);
            if (t1 - t0 > tol_) {
                shared.push_back(piece(a.wall, t0, t1));
                wall += t1 - t0;
            }
            (a.t1 < b.t1 ? i : j) += 1;
        }
        geometry::pair_overlap o;
        o.p = p_id, o.q = q_id, o.wall = wall, o.distance = geometry::distance(p, q);
        o.floor = o.distance <= 2 * g_.parameters.max_range ? geometry::detail::floor_overlap(p_floor, q_floor, floor_tol_) : 0.0;
        const geometry::pair_observations obs(o, p, q, std::span<const geometry::shared_wall>(shared));
        return {registrable(obs), o.wall, o.floor};
    }

private:
    /// A shared piece [t0, t1] of a wall, with the coverage segments it spans
    /// (first/last -1 when it lies on no coverage segment).
    geometry::shared_wall piece(int wall, double t0, double t1) const {
        geometry::shared_wall s;
        s.wall = wall, s.t0 = t0, s.t1 = t1, s.length = t1 - t0;
        s.normal = geometry::inward_normal(g_.walls[static_cast<std::size_t>(wall)]);
        s.first_segment = s.last_segment = -1;
        for (int id : on_wall_[static_cast<std::size_t>(wall)]) {
            const auto& seg = g_.segments[static_cast<std::size_t>(id)];
            if (seg.t1 <= t0 + tol_ || seg.t0 >= t1 - tol_) continue;
            if (s.first_segment < 0) s.first_segment = id;
            s.last_segment = id;
        }
        return s;
    }

    const geometry::scene_geometry& g_;
    double tol_, floor_tol_;
    std::vector<std::vector<int>> on_wall_;
};

} // namespace scanplan::refine::detail
