// `scanplan solve FILE.mps[.gz]`: reads an MPS model and solves it with the
// library's engine, printing a summary or one JSON object.
#pragma once

#include "args.hpp"
#include "exit_codes.hpp"

#include <scanplan/io/mps.hpp>
#include <scanplan/lp/presolve.hpp>
#include <scanplan/lp/simplex.hpp>
#include <scanplan/mip/branch_and_cut.hpp>

#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>

namespace scanplan::cli {

inline constexpr const char* solve_usage =
    "usage: scanplan solve FILE.mps[.gz] [--time-limit S] [--json] [--relax] [--quiet] [--no-knapsack-cuts]\n"
    "                     [--no-cmir-cuts] [--no-presolve]\n"
    "  Solves an LP or MIP given in MPS format (fixed or free, optionally gzipped).\n"
    "  MIPs are solved by branch-and-cut, with a progress log (to stderr with --json).\n"
    "  --time-limit S  stop after S seconds (status time_limit)\n"
    "  --json          print one JSON object instead of the summary\n"
    "  --relax         solve the LP relaxation of a model with integer columns\n"
    "  --quiet         no progress log\n"
    "  --no-knapsack-cuts  no lifted knapsack cover cuts (mip_options::knapsack_cuts off)\n"
    "  --no-cmir-cuts      no complemented mixed-integer rounding cuts (mip_options::cmir_cuts off)\n"
    "  --no-presolve       solve without presolve: the LP presolve for LPs, the MIP presolve\n"
    "                      (mip_options::presolve) for MIPs (both on by default)\n";

/// First lines of the text summary: the model and the status.
inline void print_header(const std::string& path, const lp::lp_problem& problem, termination t) {
    std::printf("model       %s (%d rows, %d columns, %zu nonzeros)\n", path.c_str(), problem.num_rows(),
                problem.num_cols(), problem.matrix.nonzeros());
    std::printf("status      %s\n", std::string(to_string(t)).c_str());
}

/// The members every `solve --json` object has: status, objective (null
/// without a solution), time, rows and columns; the caller adds the rest.
inline nlohmann::json summary_json(const lp::lp_problem& problem, termination t, bool has_solution, double objective,
                                   double seconds) {
    nlohmann::json j;
    j["status"] = std::string(to_string(t));
    j["objective"] = has_solution ? nlohmann::json(objective) : nlohmann::json(nullptr);
    j["time_s"] = seconds;
    j["rows"] = problem.num_rows();
    j["columns"] = problem.num_cols();
    return j;
}

/// Branch-and-cut on a MIP read from MPS; prints the summary or JSON.
inline int solve_mip(const lp::lp_problem& problem, const std::string& path, const args& a,
                     const std::atomic<bool>& stop) {
    mip::mip_options opt;
    opt.lim.time = budget::after_seconds(a.number("--time-limit", std::numeric_limits<double>::infinity(), true), &stop);
    const bool json = a.has("--json");
    if (a.has("--no-knapsack-cuts")) opt.knapsack_cuts = false;
    if (a.has("--no-cmir-cuts")) opt.cmir_cuts = false;
    if (a.has("--no-presolve")) opt.presolve = false;
    if (!a.has("--quiet"))
        opt.log.sink = [json](std::string_view line) { (json ? std::cerr : std::cout) << line << std::endl; };
    mip::branch_and_cut<> solver(problem, opt);
    const termination t = solver.solve();
    const auto& st = solver.statistics();
    const bool has = solver.has_solution();
    if (json) {
        nlohmann::json j = summary_json(problem, t, has, solver.objective(), st.seconds);
        j["bound"] = std::isfinite(solver.bound()) ? nlohmann::json(solver.bound()) : nlohmann::json(nullptr);
        j["gap"] = std::isfinite(solver.gap()) ? nlohmann::json(solver.gap()) : nlohmann::json(nullptr);
        j["nodes"] = st.nodes;
        j["iterations"] = st.lp_iterations;
        j["cuts"] = st.cuts;
        j["gomory"] = st.gomory;
        j["knapsack_covers"] = st.knapsack_covers;
        j["cmir"] = st.cmir;
        j["cliques"] = st.cliques;
        if (st.root_solved) j["root_bound"] = st.root_bound;
        if (st.presolved) {
            nlohmann::json p;
            p["rows_removed"] = st.presolve_rows_removed;
            p["columns_removed"] = st.presolve_columns_removed;
            p["bounds_tightened"] = st.presolve_bounds_tightened;
            p["coefficients_tightened"] = st.presolve_coefficients_tightened;
            p["probing_fixings"] = st.presolve_probing_fixings;
            p["parallel_merged"] = st.presolve_parallel_merged;
            p["parallel_fixed"] = st.presolve_parallel_fixed;
            p["dominated_fixed"] = st.presolve_dominated_fixed;
            p["implied_integers"] = st.presolve_implied_integers;
            p["seconds"] = st.presolve_seconds;
            j["mip_presolve"] = p;
        } else {
            j["mip_presolve"] = nullptr;
        }
        std::cout << j.dump() << "\n";
    } else {
        print_header(path, problem, t);
        if (has) std::printf("objective   %.12g\n", solver.objective());
        std::printf("bound       %.12g\n", solver.bound());
        if (has) std::printf("gap         %.6f%%\n", 100.0 * solver.gap());
        std::printf("nodes       %lld, LP iterations %lld, cuts %lld (Gomory %lld, knapsack covers %lld, c-MIR %lld, "
                    "cliques %lld)\n",
                    static_cast<long long>(st.nodes), static_cast<long long>(st.lp_iterations),
                    static_cast<long long>(st.cuts), static_cast<long long>(st.gomory),
                    static_cast<long long>(st.knapsack_covers), static_cast<long long>(st.cmir),
                    static_cast<long long>(st.cliques));
        if (st.presolved)
            std::printf("presolve    %d rows and %d columns removed, %d bounds and %d coefficients tightened, "
                        "%d probing fixings (%.3f s)\n",
                        st.presolve_rows_removed, st.presolve_columns_removed, st.presolve_bounds_tightened,
                        st.presolve_coefficients_tightened, st.presolve_probing_fixings, st.presolve_seconds);
        std::printf("time        %.3f s\n", st.seconds);
    }
    if (is_limit(t) && has) return exit_stopped;
    return exit_code_for(t);
}

/// An LP with presolve (lp::solve_with_presolve): the final status, point and
/// objective are the original LP's; the presolve's counts go to the JSON and summary.
inline int solve_lp_presolved(const lp::lp_problem& problem, const std::string& path, const args& a,
                              const lp::simplex_options& opt) {
    const lp::presolved_solve r = lp::solve_with_presolve(problem, opt);
    const termination t = r.status;
    const bool has_point = t == termination::optimal;
    const auto& ps = r.presolve;
    if (a.has("--json")) {
        nlohmann::json j = summary_json(problem, t, has_point, r.solver.objective(), r.seconds);
        j["iterations"] = r.iterations;
        nlohmann::json p;
        p["outcome"] = lp::to_string(r.outcome);
        p["rows_removed"] = ps.rows_removed;
        p["columns_removed"] = ps.columns_removed;
        p["nonzeros_removed"] = ps.nonzeros_removed;
        p["passes"] = ps.passes;
        p["empty_rows"] = ps.empty_rows;
        p["empty_columns"] = ps.empty_columns;
        p["fixed_columns"] = ps.fixed_columns;
        p["singleton_rows"] = ps.singleton_rows;
        p["forcing_rows"] = ps.forcing_rows;
        p["redundant_rows"] = ps.redundant_rows;
        p["redundant_sides"] = ps.redundant_sides;
        p["free_column_singletons"] = ps.free_column_singletons;
        p["implied_free_column_singletons"] = ps.implied_free_column_singletons;
        p["dominated_columns"] = ps.dominated_columns;
        p["doubleton_equations"] = ps.doubleton_equations;
        p["duplicate_rows"] = ps.duplicate_rows;
        p["duplicate_columns"] = ps.duplicate_columns;
        p["dominated_duplicate_columns"] = ps.dominated_duplicate_columns;
        p["seconds"] = ps.seconds;
        p["reduced_iterations"] = r.reduced_iterations;
        p["final_iterations"] = r.final_iterations;
        p["singular_bases"] = r.singular_bases;
        p["fallback"] = r.fell_back ? nlohmann::json(r.fallback_reason) : nlohmann::json(nullptr);
        j["presolve"] = p;
        std::cout << j.dump() << "\n";
    } else {
        print_header(path, problem, t);
        if (has_point) std::printf("objective   %.12g\n", r.solver.objective());
        std::printf("iterations  %lld (reduced LP %lld, original LP warm %lld)\n", static_cast<long long>(r.iterations),
                    static_cast<long long>(r.reduced_iterations), static_cast<long long>(r.final_iterations));
        std::printf("presolve    %d rows, %d columns, %lld nonzeros removed in %d passes, %.3f s\n", ps.rows_removed,
                    ps.columns_removed, static_cast<long long>(ps.nonzeros_removed), ps.passes, ps.seconds);
        std::printf("            empty rows %d, empty columns %d, fixed %d, singleton rows %d, forcing %d, redundant %d,\n"
                    "            redundant sides %d, free singletons %d, implied free %d, dominated %d, doubletons %d,\n"
                    "            duplicate rows %d, duplicate columns %d (merged) and %d (dominated)\n",
                    ps.empty_rows, ps.empty_columns, ps.fixed_columns, ps.singleton_rows, ps.forcing_rows,
                    ps.redundant_rows, ps.redundant_sides, ps.free_column_singletons, ps.implied_free_column_singletons,
                    ps.dominated_columns, ps.doubleton_equations, ps.duplicate_rows, ps.duplicate_columns,
                    ps.dominated_duplicate_columns);
        if (r.fell_back) std::printf("            fell back to the original LP: %s\n", r.fallback_reason.c_str());
        std::printf("time        %.3f s\n", r.seconds);
    }
    return exit_code_for(t);
}

inline int solve_command(int argc, char** argv, const std::atomic<bool>& stop) {
    args a(argc, argv, 2, {"--time-limit"}, {"--json", "--relax", "--quiet", "--no-knapsack-cuts", "--no-cmir-cuts", "--no-presolve", "--help"});
    if (a.has("--help")) {
        std::cout << solve_usage;
        return exit_ok;
    }
    if (a.positional().size() != 1) throw args::usage(std::string("solve needs exactly one file\n") + solve_usage);
    const std::string& path = a.positional()[0];
    lp::lp_problem problem = io::read_mps(path);
    if (problem.is_mip() && !a.has("--relax")) return solve_mip(problem, path, a, stop);
    lp::simplex_options opt;
    opt.lim.time = budget::after_seconds(a.number("--time-limit", std::numeric_limits<double>::infinity(), true), &stop);
    if (!a.has("--no-presolve")) return solve_lp_presolved(problem, path, a, opt);
    lp::simplex_solver solver(problem, opt);
    const termination t = solver.solve();
    const auto& st = solver.statistics();
    // A stopped simplex iterate is not a solution: no objective unless optimal.
    const bool has_point = t == termination::optimal;
    if (a.has("--json")) {
        nlohmann::json j = summary_json(problem, t, has_point, solver.objective(), st.seconds);
        j["iterations"] = st.iterations;
        j["presolve"] = nullptr;
        std::cout << j.dump() << "\n";
    } else {
        print_header(path, problem, t);
        if (has_point) std::printf("objective   %.12g\n", solver.objective());
        std::printf("iterations  %lld (primal %lld, dual %lld, bound flips %lld)\n",
                    static_cast<long long>(st.iterations), static_cast<long long>(st.primal_iterations),
                    static_cast<long long>(st.dual_iterations), static_cast<long long>(st.bound_flips));
        std::printf("presolve    off\n");
        std::printf("time        %.3f s\n", st.seconds);
    }
    return exit_code_for(t);
}

} // namespace scanplan::cli
