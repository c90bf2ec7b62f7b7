// art_gallery: the fewest vertex guards that see the AGPLIB polygon
// rand-20-1 (20 vertices), exactly; then the same with a scanner range limit.
// Run as a test: exits non-zero unless the guard numbers are the proven ones
// (3: brute force over all vertex subsets in tests/geometry/art_gallery.geo.cpp)
// and the guards' visibility regions cover the polygon exactly.
#include <scanplan/gallery.hpp>
#include <scanplan/survey_io/agplib.hpp>

#include <cstdio>
#include <iterator>
#include <string>
#include <vector>

namespace g = scanplan::geometry;

int main() {
    const scanplan::io::agp_polygon in = scanplan::io::read_agplib(SCANPLAN_EXAMPLE_DATA "/agp/agplib_rand-20-1.pol");
    const g::polygon& P = in.polygon;

    scanplan::gallery::art_gallery_options opt; // vertex candidates, unlimited range
    const scanplan::gallery::art_gallery_result r = scanplan::gallery::solve_art_gallery(P, opt);

    std::printf("rand-20-1: %zu vertices, area %g; %s, %zu guards (bound %g):", P.outer.size(), g::area(P),
                std::string(scanplan::to_string(r.status)).c_str(), r.guards.size(), r.bound);
    for (int k : r.guards) std::printf(" (%g, %g)", r.candidates[k].x, r.candidates[k].y);
    std::printf("\n%d iterations, %d exact checks, %zu witnesses, greedy start %d guards, %lld nodes, %.3f s\n",
                r.iterations, r.checks, r.witnesses.size(), r.greedy_guards, static_cast<long long>(r.nodes), r.seconds);

    // Check the answer on its own: P minus the union of the guards' regions is empty.
    const auto vis = scanplan::gallery::art_gallery_visibility(P, r.candidates, opt);
    g::exact_polygon_set rest(g::to_exact(P)), seen;
    for (int k : r.guards)
        for (const auto& region : vis[k]) seen.join(region);
    rest.difference(seen);
    const bool covered = rest.is_empty();
    std::printf("union of the guards' visibility polygons == P: %s\n", covered ? "yes" : "NO");

    // A scanner that reaches only 3 units: more guards, and also grid points as candidates.
    opt.max_range = 3;
    opt.grid_spacing = 1;
    const auto limited = scanplan::gallery::solve_art_gallery(P, opt);
    std::printf("range 3, vertices + unit grid (%zu candidates): %s, %zu guards\n", limited.candidates.size(),
                std::string(scanplan::to_string(limited.status)).c_str(), limited.guards.size());

    const bool ok = r.status == scanplan::termination::optimal && r.guards.size() == 3 && covered &&
                    limited.status == scanplan::termination::optimal && limited.guards.size() >= 3;
    return ok ? 0 : 1;
}
