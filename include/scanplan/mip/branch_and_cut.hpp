// branch_and_cut: LP-based branch-and-cut over lp::simplex_solver with lazy
// constraints and user cuts from separators, a cut pool, pseudocost branching and heuristics.
#pragma once

#include "../core/error.hpp"
#include "../core/limits.hpp"
#include "../core/status.hpp"
#include "../lp/lp_problem.hpp"
#include "../lp/simplex.hpp"
#include "cut_pool.hpp"
#include "detail/gomory.hpp"
#include "detail/node_queue.hpp"
#include "options.hpp"
#include "separator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <queue>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace scanplan::mip {

/// What a user heuristic sees: the node's LP point and the incumbent.
struct heuristic_context {
    std::span<const double> lp_x;      ///< LP solution at the node
    std::span<const double> incumbent; ///< empty when there is none
    double incumbent_value;            ///< +inf (minimization) when there is none
    int depth;
};

/// A user heuristic proposes full solutions; the driver checks each one
/// against every row, bound, integrality and separator before accepting it.
using heuristic = std::function<void(const heuristic_context&, std::vector<std::vector<double>>& proposals)>;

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
        global_lo_ = prob_.col_lower;
        global_up_ = prob_.col_upper;
        for (int j = 0; j < n_; ++j)
            if (is_int_[j]) { // integer bounds
                global_lo_[j] = std::ceil(global_lo_[j] - opt_.tol.integrality);
                global_up_[j] = std::floor(global_up_[j] + opt_.tol.integrality);
            }
        compute_locks();
        compute_objective_integrality();
        pc_sum_[0].assign(n_, 0.0);
        pc_sum_[1].assign(n_, 0.0);
        pc_count_[0].assign(n_, 0);
        pc_count_[1].assign(n_, 0);
    }

    branch_and_cut(const branch_and_cut&) = delete;
    branch_and_cut& operator=(const branch_and_cut&) = delete;

    mip_options& options() { return opt_; }

    /// Registers a separator; the driver references it, so it must outlive solve().
    template <separator S>
    void add_separator(S& s) {
        seps_.emplace_back(s);
        sep_stats_.push_back({s.name()});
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
        clock_ = deadline(opt_.lim);
        stats_ = {};
        run();
        stats_.seconds = clock_.elapsed_s();
        log_line(' ', true);
        return status_;
    }

    termination status() const { return status_; }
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
    const std::vector<separator_statistics>& separator_stats() const { return sep_stats_; }
    const cut_pool& pool() const { return pool_; }

private:
    struct bound_change {
        int col;
        double lo, up;
    };
    struct node {
        std::vector<bound_change> changes; ///< from the root to this node, in order
        std::shared_ptr<const lp::basis> warm;
        double bound = -lp::inf;
        double estimate = -lp::inf; ///< bound plus pseudocost estimates of the remaining fractionality
        int depth = 0;
        int branch_col = -1; ///< for the pseudocost update
        int branch_dir = 0;  ///< 0 down, 1 up
        double branch_dist = 0.0;
        double parent_obj = 0.0;
    };
    enum class outcome { pruned, branched, integral, stopped };

    // ---------------------------------------------------------------- setup
    void compute_locks() {
        down_locks_.assign(n_, 0);
        up_locks_.assign(n_, 0);
        for (int j = 0; j < n_; ++j)
            for (int k = prob_.matrix.start[j]; k < prob_.matrix.start[j + 1]; ++k) {
                const int i = prob_.matrix.index[k];
                const double a = prob_.matrix.value[k];
                const bool has_lo = std::isfinite(prob_.row_lower[i]), has_up = std::isfinite(prob_.row_upper[i]);
                if ((a > 0 && has_lo) || (a < 0 && has_up)) ++down_locks_[j];
                if ((a > 0 && has_up) || (a < 0 && has_lo)) ++up_locks_[j];
            }
    }
    void compute_objective_integrality() {
        integral_objective_ = true;
        for (int j = 0; j < n_; ++j) {
            const double c = prob_.cost[j];
            if (c == 0.0) continue;
            if (!is_int_[j] || std::abs(c - std::round(c)) > 1e-12) {
                integral_objective_ = false;
                return;
            }
        }
    }

    // ---------------------------------------------------------------- helpers
    double cutoff() const {
        if (incumbent_.empty()) return lp::inf;
        const double tol = std::max(opt_.lim.absolute_gap, opt_.lim.relative_gap * std::abs(incumbent_value_));
        // With an integral objective, values differ by whole numbers: prune anything not 1 better.
        if (integral_objective_) return incumbent_value_ - 1.0 + std::max(tol, opt_.tol.integrality);
        return incumbent_value_ - tol;
    }
    bool is_integral_value(double v) const { return std::abs(v - std::round(v)) <= opt_.tol.integrality; }

    termination limit_status() const {
        if (clock_.stop_requested()) return termination::interrupted;
        if (clock_.time_up()) return termination::time_limit;
        if (stats_.nodes >= opt_.lim.node_limit) return termination::node_limit;
        return termination::not_solved;
    }

    /// Full feasibility check of a candidate: bounds, integrality, rows, separators.
    bool feasible(const std::vector<double>& x, bool count_stats = true) {
        const double ftol = opt_.tol.solution_check;
        for (int j = 0; j < n_; ++j) {
            const double s = 1.0 + std::abs(x[j]);
            if (!std::isfinite(x[j]) || x[j] < prob_.col_lower[j] - ftol * s || x[j] > prob_.col_upper[j] + ftol * s)
                return false;
            if (is_int_[j] && !is_integral_value(x[j])) return false;
        }
        std::vector<double> ax(prob_.num_rows(), 0.0);
        for (int j = 0; j < n_; ++j)
            if (x[j] != 0.0)
                for (int k = prob_.matrix.start[j]; k < prob_.matrix.start[j + 1]; ++k)
                    ax[prob_.matrix.index[k]] += prob_.matrix.value[k] * x[j];
        for (int i = 0; i < prob_.num_rows(); ++i) {
            const double s = 1.0 + std::max(std::abs(prob_.row_lower[i]) < lp::inf ? std::abs(prob_.row_lower[i]) : 0.0,
                                            std::abs(prob_.row_upper[i]) < lp::inf ? std::abs(prob_.row_upper[i]) : 0.0);
            if (ax[i] < prob_.row_lower[i] - ftol * s || ax[i] > prob_.row_upper[i] + ftol * s) return false;
        }
        for (std::size_t s = 0; s < seps_.size(); ++s) {
            if (count_stats) ++sep_stats_[s].check_calls;
            if (!seps_[s].check(x)) return false;
        }
        return true;
    }

    double objective_of(const std::vector<double>& x) const {
        double z = prob_.objective_offset;
        for (int j = 0; j < n_; ++j) z += prob_.cost[j] * x[j];
        return z;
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
        const double z = objective_of(x);
        if (!incumbent_.empty() && z >= incumbent_value_ - opt_.lim.relative_gap * std::max(1.0, std::abs(z))) return false;
        incumbent_ = std::move(x);
        incumbent_value_ = z;
        ++stats_.incumbents;
        last_source_ = source;
        log_line('*', false);
        return true;
    }

    // ---------------------------------------------------------------- logging
    void log_line(char mark, bool final_line) {
        if (!opt_.log.enabled(log_level::info)) return;
        const double t = clock_.elapsed_s();
        if (!header_done_) {
            opt_.log(log_level::info, "        nodes       open        incumbent            bound      gap     cuts      time");
            header_done_ = true;
            last_log_ = -1e9;
        }
        if (mark == ' ' && !final_line && t - last_log_ < opt_.log_interval_s) return;
        last_log_ = t;
        char buf[200];
        const double inc = has_solution() ? sense_ * incumbent_value_ : std::nan("");
        const double gp = gap();
        char gap_text[32];
        if (std::isfinite(gp))
            std::snprintf(gap_text, sizeof gap_text, "%7.3f%%", 100.0 * gp);
        else
            std::snprintf(gap_text, sizeof gap_text, "%8s", "inf");
        char inc_text[32];
        if (has_solution())
            std::snprintf(inc_text, sizeof inc_text, "%16.9g", inc);
        else
            std::snprintf(inc_text, sizeof inc_text, "%16s", "-");
        std::snprintf(buf, sizeof buf, "%c %11lld %10zu %s %16.9g %s %8lld %8.2fs%s", mark,
                      static_cast<long long>(stats_.nodes), queue_.size(), inc_text, sense_ * best_bound_, gap_text,
                      static_cast<long long>(stats_.cuts + stats_.lazy), t,
                      mark == '*' ? (std::string("  (") + last_source_ + ")").c_str() : "");
        opt_.log(log_level::info, buf);
    }

    // ---------------------------------------------------------------- LP control
    void set_lp_limits(std::int64_t iteration_cap) {
        auto& l = lp_->options().lim;
        l.stop = opt_.lim.stop;
        l.time_limit_s = std::max(0.0, opt_.lim.time_limit_s - clock_.elapsed_s());
        l.iteration_limit = iteration_cap;
    }
    termination solve_lp(std::int64_t iteration_cap = std::numeric_limits<std::int64_t>::max()) {
        set_lp_limits(iteration_cap);
        termination t = lp_->solve();
        stats_.lp_iterations += lp_->iterations();
        if (t == termination::numerical_error) { // retry once from the slack basis
            lp_->set_basis(slack_basis());
            t = lp_->solve();
            stats_.lp_iterations += lp_->iterations();
        }
        return t;
    }
    lp::basis slack_basis() const {
        lp::basis b;
        b.col_status.assign(n_, lp::basis_status::at_lower);
        b.row_status.assign(lp_->num_rows(), lp::basis_status::basic);
        return b;
    }
    /// A stored basis extended by basic logicals for rows added since.
    lp::basis extend(const lp::basis& b) const {
        lp::basis e = b;
        e.row_status.resize(lp_->num_rows(), lp::basis_status::basic);
        return e;
    }

    /// Sets the LP bounds to the global bounds tightened by `changes`. O(n):
    /// every column is compared, so bounds tightened directly at an earlier
    /// node (reduced-cost fixing, strong branching) never leak into this one.
    void apply_bounds(const std::vector<bound_change>& changes) {
        target_lo_ = global_lo_;
        target_up_ = global_up_;
        for (const auto& c : changes) {
            target_lo_[c.col] = std::max(target_lo_[c.col], c.lo);
            target_up_[c.col] = std::min(target_up_[c.col], c.up);
        }
        for (int j = 0; j < n_; ++j) set_bounds(j, target_lo_[j], std::max(target_lo_[j], target_up_[j]));
    }
    void set_bounds(int j, double lo, double up) {
        if (cur_lo_[j] == lo && cur_up_[j] == up) return;
        cur_lo_[j] = lo;
        cur_up_[j] = up;
        lp_->set_col_bounds(j, lo, up);
    }

    // ---------------------------------------------------------------- cuts
    /// Adds violated pool entries and new cuts to the LP; returns rows added.
    int add_cuts(cut_sink& sink, const std::vector<double>& x, bool lazy) {
        int added = 0;
        for (cut& c : sink.cuts()) {
            c.normalize(opt_.tol.zero);
            if (c.index.empty()) {
                if (c.lower > opt_.tol.primal_feasibility || c.upper < -opt_.tol.primal_feasibility)
                    empty_infeasible_ = true; // an empty violated constraint: the node is infeasible
                continue;
            }
            const double threshold = lazy ? opt_.tol.primal_feasibility
                                          : opt_.tol.cut_violation * std::max(1.0, std::abs(c.activity(x)));
            const bool violated = c.violation(x) > threshold;
            int id = pool_.add(c, lazy);
            if (id < 0) { // already pooled: re-enter it when it is out of the LP and violated
                id = pool_.find(c);
                if (id < 0 || pool_.entries()[id].lp_row >= 0) continue;
            }
            if (!violated) continue;
            auto& e = pool_.entries()[id];
            e.lazy = e.lazy || lazy;
            e.lp_row = lp_->add_row(e.row.lower, e.row.upper, e.row.index, e.row.value);
            ++added;
            if (lazy)
                ++stats_.lazy;
            else
                ++stats_.cuts;
        }
        sink.clear();
        return added;
    }
    /// Pool entries not in the LP but violated by x go (back) in.
    int add_violated_pool_entries(const std::vector<double>& x) {
        int added = 0;
        for (auto& e : pool_.entries()) {
            if (e.lp_row >= 0) continue;
            const double threshold = e.lazy ? opt_.tol.primal_feasibility
                                            : opt_.tol.cut_violation * std::max(1.0, std::abs(e.row.activity(x)));
            if (e.row.violation(x) > threshold) {
                e.lp_row = lp_->add_row(e.row.lower, e.row.upper, e.row.index, e.row.value);
                ++added;
            }
        }
        return added;
    }

    bool integral(const std::vector<double>& x) const {
        for (int j = 0; j < n_; ++j)
            if (is_int_[j] && !is_integral_value(x[j])) return false;
        return true;
    }

    /// Runs enforce() of every separator whose check fails at integral x;
    /// returns false when x satisfies every family.
    bool enforce_lazy(const std::vector<double>& x, int depth, cut_sink& sink) {
        bool violated = false;
        separation_point p{x, true, depth};
        for (std::size_t s = 0; s < seps_.size(); ++s) {
            auto t0 = std::chrono::steady_clock::now();
            ++sep_stats_[s].check_calls;
            if (!seps_[s].check(x)) {
                violated = true;
                ++sep_stats_[s].enforce_calls;
                const std::size_t before = sink.size();
                seps_[s].enforce(p, sink);
                sep_stats_[s].cuts += static_cast<std::int64_t>(sink.size() - before);
                if (sink.size() == before)
                    throw invalid_argument("mip.enforce_failed", "separator '" + seps_[s].name() +
                                                                     "' rejected an integral point but added no constraint");
            }
            sep_stats_[s].seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        return violated;
    }
    void separate_user(const std::vector<double>& x, int depth, cut_sink& sink) {
        separation_point p{x, false, depth};
        for (std::size_t s = 0; s < seps_.size(); ++s) {
            auto t0 = std::chrono::steady_clock::now();
            ++sep_stats_[s].separate_calls;
            const std::size_t before = sink.size();
            seps_[s].separate(p, sink);
            sep_stats_[s].cuts += static_cast<std::int64_t>(sink.size() - before);
            sep_stats_[s].seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
    }

    // ---------------------------------------------------------------- node LP with cut loop
    /// Solves the LP at the current bounds with separation rounds.
    /// Returns the LP status; on optimal, x_ holds the LP point.
    termination node_lp(int depth, bool& integral_point) {
        const int max_rounds = depth == 0 ? opt_.root_cut_rounds : opt_.node_cut_rounds;
        int rounds = 0, stall = 0;
        double last_z = -lp::inf;
        bool separating = true;
        cut_sink sink;
        for (;;) {
            empty_infeasible_ = false;
            const termination t = solve_lp();
            if (t != termination::optimal) return t;
            const double z = lp_->objective();
            x_ = lp_->primal();
            integral_point = integral(x_);
            if (z >= cutoff()) return termination::optimal; // caller prunes
            int added = add_violated_pool_entries(x_);
            if (integral_point) {
                if (enforce_lazy(x_, depth, sink)) {
                    added += add_cuts(sink, x_, true);
                    if (empty_infeasible_) return termination::infeasible;
                    if (added == 0)
                        throw invalid_argument("mip.enforce_failed",
                                               "lazy constraints added at an integral point are not violated by it");
                }
                if (added == 0) return termination::optimal;
                continue;
            }
            if (separating && rounds < max_rounds) {
                separate_user(x_, depth, sink);
                added += add_cuts(sink, x_, false);
                if (depth == 0 && opt_.gomory_cuts && added == 0) added += gomory_round();
                ++rounds;
                if (depth == 0 && opt_.log.enabled(log_level::detail)) {
                    char buf[160];
                    std::snprintf(buf, sizeof buf, "root round %3d: lp %.9g, %d cuts added, %d rows, %.2fs", rounds, sense_ * z,
                                  added, lp_->num_rows(), clock_.elapsed_s());
                    opt_.log(log_level::detail, buf);
                }
                if (z - last_z <= opt_.tailing_off_gain * std::max(1.0, std::abs(z)))
                    ++stall;
                else
                    stall = 0;
                last_z = z;
                if (stall >= opt_.tailing_off_rounds) separating = false;
            }
            if (empty_infeasible_) return termination::infeasible;
            if (added == 0) return termination::optimal;
        }
    }

    /// Takes the cuts (not lazy rows) that are slack at the root optimum out
    /// of the LP; they stay in the pool and come back when violated.
    void drop_slack_cuts() {
        std::vector<int> rows;
        for (const auto& e : pool_.entries())
            if (e.lp_row >= 0 && !e.lazy && lp_->is_basic(n_ + e.lp_row)) rows.push_back(e.lp_row);
        if (rows.empty()) return;
        const std::vector<int> map = lp_->remove_slack_rows(rows);
        for (auto& e : pool_.entries())
            if (e.lp_row >= 0) e.lp_row = map[e.lp_row];
    }

    int gomory_round() {
        std::vector<cut> cuts = detail::gomory_cuts(*lp_, is_int_, opt_.gomory_per_round, opt_.tol);
        cut_sink sink;
        for (auto& c : cuts) sink.add(std::move(c));
        const std::int64_t before = stats_.cuts;
        const int added = add_cuts(sink, x_, false);
        stats_.gomory += stats_.cuts - before;
        return added;
    }

    // ---------------------------------------------------------------- heuristics
    void rounding_heuristic() {
        std::vector<double> r = x_;
        for (int j = 0; j < n_; ++j) {
            if (!is_int_[j] || is_integral_value(r[j])) continue;
            if (down_locks_[j] == 0)
                r[j] = std::floor(r[j]);
            else if (up_locks_[j] == 0)
                r[j] = std::ceil(r[j]);
            else
                return;
        }
        try_incumbent(std::move(r), "rounding");
    }

    void user_heuristics(int depth) {
        if (heuristics_.empty()) return;
        heuristic_context ctx{x_, incumbent_, incumbent_.empty() ? lp::inf : sense_ * incumbent_value_, depth};
        std::vector<std::vector<double>> proposals;
        for (auto& h : heuristics_) h(ctx, proposals);
        for (auto& p : proposals) try_incumbent(std::move(p), "user heuristic");
    }

    /// Fractional diving: fix the least fractional column to its nearest
    /// integer and resolve, until integral or infeasible. Restores the LP.
    void dive() {
        const lp::basis saved = lp_->get_basis();
        const std::vector<double> lo0 = cur_lo_, up0 = cur_up_;
        std::vector<double> x = x_;
        for (int step = 0; step < opt_.dive_depth; ++step) {
            int best = -1;
            double best_frac = 1.0;
            for (int j = 0; j < n_; ++j) {
                if (!is_int_[j] || is_integral_value(x[j])) continue;
                const double f = std::abs(x[j] - std::round(x[j]));
                if (f < best_frac) {
                    best_frac = f;
                    best = j;
                }
            }
            if (best < 0) {
                if (enforce_lazy_check(x)) try_incumbent(x, "diving");
                break;
            }
            const double v = std::round(x[best]);
            set_bounds(best, std::max(cur_lo_[best], v), std::min(cur_up_[best], v));
            const termination t = solve_lp(std::max<std::int64_t>(1000, 5 * lp_->num_rows()));
            if (t != termination::optimal || lp_->objective() >= cutoff()) break;
            x = lp_->primal();
        }
        for (int j = 0; j < n_; ++j) set_bounds(j, lo0[j], up0[j]);
        lp_->set_basis(extend(saved));
    }
    bool enforce_lazy_check(const std::vector<double>& x) {
        for (std::size_t s = 0; s < seps_.size(); ++s) {
            ++sep_stats_[s].check_calls;
            if (!seps_[s].check(x)) return false;
        }
        return true;
    }

    // ---------------------------------------------------------------- branching
    double pseudocost(int j, int dir) const {
        if (pc_count_[dir][j] > 0) return pc_sum_[dir][j] / pc_count_[dir][j];
        return pc_total_count_[dir] > 0 ? pc_total_sum_[dir] / pc_total_count_[dir] : 1.0;
    }
    void record_pseudocost(int j, int dir, double gain_per_unit) {
        if (!std::isfinite(gain_per_unit) || gain_per_unit < 0) gain_per_unit = std::max(0.0, gain_per_unit);
        if (!std::isfinite(gain_per_unit)) return;
        pc_sum_[dir][j] += gain_per_unit;
        ++pc_count_[dir][j];
        pc_total_sum_[dir] += gain_per_unit;
        ++pc_total_count_[dir];
    }
    static double score(double down, double up) {
        constexpr double eps = 1e-6;
        return std::max(down, eps) * std::max(up, eps);
    }

    struct branch_choice {
        int col = -1;
        double down_bound = -lp::inf, up_bound = -lp::inf; // child LP bounds from strong branching
        int fixed_col = -1;  ///< strong branching found one side infeasible: fix col to the other side
        double fix_lo = 0, fix_up = 0;
        bool infeasible = false; ///< both sides infeasible
    };

    /// Reliability branching: pseudocosts, strong branching for unreliable candidates.
    branch_choice choose_branch(double z) {
        struct cand {
            int j;
            double f, sc;
        };
        std::vector<cand> cands;
        for (int j = 0; j < n_; ++j) {
            if (!is_int_[j] || is_integral_value(x_[j])) continue;
            const double f = x_[j] - std::floor(x_[j]);
            cands.push_back({j, f, score(pseudocost(j, 0) * f, pseudocost(j, 1) * (1 - f))});
        }
        branch_choice choice;
        if (cands.empty()) return choice;
        std::stable_sort(cands.begin(), cands.end(), [](const cand& a, const cand& b) { return a.sc > b.sc; });
        choice.col = cands[0].j;
        double best_score = cands[0].sc;
        int strong_done = 0;
        const double cut = cutoff();
        std::shared_ptr<const lp::basis> saved;
        for (const cand& c : cands) {
            if (strong_done >= opt_.strong_candidates) break;
            const int j = c.j;
            if (std::min(pc_count_[0][j], pc_count_[1][j]) >= opt_.reliability) continue;
            if (!saved) saved = std::make_shared<const lp::basis>(lp_->get_basis());
            ++strong_done;
            ++stats_.strong_branchings;
            double zc[2];
            bool dead[2];
            for (int dir = 0; dir < 2; ++dir) {
                const double lo = cur_lo_[j], up = cur_up_[j];
                if (dir == 0)
                    set_bounds(j, lo, std::floor(x_[j]));
                else
                    set_bounds(j, std::ceil(x_[j]), up);
                const termination t = solve_lp(opt_.strong_iterations);
                // A dual simplex iterate's objective is a valid bound even when stopped
                // early; a primal one is not.
                const bool solved = t == termination::optimal ||
                                    (t == termination::iteration_limit && lp_->statistics().primal_iterations == 0);
                zc[dir] = solved ? lp_->objective() : z;
                set_bounds(j, lo, up);
                lp_->set_basis(extend(*saved));
                if (is_limit(t) && t != termination::iteration_limit) return choice; // time is up
                dead[dir] = t == termination::infeasible || (solved && zc[dir] >= cut);
                if (solved) record_pseudocost(j, dir, (zc[dir] - z) / (dir == 0 ? c.f : 1 - c.f));
            }
            if (dead[0] && dead[1]) {
                choice.infeasible = true;
                return choice;
            }
            if (dead[0] || dead[1]) {
                choice.fixed_col = j;
                choice.fix_lo = dead[0] ? std::ceil(x_[j]) : cur_lo_[j];
                choice.fix_up = dead[0] ? cur_up_[j] : std::floor(x_[j]);
                return choice;
            }
            const double s = score(zc[0] - z, zc[1] - z);
            if (s > best_score || choice.col == j) {
                best_score = std::max(best_score, s);
                choice.col = j;
                choice.down_bound = zc[0];
                choice.up_bound = zc[1];
            }
        }
        return choice;
    }

    // ---------------------------------------------------------------- reduced-cost fixing
    /// Tightens integer columns whose reduced cost proves that moving them
    /// would exceed the incumbent; returns the changes.
    std::vector<bound_change> reduced_cost_fixing(double z) {
        std::vector<bound_change> out;
        if (incumbent_.empty() || !opt_.reduced_cost_fixing) return out;
        const double room = cutoff() - z;
        if (!(room > 0) || !std::isfinite(room)) return out;
        const std::vector<double> d = lp_->reduced_costs();
        for (int j = 0; j < n_; ++j) {
            if (!is_int_[j] || cur_lo_[j] == cur_up_[j]) continue;
            if (d[j] > opt_.tol.dual_feasibility && std::abs(x_[j] - cur_lo_[j]) <= opt_.tol.integrality) {
                const double new_up = cur_lo_[j] + std::floor(room / d[j] + opt_.tol.integrality);
                if (new_up < cur_up_[j]) out.push_back({j, cur_lo_[j], new_up});
            } else if (d[j] < -opt_.tol.dual_feasibility && std::abs(x_[j] - cur_up_[j]) <= opt_.tol.integrality) {
                const double new_lo = cur_up_[j] - std::floor(room / -d[j] + opt_.tol.integrality);
                if (new_lo > cur_lo_[j]) out.push_back({j, new_lo, cur_up_[j]});
            }
        }
        stats_.reduced_cost_fixings += static_cast<std::int64_t>(out.size());
        return out;
    }

    // ---------------------------------------------------------------- search
    /// The proven bound: the smallest bound among open nodes (and `extra`),
    /// never above the incumbent.
    void update_best_bound(double extra) {
        double b = extra;
        b = std::min(b, queue_.min_bound());
        if (has_plunge_) b = std::min(b, plunge_.bound);
        if (has_solution()) b = std::min(b, incumbent_value_);
        best_bound_ = b;
    }

    /// Processes one node whose bounds are applied and whose basis is loaded.
    outcome process(node& nd) {
        ++stats_.nodes;
        for (;;) {
            bool integral_point = false;
            const termination t = node_lp(nd.depth, integral_point);
            if (is_limit(t)) return outcome::stopped;
            if (t == termination::infeasible) return outcome::pruned;
            if (t != termination::optimal) {
                unproven_ = true; // unbounded or numerical trouble in a node LP
                if (t == termination::unbounded && nd.depth == 0) lp_unbounded_ = true;
                return outcome::pruned;
            }
            const double z = lp_->objective();
            if (nd.branch_col >= 0 && nd.branch_dist > 0) {
                record_pseudocost(nd.branch_col, nd.branch_dir, (z - nd.parent_obj) / nd.branch_dist);
                nd.branch_col = -1;
            }
            nd.bound = std::max(nd.bound, z);
            if (nd.depth == 0) {
                stats_.root_bound = z;
                stats_.root_seconds = clock_.elapsed_s();
                drop_slack_cuts();
            }
            if (z >= cutoff()) return outcome::pruned;
            if (integral_point) {
                try_incumbent(x_, "lp");
                return outcome::integral;
            }
            // Local reduced-cost fixing (global at the root).
            auto fix = reduced_cost_fixing(z);
            for (auto& f : fix) {
                if (nd.depth == 0) {
                    global_lo_[f.col] = f.lo;
                    global_up_[f.col] = f.up;
                    set_bounds(f.col, f.lo, f.up);
                } else {
                    nd.changes.push_back(f);
                    set_bounds(f.col, std::max(cur_lo_[f.col], f.lo), std::min(cur_up_[f.col], f.up));
                }
            }
            if (opt_.rounding_heuristic) rounding_heuristic();
            user_heuristics(nd.depth);
            if (opt_.dive_every > 0 && (nd.depth == 0 || stats_.nodes % opt_.dive_every == 0)) {
                dive();
                if (z >= cutoff()) return outcome::pruned;
            }
            branch_choice bc = choose_branch(z);
            if (clock_.stop_requested() || clock_.time_up()) return outcome::stopped;
            if (bc.infeasible) return outcome::pruned;
            if (bc.fixed_col >= 0) { // one side is infeasible: tighten and resolve this node
                nd.changes.push_back({bc.fixed_col, bc.fix_lo, bc.fix_up});
                set_bounds(bc.fixed_col, bc.fix_lo, bc.fix_up);
                if (nd.depth == 0) {
                    global_lo_[bc.fixed_col] = bc.fix_lo;
                    global_up_[bc.fixed_col] = bc.fix_up;
                }
                continue;
            }
            if (bc.col < 0) return outcome::pruned; // cannot happen: fractional point has candidates
            branch_on(nd, bc, z);
            return outcome::branched;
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
            c->bound = z;
            c->branch_col = j;
            c->parent_obj = z;
        }
        // Estimates: z plus, for every fractional column, the cheaper pseudocost
        // direction; the branched column takes its child's direction.
        double base = 0.0;
        for (int k = 0; k < n_; ++k) {
            if (!is_int_[k] || is_integral_value(x_[k])) continue;
            const double fk = x_[k] - std::floor(x_[k]);
            base += std::min(pseudocost(k, 0) * fk, pseudocost(k, 1) * (1 - fk));
        }
        const double own = std::min(pseudocost(j, 0) * f, pseudocost(j, 1) * (1 - f));
        down.estimate = z + base - own + pseudocost(j, 0) * f;
        up.estimate = z + base - own + pseudocost(j, 1) * (1 - f);
        down.changes.push_back({j, cur_lo_[j], std::floor(x_[j])});
        down.branch_dir = 0;
        down.branch_dist = f;
        down.bound = std::max(z, bc.down_bound);
        up.changes.push_back({j, std::ceil(x_[j]), cur_up_[j]});
        up.branch_dir = 1;
        up.branch_dist = 1 - f;
        up.bound = std::max(z, bc.up_bound);
        // Plunge into the child nearer to the LP value; queue the other.
        const bool go_up = f >= 0.5;
        queue_.push(go_up ? std::move(down) : std::move(up));
        plunge_ = go_up ? std::move(up) : std::move(down);
        has_plunge_ = true;
    }

    void run() {
        status_ = termination::not_solved;
        best_bound_ = -lp::inf;
        lp_ = std::make_unique<Lp>(prob_, opt_.lp);
        cur_lo_ = prob_.col_lower;
        cur_up_ = prob_.col_upper;
        target_lo_.assign(n_, 0.0);
        target_up_.assign(n_, 0.0);
        for (int j = 0; j < n_; ++j) set_bounds(j, global_lo_[j], global_up_[j]);
        // Re-apply the pool (cuts and lazy rows from an earlier solve).
        for (auto& e : pool_.entries()) e.lp_row = -1;
        queue_.clear();
        selections_ = 0;
        has_plunge_ = false;
        unproven_ = false;
        lp_unbounded_ = false;
        for (int j = 0; j < n_; ++j)
            if (global_lo_[j] > global_up_[j]) {
                status_ = termination::infeasible;
                best_bound_ = lp::inf;
                return;
            }
        node root;
        has_plunge_ = true;
        plunge_ = root;
        bool first = true;
        while (has_plunge_ || !queue_.empty()) {
            if (const termination t = limit_status(); t != termination::not_solved) {
                status_ = t;
                update_best_bound(lp::inf);
                return;
            }
            node nd;
            if (has_plunge_) {
                nd = std::move(plunge_);
                has_plunge_ = false;
                apply_bounds(nd.changes); // the LP holds the parent's basis already
            } else {
                // Best estimate until there is an incumbent and then now and
                // again (to find better ones); best bound otherwise (to prove).
                const bool by_estimate = !has_solution() || (opt_.best_estimate_interval > 0 &&
                                                             ++selections_ % opt_.best_estimate_interval == 0);
                nd = by_estimate ? queue_.pop_best_estimate() : queue_.pop_best_bound();
                apply_bounds(nd.changes);
                if (nd.warm) lp_->set_basis(extend(*nd.warm));
            }
            if (nd.bound >= cutoff()) continue;
            const outcome o = process(nd);
            if (o == outcome::stopped) {
                queue_.push(nd);
                status_ = limit_status() != termination::not_solved ? limit_status() : termination::interrupted;
                update_best_bound(lp::inf);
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
            update_best_bound(lp::inf);
            log_line(' ', false);
        }
        update_best_bound(lp::inf);
        if (!has_solution()) {
            status_ = unproven_ ? termination::numerical_error : termination::infeasible;
            return;
        }
        status_ = unproven_ ? termination::numerical_error : termination::optimal;
    }

    // ---------------------------------------------------------------- data
    mip_options opt_;
    lp::lp_problem prob_; ///< the problem as a minimization
    double sense_ = 1.0;
    int n_ = 0;
    std::vector<char> is_int_;
    std::vector<double> global_lo_, global_up_, cur_lo_, cur_up_, target_lo_, target_up_;
    std::vector<int> down_locks_, up_locks_;
    bool integral_objective_ = false;

    std::unique_ptr<Lp> lp_;
    std::vector<any_separator> seps_;
    std::vector<separator_statistics> sep_stats_;
    std::vector<heuristic> heuristics_;
    cut_pool pool_;

    detail::node_queue<node> queue_;
    std::int64_t selections_ = 0;
    node plunge_;
    bool has_plunge_ = false;

    std::vector<double> x_;
    std::vector<double> incumbent_;
    double incumbent_value_ = lp::inf;
    double best_bound_ = -lp::inf;
    const char* last_source_ = "";
    bool empty_infeasible_ = false;
    bool unproven_ = false;
    bool lp_unbounded_ = false;

    std::vector<double> pc_sum_[2];
    std::vector<int> pc_count_[2];
    double pc_total_sum_[2] = {0, 0};
    std::int64_t pc_total_count_[2] = {0, 0};

    deadline clock_{};
    termination status_ = termination::not_solved;
    mip_statistics stats_{};
    bool header_done_ = false;
    double last_log_ = -1e9;
};

} // namespace scanplan::mip
