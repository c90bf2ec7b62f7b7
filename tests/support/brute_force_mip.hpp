// Test support: small MIPs solved by enumeration, to check separators and branch-and-cut against
// brute force (tests/mip/clique, tests/mip/zero_half, tests/mip/branch_and_cut).
#pragma once

#include "integer_mask.hpp"

#include <doctest/doctest.h>
#include <scanplan/mip/branch_and_cut.hpp>
#include <scanplan/mip/solution_check.hpp>

#include <algorithm>
#include <functional>
#include <vector>

namespace scanplan::test_support {

/// Every point of p's box (integer columns on the integers, continuous ones on a grid of
/// `continuous_step`) that satisfies its rows.
inline std::vector<std::vector<double>> feasible_points(const lp::lp_problem& p, double continuous_step) {
    const int n = p.num_cols();
    const auto is_int = integer_mask(p);
    std::vector<std::vector<double>> out;
    std::vector<double> x(n);
    std::function<void(int)> rec = [&](int j) {
        if (j == n) {
            if (mip::satisfies_problem(p, is_int, x, 1e-9, 1e-9)) out.push_back(x);
            return;
        }
        for (double v = p.col_lower[j]; v <= p.col_upper[j] + 1e-12; v += is_int[j] ? 1.0 : continuous_step) {
            x[j] = v;
            rec(j + 1);
        }
    };
    rec(0);
    return out;
}

/// The cut holds (both sides, 1e-9) at every point.
inline void require_holds_at_every_point(const mip::cut& c, const std::vector<std::vector<double>>& points) {
    for (const auto& x : points) {
        INFO("cut activity " << c.activity(x) << " outside [" << c.lower << ", " << c.upper << "]");
        REQUIRE(c.activity(x) <= c.upper + 1e-9);
        REQUIRE(c.activity(x) >= c.lower - 1e-9);
    }
}

inline bool all_columns_integer(const lp::lp_problem& p) {
    return std::all_of(p.col_kind.begin(), p.col_kind.end(), [](lp::var_kind k) { return k == lp::var_kind::integer; });
}

/// Branch-and-cut on p (integer columns only, so that the enumeration is exact) under options o against
/// the enumeration: infeasible when no point is feasible, else optimal with the enumerated optimum as
/// objective and bound. Returns the solver's statistics (for the caller's count of cuts).
/// `points` are p's feasible points (feasible_points(p, 1.0)); `setup` (when given) is called on the driver
/// before the solve, e.g. to add separators.
inline mip::mip_statistics check_branch_and_cut_by_enumeration(
    const lp::lp_problem& p, const mip::mip_options& o, const std::vector<std::vector<double>>& points,
    const std::function<void(mip::branch_and_cut<>&)>& setup = {}) {
    REQUIRE(all_columns_integer(p));
    double best = lp::inf;
    for (const auto& x : points) best = std::min(best, mip::objective_at(p, x));
    mip::branch_and_cut<> bc(p, o);
    if (setup) setup(bc);
    const termination t = bc.solve();
    if (points.empty()) {
        CHECK(t == termination::infeasible);
    } else {
        REQUIRE(t == termination::optimal);
        CHECK(bc.objective() == doctest::Approx(best));
        CHECK(bc.bound() == doctest::Approx(best));
    }
    return bc.statistics();
}

/// The same, enumerating p's feasible points here.
inline mip::mip_statistics check_branch_and_cut_by_enumeration(const lp::lp_problem& p, const mip::mip_options& o) {
    return check_branch_and_cut_by_enumeration(p, o, feasible_points(p, 1.0));
}

} // namespace scanplan::test_support
