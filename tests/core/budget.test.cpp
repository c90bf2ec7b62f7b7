// Tests of core/budget.hpp: a deadline and a stop flag handed down unchanged, split
// with share(f); and that the engine's layers stop at the one deadline they are handed.
#include <doctest/doctest.h>

#include <scanplan/core/budget.hpp>
#include <scanplan/lp/simplex.hpp>
#include <scanplan/mip/branch_and_cut.hpp>

#include <atomic>
#include <cmath>
#include <limits>

using namespace scanplan;

TEST_CASE("budget: no deadline by default, seconds from now, shares of what is left") {
    const budget none;
    CHECK_FALSE(none.has_deadline());
    CHECK(std::isinf(none.remaining_s()));
    CHECK_FALSE(none.expired());
    CHECK_FALSE(none.exhausted());
    CHECK_FALSE(none.share(0.5).has_deadline()); // a share of no deadline has none either
    CHECK_FALSE(budget::after_seconds(std::numeric_limits<double>::infinity()).has_deadline());
    CHECK_FALSE(budget::after_seconds(std::nan("")).has_deadline());

    const budget hundred = budget::after_seconds(100.0);
    REQUIRE(hundred.has_deadline());
    CHECK(hundred.remaining_s() <= 100.0);
    CHECK(hundred.remaining_s() > 90.0); // a slow machine may lose a few seconds, never ten here
    const budget half = hundred.share(0.5);
    CHECK(half.remaining_s() <= 50.0 + 1e-9);
    CHECK(half.remaining_s() > 40.0);
    CHECK(hundred.share(2.0).remaining_s() <= hundred.remaining_s() + 1e-9); // clamped to the whole
    CHECK(hundred.share(-1.0).expired());                                    // clamped to nothing
    CHECK(hundred.at_most(10.0).remaining_s() <= 10.0);
    CHECK(hundred.at_most(1e6).remaining_s() <= 100.0); // never past the deadline
    CHECK(none.at_most(10.0).remaining_s() <= 10.0);

    const budget gone = budget::after_seconds(-5.0);
    CHECK(gone.expired());
    CHECK(gone.exhausted());
    CHECK(gone.remaining_s() == 0.0);
    CHECK(gone.share(0.9).expired());
}

TEST_CASE("budget: the stop flag travels with every copy and share") {
    std::atomic<bool> stop{false};
    const budget b = budget::after_seconds(100.0, &stop);
    const budget s = b.share(0.25), u = budget::until_stopped(&stop), w = budget{}.with_stop(&stop);
    CHECK_FALSE(b.exhausted());
    CHECK_FALSE(u.exhausted());
    stop = true;
    for (const budget& x : {b, s, u, w}) {
        CHECK(x.stop_requested());
        CHECK(x.exhausted());
        CHECK(x.stop_flag() == &stop);
    }
    CHECK_FALSE(u.expired()); // stopped, not out of time
}

TEST_CASE("an expired budget stops the simplex and the branch-and-cut before any work, with the limit's status") {
    // max x + y s.t. x + y <= 4, x, y integer in [0, 3]: a model that needs at least one pivot.
    lp::lp_problem p;
    p.sense = lp::objective_sense::maximize;
    const int r[] = {0};
    const double one[] = {1.0};
    p.add_row(-lp::inf, 4.0);
    p.add_column(1.0, 0.0, 3.0, r, one, "x", lp::var_kind::integer);
    p.add_column(1.0, 0.0, 3.0, r, one, "y", lp::var_kind::integer);

    lp::simplex_options lo;
    lo.lim.time = budget::after_seconds(0.0);
    lp::simplex_solver s(p, lo);
    CHECK(s.solve() == termination::time_limit);
    s.options().lim.time = budget{};
    CHECK(s.solve() == termination::optimal); // the same solver with a fresh budget finishes
    CHECK(s.objective() == doctest::Approx(4.0));

    std::atomic<bool> stop{true};
    mip::mip_options mo;
    mo.lim.time = budget::until_stopped(&stop);
    mip::branch_and_cut<> stopped(p, mo);
    CHECK(stopped.solve() == termination::interrupted);
    mo.lim.time = budget::after_seconds(60.0);
    mip::branch_and_cut<> finished(p, mo);
    CHECK(finished.solve() == termination::optimal);
    CHECK(finished.objective() == doctest::Approx(4.0));
}
