// `scanplan tsp FILE.tsp`: reads a TSPLIB instance and solves it exactly by
// branch-and-cut, printing the tour length or one JSON object with the tour.
#pragma once

#include "args.hpp"
#include "exit_codes.hpp"

#include <scanplan/graph/tsp.hpp>
#include <scanplan/io/tsplib.hpp>

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdio>
#include <iostream>
#include <limits>
#include <vector>

namespace scanplan::cli {

inline constexpr const char* tsp_usage =
    "usage: scanplan tsp FILE.tsp [--time-limit S] [--json] [--quiet] [--[no-]lin-kernighan] [--[no-]combs]\n"
    "  Solves a symmetric TSPLIB instance (EUC_2D, CEIL_2D, ATT, GEO, EXPLICIT) to proven optimality.\n"
    "  --time-limit S  stop after S seconds with the best tour so far (status time_limit)\n"
    "  --json          print {status, length, tour (0-based), bound, nodes, time_s}\n"
    "  --quiet         no progress log\n"
    "  --lin-kernighan, --no-lin-kernighan  start tour by Chained Lin-Kernighan, or by iterated 2-opt + Or-opt\n"
    "  --combs, --no-combs  separate block combs in the branch-and-cut (default: at the root), or not\n"
    "  --comb-depth D  combs only at nodes of depth <= D (default 0: the root; -1: every depth)\n";

inline int tsp_command(int argc, char** argv, const std::atomic<bool>& stop) {
    args a(argc, argv, 2, {"--time-limit", "--comb-depth"}, {"--json", "--quiet", "--help", "--lin-kernighan", "--no-lin-kernighan", "--combs", "--no-combs"});
    if (a.has("--help")) {
        std::cout << tsp_usage;
        return exit_ok;
    }
    if (a.positional().size() != 1) throw args::usage(std::string("tsp needs exactly one file\n") + tsp_usage);
    const io::tsp_instance inst = io::read_tsplib(a.positional()[0]);
    graph::tsp_options opt;
    opt.lim.time = budget::after_seconds(a.number("--time-limit", std::numeric_limits<double>::infinity(), true), &stop);
    if (a.has("--lin-kernighan")) opt.lin_kernighan = true;
    if (a.has("--no-lin-kernighan")) opt.lin_kernighan = false;
    if (a.has("--combs")) opt.combs = true;
    if (a.has("--no-combs")) opt.combs = false;
    opt.comb_max_depth = static_cast<int>(a.number("--comb-depth", opt.comb_max_depth, false));
    const bool json = a.has("--json");
    if (!a.has("--quiet"))
        opt.log.sink = [json](std::string_view line) { (json ? std::cerr : std::cout) << line << std::endl; };
    // The search asks for distances many millions of times (pricing, local search): up to 4,000
    // cities they come from a table (64 MB at most), beyond from the instance's formula.
    const int n = inst.dimension;
    std::vector<int> table;
    if (n <= 4000) {
        table.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) table[static_cast<std::size_t>(i) * n + j] = inst.distance(i, j);
    }
    const auto dist = [&inst, &table, n](int i, int j) {
        return static_cast<double>(table.empty() ? inst.distance(i, j) : table[static_cast<std::size_t>(i) * n + j]);
    };
    const graph::tsp_result r = graph::solve_tsp(inst.dimension, dist, opt);
    if (json) {
        nlohmann::json j;
        j["status"] = std::string(to_string(r.status));
        j["length"] = r.tour.empty() ? nlohmann::json(nullptr) : nlohmann::json(inst.tour_length(r.tour));
        j["tour"] = r.tour;
        j["bound"] = r.bound;
        j["nodes"] = r.nodes;
        j["root_bound"] = r.root_bound;
        j["core_edges"] = r.core_edges;
        j["start_length"] = r.start_length;
        j["cut_root_bound"] = r.cut_root_bound;
        j["combs"] = r.combs;
        j["time_s"] = r.seconds;
        std::cout << j.dump() << "\n";
    } else {
        std::printf("instance    %s (%d cities, %s)\n", inst.name.c_str(), inst.dimension, inst.edge_weight_type.c_str());
        std::printf("status      %s\n", std::string(to_string(r.status)).c_str());
        if (!r.tour.empty()) std::printf("length      %lld\n", inst.tour_length(r.tour));
        std::printf("bound       %.6f (subtour LP %.6f)\n", r.bound, r.root_bound);
        std::printf("nodes       %lld, core edges %d (priced %d), root cuts %d\n", static_cast<long long>(r.nodes),
                    r.core_edges, r.priced_edges, r.cuts);
        std::printf("time        %.3f s\n", r.seconds);
    }
    if (is_limit(r.status) && !r.tour.empty()) return exit_stopped;
    return exit_code_for(r.status);
}

} // namespace scanplan::cli
