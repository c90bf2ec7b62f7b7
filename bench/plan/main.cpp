// bench/plan: the paper's Table 2 on the shipped scenes (standpoints, seconds, tour
// length, proven gap, auto's stage per method) and a table of redundancy 1 vs 2 (up to K).
// usage: scanplan_bench_plan [--time-limit S] [--max-candidates N] [--methods a,b] [--max-redundancy K] [SCENE.geojson ...]
//   methods: twostep, onestep, localsearch, ls+onestep (the default four) and auto; --max-redundancy 0 skips the second table
//        scanplan_bench_plan --tolerances 0,0.02,0.05 [--time-limit S] [--max-candidates N] [SCENE.geojson ...]
//   only the coverage-tolerance table: TwoStep per scene and tolerance (standpoints, tour, proven, time, rows)
//        scanplan_bench_plan --proof [--time-limit S] [--methods a,b] [--redundancy K] [SCENE.geojson ...]
//   only the proof table: per scene and method, each run in a child process (its peak memory):
//   standpoints and bound, tour and bound, proven gap, OneStep's root gap, live candidates and pairs, nodes, seconds
//   --zero-half on|off (any table): zero-half cuts in the count level (plan_options::zero_half_cuts, default off)
// Every plan either table reports is checked against the scene's definition by the tests'
// independent checks (tests/support/plan_checks.hpp); the "checks" column counts what failed.
#include <scanplan/geometry/compute_scene_geometry.hpp>
#include <scanplan/geometry/coverage_tolerance.hpp>
#include <scanplan/graph/algorithms.hpp>
#include <scanplan/survey_io/scene.hpp>
#include <scanplan/scan/detail/coverage_rows.hpp>
#include <scanplan/scan/planner.hpp>

#include "../../tests/support/plan_checks.hpp"

/// --zero-half on|off: plan_options::zero_half_cuts of every run.
static bool count_zero_half_cuts = scanplan::scan::plan_options{}.zero_half_cuts;

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <sstream>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <string>
#include <vector>

namespace {

/// Bridges of the plan's registration network (single registrations whose failure splits it).
int bridges_of(const scanplan::scan::plan& p, int n) {
    std::vector<std::pair<int, int>> edges;
    for (const auto& l : p.registration) edges.emplace_back(l.a, l.b);
    return static_cast<int>(scanplan::graph::bridges(n, edges).size());
}

/// The independent checks of a plan: "ok", or how many failed (each printed to stderr).
std::string checks_of(const scanplan::geometry::scene_geometry& g, const scanplan::scan::plan& p, int redundancy, bool closed,
                      const std::string& what) {
    const auto bad = scanplan::test_support::plan_violations(g, p, redundancy, closed);
    for (const auto& b : bad) std::fprintf(stderr, "checks: %s: %s\n", what.c_str(), b.c_str());
    return bad.empty() ? "ok" : std::to_string(bad.size()) + " failed";
}

/// "proven" gap of a plan: 0 when both levels are proven, the last level's relative gap otherwise, "-" for heuristics.
std::string gap_of(const scanplan::scan::plan& p) {
    if (p.optimal) return "0";
    if (p.method == scanplan::scan::plan_method::localsearch) return "-";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * p.gap);
    return buf;
}

/// The coverage-tolerance table: TwoStep at each tolerance on one geometry per scene.
void tolerance_table(const std::vector<std::string>& files, const std::vector<double>& tolerances, double time_limit,
                     int max_candidates) {
    std::printf("Coverage tolerance (TwoStep, time limit %.0f s per run; rows = wall coverage rows before / after\n"
                "dropping implied rows; longest / total = unobserved coverable wall of the plan)\n", time_limit);
    std::printf("%-14s %6s %8s %7s %8s %7s %4s %5s %9s %6s %7s %8s %8s\n", "scene", "cands", "segments", "t [m]", "rows",
                "reduced", "sp", "bound", "tour [m]", "proven", "s", "longest", "total");
    for (const auto& f : files) {
        const auto s = scanplan::io::read_scene(f);
        auto g = scanplan::geometry::compute_scene_geometry(s.description);
        const int n = static_cast<int>(g.candidates.size());
        if (n > max_candidates) continue;
        const std::string name = std::filesystem::path(f).stem().string();
        for (double t : tolerances) {
            g.parameters.coverage_tolerance = t;
            const std::size_t rows = scanplan::geometry::tolerance_rows(g.segments, t).size();
            const std::size_t reduced = scanplan::scan::detail::reduced_rows(scanplan::geometry::tolerance_rows(g.segments, t)).size();
            scanplan::scan::plan_options opt;
            opt.zero_half_cuts = count_zero_half_cuts;
            opt.method = scanplan::scan::plan_method::twostep;
            opt.closed_tour = s.planning.closed_tour; // the scene file's tour
            opt.lim.time = scanplan::budget::after_seconds(time_limit);
            const auto p = scanplan::scan::solve_plan(g, opt);
            const auto u = scanplan::geometry::unobserved(g.segments, g.candidates.size(), p.standpoints);
            std::printf("%-14s %6d %8zu %7.3f %8zu %7zu %4zu %5.0f %9.2f %6s %7.1f %8.4f %8.4f\n", name.c_str(), n, g.segments.size(), t,
                        rows, reduced, p.standpoints.size(), std::ceil(p.bound_standpoints - 1e-6), p.tour_length,
                        p.optimal ? "yes" : "no", p.time_s, u.longest, u.total);
            std::fflush(stdout);
        }
    }
}

} // namespace

/// What one run of the proof table reports (plain data: it crosses a pipe from the child).
struct proof_figures {
    int standpoints = 0;
    double bound_standpoints = 0, tour = 0, bound_tour = 0, gap = 0, seconds = 0;
    long long nodes = 0;
    bool optimal = false, tour_search = false;
    double root_bound = 0, route_bound = 0;
    int candidates = 0, live_candidates = 0;
    long pairs = 0, live_pairs = 0;
    char status[24] = {};
    char checks[16] = {}; ///< the independent plan checks: "ok" or "N failed"
};

/// Runs one method in a child process and returns its figures and its peak resident memory [MiB].
std::pair<proof_figures, double> run_in_child(const scanplan::geometry::scene_geometry& g, const scanplan::scan::plan_options& opt,
                                              const std::string& what) {
    int fd[2];
    if (pipe(fd) != 0) return {};
    const pid_t pid = fork();
    if (pid == 0) {
        close(fd[0]);
        const auto p = scanplan::scan::solve_plan(g, opt);
        proof_figures f;
        f.standpoints = static_cast<int>(p.standpoints.size());
        f.bound_standpoints = p.bound_standpoints;
        f.tour = p.tour_length;
        f.bound_tour = p.bound_tour_length;
        f.gap = p.gap;
        f.seconds = p.time_s;
        f.nodes = p.nodes;
        f.optimal = p.optimal;
        f.tour_search = p.tour_search.ran;
        f.root_bound = p.tour_search.root_bound;
        f.route_bound = p.tour_search.route_bound;
        f.candidates = p.tour_search.candidates;
        f.live_candidates = p.tour_search.live_candidates;
        f.pairs = p.tour_search.pairs;
        f.live_pairs = p.tour_search.live_pairs;
        std::snprintf(f.status, sizeof f.status, "%s", std::string(scanplan::to_string(p.status)).c_str());
        const std::string checks = p.standpoints.empty() ? "-" : checks_of(g, p, opt.redundancy, opt.closed_tour, what);
        std::snprintf(f.checks, sizeof f.checks, "%s", checks.c_str());
        const ssize_t w = write(fd[1], &f, sizeof f);
        _exit(w == static_cast<ssize_t>(sizeof f) ? 0 : 1);
    }
    close(fd[1]);
    proof_figures f;
    const ssize_t got = read(fd[0], &f, sizeof f);
    close(fd[0]);
    int status = 0;
    rusage use{};
    wait4(pid, &status, 0, &use);
    if (got != static_cast<ssize_t>(sizeof f)) std::snprintf(f.status, sizeof f.status, "%s", "child failed");
    return {f, static_cast<double>(use.ru_maxrss) / 1024.0}; // ru_maxrss: KiB on Linux
}

/// The proof table (issue: OneStep proven on real scenes): per scene and method.
void proof_table(const std::vector<std::string>& files, const std::vector<std::string>& methods, double time_limit,
                 int max_candidates, int redundancy) {
    std::printf("Proofs (time limit %.0f s per run, redundancy %d, each run in its own process): sp (bound), tour (bound),\n"
                "proven gap, root gap = (tour - root LP bound) / tour of OneStep's tour level, live = candidates / pairs the\n"
                "bounds left, peak = the run's resident memory, geometry included; proof = seconds to the proof ('-': not\n"
                "proven); checks = the independent plan checks of tests/support/plan_checks.hpp\n",
                time_limit, redundancy);
    std::printf("%-14s %-11s %4s %7s %9s %9s %7s %7s %11s %15s %8s %8s %7s %6s %-12s %s\n", "scene", "method", "sp", "(bound)", "tour",
                "(bound)", "gap", "root", "live cands", "live pairs", "nodes", "peak MiB", "s", "proof", "status", "checks");
    for (const auto& file : files) {
        const auto s = scanplan::io::read_scene(file);
        const auto g = scanplan::geometry::compute_scene_geometry(s.description);
        if (static_cast<int>(g.candidates.size()) > max_candidates) continue;
        const std::string name = std::filesystem::path(file).stem().string();
        std::vector<proof_figures> runs;
        for (const auto& m : methods) {
            scanplan::scan::plan_options opt;
            opt.zero_half_cuts = count_zero_half_cuts;
            opt.method = scanplan::scan::parse_method(m);
            opt.closed_tour = s.planning.closed_tour;
            opt.lim.time = scanplan::budget::after_seconds(time_limit);
            opt.redundancy = redundancy;
            const auto [f, peak] = run_in_child(g, opt, name + " " + m);
            runs.push_back(f);
            char root[16] = "-", cands[24] = "-", pairs[32] = "-", proof[16] = "-";
            if (f.tour_search && f.tour > 0) {
                std::snprintf(root, sizeof root, "%.1f%%", 100.0 * std::max(0.0, f.tour - f.root_bound) / f.tour);
                std::snprintf(cands, sizeof cands, "%d/%d", f.live_candidates, f.candidates);
                std::snprintf(pairs, sizeof pairs, "%ld/%ld", f.live_pairs, f.pairs);
            }
            if (f.optimal) std::snprintf(proof, sizeof proof, "%.1f", f.seconds);
            std::printf("%-14s %-11s %4d %7.1f %9.2f %9.2f %6.1f%% %7s %11s %15s %8lld %8.0f %7.1f %6s %-12s %s\n", name.c_str(),
                        m.c_str(), f.standpoints, f.bound_standpoints, f.tour, f.bound_tour, 100.0 * f.gap, root, cands, pairs,
                        f.nodes, peak, f.seconds, proof, f.status, f.checks);
            std::fflush(stdout);
        }
        // Where OneStep is proven: the other methods' tour gaps to its optimum (the paper: LocalSearch 0.7 %, TwoStep 17 %).
        for (std::size_t k = 0; k < methods.size(); ++k)
            if (methods[k] == "onestep" && runs[k].optimal && runs[k].tour > 0)
                for (std::size_t j = 0; j < methods.size(); ++j)
                    if (j != k && runs[j].standpoints == runs[k].standpoints)
                        std::printf("%-14s %-11s tour gap to OneStep's proven optimum: %.2f%%\n", "", methods[j].c_str(),
                                    100.0 * (runs[j].tour - runs[k].tour) / runs[k].tour);
    }
}

namespace {

const char* usage =
    "usage: scanplan_bench_plan [--time-limit S] [--max-candidates N] [--methods a,b] [--max-redundancy K] [SCENE.geojson ...]\n"
    "       scanplan_bench_plan --tolerances 0,0.02,0.05 [--time-limit S] [--max-candidates N] [SCENE.geojson ...]\n"
    "       scanplan_bench_plan --proof [--time-limit S] [--methods a,b] [--redundancy K] [SCENE.geojson ...]\n"
    "  methods: twostep, onestep, localsearch, ls+onestep (the default four) and auto; without scenes,\n"
    "  every scene of tests/data/scenes up to N candidates (660); --zero-half on|off: zero-half cuts in the count level (off)\n";

int run(int argc, char** argv) {
    double time_limit = 600.0;
    int max_candidates = 660, max_redundancy = 2, redundancy = 1;
    std::vector<std::string> methods = {"twostep", "onestep", "localsearch", "ls+onestep"}, files;
    std::vector<double> tolerances;
    bool proof = false;
    for (int k = 1; k < argc; ++k) {
        if (std::strcmp(argv[k], "--help") == 0) {
            std::fputs(usage, stdout);
            return 0;
        }
        if (std::strcmp(argv[k], "--proof") == 0) {
            proof = true;
            continue;
        }
        if (std::strcmp(argv[k], "--zero-half") == 0 && k + 1 < argc &&
            (std::strcmp(argv[k + 1], "on") == 0 || std::strcmp(argv[k + 1], "off") == 0)) {
            count_zero_half_cuts = std::strcmp(argv[++k], "on") == 0;
            continue;
        }
        if (std::strcmp(argv[k], "--time-limit") == 0 && k + 1 < argc) time_limit = std::stod(argv[++k]);
        else if (std::strcmp(argv[k], "--max-candidates") == 0 && k + 1 < argc) max_candidates = std::stoi(argv[++k]);
        else if (std::strcmp(argv[k], "--max-redundancy") == 0 && k + 1 < argc) max_redundancy = std::stoi(argv[++k]);
        else if (std::strcmp(argv[k], "--redundancy") == 0 && k + 1 < argc) redundancy = std::stoi(argv[++k]);
        else if (std::strcmp(argv[k], "--tolerances") == 0 && k + 1 < argc) {
            std::stringstream ss(argv[++k]);
            for (std::string t; std::getline(ss, t, ',');) tolerances.push_back(std::stod(t));
        } else if (std::strcmp(argv[k], "--methods") == 0 && k + 1 < argc) {
            methods.clear();
            std::stringstream ss(argv[++k]);
            for (std::string m; std::getline(ss, m, ',');) methods.push_back(m);
        } else if (argv[k][0] == '-') {
            std::fprintf(stderr, "scanplan_bench_plan: unknown option %s (or its value is missing)\n%s", argv[k], usage);
            return 2;
        } else files.emplace_back(argv[k]);
    }
    if (files.empty()) {
        for (const auto& e : std::filesystem::directory_iterator(SCANPLAN_SCENES))
            if (e.path().extension() == ".geojson") files.push_back(e.path().string());
        std::sort(files.begin(), files.end());
    }
    if (!tolerances.empty()) {
        tolerance_table(files, tolerances, time_limit, max_candidates);
        return 0;
    }
    if (proof) {
        proof_table(files, methods, time_limit, max_candidates, redundancy);
        return 0;
    }
    std::printf("Table 2 (time limit %.0f s per method; LocalSearch np=2, i=2)\n", time_limit);
    std::printf("%-14s %6s", "scene", "cands");
    for (const auto& m : methods)
        std::printf(" | %-11s %4s %8s %9s %7s %6s %-11s %-8s", m.c_str(), "sp", "s", "tour", "gap", "proven", "stage", "checks");
    std::printf("\n");
    struct redundancy_cell {
        int sp, bridges;
        double tour, s;
        bool proven;
        std::string checks;
    };
    std::vector<std::pair<std::string, std::vector<redundancy_cell>>> rows; // per scene, per k = 1..max_redundancy
    for (const auto& f : files) {
        const auto s = scanplan::io::read_scene(f);
        const auto g = scanplan::geometry::compute_scene_geometry(s.description);
        const int n = static_cast<int>(g.candidates.size());
        if (n > max_candidates) continue;
        const std::string name = std::filesystem::path(f).stem().string();
        std::vector<scanplan::scan::plan> plans;
        for (const auto& m : methods) {
            scanplan::scan::plan_options opt;
            opt.zero_half_cuts = count_zero_half_cuts;
            opt.method = scanplan::scan::parse_method(m);
            opt.closed_tour = s.planning.closed_tour; // the scene file's tour
            opt.lim.time = scanplan::budget::after_seconds(time_limit);
            plans.push_back(scanplan::scan::solve_plan(g, opt));
        }
        std::printf("%-14s %6d", name.c_str(), n);
        for (std::size_t i = 0; i < methods.size(); ++i)
            std::printf(" | %-11s %4zu %8.1f %9.2f %7s %6s %-11s %-8s", "", plans[i].standpoints.size(), plans[i].time_s,
                        plans[i].tour_length, gap_of(plans[i]).c_str(), plans[i].optimal ? "yes" : "no",
                        plans[i].stage.empty() ? "-" : plans[i].stage.c_str(),
                        plans[i].standpoints.empty() ? "-"
                                                     : checks_of(g, plans[i], 1, s.planning.closed_tour, name + " " + methods[i]).c_str());
        std::printf("\n");
        for (const auto& p : plans) // auto: how long each stage ran
            if (!p.stages.empty()) {
                std::printf("%-14s auto stages:", "");
                for (const auto& st : p.stages)
                    std::printf(" %s %s", st.name.c_str(),
                                st.ran ? (std::to_string(st.seconds).substr(0, std::to_string(st.seconds).find('.') + 2) + " s " +
                                          std::string(scanplan::to_string(st.status)) + (st.produced ? " (plan)" : ""))
                                             .c_str()
                                       : ("skipped (" + st.note + ")").c_str());
                std::printf("; tour bound %.2f m\n", p.bound_tour_length);
            }
        // The goal for LocalSearch: within 1 % of OneStep's tour in at most a fifth of its time.
        const auto at = [&](const char* m) {
            const auto it = std::find(methods.begin(), methods.end(), m);
            return it == methods.end() ? -1 : static_cast<int>(it - methods.begin());
        };
        if (const int ls = at("localsearch"), os = at("onestep"); ls >= 0 && os >= 0 && plans[os].tour_length > 0)
            std::printf("%-14s LocalSearch / OneStep: tour %.4f, time %.3f (OneStep %s)\n", "", plans[ls].tour_length / plans[os].tour_length,
                        plans[ls].time_s / std::max(1e-9, plans[os].time_s), plans[os].optimal ? "proven" : "stopped at the limit");
        std::fflush(stdout);
        rows.emplace_back(name, std::vector<redundancy_cell>{});
        for (int k = 1; k <= max_redundancy; ++k) {
            scanplan::scan::plan_options opt;
            opt.zero_half_cuts = count_zero_half_cuts;
            opt.method = scanplan::scan::plan_method::twostep;
            opt.lim.time = scanplan::budget::after_seconds(time_limit);
            opt.redundancy = k;
            const auto p = scanplan::scan::solve_plan(g, opt);
            rows.back().second.push_back(
                {static_cast<int>(p.standpoints.size()), bridges_of(p, n), p.tour_length, p.time_s, p.optimal,
                 p.standpoints.empty() ? "-" : checks_of(g, p, k, opt.closed_tour, name + " k=" + std::to_string(k))});
        }
    }
    std::printf("\nRedundancy 1 to %d (TwoStep; bridges = single registrations whose failure splits the network,\n"
                "counted before pruning; sp 0 = infeasible or no plan within the limit)\n",
                max_redundancy);
    std::printf("%-14s", "scene");
    for (int k = 1; k <= max_redundancy; ++k)
        std::printf(" | k=%-2d %4s %9s %7s %7s %6s %-8s", k, "sp", "tour", "bridges", "s", "proven", "checks");
    std::printf("\n");
    for (const auto& [scene, cells] : rows) {
        std::printf("%-14s", scene.c_str());
        for (const auto& c : cells)
            std::printf(" | %4s %4d %9.2f %7d %7.1f %6s %-8s", "", c.sp, c.tour, c.bridges, c.s, c.proven ? "yes" : "no",
                        c.checks.c_str());
        std::printf("\n");
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) { // unreadable scene, bad number, ...: say so, no abort
        std::fprintf(stderr, "scanplan_bench_plan: %s\n", e.what());
        return 2;
    }
}
