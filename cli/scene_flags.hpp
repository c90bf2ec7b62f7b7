// The spec's scene parameter flags (--grid-size ... --observe-floor) and the
// registrability rule flags, shared by inspect and plan: lists, parsing, JSON.
#pragma once

#include "args.hpp"

#include <scanplan/geometry/registrability.hpp>
#include <scanplan/geometry/scene_parameters.hpp>
#include <scanplan/scan/plan_options.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <set>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace scanplan::cli::detail {

/// The parameter flags that take a value.
inline std::set<std::string> parameter_flags() {
    return {"--grid-size", "--min-range", "--max-range", "--max-incidence", "--min-wall-overlap",
            "--min-floor-overlap", "--clearance", "--redundancy", "--tour", "--registrability",
            "--min-normal-eigenvalue", "--coverage-tolerance"};
}

/// The parameter flags without a value (--strict: uncoverable walls are an
/// error, see survey_io/uncoverable.hpp).
inline std::set<std::string> parameter_switches() { return {"--observe-floor", "--strict"}; }

/// `base` plus `more` (to build the flag sets of a command).
inline std::set<std::string> with(std::set<std::string> base, const std::set<std::string>& more) {
    base.insert(more.begin(), more.end());
    return base;
}

inline constexpr const char* parameter_flags_usage =
    "  --grid-size G --min-range D --max-range D --max-incidence DEG --min-wall-overlap L\n"
    "  --min-floor-overlap A --clearance C --redundancy K --tour closed|open --observe-floor\n"
    "  --coverage-tolerance T\n"
    "                  override the scene's parameters (--coverage-tolerance: wall stretches that no\n"
    "                  standpoint observes may each be up to, not including, T m long; 0: none)\n"
    "  --strict        wall parts that no candidate observes are an error (listed), not a count\n"
    "  --registrability overlap|normals --min-normal-eigenvalue M\n"
    "                  registrability rule: overlap (the spec's, default) or normals, which\n"
    "                  also needs lambda_min(normal scatter) >= M m (default M = 0.1 L_min)\n";

/// The registrability rule chosen by the flags (a metric chosen at run time).
struct flag_registrability {
    std::variant<geometry::overlap_threshold_metric, geometry::normal_distribution_metric> metric;
    bool registrable(const geometry::pair_observations& o) const {
        return std::visit([&](const auto& m) { return static_cast<bool>(m.registrable(o)); }, metric);
    }
    double weight(const geometry::pair_observations& o) const {
        return std::visit([&](const auto& m) { return static_cast<double>(m.weight(o)); }, metric);
    }
    std::string name() const {
        return std::visit([](const auto& m) { return std::string(m.name()); }, metric);
    }
    std::vector<geometry::metric_parameter> parameters() const {
        return std::visit([](const auto& m) { return m.parameters(); }, metric);
    }
    flag_registrability with_parameters(std::span<const double> v) const {
        return std::visit([&](const auto& m) { return flag_registrability{m.with_parameters(v)}; }, metric);
    }
};
static_assert(geometry::parameterized_registrability_metric<flag_registrability>);

/// --registrability overlap|normals and --min-normal-eigenvalue over the
/// parameters in force (after apply_parameter_flags, which checks them early).
inline flag_registrability registrability_flags(const args& a, const geometry::scene_parameters& p) {
    const std::string rule = a.get("--registrability").value_or("overlap");
    if (rule == "overlap") {
        if (a.has("--min-normal-eigenvalue"))
            throw args::usage("flag --min-normal-eigenvalue needs --registrability normals");
        return {geometry::overlap_threshold_metric::from(p)};
    }
    if (rule != "normals") throw args::usage("flag --registrability expects overlap or normals, got '" + rule + "'");
    auto m = geometry::normal_distribution_metric::from(p);
    m.min_eigenvalue = a.number("--min-normal-eigenvalue", m.min_eigenvalue);
    if (m.min_eigenvalue < 0) throw args::usage("flag --min-normal-eigenvalue must not be negative");
    return {m};
}

/// Applies the parameter flags over the scene's parameters: the geometry's
/// and the planning ones (--redundancy, --tour).
inline void apply_parameter_flags(const args& a, geometry::scene_parameters& p, scan::plan_options& planning) {
    p.grid_size = a.number("--grid-size", p.grid_size);
    p.min_range = a.number("--min-range", p.min_range);
    p.max_range = a.number("--max-range", p.max_range);
    p.max_incidence_deg = a.number("--max-incidence", p.max_incidence_deg);
    p.min_wall_overlap = a.number("--min-wall-overlap", p.min_wall_overlap);
    p.min_floor_overlap = a.number("--min-floor-overlap", p.min_floor_overlap);
    p.clearance = a.number("--clearance", p.clearance);
    p.coverage_tolerance = a.number("--coverage-tolerance", p.coverage_tolerance);
    if (a.has("--redundancy")) {
        const double k = a.number("--redundancy", 1);
        if (k != std::floor(k)) throw args::usage("flag --redundancy expects an integer");
        if (k < 1) throw args::usage("bad parameter: redundancy must be at least 1");
        if (k > 1e6) throw args::usage("bad parameter: redundancy must be at most 1000000");
        planning.redundancy = static_cast<int>(k);
    }
    if (auto t = a.get("--tour")) {
        if (*t != "closed" && *t != "open")
            throw args::usage("bad parameter: tour must be \"closed\" or \"open\", got \"" + *t + "\"");
        planning.closed_tour = *t == "closed";
    }
    if (a.has("--observe-floor")) p.observe_floor = true;
    if (auto why = geometry::check(p); !why.empty()) throw args::usage("bad parameter: " + why);
    (void)registrability_flags(a, p); // usage errors of the rule flags now, before any work
}

} // namespace scanplan::cli::detail
