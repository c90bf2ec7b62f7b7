// Bound flips and cost perturbation of the simplex: boxed nonbasics moved to the bound
// their reduced cost prefers, the dual ratio test's flips applied, random cost shifts.
#pragma once

#include "simplex_ratio_test.hpp"
#include "simplex_state.hpp"

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

namespace scanplan::lp::detail {

inline constexpr double perturbation = 1e-7; ///< relative size of the primal simplex's cost perturbation
inline constexpr double dual_perturbation = 1e-6; ///< relative size of the dual simplex's (10x the dual feasibility tolerance: smaller ones vanish in the Harris test)

/// Moves boxed nonbasic variables to the bound their reduced cost prefers;
/// returns true if any moved (the primal values then need recomputing).
inline bool flip_to_dual_feasible(simplex_state& st) {
    bool moved = false;
    for (int j = 0; j < st.n + st.m; ++j) {
        if (st.stat[j] == basis_status::basic || !st.is_boxed(j) || st.dual_infeasibility(j) == 0.0) continue;
        st.place_nonbasic(j, st.d[j] < 0 ? basis_status::at_upper : basis_status::at_lower);
        moved = true;
    }
    return moved;
}

/// The primal simplex's entering variable q crosses its whole range
/// (direction dir) and stays nonbasic at its other bound.
inline void flip_entering(simplex_state& st, int q, double dir) {
    ++st.stats.bound_flips;
    st.place_nonbasic(q, dir > 0 ? basis_status::at_upper : basis_status::at_lower);
}

/// Flips the breakpoints cands[0, flips_end) passed by the dual ratio test
/// to their other bound and updates the basic values: x_B -= B^{-1} (N dx_N).
inline void apply_bound_flips(simplex_state& st, const std::vector<dual_candidate>& cands, std::size_t flips_end) {
    if (flips_end == 0) return;
    vec change = vec::Zero(st.m);
    for (std::size_t g = 0; g < flips_end; ++g) {
        const int j = cands[g].j;
        const double old = st.x[j];
        st.place_nonbasic(j, st.stat[j] == basis_status::at_lower ? basis_status::at_upper : basis_status::at_lower);
        st.add_column_to(j, st.x[j] - old, change);
        ++st.stats.bound_flips;
    }
    st.factor.ftran(change);
    for (int i = 0; i < st.m; ++i) st.x[st.head[i]] -= change[i];
}

/// The random amounts of a cost perturbation: size (1 + |c_j|) u with u uniform in
/// [0.5, 1), seeded by opt.seed and the iteration count (same seed, same pivots).
class cost_perturbation {
public:
    cost_perturbation(const simplex_state& st, double size)
        : rng_(st.opt.seed + static_cast<unsigned>(st.stats.iterations)), size_(size) {}
    double magnitude(const simplex_state& st, int j) { return size_ * (1.0 + std::abs(st.cost[j])) * u_(rng_); }
    bool chance(double p) { return u_(rng_) < p; } ///< true with probability 2 p - 1 for p in [0.5, 1]

private:
    std::mt19937 rng_;
    std::uniform_real_distribution<double> u_{0.5, 1.0};
    double size_;
};

/// Perturbs the working costs against stalling on degenerate vertices:
/// nonbasics are pushed further from entering, basics shifted at random.
/// The driver removes it at the end.
inline void perturb_costs(simplex_state& st) {
    st.perturbed = true;
    cost_perturbation amount(st, perturbation);
    for (int j = 0; j < st.n; ++j) {
        const double mag = amount.magnitude(st, j);
        switch (st.stat[j]) {
        case basis_status::at_lower: st.work_cost[j] += mag; break;
        case basis_status::at_upper: st.work_cost[j] -= mag; break;
        case basis_status::basic: st.work_cost[j] += (amount.chance(0.75) ? mag : -mag); break;
        default: break;
        }
    }
}

/// The dual simplex's perturbation against dual degeneracy: the cost of every nonbasic
/// structural is moved away from entering (up at its lower bound, down at its upper one) by
/// a random relative amount, and its reduced cost with it; basic costs, and so the duals,
/// stay. A dual feasible basis stays dual feasible; ties among the ratio test's
/// breakpoints break. The driver removes it at the end, as the primal one.
inline void perturb_costs_dual(simplex_state& st) {
    st.perturbed = true;
    cost_perturbation amount(st, dual_perturbation);
    for (int j = 0; j < st.n; ++j) {
        if (st.is_fixed(j)) continue;
        const double mag = amount.magnitude(st, j);
        switch (st.stat[j]) {
        case basis_status::at_lower: st.work_cost[j] += mag, st.d[j] += mag; break;
        case basis_status::at_upper: st.work_cost[j] -= mag, st.d[j] -= mag; break;
        default: break;
        }
    }
}

} // namespace scanplan::lp::detail
