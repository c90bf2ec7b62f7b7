// `scanplan plan [SCENE]`: reads a scene, computes its geometry, solves the
// survey plan and reports it (text or the spec's JSON summary), writing the
// plan GeoJSON and an SVG drawing when asked for.
#pragma once

#include "args.hpp"
#include "crs.hpp"
#include "exit_codes.hpp"
#include "model_export.hpp"
#include "plan_outputs.hpp"
#include "scene_flags.hpp"

#include <scanplan/core/status.hpp>
#include <scanplan/geometry.hpp>
#include <scanplan/survey_io/plan_svg.hpp>
#include <scanplan/survey_io/plan_writer.hpp>
#include <scanplan/survey_io/scene.hpp>
#include <scanplan/survey_io/uncoverable.hpp>
#include <scanplan/refine/refine_plan.hpp>
#include <scanplan/scan/planner.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace scanplan::cli {

inline const std::string plan_usage = std::string(
    "usage: scanplan plan [SCENE.geojson] [flags]\n"
    "  Plans a laser-scanning survey of the scene: the fewest standpoints that observe\n"
    "  every wall with a registrable network, on the shortest tour through them.\n"
    "  SCENE defaults to the bundled example scene.\n"
    "  --method M      auto (default): twostep, then localsearch from its plan, then onestep from the best\n"
    "                  plan so far, in one --time-limit; the best plan and bounds of any stage (may run\n"
    "                  for minutes without --time-limit) | twostep | onestep | localsearch | ls+onestep\n"
    "  --formulation F default | paper\n"
    "  --time-limit S  stop the solve after S seconds with the best plan so far\n"
    "  --seed N        seed of the randomised parts (local search)\n"
    "  --ls-neighbours NP  local search: route neighbours re-planned with each standpoint (even, default 2)\n"
    "  --ls-iterations I   local search: passes over the standpoints (default 2)\n"
    "  --ls-restarts R     local search: further runs of those passes from the start, each shuffled anew,\n"
    "                      while time is left; the best run is kept (default 4; 0: the paper's one run)\n"
    "  --ls-candidates C   local search: free candidates per subproblem (default 40)\n"
    "  --refine        after the plan is found, move each standpoint off the grid (within --refine-radius)\n"
    "                  to shorten the tour, keeping coverage and registrability (summary: tour_length_grid)\n"
    "  --refine-radius R   how far a standpoint may move [m] (default: the grid size); the refinement\n"
    "                  stops at --time-limit too (its own budget, after the solve) or at Ctrl-C\n") +
    detail::parameter_flags_usage + std::string(
    "  --threads N     visibility threads (default: all)\n"
    "  -o FILE         write the plan GeoJSON (written also for infeasible scenes)\n"
    "  --svg FILE      draw the plan: route, registration network, numbered standpoints\n"
    "  --report FILE   one self-contained HTML page for the crew: the map, the route in order (legs,\n"
    "                  cumulative length, links, wall each standpoint observes), parameters, solver progress\n"
    "  --gpx FILE      standpoints (waypoints) and route (track) in WGS 84; needs the scene's CRS\n"
    "  --crs EPSG:N    the scene's projected CRS (overrides its crs member; written to the plan as\n"
    "                  urn:ogc:def:crs:EPSG::N)\n"
    "  --json          print the plan's summary object as JSON instead of the text report\n"
    "  --quiet         no progress or solver log on stderr\n") +
    detail::model_export_usage + std::string(
    "exit codes: 0 optimal (or local search, or auto without onestep, finished), 3 infeasible, 5 stopped by a limit or Ctrl-C (the best plan\n"
    "  is still written, optimal false), 2 bad input, 1 internal error\n");

namespace detail {

inline bool is_one_of(const std::string& v, std::initializer_list<std::string_view> options) {
    for (auto o : options)
        if (v == o) return true;
    return false;
}

/// A threshold's flag ("min_normal_eigenvalue" -> "--min-normal-eigenvalue") and a
/// value rounded down at 3 decimals (lower thresholds are looser: still feasible).
inline std::string flag_and_value(const std::string& name, double v) {
    std::string flag = "--" + name;
    std::replace(flag.begin(), flag.end(), '_', '-');
    char text[64];
    std::snprintf(text, sizeof text, " %.3f", std::floor(v * 1000) / 1000);
    return flag + text;
}

/// The `feasible at` lines of the text report: the thresholds of the rule in
/// force that make the scene feasible (all scaled, then each lowered alone), or why none is suggested.
inline std::string feasible_hint_lines(const geometry::feasible_parameters& f) {
    std::string out;
    if (f.found) {
        out = "feasible at   ";
        for (std::size_t i = 0; i < f.in_force.size(); ++i) out += " " + flag_and_value(f.in_force[i].name, f.suggested[i]);
        char scale[64];
        std::snprintf(scale, sizeof scale, " (%s rule, the values in force scaled by %.4g)\n", f.metric.c_str(), f.scale);
        out += scale;
    }
    for (std::size_t i = 0; i < f.alone.size(); ++i)
        if (f.alone[i]) out += "  or alone     " + flag_and_value(f.in_force[i].name, *f.alone[i]) + "\n";
    if (!f.found) out += "feasible at    no suggestion: " + f.note + "\n";
    return out;
}

} // namespace detail

inline int plan_command(int argc, char** argv, const std::atomic<bool>& stop) {
    args a(argc, argv, 2,
           detail::with(detail::with(detail::parameter_flags(), {"--method", "--formulation", "--time-limit", "--seed", "-o", "--svg", "--threads", "--report", "--gpx", "--crs",
                                                    "--ls-neighbours", "--ls-iterations", "--ls-restarts", "--ls-candidates", "--refine-radius"}),
                        detail::model_export_flags()),
           detail::with(detail::parameter_switches(), {"--json", "--quiet", "--help", "--refine"}));
    if (a.has("--help")) {
        std::cout << plan_usage;
        return exit_ok;
    }
    std::string file;
    if (a.positional().size() > 1) throw args::usage(std::string("plan takes at most one scene file\n") + plan_usage);
    if (a.positional().size() == 1) {
        file = a.positional()[0];
    } else {
#ifdef SCANPLAN_DEFAULT_SCENE
        file = SCANPLAN_DEFAULT_SCENE;
#else
        throw args::usage(std::string("plan needs a scene file (this build bundles no default scene)\n") + plan_usage);
#endif
    }
    // Parsed once, by the library's parsers (scan/method.hpp); the CLI words the error as a flag's.
    const std::string method_name = a.get("--method").value_or("auto");
    const std::string formulation_name = a.get("--formulation").value_or("default");
    scan::plan_method method{};
    scan::plan_formulation formulation{};
    try {
        method = scan::parse_method(method_name);
    } catch (const invalid_argument&) {
        throw args::usage("flag --method expects auto, onestep, twostep, localsearch or ls+onestep, got '" + method_name + "'");
    }
    try {
        formulation = scan::parse_formulation(formulation_name);
    } catch (const invalid_argument&) {
        throw args::usage("flag --formulation expects default or paper, got '" + formulation_name + "'");
    }
    const double time_limit = a.number("--time-limit", std::numeric_limits<double>::infinity(), true);
    const double seed = a.number("--seed", 0);
    if (seed < 0 || seed != std::floor(seed) || seed > 4294967295.0) throw args::usage("flag --seed expects a non-negative integer");
    const double threads = a.number("--threads", 0);
    if (threads < 0 || threads != std::floor(threads)) throw args::usage("flag --threads expects a non-negative integer");
    const bool quiet = a.has("--quiet"), json = a.has("--json");

    io::scene scene = io::read_scene(file);
    detail::apply_parameter_flags(a, scene.description.parameters, scene.planning);
    if (auto crs = a.get("--crs")) {
        if (scene.frame.geographic)
            throw args::usage("flag --crs names a projected CRS, but " + file + " is in longitude/latitude (it has no CRS to set)");
        scene.frame.crs = crs_member_from_flag("--crs", *crs);
    } else if (!scene.frame.crs.is_null() && !scene.frame.geographic) {
        const std::string name = scene.frame.crs["properties"]["name"].get<std::string>();
        if (auto why = check_projected_crs(name); !why.empty())
            throw scanplan::invalid_argument("scene.bad_crs", file + ": member 'crs': " + why);
    }
    if (a.has("--gpx") && scene.frame.crs.is_null() && !scene.frame.geographic)
        throw args::usage("flag --gpx needs the scene's CRS: " + file +
                          " is in an unnamed local frame (no crs member, not longitude/latitude); give --crs EPSG:N");
    if (!quiet)
        for (const auto& w : scene.warnings) std::fprintf(stderr, "scanplan: warning: %s\n", w.c_str());

    geometry::geometry_options gopt;
    gopt.threads = static_cast<unsigned>(threads);
    gopt.stop = &stop;
    if (!quiet) // progress lines; the warnings are printed below
        gopt.log.sink = [](std::string_view line) {
            if (line.rfind("warning: ", 0) != 0) std::cerr << "scanplan: " << line << '\n';
        };
    if (!quiet) std::fprintf(stderr, "scanplan: computing the geometry of %s ...\n", file.c_str());
    const geometry::scene_geometry g = geometry::compute_scene_geometry(scene.description, gopt, detail::registrability_flags(a, scene.description.parameters));
    if (g.interrupted) {
        std::cerr << "scanplan: plan interrupted while computing the geometry; nothing written\n";
        return exit_stopped;
    }
    if (a.has("--strict")) io::require_coverable(scene, g);
    if (!quiet) {
        for (const auto& w : g.warnings) std::fprintf(stderr, "scanplan: warning: %s\n", w.c_str());
        std::fprintf(stderr, "scanplan: geometry: %zu candidates, %zu coverage segments, %zu registrability edges, %.2f m uncoverable (%.2f s)\n",
                     g.candidates.size(), g.segments.size(), g.registrability.size(), g.uncoverable_length, g.seconds.total);
        std::fprintf(stderr, "scanplan: planning with %s ...\n", method_name.c_str());
    }

    scan::plan_options opt;
    opt.method = method;
    opt.redundancy = scene.planning.redundancy;
    opt.closed_tour = scene.planning.closed_tour;
    opt.lim.time = budget::after_seconds(time_limit, &stop); // from here: the geometry is not counted
    // The solver's log: printed (unless --quiet) and, for --report, its progress lines kept.
    progress_recorder progress;
    const auto solve_start = std::chrono::steady_clock::now();
    const bool report = a.has("--report");
    if (!quiet || report)
        opt.log.sink = [&progress, quiet, report, solve_start](std::string_view line) {
            if (!quiet) std::cerr << line << '\n';
            if (report)
                progress.line(line, std::chrono::duration<double>(std::chrono::steady_clock::now() - solve_start).count());
        };
    opt.seed = static_cast<unsigned>(seed);
    opt.formulation = formulation;
    auto whole = [&](const char* flag, int fallback, int least) {
        const double v = a.number(flag, fallback);
        if (v != std::floor(v) || v < least || v > 1e6)
            throw args::usage(std::string("flag ").append(flag).append(" expects an integer >= ").append(std::to_string(least)));
        return static_cast<int>(v);
    };
    opt.ls_neighbours = whole("--ls-neighbours", opt.ls_neighbours, 0);
    if (opt.ls_neighbours % 2 != 0) throw args::usage("flag --ls-neighbours expects an even number");
    opt.ls_iterations = whole("--ls-iterations", opt.ls_iterations, 1);
    opt.ls_restarts = whole("--ls-restarts", opt.ls_restarts, 0);
    opt.ls_candidates = whole("--ls-candidates", opt.ls_candidates, 0);
    if (a.has("--refine-radius") && !a.has("--refine")) throw args::usage("flag --refine-radius needs --refine");
    const double refine_radius = a.number("--refine-radius", 0);
    if (!(refine_radius >= 0) || !std::isfinite(refine_radius)) throw args::usage("flag --refine-radius expects a length >= 0");
    if (detail::export_models(a, file, g, opt, quiet)) return exit_ok;
    scan::plan p = a.has("--import-solution") ? detail::imported_plan(a, g, opt) : scan::solve_plan(g, opt);

    const bool infeasible = p.status == termination::infeasible;
    const bool has_plan = !infeasible && !p.standpoints.empty();
    if (has_plan && a.has("--refine")) {
        refine::refine_options ro;
        ro.radius = refine_radius;
        ro.time = budget::after_seconds(time_limit, &stop); // a budget of its own, after the solve's
        const auto r = refine::refine_plan(p, g, detail::registrability_flags(a, g.parameters), ro);
        if (!quiet)
            std::fprintf(stderr, "scanplan: refine: tour %.2f m on the grid -> %.2f m, %d of %zu standpoints moved (%d evaluations, %.2f s)\n",
                         r.tour_before, r.tour_after, r.moved, p.standpoints.size(), r.evaluations, r.seconds);
    }
    const nlohmann::json parameters = io::parameters_json(g.parameters, opt);
    // Why no plan exists, judged with the registrability rule in force (and its own thresholds).
    std::optional<io::infeasibility_diagnosis> diagnosis;
    if (infeasible) diagnosis = io::diagnose_infeasible(g, detail::registrability_flags(a, g.parameters));
    const io::infeasibility_diagnosis* why = diagnosis ? &*diagnosis : nullptr;
    std::vector<std::string> written;
    if (infeasible || has_plan) {
        if (auto out = a.get("-o")) {
            io::write_plan_file(*out, p, g, scene, parameters, why);
            written.push_back(*out);
        }
        if (auto svg = a.get("--svg")) {
            io::plan_svg_options so;
            so.title = !scene.name.empty() ? scene.name : std::filesystem::path(file).filename().string();
            io::write_plan_svg_file(*svg, p, g, so);
            written.push_back(*svg);
        }
    }
    const output_frame frame{io::to_scene_of(scene), scene.frame.crs, scene.frame.geographic};
    if (has_plan) {
        if (auto gpx = a.get("--gpx")) {
            write_gpx_file(*gpx, p, g, frame, !scene.name.empty() ? scene.name : std::filesystem::path(file).stem().string());
            written.push_back(*gpx);
        }
    }
    if (infeasible || has_plan) {
        if (auto html = a.get("--report")) {
            report_input ri;
            ri.title = !scene.name.empty() ? scene.name : std::filesystem::path(file).filename().string();
            ri.scene_file = file;
            ri.summary = io::plan_summary(p, g, parameters, why);
            ri.progress = progress.points();
            write_report_file(*html, p, g, frame, ri);
            written.push_back(*html);
        }
    }
    if (!(infeasible || has_plan) && (a.has("-o") || a.has("--svg") || a.has("--report") || a.has("--gpx"))) {
        std::fprintf(stderr, "scanplan: no plan found (%s); nothing written\n", std::string(to_string(p.status)).c_str());
    }

    const nlohmann::json summary = io::plan_summary(p, g, parameters, why);
    if (json) {
        std::cout << summary.dump() << "\n";
    } else {
        std::printf("scene          %s (%s)\n", scene.name.c_str(), file.c_str());
        std::printf("method         %s (formulation %s)%s\n", std::string(scan::to_string(p.method)).c_str(), formulation_name.c_str(),
                    p.stage.empty() ? "" : (", plan from " + p.stage).c_str());
        if (!p.stages.empty()) {
            std::string line;
            for (const auto& st : p.stages) {
                if (!line.empty()) line += ", ";
                char buf[64];
                if (st.ran) std::snprintf(buf, sizeof buf, "%s %.2f s (%s%s)", st.name.c_str(), st.seconds,
                                          std::string(to_string(st.status)).c_str(), st.produced ? ", the plan" : "");
                else std::snprintf(buf, sizeof buf, "%s skipped", st.name.c_str());
                line += buf;
                if (!st.ran && !st.note.empty()) line += " (" + st.note + ")";
                else if (st.ran && !st.note.empty()) line += " [" + st.note + "]";
            }
            std::printf("stages         %s\n", line.c_str());
        }
        std::printf("status         %s\n", std::string(to_string(p.status)).c_str());
        if (infeasible) {
            const std::string reason = summary.value("reason", std::string());
            std::printf("reason         %s\n", reason.c_str());
            if (why->explained && why->reason != reason) std::printf("why            %s\n", why->reason.c_str());
            if (why->explained) std::printf("%s", detail::feasible_hint_lines(why->parameters).c_str());
        } else if (has_plan) {
            std::printf("standpoints    %zu (lower bound %.0f)\n", p.standpoints.size(), std::ceil(p.bound_standpoints - 1e-6));
            std::printf("tour length    %.2f m, %s (lower bound %.2f m)\n", p.tour_length, p.closed_tour ? "closed" : "open",
                        p.bound_tour_length);
            if (p.refined) {
                const auto moved = std::count(p.refined->moved.begin(), p.refined->moved.end(), 1);
                std::printf("refined        %.2f m on the grid, %ld standpoints moved (bounds are the grid's)\n",
                            p.refined->tour_length_grid, static_cast<long>(moved));
            }
            if (g.parameters.coverage_tolerance > 0) {
                const auto u = geometry::unobserved(g.segments, g.candidates.size(), p.standpoints);
                std::printf("unobserved     %.4f m in %d stretches, the longest %.4f m (tolerance %g m)\n", u.total, u.count,
                            u.longest, g.parameters.coverage_tolerance);
            }
            std::printf("registration   %zu links, redundancy %d\n", p.registration.size(), p.redundancy);
            std::printf("optimal        %s (gap %.4g)\n", p.optimal ? "yes" : "no", p.gap);
            std::string route;
            const std::size_t shown = std::min<std::size_t>(p.standpoints.size(), 30);
            for (std::size_t k = 0; k < shown; ++k) {
                if (k) route += " -> ";
                route += std::to_string(p.standpoints[k]);
            }
            if (shown < p.standpoints.size()) {
                route += " -> ... (";
                route += std::to_string(p.standpoints.size() - shown);
                route += " more)";
            }
            if (p.closed_tour && p.standpoints.size() > 1) {
                route += " -> ";
                route += std::to_string(p.standpoints.front());
            }
            std::printf("route          %s\n", route.c_str());
        } else {
            std::printf("standpoints    none found before the solve stopped\n");
        }
        std::printf("candidates     %zu, %zu registrability edges, %.2f m of wall uncoverable\n", g.candidates.size(),
                    g.registrability.size(), g.uncoverable_length);
        std::printf("time           %.2f s solve, %.2f s geometry, %lld nodes\n", p.time_s, g.seconds.total, p.nodes);
        for (const auto& w : written) std::printf("written        %s\n", w.c_str());
    }
    if (p.status == termination::optimal || p.status == termination::feasible) return exit_ok;
    if (infeasible) return exit_infeasible;
    if (is_limit(p.status)) return exit_stopped;
    return exit_code_for(p.status);
}

} // namespace scanplan::cli
