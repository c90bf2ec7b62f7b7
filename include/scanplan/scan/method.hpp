// The planning methods and model formulations as enums, with their names as the CLI
// and the plan files spell them; parsed once, where the text comes in.
#pragma once

#include "../core/error.hpp"

#include <array>
#include <string>
#include <string_view>
#include <utility>

namespace scanplan::scan {

enum class plan_method {
    twostep,     ///< fewest standpoints, then the exact tour over them
    onestep,     ///< the paper's hierarchical model in one branch-and-cut
    localsearch, ///< the paper's Algorithm 1 from TwoStep's plan
    ls_onestep,  ///< LocalSearch's plan as OneStep's MIP start ("ls+onestep")
    automatic,   ///< "auto": the stages of scan/auto_method.hpp in one budget
};

enum class plan_formulation {
    standard, ///< "default": cuts at fractional points, reductions, heuristics
    paper,    ///< the paper's: single-commodity flow, lazy subtours only
};

namespace detail {
inline constexpr std::array<std::pair<plan_method, std::string_view>, 5> method_names{{
    {plan_method::automatic, "auto"},
    {plan_method::onestep, "onestep"},
    {plan_method::twostep, "twostep"},
    {plan_method::localsearch, "localsearch"},
    {plan_method::ls_onestep, "ls+onestep"},
}};
} // namespace detail

/// "twostep", "onestep", "localsearch", "ls+onestep", "auto".
constexpr std::string_view to_string(plan_method m) {
    for (const auto& [k, name] : detail::method_names)
        if (k == m) return name;
    return "?";
}
constexpr std::string_view to_string(plan_formulation f) { return f == plan_formulation::paper ? "paper" : "default"; }

/// The method named `name`; invalid_argument "scan.method" (naming the choices) otherwise.
inline plan_method parse_method(std::string_view name) {
    for (const auto& [k, n] : detail::method_names)
        if (n == name) return k;
    throw invalid_argument("scan.method", "unknown method '" + std::string(name) +
                                              "' (auto, onestep, twostep, localsearch, ls+onestep)");
}
/// "default" or "paper"; invalid_argument "scan.formulation" otherwise.
inline plan_formulation parse_formulation(std::string_view name) {
    if (name == "default") return plan_formulation::standard;
    if (name == "paper") return plan_formulation::paper;
    throw invalid_argument("scan.formulation", "unknown formulation '" + std::string(name) + "' (default or paper)");
}

} // namespace scanplan::scan
