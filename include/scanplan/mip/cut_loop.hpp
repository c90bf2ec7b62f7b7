// The cut loop of one node: solve the LP, enforce lazy constraints at integral points, separate cuts
// (Gomory cuts at the root, cliques, knapsack covers, c-MIR, zero-half) at fractional ones, until nothing is added.
#pragma once

#include "../core/error.hpp"
#include "../core/limits.hpp"
#include "../core/status.hpp"
#include "cut_admission.hpp"
#include "cut_pool.hpp"
#include "detail/clique.hpp"
#include "detail/cmir.hpp"
#include "detail/gomory.hpp"
#include "detail/knapsack_cover.hpp"
#include "detail/zero_half.hpp"
#include "options.hpp"
#include "separation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

namespace scanplan::mip {

/// The LP point a node's cut loop ended at.
struct node_lp_point {
    termination status = termination::not_solved; ///< of the last LP solve (infeasible also for an empty violated row)
    std::vector<double> x;                         ///< the LP point when status is optimal
    bool integral = false;                         ///< every integer column integral
};

template <class Lp>
class cut_loop {
public:
    cut_loop(const mip_options& opt, const std::vector<char>& is_int, cut_pool& pool, separation& sep,
             const detail::knapsack_cover_separator& knapsacks, const detail::cmir_separator& cmir,
             const detail::clique_separator& cliques, const detail::zero_half_separator& zero_half,
             mip_statistics& stats)
        : opt_(opt), is_int_(is_int), pool_(pool), sep_(sep), knapsacks_(knapsacks), cmir_(cmir), cliques_(cliques),
          zero_half_(zero_half), stats_(stats) {}

    /// Solves the LP at the current bounds with separation rounds (opt.root_cut_rounds at depth 0,
    /// opt.node_cut_rounds elsewhere, fewer on tailing off). Stops early once the LP reaches
    /// `cutoff`. `sense` and `clock` only serve the root's detail log.
    template <class SolveLp>
    node_lp_point solve(Lp& lp, int depth, double cutoff, SolveLp&& solve_lp, double sense, const stopwatch& clock) {
        const int max_rounds = depth == 0 ? opt_.root_cut_rounds : opt_.node_cut_rounds;
        int rounds = 0, stall = 0;
        double last_z = -lp::inf;
        bool separating = true;
        cut_sink sink;
        node_lp_point pt;
        for (;;) {
            empty_infeasible_ = false;
            pt.status = solve_lp(std::numeric_limits<std::int64_t>::max());
            if (pt.status != termination::optimal) return pt;
            const double z = lp.objective();
            pt.x = lp.primal();
            pt.integral = integral(pt.x);
            if (z >= cutoff) return pt; // the caller prunes
            int added = readmit_violated(pool_, pt.x, lp, opt_.tol);
            if (pt.integral) {
                if (sep_.enforce(pt.x, depth, sink)) {
                    added += admit(lp, sink, pt.x, true);
                    if (empty_infeasible_) return infeasible(pt);
                    if (added == 0)
                        throw invalid_argument("mip.enforce_failed",
                                               "lazy constraints added at an integral point are not violated by it");
                }
                if (added == 0) return pt;
                continue;
            }
            if (separating && rounds < max_rounds) {
                sep_.separate(pt.x, depth, sink);
                added += admit(lp, sink, pt.x, false);
                if (depth == 0 && opt_.gomory_cuts && added == 0) added += gomory_round(lp, pt.x);
                // Cuts below the root stay in the LP (only the root drops slack rows): a budget keeps it small.
                if (opt_.clique_cuts && (depth == 0 || stats_.clique_tree < opt_.clique_tree_cuts))
                    added += clique_round(lp, pt.x, depth); // reads x only
                if (opt_.knapsack_cuts && (depth == 0 || stats_.knapsack_tree < opt_.knapsack_tree_cuts))
                    added += knapsack_round(lp, pt.x, depth); // reads x only, not the tableau
                if (opt_.cmir_cuts &&
                    (depth == 0 || (stats_.cmir_tree < opt_.cmir_tree_cuts && cmir_misses_ < opt_.cmir_tree_misses)))
                    added += cmir_round(lp, pt.x, depth); // so does this
                if (opt_.zero_half_cuts && (depth == 0 || stats_.zero_half_tree < opt_.zero_half_tree_cuts))
                    added += zero_half_round(lp, pt.x, depth); // and this
                ++rounds;
                if (depth == 0 && opt_.log.enabled(log_level::detail)) {
                    char buf[160];
                    std::snprintf(buf, sizeof buf, "root round %3d: lp %.9g, %d cuts added, %d rows, %.2fs", rounds, sense * z,
                                  added, lp.num_rows(), clock.elapsed_s());
                    opt_.log(log_level::detail, buf);
                }
                stall = z - last_z <= opt_.tailing_off_gain * std::max(1.0, std::abs(z)) ? stall + 1 : 0;
                last_z = z;
                if (stall >= opt_.tailing_off_rounds) separating = false;
            }
            if (empty_infeasible_) return infeasible(pt);
            if (added == 0) return pt;
        }
    }

    /// Forgets what the loop learnt during an earlier solve (the c-MIR miss streak below the root).
    void restart() { cmir_misses_ = 0; }

    /// Counts, for each cut in the LP, the node LPs in a row whose optimum left it slack (n structural columns).
    void age_cuts(const Lp& lp, int n) {
        for (auto& e : pool_.entries())
            if (e.lp_row >= 0 && !e.lazy) e.slack_solves = lp.is_basic(n + e.lp_row) ? e.slack_solves + 1 : 0;
    }

    /// Takes the cuts (not lazy rows) that are slack at the LP's basis and were slack at the last
    /// `min_slack_solves` node LPs in a row out of the LP (n structural columns), when there are at least
    /// `min_rows` of them; they stay in the pool and come back when violated. Returns the map from old to new
    /// LP rows (-1: removed), empty when nothing was removed.
    std::vector<int> drop_slack_cuts(Lp& lp, int n, int min_slack_solves = 0, int min_rows = 1) {
        std::vector<int> rows;
        for (const auto& e : pool_.entries())
            if (e.lp_row >= 0 && !e.lazy && e.slack_solves >= min_slack_solves && lp.is_basic(n + e.lp_row))
                rows.push_back(e.lp_row);
        if (rows.empty() || static_cast<int>(rows.size()) < min_rows) return {};
        std::vector<int> map = lp.remove_slack_rows(rows);
        for (auto& e : pool_.entries())
            if (e.lp_row >= 0) {
                e.lp_row = map[e.lp_row];
                if (e.lp_row < 0) e.slack_solves = 0;
            }
        return map;
    }

private:
    static node_lp_point& infeasible(node_lp_point& pt) {
        pt.status = termination::infeasible;
        return pt;
    }
    bool integral(const std::vector<double>& x) const {
        for (std::size_t j = 0; j < x.size(); ++j)
            if (is_int_[j] && std::abs(x[j] - std::round(x[j])) > opt_.tol.integrality) return false;
        return true;
    }
    int admit(Lp& lp, cut_sink& sink, const std::vector<double>& x, bool lazy) {
        const admitted_cuts a = admit_cuts(sink, x, lazy, pool_, lp, opt_.tol);
        empty_infeasible_ = empty_infeasible_ || a.empty_infeasible;
        stats_.lazy += a.lazy;
        stats_.cuts += a.cuts;
        return a.rows;
    }
    int gomory_round(Lp& lp, const std::vector<double>& x) {
        std::vector<cut> cuts = detail::gomory_cuts(lp, is_int_, opt_.gomory_per_round, opt_.tol);
        cut_sink sink;
        for (auto& c : cuts) sink.add(std::move(c));
        const std::int64_t before = stats_.cuts;
        const int added = admit(lp, sink, x, false);
        stats_.gomory += stats_.cuts - before;
        return added;
    }
    /// Admits one family's cuts; counts them into `total`, and into `tree` below the root.
    /// Returns the rows added.
    int admit_family(Lp& lp, std::vector<cut> cuts, const std::vector<double>& x, int depth, std::int64_t& total,
                     std::int64_t& tree) {
        cut_sink sink;
        for (auto& c : cuts) sink.add(std::move(c));
        const std::int64_t before = stats_.cuts;
        const int added = admit(lp, sink, x, false);
        total += stats_.cuts - before;
        if (depth > 0) tree += stats_.cuts - before;
        return added;
    }
    int knapsack_round(Lp& lp, const std::vector<double>& x, int depth) {
        return admit_family(lp, knapsacks_.separate(x, opt_.knapsack_per_round), x, depth, stats_.knapsack_covers,
                            stats_.knapsack_tree);
    }
    int clique_round(Lp& lp, const std::vector<double>& x, int depth) {
        if (cliques_.empty()) return 0;
        return admit_family(lp, cliques_.separate(x, opt_.clique_per_round), x, depth, stats_.cliques,
                            stats_.clique_tree);
    }
    int cmir_round(Lp& lp, const std::vector<double>& x, int depth) {
        const std::int64_t before = stats_.cmir;
        const int added = admit_family(lp, cmir_.separate(x, opt_.cmir_per_round), x, depth, stats_.cmir, stats_.cmir_tree);
        if (depth > 0) cmir_misses_ = stats_.cmir > before ? 0 : cmir_misses_ + 1;
        return added;
    }

    /// Zero-half cuts from the model's integer rows and (zero_half_pool_rows) the integer cut and lazy rows
    /// now in the LP, whose zero-half rows are computed once per pool entry.
    int zero_half_round(Lp& lp, const std::vector<double>& x, int depth) {
        std::vector<detail::zero_half_row> extra;
        if (opt_.zero_half_pool_rows) {
            const auto& entries = pool_.entries();
            for (std::size_t id = pool_zero_half_rows_.size(); id < entries.size(); ++id) {
                pool_zero_half_rows_.emplace_back();
                zero_half_.append_rows_of(entries[id].row, pool_zero_half_rows_.back());
            }
            for (std::size_t id = 0; id < entries.size(); ++id)
                if (entries[id].lp_row >= 0)
                    extra.insert(extra.end(), pool_zero_half_rows_[id].begin(), pool_zero_half_rows_[id].end());
        }
        if (zero_half_.empty() && extra.empty()) return 0;
        return admit_family(lp, zero_half_.separate(x, opt_.zero_half_per_round, extra), x, depth, stats_.zero_half,
                            stats_.zero_half_tree);
    }

    const mip_options& opt_;
    const std::vector<char>& is_int_;
    cut_pool& pool_;
    separation& sep_;
    const detail::knapsack_cover_separator& knapsacks_;
    const detail::cmir_separator& cmir_;
    const detail::clique_separator& cliques_;
    const detail::zero_half_separator& zero_half_;
    mip_statistics& stats_;
    bool empty_infeasible_ = false;
    int cmir_misses_ = 0; ///< c-MIR rounds below the root in a row that added no cut
    std::vector<std::vector<detail::zero_half_row>> pool_zero_half_rows_; ///< by pool entry: its zero-half rows
};

} // namespace scanplan::mip
