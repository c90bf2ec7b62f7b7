// The separator concept (after SCIP's constraint handlers): check any
// candidate, enforce lazy constraints at integral points, separate cuts at fractional ones.
#pragma once

#include "cut.hpp"

#include <concepts>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::mip {

/// Where a separator writes its constraints. They go to the cut pool, never
/// straight into the LP.
class cut_sink {
public:
    void add(cut c) { cuts_.push_back(std::move(c)); }
    void add(std::span<const int> index, std::span<const double> value, double lower, double upper) {
        cut c;
        c.index.assign(index.begin(), index.end());
        c.value.assign(value.begin(), value.end());
        c.lower = lower;
        c.upper = upper;
        cuts_.push_back(std::move(c));
    }
    std::size_t size() const { return cuts_.size(); }
    bool empty() const { return cuts_.empty(); }
    std::vector<cut>& cuts() { return cuts_; }
    void clear() { cuts_.clear(); }

private:
    std::vector<cut> cuts_;
};

/// A point handed to a separator: the values of all model columns.
struct separation_point {
    std::span<const double> x;
    bool integral = false; ///< every integer column integral within tolerance
    int depth = 0;         ///< node depth (0 = root)
};

/// A constraint family the model holds implicitly.
///  - check(x): is x feasible for the whole family? Called on every candidate
///    incumbent (from the LP, heuristics or a MIP start).
///  - enforce(p, sink): p is integral and check failed: add at least one
///    violated constraint (lazy constraints; needed for correctness).
///  - separate(p, sink): p is fractional: may add violated valid cuts (strength).
template <class S>
concept separator = requires(S& s, const S& cs, std::span<const double> x, const separation_point& p, cut_sink& sink) {
    { cs.name() } -> std::convertible_to<std::string>;
    { s.check(x) } -> std::convertible_to<bool>;
    s.enforce(p, sink);
    s.separate(p, sink);
};

/// Calls, cuts and time of one separator, kept by the driver.
struct separator_statistics {
    std::string name;
    std::int64_t check_calls = 0;
    std::int64_t enforce_calls = 0;
    std::int64_t separate_calls = 0;
    std::int64_t cuts = 0;
    double seconds = 0.0;
};

/// Type-erased separator held by the branch-and-cut driver; it references
/// (does not own) the user's separator object.
class any_separator {
public:
    template <separator S>
    explicit any_separator(S& s)
        : name_(s.name()),
          check_([&s](std::span<const double> x) { return static_cast<bool>(s.check(x)); }),
          enforce_([&s](const separation_point& p, cut_sink& k) { s.enforce(p, k); }),
          separate_([&s](const separation_point& p, cut_sink& k) { s.separate(p, k); }) {}

    const std::string& name() const { return name_; }
    bool check(std::span<const double> x) const { return check_(x); }
    void enforce(const separation_point& p, cut_sink& k) const { enforce_(p, k); }
    void separate(const separation_point& p, cut_sink& k) const { separate_(p, k); }

private:
    std::string name_;
    std::function<bool(std::span<const double>)> check_;
    std::function<void(const separation_point&, cut_sink&)> enforce_;
    std::function<void(const separation_point&, cut_sink&)> separate_;
};

} // namespace scanplan::mip
