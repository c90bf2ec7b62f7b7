// A plan from another solver's solution of an exported OneStep model: the x and
// y columns mapped back, and the plan checked independently of that solver.
#pragma once

#include "../core/error.hpp"
#include "../lp/solver_solution.hpp"
#include "../geometry/scene_geometry.hpp"
#include "detail/coverage_rows.hpp"
#include "detail/plan_assembly.hpp"
#include "detail/plan_status.hpp"
#include "export_model.hpp"
#include "plan.hpp"
#include "plan_options.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>
#include <string>
#include <vector>

namespace scanplan::scan {

namespace detail {

/// The non-negative integer spelled by all of s, if any.
inline std::optional<int> whole_number(std::string_view s) {
    int v = 0;
    if (s.empty()) return std::nullopt;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size() || v < 0) return std::nullopt;
    return v;
}

} // namespace detail

/// Builds the plan encoded in a solution of export_one_step_model(g, opt):
/// x<v> = 1 are the standpoints, the y<a>_<b> edges (y<a>_depot for an open
/// tour) the route, walked from the depot or the smallest standpoint; the
/// length is recomputed from the scene's geodesics. The plan is checked on
/// its own, not trusting the solver: values integral and within bounds,
/// fixed points chosen, every coverage row (wall segment, floor face)
/// observed, the chosen registration network connected, degree 2 at every
/// standpoint (the depot) and 0 elsewhere, one single tour through all of
/// them, and the solver's objective equal to W * (free standpoints) + length.
/// Violations throw parse_error `solution.inconsistent` naming the file and,
/// where one value is at fault, its line. A solver that reports no solution
/// (infeasible) gives an infeasible plan.
inline plan plan_from_solution(const geometry::scene_geometry& g, const plan_options& opt, const lp::solver_solution& s) {
    if (opt.redundancy != 1)
        throw invalid_argument("scan.export_redundancy", "imported solutions support redundancy 1 only");
    const int n = static_cast<int>(g.candidates.size());
    const bool open = !opt.closed_tour;
    plan out;
    out.method = plan_method::onestep;
    out.closed_tour = opt.closed_tour;
    out.redundancy = 1;
    auto fail = [&](std::size_t line, const std::string& why) -> void {
        throw parse_error("solution.inconsistent", s.file, line, why);
    };
    if (!s.has_solution) {
        if (s.proved_infeasible) {
            out.status = termination::infeasible;
            out.reason = "the solver (" + s.format + ") reported the exported model infeasible: '" + s.status + "'";
            return out;
        }
        fail(1, "the solver reports no solution: '" + s.status + "'");
    }

    auto integral = [&](const std::string& name, double v, double up) {
        const double r = std::round(v);
        if (std::abs(v - r) > 1e-6 || r < -0.5 || r > up + 0.5)
            fail(s.line_of.at(name), "column " + name + " = " + std::to_string(v) + " is not an integer in 0.." +
                                         std::to_string(static_cast<int>(up)));
        return static_cast<int>(r);
    };
    std::vector<char> on(n, 0);
    struct used_edge {
        int a, b, times; // b == n: the depot
        std::string name;
    };
    std::vector<used_edge> used;
    for (const auto& [name, v] : s.values) {
        if (name.size() > 1 && name[0] == 'x') {
            const auto id = detail::whole_number(std::string_view(name).substr(1));
            if (!id) continue; // not a candidate column
            if (*id >= n) fail(s.line_of.at(name), "column " + name + ": the scene has only " + std::to_string(n) + " candidates");
            on[*id] = static_cast<char>(integral(name, v, 1.0));
        } else if (name.size() > 1 && name[0] == 'y') {
            const auto us = name.find('_');
            if (us == std::string::npos) continue;
            const auto a = detail::whole_number(std::string_view(name).substr(1, us - 1));
            const std::string_view rest = std::string_view(name).substr(us + 1);
            const std::optional<int> b = rest == "depot" ? std::optional<int>(n) : detail::whole_number(rest);
            if (!a || !b) continue;
            const std::size_t line = s.line_of.at(name);
            if (*a >= n || (*b >= n && rest != "depot") || *a >= *b)
                fail(line, "column " + name + " is not a tour edge of this scene (" + std::to_string(n) + " candidates)");
            if (*b == n && !open) fail(line, "column " + name + " is a depot edge, but the tour is closed");
            if (*b < n && !(g.routes(*a, *b) < geometry::geodesic_routes::unreachable))
                fail(line, "column " + name + ": candidates " + std::to_string(*a) + " and " + std::to_string(*b) +
                               " cannot reach each other");
            const int times = integral(name, v, 2.0);
            if (times > 0) used.push_back({*a, *b, times, name});
        }
    }
    std::vector<int> chosen;
    for (int v = 0; v < n; ++v)
        if (on[v]) chosen.push_back(v);
    if (chosen.empty()) fail(0, "no column x<v> is 1: no standpoint chosen (is this a solution of an exported scanplan model?)");
    for (int f : g.fixed)
        if (!on[f]) fail(s.line_of.count("x" + std::to_string(f)) ? s.line_of.at("x" + std::to_string(f)) : 0,
                         "fixed standpoint " + std::to_string(f) + " is not chosen");

    // Degrees and the single tour.
    std::vector<int> degree(n + 1, 0);
    std::vector<std::vector<int>> adj(n + 1);
    for (const auto& e : used) {
        for (int end : {e.a, e.b})
            if (end < n && !on[end])
                fail(s.line_of.at(e.name), "column " + e.name + " uses candidate " + std::to_string(end) + ", which is not chosen");
        degree[e.a] += e.times, degree[e.b] += e.times;
        for (int k = 0; k < e.times; ++k) adj[e.a].push_back(e.b), adj[e.b].push_back(e.a);
    }
    const bool lone_closed = !open && chosen.size() == 1;
    for (int v : chosen)
        if (degree[v] != (lone_closed ? 0 : 2))
            fail(0, "standpoint " + std::to_string(v) + " has tour degree " + std::to_string(degree[v]) + ", not " +
                        (lone_closed ? "0" : "2"));
    if (open && degree[n] != 2) fail(0, "the depot has tour degree " + std::to_string(degree[n]) + ", not 2");
    std::vector<int> order;
    if (!lone_closed) {
        const int first = open ? n : chosen.front();
        std::vector<char> seen(n + 1, 0);
        int prev = -1, cur = first;
        seen[cur] = 1;
        order.push_back(cur);
        for (;;) {
            int next = -1;
            // Two copies of one edge (y = 2, a two-node tour) lead back the same way.
            if (adj[cur].size() == 2 && adj[cur][0] == adj[cur][1]) next = adj[cur][0];
            else
                for (int w : adj[cur])
                    if (w != prev) {
                        next = w;
                        break;
                    }
            if (next == first || next < 0 || seen[next]) break;
            seen[next] = 1;
            order.push_back(next);
            prev = cur;
            cur = next;
        }
        const std::size_t want = chosen.size() + (open ? 1 : 0);
        if (order.size() != want)
            fail(0, "the y edges do not form a single tour: the tour from " + (open ? std::string("the depot") : std::to_string(first)) +
                        " visits " + std::to_string(order.size()) + " of the " + std::to_string(want) + " tour nodes (subtours)");
        if (open) order.erase(order.begin());
    } else {
        order = chosen;
    }

    // Coverage of every coverage row, and a connected registration network.
    const auto rows = detail::coverage_rows(g);
    for (std::size_t r = 0; r < rows.size(); ++r)
        if (std::none_of(rows[r].begin(), rows[r].end(), [&](int v) { return on[v] != 0; })) {
            const std::size_t walls = rows.size() - g.floor_faces.size();
            const bool wall = r < walls, windows = g.parameters.coverage_tolerance > 0;
            fail(0, (wall ? (windows ? "wall window " : "wall segment ") + std::to_string(r) : "floor face " + std::to_string(r - walls)) +
                        " is observed by no chosen standpoint");
        }
    {
        std::vector<std::vector<int>> reg(n);
        for (const auto& e : g.registrability)
            if (on[e.p] && on[e.q]) reg[e.p].push_back(e.q), reg[e.q].push_back(e.p);
        std::vector<char> reached(n, 0);
        std::vector<int> stack{chosen.front()};
        reached[chosen.front()] = 1;
        std::size_t count = 1;
        while (!stack.empty()) {
            const int v = stack.back();
            stack.pop_back();
            for (int w : reg[v])
                if (!reached[w]) reached[w] = 1, ++count, stack.push_back(w);
        }
        if (count != chosen.size())
            fail(0, "the registration network of the chosen standpoints is not connected (" + std::to_string(count) + " of " +
                        std::to_string(chosen.size()) + " reachable from " + std::to_string(chosen.front()) + ")");
    }

    detail::set_route(out, g, order);
    // The solver's objective against the plan's.
    const double W = export_weight(g);
    const double free_count = static_cast<double>(chosen.size() - g.fixed.size());
    const double expected = W * free_count + out.tour_length;
    if (std::isfinite(s.objective) && std::abs(s.objective - expected) > 1e-6 * std::max(1.0, std::abs(expected)) + 1e-4)
        fail(1, "the objective " + std::to_string(s.objective) + " does not match the plan's W * " +
                    std::to_string(static_cast<long long>(free_count)) + " + " + std::to_string(out.tour_length) + " = " +
                    std::to_string(expected) + " (W = " + std::to_string(W) +
                    "; was the model exported from this scene with the same flags?)");
    // One weighted objective: a proven optimum proves both levels; otherwise nothing is proven.
    if (s.optimal)
        detail::compose_status(out, {{termination::optimal, static_cast<double>(chosen.size())}, {termination::optimal, out.tour_length}});
    else
        detail::compose_status(out, {{s.stopped_by, 0.0}, {s.stopped_by, 0.0}});
    return out;
}

} // namespace scanplan::scan
