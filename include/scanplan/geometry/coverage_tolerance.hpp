// Coverage tolerance (spec: coverage_tolerance t): the wall coverage rows when every unobserved
// stretch of a wall may be shorter than t, and the unobserved stretches of a chosen set. CGAL-free.
#pragma once

#include "geometry_tolerances.hpp"
#include "scene_geometry.hpp"

#include <algorithm>
#include <numeric>
#include <vector>

namespace scanplan::geometry {

/// The coverable segments (indices into `segments`) grouped into runs: the
/// segments of one wall in order along it, where each starts where the one
/// before it ends (a gap of at least `join` metres, an uncoverable part or a
/// wall end, starts a new run). Unobserved stretches never reach across runs.
inline std::vector<std::vector<int>> coverable_runs(const std::vector<wall_segment>& segments,
                                                    double join = geometry_tolerances{}.length) {
    std::vector<int> order(segments.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return segments[a].wall != segments[b].wall ? segments[a].wall < segments[b].wall : segments[a].t0 < segments[b].t0;
    });
    std::vector<std::vector<int>> runs;
    for (std::size_t k = 0; k < order.size(); ++k) {
        const wall_segment& s = segments[order[k]];
        const bool joins = k > 0 && segments[order[k - 1]].wall == s.wall && s.t0 - segments[order[k - 1]].t1 < join;
        if (!joins) runs.emplace_back();
        runs.back().push_back(order[k]);
    }
    return runs;
}

/// The wall rows at tolerance t (unreduced, sorted observer lists). t <= 0: one
/// row per segment, its observers (the exact rule, in segment order). t > 0: per
/// run, for each segment i the window that starts at its start and is t long
/// meets segments i..j (j the first with length(i..j) >= t); its row is the union
/// of their observers (leaving all of i..j unobserved leaves a stretch >= t).
/// Windows that reach past the run's end give no row: a whole run shorter than
/// t may stay unobserved. Windows starting inside a segment meet a superset of
/// the segments of the window starting at that segment's start (or reach past
/// the end), so these rows imply all others.
inline std::vector<std::vector<int>> tolerance_rows(const std::vector<wall_segment>& segments, double t,
                                                    double join = geometry_tolerances{}.length) {
    std::vector<std::vector<int>> rows;
    if (!(t > 0)) {
        rows.reserve(segments.size());
        for (const auto& s : segments) rows.push_back(s.observers);
        return rows;
    }
    for (const auto& run : coverable_runs(segments, join)) {
        // start[k]: distance along the run to the start of its k-th segment (lengths, so
        // joined gaps below `join` do not count).
        std::vector<double> start(run.size() + 1, 0.0);
        for (std::size_t k = 0; k < run.size(); ++k) start[k + 1] = start[k] + segments[run[k]].length;
        std::size_t j = 0;
        for (std::size_t i = 0; i < run.size(); ++i) {
            j = std::max(j, i);
            // A stretch within `join` of t counts as t long (not shorter: not allowed).
            while (j < run.size() && start[j + 1] - start[i] < t - join) ++j;
            if (j == run.size()) break; // this and every later window reach past the run's end
            std::vector<int> row;
            for (std::size_t k = i; k <= j; ++k) {
                const auto& o = segments[run[k]].observers;
                row.insert(row.end(), o.begin(), o.end());
            }
            std::sort(row.begin(), row.end());
            row.erase(std::unique(row.begin(), row.end()), row.end());
            rows.push_back(std::move(row));
        }
    }
    return rows;
}

/// The coverable wall that a set of standpoints leaves unobserved.
struct unobserved_stretches {
    double longest = 0; ///< [m] the longest run of consecutive unobserved segments
    double total = 0;   ///< [m] all unobserved coverable wall
    int count = 0;      ///< number of stretches
};

/// Unobserved stretches of the coverable segments for the candidates with
/// chosen[c] != 0 (uncoverable parts are not counted and end a stretch).
inline unobserved_stretches unobserved(const std::vector<wall_segment>& segments, const std::vector<char>& chosen,
                                       double join = geometry_tolerances{}.length) {
    unobserved_stretches out;
    auto seen = [&](const wall_segment& s) {
        return std::any_of(s.observers.begin(), s.observers.end(), [&](int c) {
            return c >= 0 && static_cast<std::size_t>(c) < chosen.size() && chosen[c] != 0;
        });
    };
    for (const auto& run : coverable_runs(segments, join)) {
        double stretch = 0;
        auto close = [&] {
            if (stretch > 0) out.longest = std::max(out.longest, stretch), out.total += stretch, ++out.count;
            stretch = 0;
        };
        for (int s : run) {
            if (seen(segments[s])) close();
            else stretch += segments[s].length;
        }
        close();
    }
    return out;
}

/// Same, for a list of standpoint ids among n candidates.
inline unobserved_stretches unobserved(const std::vector<wall_segment>& segments, std::size_t n,
                                       const std::vector<int>& standpoints, double join = geometry_tolerances{}.length) {
    std::vector<char> chosen(n, 0);
    for (int c : standpoints)
        if (c >= 0 && static_cast<std::size_t>(c) < n) chosen[c] = 1;
    return unobserved(segments, chosen, join);
}

} // namespace scanplan::geometry
