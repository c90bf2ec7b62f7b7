// The `auto` method: TwoStep, LocalSearch from its plan, the count searched again while
// it is unproven, then OneStep, in one time budget; the best plan and the best proven bounds.
#pragma once

#include "detail/plan_status.hpp"
#include "local_search.hpp"
#include "one_step.hpp"
#include "plan.hpp"
#include "plan_options.hpp"
#include "two_step.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace scanplan::scan {

/// The most of the time limit that the first TwoStep may use in `auto`. It
/// binds only when TwoStep's count is not proven sooner: TwoStep proven in
/// 0.2 s leaves the rest to the later stages.
inline constexpr double auto_two_step_time_share = 0.5;

/// Where the count is still unproven after LocalSearch, the share of the time
/// left that `auto` gives a second count search (TwoStep from the best plan so
/// far, its MIP start); the rest goes to LocalSearch from a smaller plan and to
/// OneStep. The count is the first objective: a plan with one standpoint more
/// is worse whatever its tour, and OneStep proves nothing while the count is
/// unproven (it gives a tour bound only).
inline constexpr double auto_count_time_share = 0.85;

namespace detail {

/// `a` is better than `b` in the hierarchical objective: fewer standpoints,
/// or as many and a shorter tour. A plan without standpoints is never better.
inline bool better_plan(const plan& a, const plan& b) {
    if (a.standpoints.empty()) return false;
    if (b.standpoints.empty()) return true;
    if (a.standpoints.size() != b.standpoints.size()) return a.standpoints.size() < b.standpoints.size();
    return a.tour_length < b.tour_length - 1e-9 * std::max(1.0, b.tour_length);
}

inline std::string seconds_text(double s) {
    if (!std::isfinite(s)) return "no limit";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f s", s);
    return buf;
}

inline std::string plan_text(const plan& p) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%zu standpoints, %.2f m", p.standpoints.size(), p.tour_length);
    return buf;
}

} // namespace detail

/// `auto`: the stages below in one time budget (opt.lim.time), each given
/// what the earlier ones did not use:
/// 1. TwoStep, with at most auto_two_step_time_share of the budget;
/// 2. LocalSearch from TwoStep's plan (it stops when its passes are done);
/// 3. only while the count is unproven: TwoStep again, from the best plan so
///    far (its MIP start) with auto_count_time_share of what is left, and
/// 4. when that finds fewer standpoints, LocalSearch from its plan;
/// 5. OneStep with the best plan so far as its MIP start.
/// A stage is skipped when no time is left, after Ctrl-C (the budget's stop
/// flag), when there is no plan of two or more standpoints to improve, and
/// OneStep beyond max_onestep_candidates; a later stage that throws is
/// recorded (stage_report::note) and its plan ignored. The result is the best
/// plan of any stage (better_plan; ties keep the earlier stage's), with:
/// - bound_standpoints: the largest count bound of any stage (TwoStep's level 1);
/// - bound_tour_length: OneStep's bound, a lower bound on the tour of every
///   plan with at most its start's standpoints (TwoStep's and LocalSearch's
///   tours are no bounds, so without OneStep it is 0);
/// - optimal: only when the count is proven (bound_standpoints >= standpoints
///   - 0.5) and the tour too (OneStep proved it, the tour meets that bound,
///   or the tour is 0: a single standpoint);
/// - status: optimal, else interrupted after Ctrl-C, else time_limit when a
///   stage stopped at its limit or was skipped for lack of time, else
///   feasible; infeasible when TwoStep proves the scene infeasible;
/// - gap: the count's relative gap while the count is unproven, else the tour's;
/// - stage and stages: which stage produced the plan, and per stage what it ran.
inline plan solve_auto(const geometry::scene_geometry& g, const plan_options& opt) {
    detail::check_local_search_options(opt); // bad options are refused before any stage runs
    const stopwatch clock;
    const budget& time = opt.lim.time;
    const int n = static_cast<int>(g.candidates.size());

    std::vector<stage_report> stages;
    plan best;
    int best_stage = -1;
    long long nodes = 0;
    bool limited = false;          // a stage stopped at its time limit, or was skipped for lack of time
    double count_bound = 0.0, tour_bound = 0.0;
    bool tour_proven = false;
    const auto count_proven = [&] { return count_bound >= static_cast<double>(best.standpoints.size()) - 0.5; };

    auto skip = [&](const char* name, std::string why) {
        stage_report r;
        r.name = name;
        r.note = std::move(why);
        opt.log(log_level::info, std::string("auto: stage ") + name + " skipped: " + r.note);
        stages.push_back(std::move(r));
    };
    /// Why a later stage cannot run now, or "" when it can.
    auto cannot_run = [&]() -> std::string {
        if (time.stop_requested()) return "stopped (Ctrl-C) before it started";
        if (best.standpoints.size() < 2) return best.standpoints.empty() ? "no plan to start from" : "a plan of one standpoint: nothing to improve";
        if (time.expired()) {
            limited = true;
            return "no time left";
        }
        return {};
    };
    /// Records what a stage that ran gave (started at t0).
    auto record = [&](stage_report r, const plan& p, double t0) {
        r.ran = true;
        r.seconds = clock.elapsed_s() - t0;
        r.status = p.status;
        r.standpoints = p.status == termination::infeasible ? 0 : static_cast<int>(p.standpoints.size());
        r.tour_length = r.standpoints ? p.tour_length : 0.0;
        if (p.status == termination::time_limit) limited = true;
        nodes += p.nodes;
        count_bound = std::max(count_bound, p.bound_standpoints);
        stages.push_back(std::move(r));
    };
    /// Runs a later stage with budget `b` from the best plan so far; a stage
    /// that throws is recorded and the plan so far kept. True when its plan
    /// became the best.
    auto run_stage = [&](const char* name, const budget& b, auto&& solve) {
        stage_report r;
        r.name = name;
        r.time_limit_s = b.remaining_s();
        const std::string from = stages[static_cast<std::size_t>(best_stage)].name;
        opt.log(log_level::info, std::string("auto: stage ") + name + " started from " + from + "'s plan (" +
                                     detail::plan_text(best) + ") (time limit " + detail::seconds_text(r.time_limit_s) + ")");
        plan_options o = opt;
        o.lim.time = b;
        const double t0 = clock.elapsed_s();
        try {
            const plan p = solve(o);
            record(std::move(r), p, t0);
            if (!detail::better_plan(p, best)) return false;
            best = p;
            best_stage = static_cast<int>(stages.size()) - 1;
            return true;
        } catch (const std::exception& e) {
            r.ran = true;
            r.seconds = clock.elapsed_s() - t0;
            r.status = termination::numerical_error;
            r.note = std::string("failed: ") + e.what();
            opt.log(log_level::info, std::string("auto: stage ") + name + " " + r.note + "; the plan so far is kept");
            stages.push_back(std::move(r));
            return false;
        }
    };

    // Stage 1: TwoStep, the fewest standpoints and the exact tour over them.
    {
        plan_options o = opt;
        o.lim.time = time.share(auto_two_step_time_share);
        stage_report r;
        r.name = "twostep";
        r.time_limit_s = o.lim.time.remaining_s();
        opt.log(log_level::info, "auto: stage twostep started (time limit " + detail::seconds_text(r.time_limit_s) + ")");
        plan two = solve_two_step(g, o);
        record(std::move(r), two, 0.0);
        if (is_limit(two.status) && two.status != termination::interrupted) limited = true;
        if (two.status == termination::infeasible || two.standpoints.empty()) {
            two.method = plan_method::automatic;
            two.stage = "twostep";
            two.stages = std::move(stages);
            two.stages.front().produced = true;
            const char* why = two.status == termination::infeasible ? "TwoStep proved the scene infeasible" : "no plan to start from";
            two.stages.push_back({"localsearch", false, 0, 0, termination::not_solved, 0, 0, false, why});
            two.stages.push_back({"onestep", false, 0, 0, termination::not_solved, 0, 0, false, why});
            two.time_s = clock.elapsed_s();
            return two;
        }
        best = std::move(two);
        best_stage = 0;
    }

    const auto local_search = [&](const plan_options& o) { return solve_local_search(g, o, &best); };
    // Stage 2: LocalSearch from TwoStep's plan.
    if (std::string why = cannot_run(); !why.empty()) skip("localsearch", why);
    else run_stage("localsearch", time, local_search);

    // Stages 3 and 4, while the count is unproven: the count first, from the best plan so far.
    if (!count_proven()) {
        if (std::string why = cannot_run(); !why.empty()) {
            skip("twostep", why);
        } else {
            const std::size_t before = best.standpoints.size();
            const bool improved = run_stage("twostep", time.share(auto_count_time_share),
                                            [&](const plan_options& o) { return solve_two_step(g, o, &best); });
            if (improved && best.standpoints.size() < before) {
                if (std::string why2 = cannot_run(); !why2.empty()) skip("localsearch", why2);
                else run_stage("localsearch", time, local_search);
            }
        }
    }

    // Stage 5: OneStep from the best plan so far: its tour bound, and the proof.
    std::string why = cannot_run();
    if (why.empty() && n > max_onestep_candidates)
        why = std::to_string(n) + " candidates; OneStep is limited to " + std::to_string(max_onestep_candidates);
    if (!why.empty()) {
        skip("onestep", why);
    } else {
        run_stage("onestep", time, [&](const plan_options& o) {
            plan one = solve_one_step(g, o, &best);
            // Valid for every plan with at most best's standpoints (the start's), so for the plan returned.
            tour_bound = one.bound_tour_length;
            tour_proven = one.optimal;
            return one;
        });
    }

    const bool count_done = count_proven();
    plan out = std::move(best);
    stages[static_cast<std::size_t>(best_stage)].produced = true;
    tour_proven = tour_proven || out.tour_length <= tour_bound * (1.0 + 1e-9) || out.tour_length == 0.0;
    out.method = plan_method::automatic;
    out.stage = stages[static_cast<std::size_t>(best_stage)].name;
    out.stages = std::move(stages);
    out.nodes = nodes;
    const termination open = time.stop_requested() ? termination::interrupted
                             : limited               ? termination::time_limit
                                                     : termination::feasible;
    detail::compose_status(out, {{count_done ? termination::optimal : open, count_bound},
                                 {tour_proven ? termination::optimal : open, tour_bound}});
    out.time_s = clock.elapsed_s();
    opt.log(log_level::info, "auto: plan from " + out.stage + ": " + detail::plan_text(out) + ", " +
                                 std::string(to_string(out.status)));
    return out;
}

} // namespace scanplan::scan
