// The objective feasibility pump (Fischetti, Glover, Lodi 2005; Achterberg, Berthold 2007): alternates
// rounding an LP point and an LP nearest (in L1 over the integer columns at a bound) to that rounding.
#pragma once

#include "../core/budget.hpp"
#include "../core/status.hpp"
#include "../lp/lp_problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <span>
#include <vector>

namespace scanplan::mip {

struct pump_settings {
    int max_rounds = 200;      ///< LP solves at most
    double alpha_decay = 0.9;  ///< the objective's weight starts at 1 and shrinks by this factor each round
    int flips = 40;            ///< on a 1-cycle, flip between flips/2 and 3*flips/2 of the most distant columns (10teams: 40 better than 10 or 20)
    unsigned seed = 1;
};

/// Pumps from LP point x over `lp`, an LP of the problem (its rows, the search's bounds) whose costs the
/// pump overwrites and restores. Each rounding (continuous columns from the LP point) and each LP point
/// integral on the integer columns goes to `propose`, which checks it and returns true to stop the pump.
/// Integer columns strictly inside their bounds in the rounding get no distance term (no auxiliary columns).
/// Returns the LP solves made.
template <class Lp, class SolveLp, class Propose>
int feasibility_pump(Lp& lp, const lp::lp_problem& p, const std::vector<char>& is_int, std::span<const double> lo,
                     std::span<const double> up, std::vector<double> x, double integrality_tol,
                     const pump_settings& s, const budget& time, SolveLp&& solve_lp, Propose&& propose) {
    const int n = p.num_cols();
    int integers = 0;
    double cnorm = 0;
    for (int j = 0; j < n; ++j) {
        if (is_int[j]) ++integers;
        cnorm += p.cost[j] * p.cost[j];
    }
    if (integers == 0) return 0;
    cnorm = std::sqrt(cnorm);
    const double cscale = cnorm > 0 ? std::sqrt(static_cast<double>(integers)) / cnorm : 0.0;
    std::mt19937 rng(s.seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    auto round_point = [&](const std::vector<double>& v) {
        std::vector<double> r = v;
        for (int j = 0; j < n; ++j)
            if (is_int[j]) r[j] = std::clamp(std::round(v[j]), std::ceil(lo[j] - integrality_tol),
                                             std::floor(up[j] + integrality_tol));
        return r;
    };
    auto integral_on_integers = [&](const std::vector<double>& v) {
        for (int j = 0; j < n; ++j)
            if (is_int[j] && std::abs(v[j] - std::round(v[j])) > integrality_tol) return false;
        return true;
    };
    std::vector<double> xr = round_point(x);
    std::vector<std::vector<double>> recent; // the last roundings, to detect cycles
    double alpha = 1.0;
    int solves = 0;
    for (int round = 0; round < s.max_rounds && !time.exhausted(); ++round) {
        if (propose(xr)) break;
        alpha *= s.alpha_decay;
        for (int j = 0; j < n; ++j) {
            double d = 0;
            if (is_int[j]) {
                if (xr[j] <= lo[j] + integrality_tol) d = 1.0;
                else if (xr[j] >= up[j] - integrality_tol) d = -1.0;
            }
            lp.set_cost(j, (1.0 - alpha) * d + alpha * cscale * p.cost[j]);
        }
        const termination t = solve_lp();
        ++solves;
        if (t != termination::optimal) break;
        x = lp.primal();
        if (integral_on_integers(x) && propose(x)) break;
        std::vector<double> next = round_point(x);
        for (int j = 0; j < n; ++j)
            if (!is_int[j]) next[j] = x[j];
        auto same_integers = [&](const std::vector<double>& a, const std::vector<double>& b) {
            for (int j = 0; j < n; ++j)
                if (is_int[j] && a[j] != b[j]) return false;
            return true;
        };
        // One step towards the LP point, or away from the bound it sits at when they agree.
        auto flip = [&](int j, std::vector<double>& r) {
            const double step = x[j] > r[j] + integrality_tol ? 1.0 : x[j] < r[j] - integrality_tol ? -1.0
                                : r[j] >= up[j] ? -1.0 : 1.0;
            r[j] = std::clamp(r[j] + step, lo[j], up[j]);
        };
        if (same_integers(next, xr)) { // a 1-cycle: flip the columns farthest from the LP point
            std::vector<std::pair<double, int>> far;
            for (int j = 0; j < n; ++j)
                if (is_int[j] && up[j] > lo[j]) far.emplace_back(std::abs(x[j] - next[j]), j);
            const int flips = std::min<int>(static_cast<int>(far.size()),
                                            s.flips / 2 + static_cast<int>(unit(rng) * s.flips));
            std::partial_sort(far.begin(), far.begin() + flips, far.end(), std::greater<>());
            for (int k = 0; k < flips; ++k) {
                const int j = far[k].second;
                if (far[k].first <= integrality_tol && k > 0) break; // nothing left that the LP disagrees with
                flip(j, next);
            }
        } else if (std::any_of(recent.begin(), recent.end(),
                               [&](const std::vector<double>& r) { return same_integers(next, r); })) {
            // A longer cycle: a random perturbation (FGL's restart), biased to the columns far from the LP point.
            for (int j = 0; j < n; ++j) {
                if (!is_int[j] || up[j] <= lo[j]) continue;
                const double rho = unit(rng) - 0.3;
                if (std::abs(x[j] - next[j]) + std::max(rho, 0.0) > 0.5) flip(j, next);
            }
        }
        recent.push_back(xr);
        if (recent.size() > 3) recent.erase(recent.begin());
        xr = std::move(next);
    }
    for (int j = 0; j < n; ++j) lp.set_cost(j, p.cost[j]);
    return solves;
}

} // namespace scanplan::mip
