// branch_and_cut: the search driver of LP-based branch-and-cut over lp::simplex_solver:
// node selection and processing, with its parts (domain, separation, branching, heuristics, log) in their own headers.
#pragma once

#include "../core/error.hpp"
#include "../core/limits.hpp"
#include "../core/status.hpp"
#include "../lp/lp_problem.hpp"
#include "../lp/simplex.hpp"
#include "branching.hpp"
#include "cut_loop.hpp"
#include "cut_pool.hpp"
#include "detail/clique.hpp"
#include "detail/cmir.hpp"
#include "detail/gomory.hpp"
#include "detail/knapsack_cover.hpp"
#include "detail/node_queue.hpp"
#include "detail/search_node.hpp"
#include "detail/zero_half.hpp"
#include "feasibility_pump.hpp"
#include "heuristics.hpp"
#include "node_domain.hpp"
#include "options.hpp"
#include "outcome.hpp"
#include "presolve.hpp"
#include "pseudocosts.hpp"
#include "reduced_cost_fixing.hpp"
#include "rens.hpp"
#include "search_log.hpp"
#include "separation.hpp"
#include "separator.hpp"
#include "solution_check.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <queue>
#include <random>
#include <span>
#include <string>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

namespace scanplan::mip {

/// The LP interface branch_and_cut needs (lp::simplex_solver is the model).
template <class L>
concept mip_lp = requires(L& lp, const L& clp, int j, double v, std::span<const int> idx, std::span<const double> val,
                          const lp::basis& b) {
    { lp.solve() } -> std::same_as<termination>;
    { clp.objective() } -> std::convertible_to<double>;
    { clp.primal() } -> std::convertible_to<std::vector<double>>;
    { clp.reduced_costs() } -> std::convertible_to<std::vector<double>>;
    { clp.get_basis() } -> std::same_as<lp::basis>;
    lp.set_basis(b);
    lp.set_col_bounds(j, v, v);
    lp.set_cost(j, v);
    { lp.add_row(v, v, idx, val) } -> std::convertible_to<int>;
    { clp.num_rows() } -> std::convertible_to<int>;
    { clp.iterations() } -> std::convertible_to<std::int64_t>;
    { clp.statistics().primal_iterations } -> std::convertible_to<std::int64_t>;
    lp.options().lim.iteration_limit;
};
static_assert(mip_lp<lp::simplex_solver>);

/// Solves  min/max c'x  s.t. the rows and bounds of an lp_problem, integrality
/// of its integer columns, and every constraint family of the added
/// separators. Compute, status, query: solve(), then status(), objective(),
/// bound(), solution().
template <mip_lp Lp = lp::simplex_solver>
class branch_and_cut {
public:
    explicit branch_and_cut(lp::lp_problem problem, mip_options options = {})
        : opt_(std::move(options)), prob_(std::move(problem)) {
        opt_.lp.tol = opt_.tol; // one tolerance object for the whole solve
        opt_.lp.seed = opt_.seed;
        prob_.validate();
        sense_ = prob_.sense == lp::objective_sense::maximize ? -1.0 : 1.0;
        if (sense_ < 0) { // work on a minimization internally
            for (double& c : prob_.cost) c = -c;
            prob_.objective_offset = -prob_.objective_offset;
            prob_.sense = lp::objective_sense::minimize;
        }
        n_ = prob_.num_cols();
        is_int_.assign(n_, 0);
        for (int j = 0; j < n_; ++j) is_int_[j] = prob_.col_kind[j] == lp::var_kind::integer;
        domain_ = node_domain(prob_, is_int_, opt_.tol.integrality);
        {
            const auto [lo, up] = rounded_bounds(prob_, is_int_, opt_.tol.integrality);
            knapsacks_ = detail::knapsack_cover_separator(prob_, lo, up, is_int_);
            cmir_ = detail::cmir_separator(prob_, lo, up, is_int_);
            if (opt_.clique_cuts) cliques_ = detail::clique_separator(prob_, lo, up, is_int_);
            zero_half_ = detail::zero_half_separator(prob_, lo, up, is_int_); // O(nonzeros): built even when off
        }
        locks_ = compute_locks(prob_);
        integral_objective_ = has_integral_objective(prob_, is_int_);
        pseudocosts_ = pseudocost_table(n_);
    }

    branch_and_cut(const branch_and_cut&) = delete;
    branch_and_cut& operator=(const branch_and_cut&) = delete;

    mip_options& options() { return opt_; }

    /// Registers a separator (a constraint family, a cut separator, or both);
    /// the driver references it, so it must outlive solve().
    template <separator S>
    void add_separator(S& s) {
        separation_.add(s);
    }
    /// Registers type-erased separators, in order (model::solve's runtime list).
    void add_separators(std::span<const any_separator> seps) {
        for (const any_separator& s : seps) separation_.add_erased(s);
    }

    void add_heuristic(heuristic h) { heuristics_.push_back(std::move(h)); }

    /// Offers a start solution (MIP start); returns true when it is feasible
    /// and better than the incumbent, and so becomes the incumbent.
    bool add_start(std::span<const double> x) {
        if (static_cast<int>(x.size()) != n_)
            throw invalid_argument("mip.start_size", "start has " + std::to_string(x.size()) + " values, the model " +
                                                         std::to_string(n_) + " columns");
        return try_incumbent(std::vector<double>(x.begin(), x.end()), "start");
    }

    termination solve() {
        clock_ = stopwatch{};
        stats_ = {};
        inner_logged_ = false;
        // The presolve works on the model's own columns and rows: separators and heuristics see the
        // original space, so with any of them the search runs on the original problem.
        if (opt_.presolve && separation_.empty() && heuristics_.empty())
            run_presolved();
        else
            run();
        stats_.seconds = clock_.elapsed_s();
        log_line(' ', true);
        return status_;
    }

    termination status() const { return status_; }
    /// Why the search stopped, what it proved, and what it holds.
    search_outcome outcome() const {
        search_outcome o;
        std::tie(o.stopped, o.proven) = split_termination(status_);
        o.has_solution = has_solution();
        o.objective = objective();
        o.bound = bound();
        o.gap = gap();
        return o;
    }
    bool has_solution() const { return !incumbent_.empty(); }
    /// Incumbent objective in the problem's own sense (NaN without one).
    double objective() const { return has_solution() ? sense_ * incumbent_value_ : std::nan(""); }
    /// Proven bound in the problem's own sense (lower bound for a minimization).
    double bound() const { return sense_ * best_bound_; }
    /// Relative gap |incumbent - bound| / max(1, |incumbent|); +inf without an incumbent.
    double gap() const {
        if (!has_solution()) return lp::inf;
        return std::max(0.0, incumbent_value_ - best_bound_) / std::max(1.0, std::abs(incumbent_value_));
    }
    const std::vector<double>& solution() const { return incumbent_; }
    const mip_statistics& statistics() const { return stats_; }
    const std::vector<separator_statistics>& separator_stats() const { return separation_.statistics(); }
    const cut_pool& pool() const { return pool_; }

private:
    using node = detail::search_node;
    enum class node_result { pruned, branched, integral, stopped };

    double cutoff() const {
        if (incumbent_.empty()) return lp::inf;
        const double tol = std::max(opt_.lim.absolute_gap, opt_.lim.relative_gap * std::abs(incumbent_value_));
        // With an integral objective, values differ by whole numbers: prune anything not 1 better.
        if (integral_objective_) return incumbent_value_ - 1.0 + std::max(tol, opt_.tol.integrality);
        return incumbent_value_ - tol;
    }
    /// The problem's bounds with integer columns rounded inwards (as in node_domain): the global bounds
    /// the knapsack and c-MIR separators read, so that their cuts are valid at every node.
    static std::pair<std::vector<double>, std::vector<double>> rounded_bounds(const lp::lp_problem& p,
                                                                              const std::vector<char>& is_int,
                                                                              double integrality_tol) {
        std::vector<double> lo = p.col_lower, up = p.col_upper;
        for (std::size_t j = 0; j < lo.size(); ++j)
            if (is_int[j]) {
                lo[j] = std::ceil(lo[j] - integrality_tol);
                up[j] = std::floor(up[j] + integrality_tol);
            }
        return {std::move(lo), std::move(up)};
    }
    bool is_integral_value(double v) const { return std::abs(v - std::round(v)) <= opt_.tol.integrality; }

    termination limit_status() const {
        if (opt_.lim.time.stop_requested()) return termination::interrupted;
        if (opt_.lim.time.expired()) return termination::time_limit;
        if (stats_.nodes >= opt_.lim.node_limit) return termination::node_limit;
        return termination::not_solved;
    }

    /// Full feasibility check of a candidate: bounds, integrality, rows, constraint families.
    bool feasible(const std::vector<double>& x) {
        return satisfies_problem(prob_, is_int_, x, opt_.tol.solution_check, opt_.tol.integrality) && separation_.check(x);
    }

    /// Accepts x as incumbent if feasible (after rounding integer columns) and better.
    bool try_incumbent(std::vector<double> x, const char* source) {
        if (static_cast<int>(x.size()) != n_) return false;
        std::vector<double> rounded = x;
        for (int j = 0; j < n_; ++j)
            if (is_int_[j]) rounded[j] = std::round(rounded[j]);
        if (feasible(rounded))
            x = std::move(rounded);
        else if (!feasible(x))
            return false;
        const double z = objective_at(prob_, x);
        if (!incumbent_.empty() && z >= incumbent_value_ - opt_.lim.relative_gap * std::max(1.0, std::abs(z))) return false;
        incumbent_ = std::move(x);
        incumbent_value_ = z;
        ++stats_.incumbents;
        last_source_ = source;
        log_line('*', false);
        if (opt_.on_incumbent) opt_.on_incumbent(incumbent_, source);
        return true;
    }

    void log_line(char mark, bool final_line) {
        if (inner_logged_) return;
        search_progress p;
        p.nodes = stats_.nodes;
        p.open = queue_.size();
        p.has_incumbent = has_solution();
        p.incumbent = objective();
        p.bound = bound();
        p.gap = gap();
        p.cuts = stats_.cuts + stats_.lazy;
        p.seconds = clock_.elapsed_s();
        log_.line(opt_.log, opt_.log_interval_s, mark, final_line, p, last_source_);
    }

    // ---------------------------------------------------------------- LP control
    termination solve_lp(std::int64_t iteration_cap = std::numeric_limits<std::int64_t>::max()) {
        auto& l = lp_->options().lim;
        l.time = opt_.lim.time;
        l.iteration_limit = iteration_cap;
        termination t = lp_->solve();
        stats_.lp_iterations += lp_->iterations();
        if (t == termination::numerical_error) { // retry once from the slack basis
            lp::basis b;
            b.col_status.assign(n_, lp::basis_status::at_lower);
            b.row_status.assign(lp_->num_rows(), lp::basis_status::basic);
            lp_->set_basis(b);
            t = lp_->solve();
            stats_.lp_iterations += lp_->iterations();
        }
        return t;
    }
    auto lp_solver() {
        return [this](std::int64_t cap) { return solve_lp(cap); };
    }

    // ---------------------------------------------------------------- heuristics
    /// Rounding, the feasibility pump and RENS/RINS (mip_options::pump_rounds, rens_node_limit), the user
    /// heuristics and (every dive_every nodes) a dive; returns whether it dived.
    bool run_heuristics(const node& nd) {
        if (opt_.rounding_heuristic)
            if (auto r = lock_rounding(x_, is_int_, locks_, opt_.tol.integrality)) try_incumbent(std::move(*r), "rounding");
        if (nd.depth == 0 && !has_solution() && opt_.pump_rounds > 0) run_pump();
        if (opt_.rens_node_limit > 0) {
            if (nd.depth == 0) {
                run_submip(false);
                if (has_solution()) run_submip(true);
            } else if (opt_.rens_every > 0 && stats_.nodes % opt_.rens_every == 0) {
                run_submip(has_solution());
            }
        }
        if (!heuristics_.empty()) {
            heuristic_context ctx{x_, incumbent_, incumbent_.empty() ? lp::inf : sense_ * incumbent_value_, nd.depth};
            std::vector<std::vector<double>> proposals;
            for (auto& h : heuristics_) h(ctx, proposals);
            for (auto& p : proposals) try_incumbent(std::move(p), "user heuristic");
        }
        const int every = !has_solution() && opt_.dive_every_before_incumbent > 0
                              ? std::min(opt_.dive_every, opt_.dive_every_before_incumbent)
                              : opt_.dive_every;
        if (opt_.dive_every <= 0 || (nd.depth != 0 && stats_.nodes % every != 0)) return false;
        // The rules take turns: nearest rounding, then rounding up (which suits partitioning rows).
        const dive_rule rule = (dives_++ % 2 == 0) ? dive_rule::fractional : dive_rule::up;
        fractional_dive(*lp_, domain_, x_, is_int_, opt_.tol.integrality, opt_.dive_depth, cutoff(), lp_solver(),
                        [this](const std::vector<double>& x) {
                            if (separation_.check(x)) try_incumbent(x, "diving");
                        },
                        rule);
        return true;
    }

    /// The objective feasibility pump (at the root) on an LP of its own: the problem's rows and the root LP's cuts
    /// at the node's bounds, solved by the primal simplex (the pump changes only costs), restarted after each solution it finds with an
    /// objective row that asks for a better one, and (while there is none) with another seed after pump_stage_rounds;
    /// every rounding it proposes is checked by try_incumbent.
    void run_pump() {
        lp::simplex_options lo = opt_.lp;
        lo.algorithm = lp::simplex_algorithm::primal;
        Lp lp(prob_, lo);
        for (int j = 0; j < n_; ++j) lp.set_col_bounds(j, domain_.lo(j), domain_.up(j));
        for (const auto& e : pool_.entries()) // the cuts in the root LP (valid everywhere): a tighter pump LP
            if (e.lp_row >= 0) lp.add_row(e.row.lower, e.row.upper, e.row.index, e.row.value);
        pump_settings ps;
        ps.max_rounds = opt_.pump_rounds;
        ps.seed = opt_.seed;
        const budget time = opt_.lim.time.share(opt_.pump_time_share);
        const std::int64_t cap = std::max<std::int64_t>(1000, 20 * lp.num_rows());
        std::vector<int> obj_cols;
        std::vector<double> obj_vals;
        for (int j = 0; j < n_; ++j)
            if (prob_.cost[j] != 0) {
                obj_cols.push_back(j);
                obj_vals.push_back(prob_.cost[j]);
            }
        int obj_row = -1;
        for (int left = opt_.pump_rounds; left > 0 && !time.exhausted();) {
            bool found = false;
            ps.max_rounds = std::min(left, opt_.pump_stage_rounds);
            const int solves = feasibility_pump(
                lp, prob_, is_int_, domain_.lower(), domain_.upper(), x_, opt_.tol.integrality, ps, time,
                [&] {
                    auto& l = lp.options().lim;
                    l.time = time;
                    l.iteration_limit = cap;
                    const termination t = lp.solve();
                    stats_.lp_iterations += lp.iterations();
                    return t;
                },
                [&](const std::vector<double>& y) {
                    if (!separation_.check(y) || !try_incumbent(y, "pump")) return false;
                    ++stats_.heuristic_solutions_pump;
                    return found = true;
                });
            stats_.pump_lp_solves += solves;
            left -= std::max(solves, 1);
            ++ps.seed;
            if (!found && solves < ps.max_rounds) break; // the LP failed (infeasible with the objective row), or time is up
            if (!found && has_solution()) break;           // no better one in a whole stage
            if (!found) continue;                          // none yet: a new start with another seed
            if (obj_cols.empty() || !std::isfinite(cutoff())) break;
            const double rhs = cutoff() - prob_.objective_offset;
            if (obj_row < 0)
                obj_row = lp.add_row(-lp::inf, rhs, obj_cols, obj_vals);
            else
                lp.set_row_bounds(obj_row, -lp::inf, rhs);
        }
    }

    /// RENS (rins false) or RINS: a sub-MIP (a driver of its own, without sub-MIPs) on the problem with the
    /// integral part of the LP point fixed (RINS: where it agrees with the incumbent); its solution is only a
    /// proposal, checked by try_incumbent like any other. Skipped with separators: the sub-MIP does not know their families.
    void run_submip(bool rins) {
        if (!separation_.empty()) return;
        rens_neighbourhood nb = // within the node's bounds: a subset of the problem's, so its points are the problem's
            rens_subproblem(prob_, is_int_, x_, domain_.lower(), domain_.upper(), opt_.tol.integrality,
                            rins ? std::span<const double>(incumbent_) : std::span<const double>());
        if (nb.integers == 0 || nb.fixed_fraction() < opt_.rens_min_fixed) return;
        ++stats_.submip_runs;
        mip_options so = opt_;
        so.rens_node_limit = 0;
        so.pump_rounds = 0;
        so.presolve = true; // removes the fixed columns (the search may run unpresolved: the inner driver of run_presolved)
        so.log = {};
        so.on_incumbent = nullptr;
        so.lim.node_limit = opt_.rens_node_limit;
        so.lim.time = opt_.lim.time.share(opt_.rens_time_share);
        branch_and_cut<Lp> sub(std::move(nb.sub), so);
        if (has_solution()) sub.add_start(incumbent_); // kept only when inside the neighbourhood
        sub.solve();
        stats_.submip_nodes += sub.statistics().nodes;
        stats_.lp_iterations += sub.statistics().lp_iterations;
        if (sub.has_solution() && try_incumbent(sub.solution(), rins ? "rins" : "rens"))
            ++(rins ? stats_.heuristic_solutions_rins : stats_.heuristic_solutions_rens);
    }

    // ---------------------------------------------------------------- search
    /// The proven bound: the smallest bound among open nodes, never above the incumbent.
    void update_best_bound() {
        double b = queue_.min_bound();
        if (has_plunge_) b = std::min(b, plunge_.bound);
        if (has_solution()) b = std::min(b, incumbent_value_);
        best_bound_ = b;
    }

    /// Processes one node whose bounds are applied and whose basis is loaded.
    node_result process(node& nd) {
        ++stats_.nodes;
        for (;;) {
            node_lp_point pt = cut_loop_.solve(*lp_, nd.depth, cutoff(), lp_solver(), sense_, clock_);
            const termination t = pt.status;
            if (t == termination::optimal) x_ = std::move(pt.x);
            if (is_limit(t)) return node_result::stopped;
            if (t == termination::infeasible) return node_result::pruned;
            if (t != termination::optimal) {
                unproven_ = true; // unbounded or numerical trouble in a node LP
                if (t == termination::unbounded && nd.depth == 0) lp_unbounded_ = true;
                return node_result::pruned;
            }
            const double z = lp_->objective();
            cut_loop_.age_cuts(*lp_, n_);
            if (nd.branch_col >= 0 && nd.branch_dist > 0) {
                pseudocosts_.record(nd.branch_col, nd.branch_dir, (z - nd.parent_obj) / nd.branch_dist);
                nd.branch_col = -1;
            }
            nd.bound = std::max(nd.bound, z);
            if (nd.depth == 0) {
                stats_.root_solved = true;
                stats_.root_bound = sense_ * z;
                stats_.root_seconds = clock_.elapsed_s();
                cut_loop_.drop_slack_cuts(*lp_, n_);
            }
            if (z >= cutoff()) return node_result::pruned;
            if (pt.integral) {
                try_incumbent(x_, "lp");
                return node_result::integral;
            }
            fix_by_reduced_costs(nd, z); // local, and global at the root
            if (run_heuristics(nd) && z >= cutoff()) return node_result::pruned;
            const branch_choice bc = reliability_branching(*lp_, domain_, pseudocosts_, x_, is_int_, z, cutoff(), opt_,
                                                           stats_, lp_solver());
            if (bc.stopped || opt_.lim.time.exhausted()) return node_result::stopped;
            if (bc.infeasible) return node_result::pruned;
            if (bc.fixed_col >= 0) { // one side is infeasible: tighten and resolve this node
                nd.changes.push_back({bc.fixed_col, bc.fix_lo, bc.fix_up});
                if (nd.depth == 0)
                    domain_.tighten_globally(*lp_, bc.fixed_col, bc.fix_lo, bc.fix_up);
                else
                    domain_.set(*lp_, bc.fixed_col, bc.fix_lo, bc.fix_up);
                continue;
            }
            if (bc.col < 0) return node_result::pruned; // cannot happen: fractional point has candidates
            branch_on(nd, bc, z);
            return node_result::branched;
        }
    }

    void fix_by_reduced_costs(node& nd, double z) {
        const double room = cutoff() - z;
        if (incumbent_.empty() || !opt_.reduced_cost_fixing || !(room > 0) || !std::isfinite(room)) return;
        const auto fix = reduced_cost_fixings(lp_->reduced_costs(), x_, domain_, is_int_, room, opt_.tol);
        stats_.reduced_cost_fixings += static_cast<std::int64_t>(fix.size());
        for (const auto& f : fix) {
            if (nd.depth == 0) {
                domain_.tighten_globally(*lp_, f.col, f.lo, f.up);
            } else {
                nd.changes.push_back(f);
                domain_.set(*lp_, f.col, std::max(domain_.lo(f.col), f.lo), std::min(domain_.up(f.col), f.up));
            }
        }
    }

    void branch_on(const node& nd, const branch_choice& bc, double z) {
        const int j = bc.col;
        const double f = x_[j] - std::floor(x_[j]);
        auto warm = std::make_shared<const lp::basis>(lp_->get_basis());
        node down, up;
        for (node* c : {&down, &up}) {
            c->changes = nd.changes;
            c->warm = warm;
            c->depth = nd.depth + 1;
            c->branch_col = j;
            c->parent_obj = z;
        }
        std::tie(down.estimate, up.estimate) = pseudocosts_.child_estimates(x_, is_int_, j, z, opt_.tol.integrality);
        down.changes.push_back({j, domain_.lo(j), std::floor(x_[j])});
        down.branch_dir = 0;
        down.branch_dist = f;
        down.bound = std::max(z, bc.down_bound);
        up.changes.push_back({j, std::ceil(x_[j]), domain_.up(j)});
        up.branch_dir = 1;
        up.branch_dist = 1 - f;
        up.bound = std::max(z, bc.up_bound);
        // Plunge into the child nearer to the LP value; queue the other.
        const bool go_up = f >= 0.5;
        queue_.push(go_up ? std::move(down) : std::move(up));
        plunge_ = go_up ? std::move(up) : std::move(down);
        has_plunge_ = true;
    }

    /// The next node: the plunge child if any, else by best estimate until
    /// there is an incumbent and then now and again (to find better ones),
    /// by best bound otherwise (to prove). Its bounds and basis are loaded.
    node next_node() {
        node nd;
        if (has_plunge_) {
            nd = std::move(plunge_);
            has_plunge_ = false;
            domain_.apply(*lp_, nd.changes); // the LP holds the parent's basis already
            return nd;
        }
        const bool by_estimate =
            !has_solution() || (opt_.best_estimate_interval > 0 && ++selections_ % opt_.best_estimate_interval == 0);
        nd = by_estimate ? queue_.pop_best_estimate() : queue_.pop_best_bound();
        domain_.apply(*lp_, nd.changes);
        if (nd.warm) lp_->set_basis(with_new_rows_basic(*nd.warm, lp_->num_rows()));
        return nd;
    }

    /// Below the root: takes the cuts slack at the last tree_cut_age node LPs out of the LP (they stay in the
    /// pool) and maps the open nodes' stored bases to the rows left; a node whose basis held a removed row
    /// nonbasic starts from the LP's basis instead. A smaller relaxation at every later node: no plan is lost,
    /// a cut violated again comes back from the pool.
    void age_out_tree_cuts() {
        const std::vector<int> map = cut_loop_.drop_slack_cuts(*lp_, n_, opt_.tree_cut_age, opt_.tree_cut_purge_rows);
        if (map.empty()) return;
        stats_.cuts_aged_out += static_cast<std::int64_t>(std::count(map.begin(), map.end(), -1));
        std::unordered_map<const lp::basis*, std::shared_ptr<const lp::basis>> mapped;
        auto remap = [&](node& nd) {
            if (!nd.warm) return;
            auto [it, fresh] = mapped.try_emplace(nd.warm.get());
            if (fresh)
                if (std::optional<lp::basis> b = without_removed_rows(*nd.warm, map))
                    it->second = std::make_shared<const lp::basis>(std::move(*b));
            if (!it->second) ++stats_.warm_bases_lost;
            nd.warm = it->second;
        };
        queue_.for_each(remap);
        if (has_plunge_) remap(plunge_);
    }

    void run() {
        status_ = termination::not_solved;
        best_bound_ = -lp::inf;
        lp_ = std::make_unique<Lp>(prob_, opt_.lp);
        domain_.attach(*lp_, prob_);
        for (auto& e : pool_.entries()) e.lp_row = -1; // re-applied when violated (cuts and lazy rows of an earlier solve)
        cut_loop_.restart();
        queue_.clear();
        selections_ = 0;
        dives_ = 0;
        unproven_ = false;
        lp_unbounded_ = false;
        if (domain_.empty()) {
            status_ = termination::infeasible;
            best_bound_ = lp::inf;
            return;
        }
        plunge_ = node{};
        has_plunge_ = true;
        bool first = true;
        while (has_plunge_ || !queue_.empty()) {
            if (const termination t = limit_status(); t != termination::not_solved) {
                status_ = t;
                update_best_bound();
                return;
            }
            node nd = next_node();
            if (nd.bound >= cutoff()) continue;
            const node_result o = process(nd);
            if (o == node_result::stopped) {
                queue_.push(nd);
                status_ = limit_status() != termination::not_solved ? limit_status() : termination::interrupted;
                update_best_bound();
                return;
            }
            if (first) {
                first = false;
                if (lp_unbounded_) {
                    status_ = has_solution() ? termination::unbounded : termination::infeasible_or_unbounded;
                    return;
                }
            }
            if (has_plunge_ && plunge_.bound >= cutoff()) has_plunge_ = false;
            if (nd.depth > 0 && opt_.tree_cut_age > 0 && stats_.nodes % std::max(1, opt_.tree_cut_purge_nodes) == 0)
                age_out_tree_cuts();
            update_best_bound();
            log_line(' ', false);
        }
        update_best_bound();
        if (!has_solution())
            status_ = unproven_ ? termination::numerical_error : termination::infeasible;
        else
            status_ = unproven_ ? termination::numerical_error : termination::optimal;
    }

    /// Presolves, searches the reduced problem with a driver of its own, and maps its incumbent back;
    /// the incumbent must pass the check against this (the original) problem, or the search is run again
    /// on the original with the time left. The inner bound is valid here: every reduction keeps the
    /// integer-feasible points.
    void run_presolved() {
        presolve_settings ps;
        ps.bounds = opt_.presolve_bounds;
        ps.coefficients = opt_.presolve_coefficients;
        ps.probing = opt_.presolve_probing;
        ps.probing_seconds = opt_.presolve_probing_seconds;
        ps.parallel = opt_.presolve_parallel;
        ps.dominated = opt_.presolve_dominated;
        ps.implied_integers = opt_.presolve_implied_integers;
        ps.integrality = opt_.tol.integrality;
        mip_presolver pre(prob_, is_int_, ps);
        const presolve_status ps_status = pre.run(opt_.lim.time);
        const presolve_counts& pc = pre.counts();
        set_presolve_counts(stats_, pc);
        if (opt_.log.enabled(log_level::info)) {
            char buf[480];
            std::snprintf(buf, sizeof buf,
                          "presolve: %d rows, %d columns -> %d rows, %d columns; %d bounds and %d coefficients "
                          "tightened, %d probing fixings, %d parallel columns merged and %d fixed, %d dominated "
                          "columns fixed, %d implied integers; %.2fs%s",
                          prob_.num_rows(), n_, ps_status == presolve_status::infeasible ? 0 : pre.reduced().num_rows(),
                          ps_status == presolve_status::infeasible ? 0 : pre.reduced().num_cols(), pc.bounds_tightened,
                          pc.coefficients_tightened, pc.probing_fixings, pc.parallel_merged, pc.parallel_fixed,
                          pc.dominated_fixed, pc.implied_integers, pc.seconds,
                          ps_status == presolve_status::infeasible ? " (infeasible)" : "");
            opt_.log(log_level::info, buf);
        }
        if (ps_status == presolve_status::infeasible) {
            if (has_solution()) return fall_back("presolve found infeasible a problem with a feasible start");
            status_ = termination::infeasible;
            best_bound_ = lp::inf;
            return;
        }
        const lp::lp_problem& red = pre.reduced();
        if (red.num_cols() == 0) { // every column fixed
            const std::vector<double> x = pre.postsolve({});
            if (!feasible(x)) return fall_back("the presolved point fails the original problem");
            best_bound_ = objective_at(prob_, x);
            try_incumbent(x, "presolve");
            status_ = termination::optimal;
            best_bound_ = incumbent_value_;
            return;
        }
        mip_options io = opt_;
        io.presolve = false;
        io.on_incumbent = nullptr; // the inner incumbents are in the reduced columns
        branch_and_cut<Lp> inner(red, io);
        if (has_solution()) inner.add_start(pre.reduce(incumbent_));
        const termination t = inner.solve();
        inner_logged_ = true; // the inner driver wrote the search's log, in the same objective
        const std::int64_t starts = stats_.incumbents;
        best_bound_ = t == termination::infeasible ? lp::inf : inner.bound(); // inner works on prob_'s minimization
        if (inner.has_solution()) {
            const std::vector<double> x = pre.postsolve(inner.solution());
            if (!feasible(x)) return fall_back("the presolved search's solution fails the original problem");
            try_incumbent(x, "presolved search");
        }
        {
            mip_statistics st = inner.statistics();
            set_presolve_counts(st, pc);
            st.incumbents += starts;
            stats_ = st;
        }
        if (t == termination::infeasible && has_solution())
            return fall_back("the presolved problem is infeasible, yet a start is feasible");
        status_ = t;
        if (has_solution()) best_bound_ = std::min(best_bound_, incumbent_value_);
        if (t == termination::optimal && !has_solution()) return fall_back("the presolved search is optimal without a solution");
    }

    /// The presolve's counts in the statistics (which then say the search ran presolved).
    static void set_presolve_counts(mip_statistics& st, const presolve_counts& pc) {
        st.presolved = true;
        st.presolve_rows_removed = pc.rows_removed;
        st.presolve_columns_removed = pc.columns_removed;
        st.presolve_bounds_tightened = pc.bounds_tightened;
        st.presolve_coefficients_tightened = pc.coefficients_tightened;
        st.presolve_probing_fixings = pc.probing_fixings;
        st.presolve_parallel_merged = pc.parallel_merged;
        st.presolve_parallel_fixed = pc.parallel_fixed;
        st.presolve_dominated_fixed = pc.dominated_fixed;
        st.presolve_implied_integers = pc.implied_integers;
        st.presolve_seconds = pc.seconds;
    }

    void fall_back(const char* why) {
        if (opt_.log.enabled(log_level::info)) opt_.log(log_level::info, std::string("presolve: ") + why + "; solving the original problem");
        stats_.presolved = false;
        inner_logged_ = false;
        run();
    }

    mip_options opt_;
    lp::lp_problem prob_; ///< the problem as a minimization
    double sense_ = 1.0;
    int n_ = 0;
    std::vector<char> is_int_;
    node_domain domain_;
    variable_locks locks_;
    bool integral_objective_ = false;

    std::unique_ptr<Lp> lp_;
    separation separation_;
    std::vector<heuristic> heuristics_;
    cut_pool pool_;
    detail::knapsack_cover_separator knapsacks_;
    detail::cmir_separator cmir_;
    detail::clique_separator cliques_;
    detail::zero_half_separator zero_half_;
    pseudocost_table pseudocosts_;

    detail::node_queue<node> queue_;
    std::int64_t selections_ = 0;
    std::int64_t dives_ = 0;
    node plunge_;
    bool has_plunge_ = false;

    std::vector<double> x_;
    std::vector<double> incumbent_;
    double incumbent_value_ = lp::inf;
    double best_bound_ = -lp::inf;
    const char* last_source_ = "";
    bool unproven_ = false;
    bool lp_unbounded_ = false;
    bool inner_logged_ = false; ///< the presolved search's driver wrote the log: this one stays quiet

    stopwatch clock_{};
    termination status_ = termination::not_solved;
    mip_statistics stats_{};
    search_log log_;
    cut_loop<Lp> cut_loop_{opt_, is_int_, pool_, separation_, knapsacks_, cmir_, cliques_, zero_half_, stats_}; ///< after the members it references
};

} // namespace scanplan::mip
