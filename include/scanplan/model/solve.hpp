// solve(model): lowers a model and runs the simplex (LP) or branch-and-cut
// (MIP or separators), with hierarchical objectives solved level by level.
#pragma once

#include "../core/status.hpp"
#include "../lp/simplex.hpp"
#include "../mip/branch_and_cut.hpp"
#include "../mip/heuristics.hpp"
#include "../mip/separator.hpp"
#include "model.hpp"
#include "objective.hpp"
#include "solution.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace scanplan {

/// What a solve runs beside the model's own rows: the branch-and-cut's
/// options, separators (lazy constraint families and cut separators, written
/// against the model's handles with model/cuts.hpp; referenced, so they must
/// outlive the solve) and primal heuristics (proposals over the model's columns).
struct solve_options {
    mip::mip_options mip{};
    std::vector<mip::any_separator> separators;
    std::vector<mip::heuristic> heuristics;

    solve_options() = default;
    solve_options(mip::mip_options o) : mip(std::move(o)) {} // NOLINT: a mip_options is a solve_options without extras

    template <mip::separator S>
    solve_options& add_separator(S& s) {
        separators.emplace_back(s);
        return *this;
    }
    solve_options& add_heuristic(mip::heuristic h) {
        heuristics.push_back(std::move(h));
        return *this;
    }
};

namespace detail {

/// Solves one lowered level; returns status, objective, primal, duals, bound, gap and nodes.
inline solution solve_level(const model& m, const lp::lp_problem& p, const solve_options& o,
                            const std::vector<double>& start) {
    const mip::mip_options& opt = o.mip;
    if (!p.is_mip() && o.separators.empty()) {
        lp::simplex_options lo = opt.lp;
        lo.lim = opt.lim;
        lo.tol = opt.tol;
        lp::simplex_solver s(p, lo);
        const termination t = s.solve();
        if (t == termination::optimal || is_limit(t)) {
            solution r(m.id(), t, s.objective(), s.primal(), t == termination::optimal ? s.row_duals() : std::vector<double>{});
            r.set_search(t == termination::optimal ? s.objective() : std::nan(""), 0, t == termination::optimal ? 0.0 : lp::inf);
            r.set_root_bound(r.bound());
            return r;
        }
        return solution(m.id(), t, std::nan(""), {});
    }
    mip::branch_and_cut<> bc(p, opt);
    bc.add_separators(o.separators);
    for (const mip::heuristic& h : o.heuristics) bc.add_heuristic(h);
    if (!start.empty()) bc.add_start(start);
    const termination t = bc.solve();
    solution r = bc.has_solution() ? solution(m.id(), t, bc.objective(), bc.solution()) : solution(m.id(), t, std::nan(""), {});
    r.set_search(bc.bound(), bc.statistics().nodes, bc.gap());
    if (bc.statistics().root_solved) r.set_root_bound(bc.statistics().root_bound);
    return r;
}

} // namespace detail

/// Solves m. With several objectives, the most important level is solved
/// first; each later level is solved subject to every earlier objective
/// staying within min(abs_tol, rel_tol |z*|) of its optimum z* (only the
/// tolerances set > 0 count; none set: exactly z*), starting from the previous level's
/// solution; the first level starts from the model's MIP start
/// (model::set_start) when it has one. The options' separators and
/// heuristics apply to every level. The returned objective, bound and gap
/// are the last level's; nodes count every level's.
inline solution solve(const model& m, const solve_options& o = {}) {
    const std::vector<objective> levels = m.objectives_by_priority();
    if (levels.size() <= 1) {
        const lp::lp_problem p = m.lower();
        return detail::solve_level(m, p, o, m.start_values());
    }
    std::vector<std::pair<objective, double>> fixed; // earlier levels with their optimum z*
    std::vector<double> start = m.start_values();
    std::int64_t nodes = 0;
    solution last;
    for (const objective& level : levels) {
        lp::lp_problem p = m.lower(level);
        for (const auto& [prev, z] : fixed) { // earlier objective within its tolerance of its own z*
            std::vector<int> cols;
            std::vector<double> vals;
            for (const auto& term : prev.expr.terms()) {
                cols.push_back(term.v.index());
                vals.push_back(term.coef);
            }
            // The tighter of the tolerances that are set (> 0); exact when none is.
            double tol = lp::inf;
            if (prev.abs_tol > 0) tol = std::min(tol, prev.abs_tol);
            if (prev.rel_tol > 0) tol = std::min(tol, prev.rel_tol * std::abs(z));
            if (!std::isfinite(tol)) tol = 0.0;
            const double c = prev.expr.constant();
            if (prev.sense == objective_sense::minimize)
                p.add_row(-lp::inf, z + tol - c, cols, vals);
            else
                p.add_row(z - tol - c, lp::inf, cols, vals);
        }
        last = detail::solve_level(m, p, o, start);
        nodes += last.nodes();
        last.set_search(last.bound(), nodes, last.gap());
        if (last.status() != termination::optimal) return last;
        start.assign(last.values().begin(), last.values().end());
        fixed.emplace_back(level, level.expr.evaluate(start));
    }
    return last;
}

/// solve(m, o) with the separators given in order: `solve(m, {}, subtours)`.
template <class... Separators>
    requires(mip::separator<Separators> && ...)
solution solve(const model& m, const mip::mip_options& opt, Separators&... seps) {
    solve_options o(opt);
    (o.add_separator(seps), ...);
    return solve(m, o);
}

} // namespace scanplan
