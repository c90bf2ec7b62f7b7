// Internal: a derivative-free bounded minimisation in a few variables with
// NLopt's C interface (subplex), owning the optimiser and catching nothing.
#pragma once

#include <scanplan/core/error.hpp>

#include <nlopt.h>

#include <functional>
#include <memory>
#include <vector>

namespace scanplan::refine::detail {

struct minimize_result {
    std::vector<double> x; ///< the best point NLopt returned
    double value = 0;      ///< f(x)
    int evaluations = 0;
};

/// Minimises f over the box [lower, upper] from x0 with NLopt's subplex
/// (LN_SBPLX: robust to the kinks and the infeasibility plateaus of
/// penalised objectives), at most `max_evaluations` calls, first step `step`.
inline minimize_result minimize_in_box(const std::function<double(const std::vector<double>&)>& f,
                                       std::vector<double> x0, const std::vector<double>& lower,
                                       const std::vector<double>& upper, double step, int max_evaluations,
                                       double x_tolerance) {
    const unsigned n = static_cast<unsigned>(x0.size());
    std::unique_ptr<nlopt_opt_s, decltype(&nlopt_destroy)> opt(nlopt_create(NLOPT_LN_SBPLX, n), &nlopt_destroy);
    if (!opt) throw invalid_argument("refine.nlopt", "NLopt could not create the subplex optimiser");
    struct context {
        const std::function<double(const std::vector<double>&)>* f;
        std::vector<double> x;
        int evaluations = 0;
    } ctx{&f, std::vector<double>(n), 0};
    auto trampoline = [](unsigned dim, const double* x, double*, void* data) -> double {
        auto* c = static_cast<context*>(data);
        c->x.assign(x, x + dim);
        ++c->evaluations;
        return (*c->f)(c->x);
    };
    nlopt_set_lower_bounds(opt.get(), lower.data());
    nlopt_set_upper_bounds(opt.get(), upper.data());
    nlopt_set_min_objective(opt.get(), trampoline, &ctx);
    nlopt_set_maxeval(opt.get(), max_evaluations);
    nlopt_set_xtol_abs1(opt.get(), x_tolerance);
    nlopt_set_initial_step1(opt.get(), step);
    minimize_result r;
    double value = 0;
    const nlopt_result status = nlopt_optimize(opt.get(), x0.data(), &value);
    if (status < 0 && status != NLOPT_ROUNDOFF_LIMITED) {
        // NLopt failed (out of memory, invalid arguments): report no move.
        r.x.clear();
    } else {
        r.x = x0;
    }
    r.value = value;
    r.evaluations = ctx.evaluations;
    return r;
}

} // namespace scanplan::refine::detail
