// The tour level on a core of its edges (OneStep's level 2): each node's cheapest
// edges in the LP, the others priced in by reduced cost at the root, a final check proves the core's optimum.
#pragma once

#include "../../graph/edge_cut_shore.hpp"
#include "../../model/cuts.hpp"
#include "../../model/incremental_lp.hpp"
#include "tour_level.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::scan::detail {

/// How the core starts and grows.
struct tour_core_options {
    int neighbours = 10;     ///< each tour node's cheapest free edges start in the core
    int price_batch = 500;   ///< most edges priced in per pricing round
    int root_rounds = 300;   ///< cut rounds of the root LP, at most (the time share and the stall rule end it first)
    double root_time_share = 0.5; ///< of the time left, for the root's rounds
    int min_growth = 2000;   ///< steps a pass adds when the final check asks for more: max(this, core size)
    int row_pair_flows = 3000; ///< root rounds: max-flows per round for the lifted covering-tour cuts ...
    int row_pair_cuts = 100;   ///< ... and the most violated distinct cuts added per round
    int search_root_cut_rounds = 5; ///< the search on the core starts from the root's cuts: few rounds of its own
    int root_purge_rows = 600; ///< the root LP drops its cuts of zero dual when it holds this many (or twice the last kept)
};

/// What the core solve did, for the log and the bench.
struct tour_core_report {
    long core_edges = 0;   ///< edges in the last pass's model
    long priced = 0;       ///< edges priced in at the roots
    int passes = 0;        ///< models solved (a pass adds the edges the final check asks for)
    int purges = 0;        ///< root LPs rebuilt without their cuts of zero dual
};

/// The edges of `tp` that start in the core: every edge with y fixed above 0,
/// the edges of the start cycle, every depot edge, and each node's
/// `neighbours` cheapest free edges.
inline std::vector<char> initial_tour_core(const network_problem& np, const tour_problem& tp,
                                           const std::vector<int>& start_cycle, int neighbours) {
    const int m = np.nodes;
    std::vector<char> in(tp.edges.size(), 0);
    std::vector<std::vector<int>> at(static_cast<std::size_t>(m) + 1);
    std::map<std::pair<int, int>, int> index;
    for (std::size_t e = 0; e < tp.edges.size(); ++e) {
        const tour_edge& te = tp.edges[e];
        if (te.lower > 0.0 || te.a == m || te.b == m) in[e] = 1;
        at[te.a].push_back(static_cast<int>(e));
        at[te.b].push_back(static_cast<int>(e));
        index.emplace(std::make_pair(std::min(te.a, te.b), std::max(te.a, te.b)), static_cast<int>(e));
    }
    for (std::size_t i = 0; i + 1 < start_cycle.size() + (start_cycle.size() > 2 ? 1 : 0); ++i) {
        const int a = start_cycle[i], b = start_cycle[(i + 1) % start_cycle.size()];
        if (auto it = index.find({std::min(a, b), std::max(a, b)}); it != index.end()) in[it->second] = 1;
    }
    for (int v = 0; v < m; ++v) {
        std::vector<int>& es = at[v];
        const auto k = static_cast<std::ptrdiff_t>(std::min<std::size_t>(static_cast<std::size_t>(neighbours), es.size()));
        std::partial_sort(es.begin(), es.begin() + k, es.end(),
                          [&](int a, int b) { return tp.edges[a].cost < tp.edges[b].cost; });
        for (std::ptrdiff_t t = 0; t < k; ++t) in[es[t]] = 1;
    }
    return in;
}

/// The cuts of `from` to carry into `into` (a model of the same columns): every
/// row of `cut_rows` except those whose dual in `cut_dual` is 0 (rows added
/// after the last priced LP have no entry there and are kept).
inline std::vector<int> carry_cuts(const model& from, const std::vector<constraint>& cut_rows,
                                   const std::vector<double>& cut_dual, model& into, std::vector<bounded_expr>& exprs) {
    std::vector<int> carried;
    for (std::size_t i = 0; i < cut_rows.size(); ++i) {
        if (i < cut_dual.size() && cut_dual[i] == 0.0) continue;
        linear_expr e;
        for (const linear_term& t : from.expression(cut_rows[i]).terms()) e.add_term(into.var_at(t.v.index()), t.coef);
        exprs.push_back(bounded_expr{std::move(e), from.lower(cut_rows[i]), from.upper(cut_rows[i])});
        carried.push_back(static_cast<int>(i));
    }
    return carried;
}

/// The tour level as solve_tour_level solves it (default formulation), on a
/// core of the edges. Each pass: the model over the core's edges and its
/// root on the live LP, where each round prices in the edges outside the core
/// of reduced cost rc_e = c_e - pi(deg a) - pi(deg b) - sum_k pi_k a_k(e) < 0
/// (a_k(e) read off cut k's recorded shore) and, when none is left, separates
/// the tour cuts (generalized subtour, rooted and covering-tour), until
/// neither adds, the bound stalls or the root's share of the time is spent.
/// With `root` the last LP's value, a plan using the edges E' left out costs
/// at least root + rc(E'): at least root + the least rc_e when none is
/// negative (pricing finished), at least root + the negative rc's in any
/// case (the bound outside the core). Branch-and-cut (solve_tour_model) then
/// runs on a fresh model of the core with the root's binding cuts; its
/// optimum z is optimal when pricing had finished and no edge left out has
/// root + rc_e < z, else the most promising of those edges join the core and
/// the next pass starts. A search stopped by a limit reports
/// min(core bound, bound outside the core), a bound on every plan.
inline level_result solve_tour_level_on_core(const network_problem& np, const tour_problem& tp,
                                             const std::vector<int>& start_cycle, const level_options& o,
                                             const tour_core_options& co = {}, tour_core_report* report = nullptr) {
    level_result out;
    if (o.lim.time.stop_requested()) {
        out.status = termination::interrupted;
        return out;
    }
    tour_core_report rep;
    int neighbours = co.neighbours;
    std::vector<char> in_core = initial_tour_core(np, tp, start_cycle, neighbours);
    for (;;) {
        ++rep.passes;
        tour_problem core = tp;
        core.edges.clear();
        std::vector<int> outside; // tp.edges indices not in the model
        for (std::size_t e = 0; e < tp.edges.size(); ++e)
            if (in_core[e]) core.edges.push_back(tp.edges[e]);
            else outside.push_back(static_cast<int>(e));
        tour_model tm = build_tour_level(np, core);
        const int k = static_cast<int>(tm.tour_var.size());
        const std::vector<int> tour_col = columns_of(tm.tour_var);

        // --- root: cut rounds and pricing on the live LP --------------------------------
        std::optional<incremental_lp> lp(std::in_place, tm.m);
        std::vector<constraint> cut_rows;
        std::vector<graph::edge_cut_shore> shores; // shores[i]: the edge part of cut_rows[i]
        double root = -lp::inf;
        termination lp_status = termination::optimal;
        std::vector<double> rc_outside; // per `outside` entry, from the final root duals
        std::vector<double> cut_dual;   // per cut row (those of the last priced LP), its dual there
        auto reduced_costs = [&]() {
            std::vector<double> pi_deg(static_cast<std::size_t>(k)), pi_cut;
            std::vector<int> live; // cut rows with a nonzero dual
            for (int v = 0; v < k; ++v) pi_deg[v] = lp->dual(tm.degree[v]);
            cut_dual.assign(cut_rows.size(), 0.0);
            for (std::size_t i = 0; i < cut_rows.size(); ++i) {
                const double pi = cut_dual[i] = lp->dual(cut_rows[i]);
                if (pi != 0.0) live.push_back(static_cast<int>(i)), pi_cut.push_back(pi);
            }
            std::vector<double> rc(outside.size());
            for (std::size_t t = 0; t < outside.size(); ++t) {
                const tour_edge& te = tp.edges[outside[t]];
                const int a = tm.tour_id[te.a], b = tm.tour_id[te.b];
                double r = te.cost - pi_deg[a] - pi_deg[b];
                for (std::size_t j = 0; j < live.size(); ++j) r -= pi_cut[j] * shores[live[j]].coefficient(a, b);
                rc[t] = r;
            }
            return rc;
        };
        // Each round: solve; price in the steps of negative reduced cost; when there
        // are none, separate; stop when neither adds, the bound stalls or the root's
        // share of the time is spent.
        const budget root_time = o.lim.time.share(co.root_time_share);
        lp->options().lim.time = root_time;
        double last = -lp::inf;
        int stall = 0, cut_rounds = 0;
        long purge_at = co.root_purge_rows;
        int source_row = 0; // the rotation of the row-pair sources over the rounds
        bool priced_out = false; // the last LP had no step of negative reduced cost left out
        for (;;) {
            lp_status = lp->solve();
            if (lp_status != termination::optimal) break;
            root = lp->objective_value();
            rc_outside = reduced_costs();
            std::vector<std::pair<double, int>> negative; // (rc, position in outside)
            for (std::size_t t = 0; t < outside.size(); ++t)
                if (rc_outside[t] < -1e-9 * std::max(1.0, tp.edges[outside[t]].cost)) negative.push_back({rc_outside[t], static_cast<int>(t)});
            priced_out = negative.empty();
            if (root_time.exhausted()) break;
            if (!negative.empty()) {
                std::sort(negative.begin(), negative.end());
                if (static_cast<int>(negative.size()) > co.price_batch) negative.resize(co.price_batch);
                std::vector<char> taken(outside.size(), 0);
                std::vector<column_entry> column;
                for (const auto& [rc, t] : negative) {
                    const tour_edge& te = tp.edges[outside[t]];
                    const int a = tm.tour_id[te.a], b = tm.tour_id[te.b];
                    column.assign({{tm.degree[a], 1.0}, {tm.degree[b], 1.0}});
                    for (std::size_t i = 0; i < shores.size(); ++i)
                        if (const double coef = shores[i].coefficient(a, b); coef != 0.0) column.push_back({cut_rows[i], coef});
                    tm.y.push_back(lp->add_var(te.lower, te.upper, var_type::integer, te.cost, column));
                    tm.local_edges.emplace_back(a, b);
                    core.edges.push_back(te);
                    in_core[outside[t]] = 1;
                    taken[t] = 1;
                    ++rep.priced;
                }
                std::vector<int> still;
                std::vector<double> rc_still;
                for (std::size_t t = 0; t < outside.size(); ++t)
                    if (!taken[t]) still.push_back(outside[t]), rc_still.push_back(rc_outside[t]);
                outside = std::move(still);
                rc_outside = std::move(rc_still);
                continue;
            }
            if (static_cast<long>(cut_rows.size()) >= purge_at) {
                // Keep the LP small: a fresh model of the core with the cuts of nonzero dual only
                // (the same optimum, its duals still feasible), solved anew.
                tour_model fresh = build_tour_level(np, core);
                std::vector<bounded_expr> kept;
                std::vector<graph::edge_cut_shore> kept_shores;
                for (int i : carry_cuts(tm.m, cut_rows, cut_dual, fresh.m, kept)) kept_shores.push_back(std::move(shores[i]));
                lp.reset();
                tm = std::move(fresh);
                lp.emplace(tm.m);
                lp->options().lim.time = root_time;
                cut_rows.clear();
                for (bounded_expr& e : kept) cut_rows.push_back(lp->add_constraint(std::move(e)));
                shores = std::move(kept_shores);
                cut_dual.assign(cut_rows.size(), 1.0);
                purge_at = std::max<long>(co.root_purge_rows, 2 * static_cast<long>(cut_rows.size()));
                ++rep.purges;
                continue;
            }
            stall = root - last <= 1e-4 * std::max(1.0, std::abs(root)) ? stall + 1 : 0;
            last = root;
            if (stall >= 3 || cut_rounds >= co.root_rounds) break;
            ++cut_rounds;
            graph::connectivity_separator tour(k, tm.local_edges, tour_col, columns_of(tm.y), 2);
            graph::rooted_subtour_cuts rooted = tour_level_cuts(np, core, tm);
            rooted.set_row_pair_limits(co.row_pair_flows, co.row_pair_cuts);
            rooted.set_next_source_row(source_row);
            std::vector<graph::edge_cut_shore> found;
            tour.record_shores(&found);
            rooted.record_shores(&found);
            mip::cut_sink sink;
            const mip::separation_point p{lp->values(), false, 0};
            tour.separate(p, sink);
            rooted.separate(p, sink);
            source_row = rooted.next_source_row();
            if (sink.size() != found.size())
                throw invalid_argument("scan.tour_core", "a tour cut without its shore (internal error)");
            if (sink.empty()) break;
            for (std::size_t i = 0; i < sink.size(); ++i) {
                cut_rows.push_back(lp->add_constraint(to_constraint(tm.m, sink.cuts()[i])));
                shores.push_back(std::move(found[i]));
            }
        }
        rep.core_edges = static_cast<long>(core.edges.size());
        if (lp_status == termination::infeasible && !outside.empty()) {
            // No plan on these edges (no pricing without duals): twice the neighbours, and again.
            neighbours *= 2;
            const std::vector<char> more = initial_tour_core(np, tp, start_cycle, neighbours);
            for (std::size_t e = 0; e < in_core.size(); ++e) in_core[e] = in_core[e] || more[e];
            continue;
        }
        if (lp_status != termination::optimal && !(is_limit(lp_status) && root > -lp::inf)) {
            // a proof of infeasibility, a numerical failure, or a limit before any root LP
            out.status = is_limit(lp_status) || lp_status == termination::infeasible ? lp_status : termination::numerical_error;
            break;
        }
        // Every plan using steps left out costs at least root + sum of their rc: at least
        // root + the negative rc's (times their upper bounds), or, when none is negative,
        // root + the least rc. (After a limit, root and rc_outside are the last optimal LP's.)
        double least_outside = root;
        {
            double negative_sum = 0.0, least = lp::inf;
            for (std::size_t t = 0; t < outside.size(); ++t) {
                if (rc_outside[t] < 0.0) negative_sum += rc_outside[t] * tp.edges[outside[t]].upper;
                least = std::min(least, rc_outside[t]);
            }
            least_outside = negative_sum < 0.0 ? root + negative_sum : root + (outside.empty() ? lp::inf : least);
        }
        if (o.log.enabled(log_level::info))
            o.log(log_level::info, "tour core: pass " + std::to_string(rep.passes) + ", " + std::to_string(core.edges.size()) +
                                       " of " + std::to_string(tp.edges.size()) + " edges (" + std::to_string(rep.priced) +
                                       " priced in), root LP " + std::to_string(root) +
                                       (priced_out ? " over every step" : " (pricing not finished)") + ", bound outside the core " +
                                       std::to_string(least_outside) + ", " + std::to_string(cut_rows.size()) + " cuts");

        // --- branch-and-cut on the core --------------------------------------------------
        // A fresh model over the core's steps (the same columns, built in the same order)
        // with the root's binding cuts only: those of nonzero dual at the last priced LP and
        // those added after it. The separators find the others again where they bind.
        tour_model bc = build_tour_level(np, core);
        if (bc.m.num_vars() != tm.m.num_vars())
            throw invalid_argument("scan.tour_core", "the core model's columns differ from the root's (internal error)");
        std::vector<bounded_expr> carried;
        carry_cuts(tm.m, cut_rows, cut_dual, bc.m, carried);
        const long kept = static_cast<long>(carried.size());
        for (bounded_expr& e : carried) bc.m.add_constraint(std::move(e));
        if (o.log.enabled(log_level::info))
            o.log(log_level::info, "tour core: branch-and-cut on " + std::to_string(core.edges.size()) + " steps with " +
                                       std::to_string(kept) + " of the root's " + std::to_string(cut_rows.size()) + " cuts");
        out = solve_tour_model(np, core, bc, start_cycle, o, co.search_root_cut_rounds);
        // The core's root bound holds for plans inside the core, least_outside for the others.
        out.root_bound = std::min(out.root_bound > 0.0 ? out.root_bound : root, least_outside);
        const double z = out.objective;
        if (out.status == termination::optimal) {
            // With duals feasible for every step (priced out), a step e left out is in a
            // better plan only if root + rc_e < z; without, the steps of negative rc join too.
            const double target = z - 1e-6 * std::max(1.0, std::abs(z));
            std::vector<std::pair<double, int>> needed; // (rc, edge)
            for (std::size_t t = 0; t < outside.size(); ++t)
                if (root + rc_outside[t] < target || (!priced_out && rc_outside[t] < 0.0))
                    needed.push_back({rc_outside[t], outside[t]});
            if (needed.empty() && priced_out) break; // no edge left out is in a better plan
            if (o.lim.time.exhausted()) { // no time for another pass: the core's optimum is not proven
                out.status = termination::time_limit;
                out.bound = std::min(z, least_outside);
                break;
            }
            // The most promising first (least root + rc), at most as many as the core holds
            // (or co.min_growth), so that the core stays sparse while it grows.
            const std::size_t asked = needed.size();
            std::stable_sort(needed.begin(), needed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
            const std::size_t grow = std::max<std::size_t>(core.edges.size(), static_cast<std::size_t>(co.min_growth));
            if (needed.size() > grow) needed.resize(grow);
            o.log(log_level::info, "tour core: " + std::to_string(asked) + " steps left out could shorten the route; adding " +
                                       std::to_string(needed.size()) + " of them and solving again");
            for (const auto& entry : needed) in_core[entry.second] = 1;
            continue;
        }
        out.bound = std::min(out.bound, least_outside);
        break;
    }
    if (report) *report = rep;
    return out;
}

} // namespace scanplan::scan::detail
