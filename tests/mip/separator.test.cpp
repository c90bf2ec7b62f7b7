// Tests of mip/separator.hpp and mip/outcome.hpp: archetypes of the two separator
// concepts, the driver using each role alone, and the outcome kept apart from the status.
#include <doctest/doctest.h>

#include <scanplan/io/mps.hpp>
#include <scanplan/mip.hpp>

#include "../support/known_answers.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <span>
#include <string>
#include <vector>

using namespace scanplan;

namespace {

// ---- archetypes: exactly what each concept asks for, nothing more
struct family_archetype {
    std::string name() const { return "family"; }
    bool check(std::span<const double>) { return true; }
    void enforce(const mip::separation_point&, mip::cut_sink&) {}
};
struct cut_archetype {
    std::string name() const { return "cuts"; }
    void separate(const mip::separation_point&, mip::cut_sink&) {}
};
struct both_archetype : family_archetype, cut_archetype {
    std::string name() const { return "both"; }
};
struct check_only { // a family that cannot enforce is no family
    std::string name() const { return "check only"; }
    bool check(std::span<const double>) { return true; }
};
struct nameless {
    bool check(std::span<const double>) { return true; }
    void enforce(const mip::separation_point&, mip::cut_sink&) {}
    void separate(const mip::separation_point&, mip::cut_sink&) {}
};
static_assert(mip::constraint_family<family_archetype> && !mip::cut_separator<family_archetype>);
static_assert(mip::cut_separator<cut_archetype> && !mip::constraint_family<cut_archetype>);
static_assert(mip::constraint_family<both_archetype> && mip::cut_separator<both_archetype>);
static_assert(mip::separator<family_archetype> && mip::separator<cut_archetype> && mip::separator<both_archetype>);
static_assert(!mip::separator<check_only> && !mip::separator<nameless>);


/// Weighted stable sets of a cycle C_n: max w'x, x_i + x_{i+1} <= 1 for every
/// edge. `rows` says whether the edge rows are in the LP.
lp::lp_problem cycle_stable_set(const std::vector<double>& w, bool rows) {
    const int n = static_cast<int>(w.size());
    lp::lp_problem p;
    p.sense = lp::objective_sense::maximize;
    if (rows) {
        p.row_lower.assign(n, -lp::inf);
        p.row_upper.assign(n, 1.0);
    }
    for (int i = 0; i < n; ++i) {
        std::vector<int> r;
        std::vector<double> v;
        if (rows) { // column i is in edge rows i-1 and i
            r = {(i + n - 1) % n, i};
            std::sort(r.begin(), r.end());
            v = {1.0, 1.0};
        }
        p.add_column(w[i], 0, 1, r, v, "x" + std::to_string(i), lp::var_kind::integer);
    }
    return p;
}

double brute_force_cycle(const std::vector<double>& w) {
    const int n = static_cast<int>(w.size());
    double best = 0;
    for (int mask = 0; mask < (1 << n); ++mask) {
        bool ok = true;
        double v = 0;
        for (int i = 0; i < n && ok; ++i)
            if (mask >> i & 1) {
                ok = !(mask >> ((i + 1) % n) & 1);
                v += w[i];
            }
        if (ok) best = std::max(best, v);
    }
    return best;
}

/// No two neighbours on a cycle both chosen: the edge rows x_i + x_{i+1} <= 1
/// held lazily, with no separate(): a constraint family alone.
struct cycle_packing {
    int n;
    std::string name() const { return "cycle_packing"; }
    bool check(std::span<const double> x) const {
        for (int i = 0; i < n; ++i)
            if (x[i] + x[(i + 1) % n] > 1.5) return false;
        return true;
    }
    void enforce(const mip::separation_point& p, mip::cut_sink& sink) {
        for (int i = 0; i < n; ++i)
            if (p.x[i] + p.x[(i + 1) % n] > 1.5) {
                const int idx[] = {i, (i + 1) % n};
                const double val[] = {1.0, 1.0};
                sink.add(idx, val, -lp::inf, 1.0);
            }
    }
};
static_assert(mip::constraint_family<cycle_packing> && !mip::cut_separator<cycle_packing>);

/// The odd-cycle inequality x(C_n) <= (n - 1) / 2 (valid for every stable set
/// of an odd cycle), with no check(): a cut separator alone.
struct odd_cycle_cut {
    int n;
    int calls = 0;
    std::string name() const { return "odd cycle"; }
    void separate(const mip::separation_point& p, mip::cut_sink& sink) {
        ++calls;
        double sum = 0;
        for (int i = 0; i < n; ++i) sum += p.x[i];
        if (sum > (n - 1) / 2.0 + 1e-6) {
            std::vector<int> idx(n);
            for (int i = 0; i < n; ++i) idx[i] = i;
            sink.add(idx, std::vector<double>(n, 1.0), -lp::inf, (n - 1) / 2.0);
        }
    }
};

} // namespace

// The driver instantiates with the archetypes alone: it uses only what the concepts give.
template void mip::branch_and_cut<>::add_separator<family_archetype>(family_archetype&);
template void mip::branch_and_cut<>::add_separator<cut_archetype>(cut_archetype&);

TEST_CASE("a constraint family alone and a cut separator alone: each role does its job, the optimum is brute force's") {
    const std::vector<double> w = {5, 3, 8, 2, 7, 4, 6, 9, 1, 5, 8, 3, 6}; // n = 13, odd
    const double best = brute_force_cycle(w);
    {
        // A lazy family with no rows in the LP gives the brute-force optimum.
        cycle_packing family{13};
        mip::branch_and_cut<> bc(cycle_stable_set(w, false));
        bc.add_separator(family);
        REQUIRE(bc.solve() == termination::optimal);
        CHECK(bc.objective() == doctest::Approx(best));
        CHECK(family.check(bc.solution()));
        REQUIRE(bc.separator_stats().size() == 1);
        const auto& st = bc.separator_stats().at(0);
        CHECK(st.enforce_calls > 0);
        CHECK(st.separate_calls == 0); // no separate(): never asked to
        CHECK(bc.statistics().lazy > 0);
    }
    {
        // With all w equal, the LP over the edge rows sits at x = 1/2 (value n/2);
        // the odd-cycle cut closes it to (n - 1)/2 at the root.
        const std::vector<double> ones(13, 1.0);
        odd_cycle_cut cuts{13};
        mip::mip_options o;
        o.gomory_cuts = false;
        mip::branch_and_cut<> bc(cycle_stable_set(ones, true), o);
        bc.add_separator(cuts);
        REQUIRE(bc.solve() == termination::optimal);
        CHECK(bc.objective() == doctest::Approx(brute_force_cycle(ones)));
        CHECK(brute_force_cycle(ones) == 6.0);
        CHECK(cuts.calls > 0);
        const auto& st = bc.separator_stats().at(0);
        CHECK(st.check_calls == 0); // no check(): it holds no constraint of the model
        CHECK(st.enforce_calls == 0);
        CHECK(st.cuts >= 1);
        CHECK(bc.statistics().root_bound == doctest::Approx(6.0)); // the cut is in the root bound
    }
}

TEST_CASE("the outcome keeps why the search stopped apart from what it proved and holds") {
    {
        const std::vector<double> w = {5, 3, 8, 2, 7};
        mip::branch_and_cut<> bc(cycle_stable_set(w, true));
        REQUIRE(bc.solve() == termination::optimal);
        const mip::search_outcome o = bc.outcome();
        CHECK(o.stopped == mip::stop_reason::finished);
        CHECK(o.proven == mip::proof::optimal);
        CHECK(o.has_solution);
        CHECK(o.objective == doctest::Approx(brute_force_cycle(w)));
        CHECK(o.bound == doctest::Approx(o.objective));
        CHECK(o.gap <= 1e-9);
    }
    {
        lp::lp_problem p; // 2x = 1, x integer
        p.row_lower = {1};
        p.row_upper = {1};
        const int r0[] = {0};
        const double two[] = {2};
        p.add_column(1, 0, 10, r0, two, "x", lp::var_kind::integer);
        mip::branch_and_cut<> bc(p);
        bc.solve();
        const auto o = bc.outcome();
        CHECK(o.stopped == mip::stop_reason::finished);
        CHECK(o.proven == mip::proof::infeasible);
        CHECK_FALSE(o.has_solution);
        CHECK(std::isnan(o.objective));
        CHECK(std::isinf(o.gap));
    }
    {
        // A node limit with a start: stopped by the limit, nothing proven, the start held with a valid bound.
        const lp::lp_problem p = io::read_mps(test::data_path("miplib3/p0033.mps.gz"));
        mip::branch_and_cut<> full(p);
        REQUIRE(full.solve() == termination::optimal);
        mip::mip_options o1;
        o1.lim.node_limit = 1;
        o1.dive_every = 0;
        o1.root_cut_rounds = 0;
        o1.gomory_cuts = false;
        o1.strong_candidates = 0;
        mip::branch_and_cut<> bc(p, o1);
        REQUIRE(bc.add_start(full.solution()));
        const termination t = bc.solve();
        const auto o = bc.outcome();
        if (t == termination::node_limit) {
            CHECK(o.stopped == mip::stop_reason::node_limit);
            CHECK(o.proven == mip::proof::none);
        } else {
            CHECK(t == termination::optimal); // the root alone proved it
            CHECK(o.proven == mip::proof::optimal);
        }
        CHECK(o.has_solution);
        CHECK(o.objective == doctest::Approx(3089));
        CHECK(o.bound <= 3089 + 1e-6);
        CHECK(o.bound > 0);
    }
    {
        std::atomic<bool> stop{true};
        mip::mip_options o2;
        o2.lim.time = budget::until_stopped(&stop);
        mip::branch_and_cut<> bc(cycle_stable_set({1, 2, 3}, true), o2);
        CHECK(bc.solve() == termination::interrupted);
        CHECK(bc.outcome().stopped == mip::stop_reason::interrupted);
        CHECK(bc.outcome().proven == mip::proof::none);
    }
}
