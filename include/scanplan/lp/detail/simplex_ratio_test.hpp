// Ratio tests of the simplex: the primal two-pass Harris test (phase 1 aware) and the
// dual bound-flipping ratio test over Harris groups of breakpoints.
#pragma once

#include "../lp_problem.hpp"
#include "simplex_pricing.hpp"
#include "simplex_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <vector>

namespace scanplan::lp::detail {

// ---- primal: Harris ratio test ------------------------------------------------------

/// The bound basic variable at position i moves to at rate `rate` (< 0: down);
/// in phase 1 an infeasible variable may pass its violated bound up to the other one.
/// False when there is none (infinite, or no bound in that direction).
inline bool primal_leaving_bound(const simplex_state& st, int i, double rate, bool phase1, double& bound) {
    const double ptol = st.opt.tol.primal_feasibility;
    const int j = st.head[i];
    const double xv = st.x[j];
    if (rate < 0) {
        if (phase1 && xv > st.up[j] + ptol)
            bound = st.up[j];
        else if (phase1 && xv < st.lo[j] - ptol)
            return false;
        else
            bound = st.lo[j];
    } else {
        if (phase1 && xv < st.lo[j] - ptol)
            bound = st.lo[j];
        else if (phase1 && xv > st.up[j] + ptol)
            return false;
        else
            bound = st.up[j];
    }
    return std::isfinite(bound);
}

/// Calls f(i, bound, gap, rate) for every basic position i that limits the step of an
/// entering variable moving in direction dir: |alpha_i| above the pivot tolerance and a
/// bound toward which x_B(i) moves at |rate| per unit step, `gap` its distance to it.
template <class F>
inline void for_each_limiting_row(const simplex_state& st, const vec& alpha, double dir, bool phase1, F&& f) {
    const double pivtol = st.opt.tol.pivot;
    for (int i = 0; i < st.m; ++i) {
        if (std::abs(alpha[i]) <= pivtol) continue;
        const double rate = -dir * alpha[i];
        double bound;
        if (!primal_leaving_bound(st, i, rate, phase1, bound)) continue;
        const double xv = st.x[st.head[i]];
        f(i, bound, rate < 0 ? xv - bound : bound - xv, std::abs(rate));
    }
}

/// Harris pass 1: the largest step with every basic variable inside its
/// bounds relaxed by the feasibility tolerance (inf when nothing limits it).
inline double harris_step_bound(const simplex_state& st, const vec& alpha, double dir, bool phase1) {
    const double ptol = st.opt.tol.primal_feasibility;
    double theta_max = inf;
    for_each_limiting_row(st, alpha, dir, phase1, [&](int, double, double gap, double rate) {
        theta_max = std::min(theta_max, (gap + ptol) / rate);
    });
    return theta_max;
}

/// One primal step: the leaving position r (-1: the entering variable flips
/// to its other bound), the step length and the bound the leaving variable takes.
struct primal_step {
    int r = -1;
    double theta = 0.0;
    double leave_bound = 0.0;
};

/// Harris pass 2 for entering q moving in direction dir: a bound flip of q
/// when its range fits within theta_max, else among the rows whose exact
/// ratio is at most theta_max the one with the largest |alpha|.
inline primal_step harris_choose(const simplex_state& st, const vec& alpha, int q, double dir, bool phase1,
                                 double theta_max) {
    primal_step step;
    const double range = st.up[q] - st.lo[q];
    if (range <= theta_max) {
        step.theta = range;
        return step;
    }
    double best_alpha = 0.0;
    for_each_limiting_row(st, alpha, dir, phase1, [&](int i, double bound, double gap, double rate) {
        const double exact = gap / rate;
        if (exact <= theta_max && rate > best_alpha) { // rate = |alpha_i|
            best_alpha = rate;
            step.r = i;
            step.theta = std::max(exact, 0.0);
            step.leave_bound = bound;
        }
    });
    return step;
}

// ---- dual: bound-flipping ratio test ------------------------------------------------

/// A breakpoint of the dual ratio test: nonbasic j, its ratio, its Harris
/// (tolerance-relaxed) ratio and |pivot row entry|.
struct dual_candidate {
    int j;
    double ratio, harris, abs_t;
};

/// The breakpoints of the pivot row in w for a leaving variable moving in
/// direction s (+1: up to its lower bound, -1: down to its upper one).
inline void dual_candidates(const simplex_state& st, const pivot_row_work& w, double s,
                            std::vector<dual_candidate>& cands) {
    const double dtol = st.opt.tol.dual_feasibility, pivtol = st.opt.tol.pivot;
    cands.clear();
    for (int j : w.touched) {
        if (st.stat[j] == basis_status::basic) continue;
        if (st.is_fixed(j)) continue;
        const double t = -s * w.arow[j];
        const double dj = st.d[j];
        if (st.stat[j] == basis_status::at_lower && t > pivtol)
            cands.push_back({j, std::max(dj, 0.0) / t, (dj + dtol) / t, t});
        else if (st.stat[j] == basis_status::at_upper && t < -pivtol)
            cands.push_back({j, std::min(dj, 0.0) / t, (dj - dtol) / t, -t});
        else if (st.stat[j] == basis_status::at_zero && std::abs(t) > pivtol)
            cands.push_back({j, std::abs(dj) / std::abs(t), (std::abs(dj) + dtol) / std::abs(t), std::abs(t)});
    }
}

/// The outcome of the dual ratio test: entering q (-1: none, the LP looks
/// dual unbounded) with its ratio; cands[0, flips_end) are the passed
/// breakpoints, to be flipped to their other bound.
struct dual_choice {
    int q = -1;
    double q_ratio = 0.0;
    std::size_t flips_end = 0;
};

/// Walks the breakpoints: passes (flips) whole Harris groups of boxed
/// variables while the dual objective keeps improving; `delta` is the
/// leaving variable's infeasibility. Each group (the remaining candidates
/// whose ratio is within the smallest Harris bound among them) is
/// partitioned to the front in one scan; usually only one or two groups are looked at.
inline dual_choice bound_flipping_ratio_test(const simplex_state& st, std::vector<dual_candidate>& cands,
                                             double delta) {
    dual_choice c;
    double slope = delta;
    std::size_t k = 0;
    while (k < cands.size()) {
        double bound = inf;
        for (std::size_t g = k; g < cands.size(); ++g) bound = std::min(bound, cands[g].harris);
        auto mid = std::partition(cands.begin() + static_cast<std::ptrdiff_t>(k), cands.end(),
                                  [bound](const dual_candidate& a) { return a.ratio <= bound; });
        std::size_t e = static_cast<std::size_t>(mid - cands.begin());
        if (e == k) { // cannot happen with consistent tolerances; keep progress
            auto first = std::min_element(cands.begin() + static_cast<std::ptrdiff_t>(k), cands.end(),
                                          [](const dual_candidate& a, const dual_candidate& b) { return a.ratio < b.ratio; });
            std::iter_swap(cands.begin() + static_cast<std::ptrdiff_t>(k), first);
            e = k + 1;
        }
        double drop = 0.0;
        for (std::size_t g = k; g < e; ++g) {
            const int j = cands[g].j;
            drop += cands[g].abs_t * (st.is_boxed(j) ? st.up[j] - st.lo[j] : inf);
        }
        // Pass the group only if the leaving row stays clearly infeasible after its flips.
        const bool passable = std::isfinite(drop) && slope - drop > st.opt.tol.primal_feasibility;
        if (passable && e < cands.size()) {
            slope -= drop;
            k = e;
            c.flips_end = e;
            continue;
        }
        if (passable) break; // every breakpoint passed and the row is still infeasible
        double best_t = 0.0;
        for (std::size_t g = k; g < e; ++g)
            if (cands[g].abs_t > best_t) {
                best_t = cands[g].abs_t;
                c.q = cands[g].j;
                c.q_ratio = cands[g].ratio;
            }
        break;
    }
    return c;
}

} // namespace scanplan::lp::detail
