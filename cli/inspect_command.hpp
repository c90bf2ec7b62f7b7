// `scanplan inspect SCENE`: reads a scene, computes its geometry (candidates,
// coverage segments, overlaps, registrability, routes) and reports it as text, JSON or SVG.
#pragma once

#include "args.hpp"
#include "exit_codes.hpp"
#include "scene_flags.hpp"

#include <scanplan/geometry.hpp>
#include <scanplan/survey_io/scene.hpp>
#include <scanplan/survey_io/uncoverable.hpp>
#include <scanplan/io/detail/atomic_file.hpp>
#include <scanplan/survey_io/scene_svg.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace scanplan::cli {

inline const std::string inspect_usage = std::string(
    "usage: scanplan inspect SCENE.geojson [flags] [--json] [--svg FILE]\n"
    "  Computes the scene geometry: candidates, coverage segments, uncoverable walls,\n"
    "  overlaps, the registrability graph and geodesic routes.\n"
    ) + detail::parameter_flags_usage + std::string(
    "  --threads N     visibility threads (default: all)\n"
    "  --no-routes     skip the geodesic distance matrix\n"
    "  --json          print one JSON object instead of the summary\n"
    "  --svg FILE      draw P, obstacles, restricted areas, candidates and the walls\n"
    "                  coloured by how many candidates observe them (uncoverable in red)\n");

inline int inspect_command(int argc, char** argv, const std::atomic<bool>& stop) {
    args a(argc, argv, 2, detail::with(detail::parameter_flags(), {"--svg", "--threads"}),
           detail::with(detail::parameter_switches(), {"--json", "--no-routes", "--help"}));
    if (a.has("--help")) {
        std::cout << inspect_usage;
        return exit_ok;
    }
    if (a.positional().size() != 1) throw args::usage(std::string("inspect needs exactly one scene file\n") + inspect_usage);
    io::scene scene = io::read_scene(a.positional()[0]);
    detail::apply_parameter_flags(a, scene.description.parameters, scene.planning);
    geometry::geometry_options opt;
    opt.threads = static_cast<unsigned>(a.number("--threads", 0));
    opt.routes = !a.has("--no-routes");
    opt.stop = &stop;
    const auto registrability = detail::registrability_flags(a, scene.description.parameters);
    const geometry::scene_geometry g = [&] {
        try {
            return geometry::compute_scene_geometry(scene.description, opt, registrability);
        } catch (const invalid_argument& e) {
            // The same id, with the file named (the geometry layer does not know it).
            const std::string id = e.id().substr(std::string("scanplan.invalid_argument.").size());
            const std::string what = e.what();
            throw invalid_argument(id, scene.file + ": " + what.substr(what.find("] ") + 2));
        }
    }();
    if (g.interrupted) {
        std::cerr << "scanplan: inspect interrupted\n";
        return exit_stopped;
    }
    if (a.has("--strict")) io::require_coverable(scene, g);
    if (g.candidates.empty()) {
        // Nothing to plan from: say why rather than report an empty geometry.
        const auto& p = g.parameters;
        throw invalid_argument("scene.no_candidates",
                               scene.file + ": no candidate standpoint: " +
                                   (g.candidate_region.empty()
                                        ? std::string("the restricted areas cover all of P")
                                        : "no point of the grid (grid_size " + std::to_string(p.grid_size) +
                                              " m) lies inside P, outside the restricted areas and at least clearance " +
                                              std::to_string(p.clearance) + " m from the walls") +
                                   ", and the scene has no fixed standpoint");
    }
    std::vector<std::string> warnings = scene.warnings;
    warnings.insert(warnings.end(), g.warnings.begin(), g.warnings.end());
    if (auto svg = a.get("--svg")) {
        io::detail::write_file_atomically(*svg, "cli.svg", [&](std::ostream& out) { io::write_scene_svg(out, g); });
    }
    std::size_t unreachable = 0;
    for (double d : g.routes.distance) unreachable += !(d < geometry::geodesic_routes::unreachable);
    if (a.has("--json")) {
        nlohmann::json j;
        j["scene"] = scene.name;
        j["file"] = scene.file;
        j["geographic"] = scene.frame.geographic;
        j["candidates"] = g.candidates.size();
        j["fixed"] = g.fixed;
        j["walls"] = g.walls.size();
        j["wall_length"] = g.wall_length;
        j["coverable_length"] = g.coverable_length;
        j["uncoverable_length"] = g.uncoverable_length;
        j["segments"] = g.segments.size();
        j["uncoverable_parts"] = g.uncoverable.size() + g.dropped_walls.size();
        j["pairs"] = g.overlaps.size();
        j["registrability_edges"] = g.registrability.size();
        j["floor_faces"] = g.floor_faces.size();
        j["floor_arrangement_faces"] = g.floor_arrangement_faces;
        j["floor_strips"] = g.floor_strips;
        j["routing_corners"] = g.routes.corners.size();
        j["unreachable_pairs"] = opt.routes ? nlohmann::json(unreachable) : nlohmann::json(nullptr);
        j["area"] = geometry::area(g.region);
        j["dropped_pieces"] = g.dropped.size();
        j["warnings"] = warnings;
        j["parameters"] = io::parameters_json(g.parameters, scene.planning);
        j["seconds"] = {{"polygon", g.seconds.polygon}, {"candidates", g.seconds.candidates},
                        {"visibility", g.seconds.visibility}, {"segments", g.seconds.segments},
                        {"overlaps", g.seconds.overlaps}, {"registrability", g.seconds.registrability},
                        {"floor", g.seconds.floor}, {"routing", g.seconds.routing}, {"total", g.seconds.total}};
        std::cout << j.dump() << "\n";
    } else {
        for (const auto& w : warnings) std::fprintf(stderr, "scanplan: warning: %s\n", w.c_str());
        std::printf("scene          %s (%s)\n", scene.name.c_str(), scene.file.c_str());
        std::printf("P              %.2f m^2, %zu holes, %zu walls%s\n", geometry::area(g.region), g.region.holes.size(),
                    g.walls.size(), g.dropped.empty() ? "" : (", " + std::to_string(g.dropped.size()) + " pieces dropped").c_str());
        std::printf("candidates     %zu (%zu fixed)\n", g.candidates.size(), g.fixed.size());
        std::printf("walls          %.2f m to observe: %.2f m coverable, %.2f m uncoverable\n", g.wall_length,
                    g.coverable_length, g.uncoverable_length);
        std::printf("segments       %zu coverage segments, %zu uncoverable parts\n", g.segments.size(),
                    g.uncoverable.size() + g.dropped_walls.size());
        std::printf("registrability %zu edges among %zu pairs within 2 max_range\n", g.registrability.size(), g.overlaps.size());
        if (g.parameters.observe_floor)
            std::printf("floor faces    %zu rows (of %zu faces seen by some candidate, in %zu strips), %.2f s\n",
                        g.floor_faces.size(), g.floor_arrangement_faces, g.floor_strips, g.seconds.floor);
        if (opt.routes) std::printf("routing        %zu corner nodes, %zu unreachable ordered pairs\n", g.routes.corners.size(), unreachable);
        std::printf("time           %.2f s (visibility %.2f, segments %.2f, overlaps %.2f, routing %.2f)\n", g.seconds.total,
                    g.seconds.visibility, g.seconds.segments, g.seconds.overlaps, g.seconds.routing);
    }
    return exit_ok;
}

} // namespace scanplan::cli
