// `scanplan plan --export-mps/--export-lp/--import-solution`: write the whole
// OneStep model for other solvers, and read their solution back as a plan.
#pragma once

#include "args.hpp"
#include "exit_codes.hpp"
#include "scene_flags.hpp"

#include <scanplan/io/detail/atomic_file.hpp>
#include <scanplan/io/lp_format.hpp>
#include <scanplan/io/mps.hpp>
#include <scanplan/io/solution_file.hpp>
#include <scanplan/scan/export_model.hpp>
#include <scanplan/scan/import_solution.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

namespace scanplan::cli::detail {

inline constexpr const char* model_export_usage =
    "  --export-mps FILE  write the whole OneStep model (MPS) for another solver; no solve\n"
    "  --export-lp FILE   the same in CPLEX LP format (e.g. for HiGHS)\n"
    "  --import-solution FILE  read a CBC or HiGHS solution of the exported model as the plan\n";

inline std::set<std::string> model_export_flags() { return {"--export-mps", "--export-lp", "--import-solution"}; }

/// The header comment of an exported file, one line per entry (no comment marker).
inline std::vector<std::string> export_header(const std::string& scene_file, const geometry::scene_geometry& g,
                                              const scan::plan_options& opt, const scan::exported_model& em) {
    const auto& p = em.problem;
    std::ostringstream w;
    w.precision(17);
    w << em.weight;
    return {
        "scanplan OneStep model (scanplan plan --export-mps/--export-lp); docs/exporting-models.md",
        "scene: " + scene_file,
        "parameters: " + io::parameters_json(g.parameters, opt).dump(),
        "candidates: " + std::to_string(em.candidates) + ", fixed: " + std::to_string(em.fixed) + ", tour: " +
            (em.closed_tour ? "closed" : "open") + ", rows: " + std::to_string(p.num_rows()) + ", columns: " +
            std::to_string(p.num_cols()),
        "objective: W * (standpoints not fixed) + tour length [m], W = " + w.str(),
        "  standpoints = fixed + floor(objective / W), tour length = objective - W * floor(objective / W)",
        "columns: x<v> candidate v is a standpoint; y<a>_<b> tour edge a-b (0..2), y<a>_depot open-tour end;",
        "  depot (fixed 1); s<v> lone closed-tour standpoint; r<v> tour-flow root; g<a>_<b> tour flow a->b;",
        "  w<v>, f<a>_<b> registration-network flow (sink, flow a->b); v, a, b are 0-based candidate ids",
        "import a solution: scanplan plan SCENE (same flags) --import-solution FILE.sol",
    };
}

/// Writes the requested model files; false when none was asked for.
inline bool export_models(const args& a, const std::string& scene_file, const geometry::scene_geometry& g,
                          const scan::plan_options& opt, bool quiet) {
    const auto mps = a.get("--export-mps"), lpf = a.get("--export-lp");
    if (!mps && !lpf) return false;
    if (a.has("--import-solution")) throw args::usage("--import-solution cannot be combined with --export-mps/--export-lp");
    const scan::exported_model em = scan::export_one_step_model(g, opt);
    const auto header = export_header(scene_file, g, opt, em);
    auto write = [&](const std::string& path, const char* marker, auto writer) {
        io::detail::write_file_atomically(path, "file.open_failed", "file.write_failed", [&](std::ostream& out) {
            for (const auto& line : header) out << marker << ' ' << line << '\n';
            writer(em.problem, out);
        });
        if (!quiet) std::fprintf(stderr, "scanplan: wrote %s (%d rows, %d columns, W = %g)\n", path.c_str(),
                                 em.problem.num_rows(), em.problem.num_cols(), em.weight);
    };
    if (mps) write(*mps, "*", [](const lp::lp_problem& p, std::ostream& o) { io::write_mps(p, o); });
    if (lpf) write(*lpf, "\\", [](const lp::lp_problem& p, std::ostream& o) { io::write_lp(p, o); });
    return true;
}

/// The plan of --import-solution FILE (checked; see scan::plan_from_solution).
inline scan::plan imported_plan(const args& a, const geometry::scene_geometry& g, const scan::plan_options& opt) {
    const lp::solver_solution s = io::read_solver_solution(*a.get("--import-solution"));
    return scan::plan_from_solution(g, opt, s);
}

} // namespace scanplan::cli::detail
