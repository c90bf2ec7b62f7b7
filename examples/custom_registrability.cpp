// custom_registrability: a user-defined registrability metric plugged into the
// geometry pipeline without touching the library. Two scans register when the
// spec's overlap rule holds AND the standpoints are at most max_distance apart
// (say, the targets' reach). Computes small_office's geometry with it and with
// the default rule, and with the shipped normals rule on the same overlaps.
// Run as a test: exits non-zero unless the custom edges are a subset of the default ones,
// and unless the diagnosis of a reach too short to plan with says it cannot suggest a value.
#include <scanplan/geometry.hpp>
#include <scanplan/survey_io/plan_writer.hpp>
#include <scanplan/survey_io/scene.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace sg = scanplan::geometry;

namespace {

/// The spec's overlap rule plus a maximum distance between the standpoints.
struct overlap_within_reach {
    sg::overlap_threshold_metric overlap; // L_pq >= L_min and A_pq >= A_min
    double max_distance = 8.0;            // [m]

    bool registrable(const sg::pair_observations& o) const {
        return overlap.registrable(o) && sg::distance(o.p_position, o.q_position) <= max_distance;
    }
    /// Prefer strong, short edges: wall overlap discounted by distance.
    double weight(const sg::pair_observations& o) const {
        return o.overlap.wall / (1 + sg::distance(o.p_position, o.q_position));
    }
};
static_assert(sg::registrability_metric<overlap_within_reach>);

std::vector<std::pair<int, int>> edges(const std::vector<sg::registrability_edge>& graph) {
    std::vector<std::pair<int, int>> out;
    for (const auto& e : graph) out.emplace_back(e.p, e.q);
    std::sort(out.begin(), out.end());
    return out;
}

} // namespace

int main(int argc, char** argv) {
    const std::string file = argc > 1 ? argv[1] : SCANPLAN_EXAMPLE_SCENES "/small_office.geojson";
    const scanplan::io::scene scene = scanplan::io::read_scene(file);
    const sg::scene_parameters& par = scene.description.parameters;

    const overlap_within_reach custom{sg::overlap_threshold_metric::from(par), 8.0};
    const sg::scene_geometry mine = sg::compute_scene_geometry(scene.description, {}, custom);
    const sg::scene_geometry def = sg::compute_scene_geometry(scene.description); // the spec's rule
    // A metric can also be applied to computed overlaps afterwards:
    const auto normals = sg::registrability_graph(def, sg::normal_distribution_metric::from(par));

    const auto a = edges(mine.registrability), b = edges(def.registrability), c = edges(normals);
    std::printf("%s: %zu candidates, %zu pairs within 2 max_range\n", scene.name.c_str(), def.candidates.size(),
                def.overlaps.size());
    std::printf("registrability edges: %zu default (overlap), %zu overlap within %.1f m, %zu normals\n", b.size(),
                a.size(), custom.max_distance, c.size());

    bool ok = std::includes(b.begin(), b.end(), a.begin(), a.end()) &&
              std::includes(b.begin(), b.end(), c.begin(), c.end()) && !a.empty() && a.size() < b.size();
    for (const auto& e : mine.registrability)
        ok = ok && sg::distance(mine.candidates[e.p], mine.candidates[e.q]) <= custom.max_distance;
    if (!ok) std::printf("error: the custom edges are not a non-empty proper subset of the default ones\n");

    // With a reach shorter than any two candidates' distance the scene cannot be planned. The
    // metric declares no parameters (no parameters() / with_parameters()), so the diagnosis
    // explains the split but suggests no value.
    sg::scene_geometry short_reach = def;
    const overlap_within_reach too_short{sg::overlap_threshold_metric::from(par), 0.5};
    short_reach.registrability = sg::registrability_graph(def, too_short);
    const auto why = scanplan::io::diagnose_infeasible(short_reach, too_short);
    std::printf("reach %.1f m: %zu edges; %s\nhint: %s\n", too_short.max_distance, short_reach.registrability.size(),
                why.reason.c_str(), why.parameters.note.c_str());
    const bool honest = why.explained && !why.parameters.found && why.parameters.suggested.empty() &&
                        why.parameters.note.find("no value can be suggested") != std::string::npos;
    if (!honest) std::printf("error: the diagnosis of the custom metric suggests a value it cannot know\n");
    return ok && honest ? 0 : 1;
}
