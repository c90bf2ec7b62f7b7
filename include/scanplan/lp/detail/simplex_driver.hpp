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

/// Brings the phase-1 costs up to date with the basic values: -1 on basics
/// below their lower bound, +1 above their upper one, 0 elsewhere (the
/// caller zeroes a leaving variable's). Returns whether any cost changed;
/// `phase1` says whether any basic is infeasible.
inline bool refresh_phase1_costs(const simplex_state& st, std::vector<double>& phase_cost, bool& phase1) {
    const double ptol = st.opt.tol.primal_feasibility;
    bool changed = false;
    phase1 = false;
    for (int i = 0; i < st.m; ++i) {
        const int j = st.head[i];
        const double c = st.x[j] < st.lo[j] - ptol ? -1.0 : st.x[j] > st.up[j] + ptol ? 1.0 : 0.0;
        if (c != 0.0) phase1 = true;
        if (c != phase_cost[j]) phase_cost[j] = c, changed = true;
    }
    return changed;
}

/// Reduced costs after the basis change at row r (q entering, alpha_r = pivot,
/// w the pivot row of the basis before it): d_j -= theta d * alpha_rj with
/// theta = d_q / alpha_rq; the leaving variable gets -theta, q gets 0.
inline void update_reduced_costs(simplex_state& st, int r, int q, double pivot, const pivot_row_work& w) {
    const double theta = st.d[q] / pivot;
    for (int j : w.touched)
        if (st.stat[j] != basis_status::basic && j != q) st.d[j] -= theta * w.arow[j];
    st.d[st.head[r]] = -theta;
    st.d[q] = 0.0;
}

// ---- primal simplex (phase 1: minimize the sum of infeasibilities) -------------
/// Devex pricing on reduced costs kept up to date from the pivot row
/// (recomputed from B^{-T} c_B after a refactorization, a change of the
/// phase-1 costs or a perturbation, and before optimality is declared).
inline termination primal_simplex(simplex_state& st, const budget& time) {
    std::fill(st.devex.begin(), st.devex.end(), 1.0);
    st.dse_valid = false;
    std::vector<double> phase_cost(st.n + st.m, 0.0);
    pivot_row_work w(st);
    bool verified = false;
    bool duals_fresh = false;  // d = c - A^T B^{-T} c_B computed, not updated, for the current basis
    bool duals_valid = false;  // d is valid for the current basis and costs (fresh or updated)
    bool duals_phase1 = false; // the costs d is valid for: phase_cost (true) or work_cost
    int degenerate_run = 0;
    // A fresh factor (a singular basis may have been repaired): values, phase costs and duals anew.
    auto fresh_factor = [&] {
        refactor(st);
        compute_primal(st);
        std::fill(phase_cost.begin(), phase_cost.end(), 0.0);
        duals_valid = false;
    };
    for (;;) {
        if (auto t = st.limit_reached(time); t != termination::not_solved) return t;
        if (st.factor.updates() >= st.opt.refactor_interval) fresh_factor();
        bool phase1 = false;
        const bool costs_changed = refresh_phase1_costs(st, phase_cost, phase1);
        if (!duals_valid || phase1 != duals_phase1 || (phase1 && costs_changed)) {
            compute_duals(st, phase1 ? phase_cost : st.work_cost);
            duals_valid = duals_fresh = true;
            duals_phase1 = phase1;
        }
        int q = devex_price(st);
        if (q < 0 && !duals_fresh) { // updated reduced costs drift: price again on fresh ones
            compute_duals(st, phase1 ? phase_cost : st.work_cost);
            duals_fresh = true;
            q = devex_price(st);
        }
        if (q < 0) {
            if (!phase1) return termination::optimal;
            if (!verified) {
                fresh_factor();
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
                fresh_factor();
                verified = true;
                continue;
            }
            if (phase1) return termination::numerical_error;
            return termination::unbounded;
        }
        const primal_step step = harris_choose(st, alpha, q, dir, phase1, theta_max);
        const int r = step.r;
        const double theta = step.theta;
        if (r >= 0) {
            const vec rho = btran_unit(st, r);
            pivot_row(st, rho, w);
            const double row_pivot = st.dot_column(q, rho); // alpha_rq from the row, against the column's
            if (std::abs(alpha[r] - row_pivot) > pivot_mismatch * (1.0 + std::abs(alpha[r])) &&
                st.factor.updates() > 0) {
                fresh_factor();
                continue;
            }
            devex_update(st, r, q, alpha[r], w);
        }
        verified = false;
        // Perturb costs against stalling on degenerate vertices.
        degenerate_run = theta == 0.0 ? degenerate_run + 1 : 0;
        const bool perturb = !phase1 && !st.perturbed && degenerate_run > st.opt.stall_before_perturbation;
        if (perturb) perturb_costs(st);

        ++st.stats.iterations;
        ++st.stats.primal_iterations;
        st.x[q] += dir * theta;
        if (theta != 0.0)
            for (int i = 0; i < st.m; ++i) st.x[st.head[i]] -= dir * theta * alpha[i];
        if (r < 0) { // bound flip of the entering variable: the basis and the duals stay
            flip_entering(st, q, dir);
        } else {
            const int leaving = st.head[r];
            update_reduced_costs(st, r, q, alpha[r], w);
            duals_fresh = false;
            if (phase_cost[leaving] != 0.0) phase_cost[leaving] = 0.0, duals_valid = !phase1 && duals_valid;
            st.stat[leaving] = step.leave_bound == st.lo[leaving] ? basis_status::at_lower : basis_status::at_upper;
            st.x[leaving] = step.leave_bound;
            replace_basic(st, r, q, alpha);
        }
        if (perturb) duals_valid = false; // the costs changed under the updated duals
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
    int degenerate_run = 0;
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
        degenerate_run = choice.q_ratio == 0.0 ? degenerate_run + 1 : 0;
        if (st.opt.perturb_dual && !st.perturbed && degenerate_run > st.opt.stall_before_perturbation) {
            perturb_costs_dual(st);
            degenerate_run = 0;
            continue; // the ratio test again, on the perturbed reduced costs
        }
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

// ---- dual phase 1: the auxiliary problem ------------------------------------------
/// Looks for a dual feasible basis by the dual simplex on the auxiliary problem of
/// Koberstein (2005, "The dual simplex method, techniques for a fast and stable
/// implementation", sec. 4.1.4, the "subproblem approach"; also Fourer 1994): every
/// bound replaced by a box around 0 (free [-1, 1], only a lower bound [0, 1], only an
/// upper one [-1, 0], boxed and fixed [0, 0]), the costs kept. Every basis of it is dual
/// feasible after bound flips, x = 0 is feasible, so the dual simplex ends optimal; its
/// optimum minimizes the original's total dual infeasibility over the bases reached, and
/// at zero the basis is dual feasible for the original problem. The original bounds come
/// back in every case, each nonbasic on the bound its reduced cost prefers; the caller
/// checks dual feasibility (the primal simplex takes over when it is not).
inline termination dual_phase1(simplex_state& st, const budget& time) {
    const std::vector<double> lo = st.lo, up = st.up;
    for (int j = 0; j < st.n + st.m; ++j) {
        const bool has_lo = std::isfinite(lo[j]), has_up = std::isfinite(up[j]);
        st.lo[j] = has_lo ? 0.0 : -1.0; // lower only [0, 1], upper only [-1, 0], free [-1, 1], boxed [0, 0]
        st.up[j] = has_up ? 0.0 : 1.0;
    }
    for (int j = 0; j < st.n + st.m; ++j)
        if (st.stat[j] != basis_status::basic) st.place_nonbasic(j, st.d[j] < 0 ? basis_status::at_upper : basis_status::at_lower);
    compute_primal(st);
    // The dual simplex ends on primal feasibility of the auxiliary problem; its updated reduced
    // costs may have drifted, and it may have perturbed the costs: what is left dual
    // infeasible after the bounds come back goes to the primal simplex (the driver).
    const termination t = dual_simplex(st, time);
    st.lo = lo;
    st.up = up;
    for (int j = 0; j < st.n + st.m; ++j) {
        if (st.stat[j] == basis_status::basic) continue;
        const double dj = st.d[j], dtol = st.opt.tol.dual_feasibility;
        basis_status want = dj < 0 ? basis_status::at_upper : basis_status::at_lower;
        if (std::abs(dj) <= dtol && st.stat[j] == basis_status::at_upper) want = basis_status::at_upper;
        st.place_nonbasic(j, want);
    }
    compute_primal(st);
    return t;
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
    bool dual_phase1_tried = false; // once per solve: the primal simplex takes what it leaves
    bool dual_failed = false;       // the dual simplex ended in numerical trouble: primal from then on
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
        if (!df && st.opt.algorithm != simplex_algorithm::primal && st.opt.dual_phase1 && !dual_phase1_tried) {
            dual_phase1_tried = true;
            ++st.stats.dual_phase1_runs;
            const termination t1 = dual_phase1(st, time);
            if (is_limit(t1)) {
                compute_duals(st, st.work_cost);
                return t1;
            }
            compute_duals(st, st.work_cost);
            pf = st.primal_feasible();
            df = st.dual_feasible();
            if (pf && df) continue; // the round's checks (unscaled, perturbation) decide
        }
        termination t;
        if (df && !pf && st.opt.algorithm != simplex_algorithm::primal && !dual_failed) {
            t = dual_simplex(st, time);
            if (t == termination::numerical_error) { // the primal simplex goes on from a fresh factor
                dual_failed = true;
                ++st.stats.dual_fallbacks;
                refactor(st);
                compute_primal(st);
                continue;
            }
        } else {
            t = primal_simplex(st, time);
        }
        if (t == termination::unbounded && st.perturbed) {
            // Perturbed costs can tilt a ray of optimal points into a descent ray: check the
            // claim with the true costs.
            st.perturbed = false;
            st.work_cost = st.cost;
            refactor(st);
            compute_primal(st);
            continue;
        }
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
