// A uniform-grid bucket index over segments (double boxes): the candidates
// that exact predicates then check. Internal to the geometry layer.
#pragma once

#include "../point.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace scanplan::geometry::detail {

class segment_index {
public:
    segment_index() = default;
    /// Each segment goes into every cell its box, widened by `margin`, meets.
    segment_index(const std::vector<std::pair<point, point>>& segs, double cell, double margin)
        : segs_(segs), cell_(cell) {
        for (std::size_t k = 0; k < segs.size(); ++k) {
            const auto [a, b] = segs[k];
            const double m = margin;
            const long i0 = cx(std::min(a.x, b.x) - m), i1 = cx(std::max(a.x, b.x) + m);
            const long j0 = cx(std::min(a.y, b.y) - m), j1 = cx(std::max(a.y, b.y) + m);
            for (long i = i0; i <= i1; ++i)
                for (long j = j0; j <= j1; ++j) cells_[key(i, j)].push_back(static_cast<int>(k));
        }
        stamp_.assign(segs.size(), 0);
    }
    /// Segments whose cell contains p.
    const std::vector<int>& near(point p) const {
        auto it = cells_.find(key(cx(p.x), cx(p.y)));
        return it == cells_.end() ? empty_ : it->second;
    }
    /// Calls f(k) once for every segment in a cell that meets the box.
    template <class F>
    void for_box(double x0, double y0, double x1, double y1, F&& f) const {
        ++tick_;
        if (tick_ == 0) std::fill(stamp_.begin(), stamp_.end(), 0), tick_ = 1;
        for (long i = cx(x0); i <= cx(x1); ++i)
            for (long j = cx(y0); j <= cx(y1); ++j) {
                auto it = cells_.find(key(i, j));
                if (it == cells_.end()) continue;
                for (int k : it->second)
                    if (stamp_[k] != tick_) {
                        stamp_[k] = tick_;
                        if (!f(k)) return;
                    }
            }
    }
    const std::pair<point, point>& segment(int k) const { return segs_[k]; }
    double cell() const { return cell_; }

private:
    long cx(double v) const { return static_cast<long>(std::floor(v / cell_)); }
    static std::int64_t key(long i, long j) { return (static_cast<std::int64_t>(i) << 32) ^ static_cast<std::uint32_t>(j); }
    std::vector<std::pair<point, point>> segs_;
    double cell_ = 1;
    std::unordered_map<std::int64_t, std::vector<int>> cells_;
    std::vector<int> empty_;
    mutable std::vector<std::uint32_t> stamp_;
    mutable std::uint32_t tick_ = 0;
};

} // namespace scanplan::geometry::detail

namespace scanplan::geometry::detail {

/// Squared distance between segments a-b and c-d (0 when they cross).
inline double segment_squared_distance(point a, point b, point c, point d) {
    const double o1 = cross(b - a, c - a), o2 = cross(b - a, d - a);
    const double o3 = cross(d - c, a - c), o4 = cross(d - c, b - c);
    if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return 0;
    return std::min({squared_distance(a, c, d), squared_distance(b, c, d), squared_distance(c, a, b),
                     squared_distance(d, a, b)});
}

/// Does the segment a-b keep at least `clear` from every indexed segment?
/// Visits only the cells along a-b (widened by `clear`).
inline bool keeps_clear(const segment_index& idx, point a, point b, double clear) {
    const double c2 = clear * clear;
    const double cell = idx.cell();
    if (a.x > b.x) std::swap(a, b);
    const double x0 = a.x - clear, x1 = b.x + clear;
    bool ok = true;
    const long i0 = static_cast<long>(std::floor(x0 / cell)), i1 = static_cast<long>(std::floor(x1 / cell));
    const double dx = b.x - a.x;
    for (long i = i0; i <= i1 && ok; ++i) {
        // y-range of the segment over the column [i cell, (i+1) cell], widened by clear.
        const double cx0 = std::max(x0, i * cell), cx1 = std::min(x1, (i + 1) * cell);
        double ya, yb;
        if (dx <= 0) {
            ya = std::min(a.y, b.y), yb = std::max(a.y, b.y);
        } else {
            const double t0 = std::clamp((cx0 - a.x) / dx, 0.0, 1.0), t1 = std::clamp((cx1 - a.x) / dx, 0.0, 1.0);
            ya = a.y + t0 * (b.y - a.y), yb = a.y + t1 * (b.y - a.y);
            if (ya > yb) std::swap(ya, yb);
        }
        idx.for_box(cx0, ya - clear, cx1, yb + clear, [&](int k) {
            const auto& [c, d] = idx.segment(k);
            if (segment_squared_distance(a, b, c, d) < c2) ok = false;
            return ok;
        });
    }
    return ok;
}

} // namespace scanplan::geometry::detail
