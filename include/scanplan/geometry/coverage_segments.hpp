// Critical points and coverage segments: R split into pieces with identical
// visibility sets, one representative each; unobserved pieces are uncoverable.
#pragma once

#include "geometry_tolerances.hpp"
#include "scene_geometry.hpp"

#include <algorithm>
#include <vector>

namespace scanplan::geometry {

struct coverage_result {
    std::vector<wall_segment> segments;    ///< observed by at least one candidate
    std::vector<wall_segment> uncoverable; ///< observed by none
    double wall_length = 0, coverable_length = 0, uncoverable_length = 0;
};

/// Splits every observed wall at the critical points (the ends of the parts
/// in `observed`, merged within tol.length) and lists each piece's observers.
inline coverage_result compute_coverage(const std::vector<wall>& walls,
                                        const std::vector<std::vector<wall_part>>& observed,
                                        const geometry_tolerances& tol = {}) {
    coverage_result out;
    struct event {
        double t;
        int candidate;
        int delta;
    };
    std::vector<std::vector<event>> events(walls.size());
    for (std::size_t c = 0; c < observed.size(); ++c)
        for (const wall_part& p : observed[c]) {
            events[p.wall].push_back({p.t0, static_cast<int>(c), +1});
            events[p.wall].push_back({p.t1, static_cast<int>(c), -1});
        }
    std::vector<int> count(observed.size(), 0);
    std::vector<int> active;
    auto make = [&](int w, double t0, double t1, std::vector<int> obs) {
        const wall& wl = walls[w];
        const point u = (1.0 / wl.length) * (wl.b - wl.a);
        wall_segment s;
        s.wall = w, s.t0 = t0, s.t1 = t1;
        s.a = wl.a + t0 * u, s.b = wl.a + t1 * u;
        s.representative = wl.a + (0.5 * (t0 + t1)) * u;
        s.length = t1 - t0;
        s.observers = std::move(obs);
        return s;
    };
    auto emit = [&](int w, double t0, double t1, std::vector<int> obs) {
        if (t1 - t0 < tol.length) return;
        auto& list = obs.empty() ? out.uncoverable : out.segments;
        // Consecutive pieces of one wall with the same observers are one segment.
        if (!list.empty() && list.back().wall == w && list.back().observers == obs &&
            t0 - list.back().t1 < tol.length) {
            list.back() = make(w, list.back().t0, t1, std::move(obs));
            return;
        }
        list.push_back(make(w, t0, t1, std::move(obs)));
    };
    for (std::size_t w = 0; w < walls.size(); ++w) {
        if (!walls[w].observe) continue;
        const double len = walls[w].length;
        out.wall_length += len;
        auto& ev = events[w];
        std::sort(ev.begin(), ev.end(), [](const event& a, const event& b) { return a.t < b.t; });
        auto sorted_active = [&] {
            std::vector<int> obs = active;
            std::sort(obs.begin(), obs.end());
            return obs;
        };
        double cur = 0; // start of the current piece
        std::size_t k = 0;
        while (k < ev.size()) {
            const double base = std::clamp(ev[k].t, 0.0, len);
            if (base > cur) emit(static_cast<int>(w), cur, base, sorted_active());
            // Events closer than tol.length are one critical point.
            while (k < ev.size() && ev[k].t - base < tol.length) {
                const event& e = ev[k++];
                int& n = count[e.candidate];
                const bool was = n > 0;
                n += e.delta;
                if (!was && n > 0) active.push_back(e.candidate);
                if (was && n <= 0) active.erase(std::find(active.begin(), active.end(), e.candidate));
            }
            cur = std::max(cur, base);
        }
        if (len > cur) emit(static_cast<int>(w), cur, len, sorted_active());
        for (int c : active) count[c] = 0;
        active.clear();
    }
    for (const auto& s : out.segments) out.coverable_length += s.length;
    for (const auto& s : out.uncoverable) out.uncoverable_length += s.length;
    return out;
}

} // namespace scanplan::geometry
