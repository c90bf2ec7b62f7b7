// The phase and driver loops of the simplex: the primal simplex (phase 1 on the sum of
// infeasibilities, phase 2), the dual simplex, and the rounds that choose between them.
#pragma once

#include "../../core/budget.hpp"
#include "../../core/status.hpp"
#include "../simplex_options.hpp"
#include "simplex_basis.hpp"
#include "simplex_flips_perturbation.hpp"
#include "simplex_pricing.hpp"
#include "simplex_ratio_test.hpp"
#include "simplex_state.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace scanplan::lp::detail {

inline constexpr double pivot_mismatch = 1e-6; ///< relative gap allowed between the pivot from the column and from the row
inline constexpr int max_rounds = 20;           ///< primal/dual runs (each verified on a fresh factor) before giving up

/// Phase-1 costs: -1 on basics below their lower bound, +1 above their
/// upper one, 0 elsewhere. Returns false (costs untouched) when the basis is primal feasible.
inline bool phase1_costs(const simplex_state& st, std::vector<double>& phase_cost) {
    const double ptol = st.opt.tol.primal_feasibility;
    bool phase1 = false;
    for (int i = 0; i < st.m; ++i)
        if (st.primal_infeasibility(st.head[i]) > 0.0) {
            phase1 = true;
            break;
        }
    if (!phase1) return false;
    std::fill(phase_cost.begin(), phase_cost.end(), 0.0);
    for (int i = 0; i < st.m; ++i) {
        const int j = st.head[i];
        if (st.x[j] < st.lo[j] - ptol)
            phase_cost[j] = -1.0;
        else if (st.x[j] > st.up[j] + ptol)
            phase_cost[j] = 1.0;
    }
    return true;
}

// ---- primal simplex (phase 1: minimize the sum of infeasibilities) -------------
inline termination primal_simplex(simplex_state& st, const budget& time) {
    std::fill(st.devex.begin(), st.devex.end(), 1.0);
    st.dse_valid = false;
    std::vector<double> phase_cost(st.n + st.m, 0.0);
    bool verified = false;
    int degenerate_run = 0;
    for (;;) {
        if (auto t = st.limit_reached(time); t != termination::not_solved) return t;
        if (st.factor.updates() >= st.opt.refactor_interval) {
            refactor(st);
            compute_primal(st);
        }
        const bool phase1 = phase1_costs(st, phase_cost);
        compute_duals(st, phase1 ? phase_cost : st.work_cost);
        const int q = devex_price(st);
        if (q < 0) {
            if (!phase1) return termination::optimal;
            if (!verified) {
                refactor(st);
                compute_primal(st);
                verified = true;
                continue;
            }
            return termination::infeasible;
        }
        const double dir = st.d[q] < 0 ? 1.0 : -1.0;
        const vec alpha = ftran_column(st, q);

        const double theta_max = harris_step_bound(st, alpha, dir, phase1);
        if (!std::isfinite(theta_max) && !std::isfinite(st.up[q] - st.lo[q])) {
            if (!verified) {
                refactor(st);
                compute_primal(st);
                verified = true;
                continue;
            }
            if (phase1) return termination::numerical_error;
            return termination::unbounded;
        }
        verified = false;
        const primal_step step = harris_choose(st, alpha, q, dir, phase1, theta_max);
        const int r = step.r;
        const double theta = step.theta;
        // Perturb costs against stalling on degenerate vertices.
        degenerate_run = theta == 0.0 ? degenerate_run + 1 : 0;
        if (!phase1 && !st.perturbed && degenerate_run > st.opt.stall_before_perturbation) perturb_costs(st);

        ++st.stats.iterations;
        ++st.stats.primal_iterations;
        st.x[q] += dir * theta;
        if (theta != 0.0)
            for (int i = 0; i < st.m; ++i) st.x[st.head[i]] -= dir * theta * alpha[i];
        if (r < 0) { // bound flip of the entering variable
            flip_entering(st, q, dir);
            continue;
        }
        const int leaving = st.head[r];
        devex_update(st, r, q, alpha[r]);
        st.stat[leaving] = step.leave_bound == st.lo[leaving] ? basis_status::at_lower : basis_status::at_upper;
        st.x[leaving] = step.leave_bound;
        replace_basic(st, r, q, alpha);
    }
}

// ---- dual simplex with dual steepest edge and a bound-flipping ratio test ------
inline termination dual_simplex(simplex_state& st, const budget& time) {
    if (!st.dse_valid || static_cast<int>(st.dse.size()) != st.m) st.dse.assign(st.m, 1.0);
    st.dse_valid = true;
    const double pivtol = st.opt.tol.pivot;
    bool verified = false;
    std::vector<dual_candidate> cands;
    pivot_row_work w(st);
    for (;;) {
        if (auto t = st.limit_reached(time); t != termination::not_solved) return t;
        if (st.factor.updates() >= st.opt.refactor_interval) {
            refactor(st);
            compute_primal(st);
            compute_duals(st, st.work_cost);
        }
        const int r = dse_price(st);
        if (r < 0) return termination::optimal;
        const int leaving = st.head[r];
        const bool to_lower = st.x[leaving] < st.lo[leaving];
        const double s = to_lower ? 1.0 : -1.0;
        const double delta = to_lower ? st.lo[leaving] - st.x[leaving] : st.x[leaving] - st.up[leaving];
        const vec rho = btran_unit(st, r);
        pivot_row(st, rho, w);
        dual_candidates(st, w, s, cands);
        auto recheck = [&]() -> bool {
            if (verified) return false;
            refactor(st);
            compute_primal(st);
            compute_duals(st, st.work_cost);
            verified = true;
            return true;
        };
        if (cands.empty()) {
            if (recheck()) continue;
            return termination::infeasible;
        }
        const dual_choice choice = bound_flipping_ratio_test(st, cands, delta);
        const int q = choice.q;
        if (q < 0) {
            if (recheck()) continue;
            return termination::infeasible;
        }
        const vec alpha = ftran_column(st, q);
        if (std::abs(alpha[r]) <= pivtol ||
            std::abs(alpha[r] - w.arow[q]) > pivot_mismatch * (1.0 + std::abs(alpha[r]))) {
            if (st.factor.updates() == 0 && verified) return termination::numerical_error;
            refactor(st);
            compute_primal(st);
            compute_duals(st, st.work_cost);
            verified = true;
            continue;
        }
        verified = false;
        apply_bound_flips(st, cands, choice.flips_end);
        // Primal step: the leaving variable goes to its violated bound.
        const double bound = to_lower ? st.lo[leaving] : st.up[leaving];
        const double theta_p = (st.x[leaving] - bound) / alpha[r];
        for (int i = 0; i < st.m; ++i) st.x[st.head[i]] -= theta_p * alpha[i];
        st.x[q] += theta_p;
        // Dual step.
        double theta_d = -s * choice.q_ratio;
        if (st.stat[q] == basis_status::at_zero) theta_d = st.d[q] / w.arow[q];
        for (int j : w.touched)
            if (st.stat[j] != basis_status::basic) st.d[j] -= theta_d * w.arow[j];
        st.d[leaving] = -theta_d;
        st.d[q] = 0.0;
        dse_update(st, r, rho, alpha);

        ++st.stats.iterations;
        ++st.stats.dual_iterations;
        st.stat[leaving] = to_lower ? basis_status::at_lower : basis_status::at_upper;
        if (st.is_fixed(leaving)) st.stat[leaving] = basis_status::at_lower;
        st.x[leaving] = bound;
        replace_basic(st, r, q, alpha);
    }
}

// ---- unscaled check -----------------------------------------------------------
/// The largest primal and dual infeasibility in the problem's own units,
/// each relative to its tolerance (> 1: violated). The scaled test can pass
/// while these fail: a column of scale s carries its scaled violation times
/// s and its scaled reduced cost divided by s into the original problem.
inline double unscaled_violation(const simplex_state& st) {
    const double tp = st.opt.tol.primal_feasibility, td = st.opt.tol.dual_feasibility;
    double worst = 0.0;
    for (int i = 0; i < st.m; ++i) {
        const int j = st.head[i];
        const double s = st.var_scale(j);
        const double v = std::max({0.0, st.lo[j] - st.x[j], st.x[j] - st.up[j]}) * s;
        worst = std::max(worst, v / (tp * std::max(1.0, std::abs(st.x[j] * s))));
    }
    for (int j = 0; j < st.n + st.m; ++j) {
        if (st.stat[j] == basis_status::basic || st.is_fixed(j)) continue;
        const double dj = st.d[j];
        double v = 0.0;
        switch (st.stat[j]) {
        case basis_status::at_lower: v = std::max(0.0, -dj); break;
        case basis_status::at_upper: v = std::max(0.0, dj); break;
        case basis_status::at_zero: v = std::abs(dj); break;
        default: break;
        }
        worst = std::max(worst, v / st.var_scale(j) / td);
    }
    return worst;
}

inline constexpr int max_tightenings = 2;          ///< rounds with tighter scaled tolerances after a failed unscaled check
inline constexpr double tightest_tolerance = 1e-11; ///< scaled tolerances never go below this

// ---- driver -------------------------------------------------------------------
/// Rounds of primal or dual simplex (dual when the basis is dual feasible,
/// possibly after bound flips, and primal infeasible), each ending optimal
/// verified on a fresh factorization; a perturbation is removed and the
/// problem reoptimized with the true costs. An optimum must also pass the
/// unscaled check: when its infeasibilities in the problem's own units
/// exceed the tolerances, the scaled tolerances are tightened (by the
/// violation's factor, at most max_tightenings times) and the rounds go on.
/// The caller restores the tolerances.
inline termination run_simplex(simplex_state& st, const budget& time) {
    int tightenings = 0;
    for (int j = 0; j < st.n + st.m; ++j) // crossed bounds: infeasible before any pivot
        if (st.lo[j] > st.up[j] + st.opt.tol.primal_feasibility) return termination::infeasible;
    ensure_factor(st);
    compute_primal(st);
    for (int round = 0; round < max_rounds; ++round) {
        compute_duals(st, st.work_cost);
        bool pf = st.primal_feasible();
        bool df = st.dual_feasible();
        if (pf && df) {
            if (!st.perturbed) {
                const double worst = tightenings < max_tightenings ? unscaled_violation(st) : 0.0;
                if (worst <= 1.0) return termination::optimal;
                ++tightenings;
                const double factor = std::min(1e3, 2.0 * worst);
                st.opt.tol.primal_feasibility = std::max(tightest_tolerance, st.opt.tol.primal_feasibility / factor);
                st.opt.tol.dual_feasibility = std::max(tightest_tolerance, st.opt.tol.dual_feasibility / factor);
                ++st.stats.unscaled_cleanups;
                continue;
            }
            st.perturbed = false; // drop the perturbation and reoptimize with true costs
            st.work_cost = st.cost;
            continue;
        }
        if (!df && st.opt.algorithm != simplex_algorithm::primal && flip_to_dual_feasible(st)) {
            compute_primal(st);
            pf = st.primal_feasible();
            df = st.dual_feasible();
        }
        termination t;
        if (df && !pf && st.opt.algorithm != simplex_algorithm::primal)
            t = dual_simplex(st, time);
        else
            t = primal_simplex(st, time);
        if (t != termination::optimal) {
            if (t == termination::infeasible || t == termination::unbounded || is_limit(t)) compute_duals(st, st.work_cost);
            return t;
        }
        refactor(st); // verify on a fresh factorization
        compute_primal(st);
    }
    return termination::numerical_error;
}

} // namespace scanplan::lp::detail
