// The larger Netlib LPs of tests/data/netlib-large (up to 6,072 rows): each solved
// by the simplex (default options, as `scanplan solve` does) to the known optimum
// of tests/data/README.tsv (relative 1e-6), with a KKT certificate checked from the
// original problem data (tests/support/kkt.hpp) and the objective recomputed from x.
// Those that take more than a few seconds here are in the suite "long"
// (ctest -L long); bench/README.md lists the seconds measured and the LPs
// the simplex does not solve within bench/lp's limit (no test for those).
#include <doctest/doctest.h>

#include <scanplan/io/mps.hpp>
#include <scanplan/lp/simplex.hpp>

#include "../support/kkt.hpp"
#include "../support/known_answers.hpp"

#include <algorithm>
#include <cmath>
#include <string>

using namespace scanplan;

namespace {

void check_netlib_large(const std::string& name) {
    const std::string file = "netlib-large/" + name + ".mps.gz";
    const auto optima = test::known_optima("netlib-large/");
    REQUIRE(optima.count(file) == 1);
    const double optimum = optima.at(file);
    const lp::lp_problem p = io::read_mps(test::data_path(file));
    lp::simplex_solver s(p, lp::simplex_options{});
    REQUIRE(s.solve() == termination::optimal);
    const double scale = std::max(1.0, std::abs(optimum));
    CHECK(std::abs(s.objective() - optimum) <= 1e-6 * scale);
    // The objective of the point itself, from the file's costs and offset.
    const auto x = s.primal();
    REQUIRE(x.size() == static_cast<std::size_t>(p.num_cols()));
    double z = p.objective_offset;
    for (int j = 0; j < p.num_cols(); ++j) z += p.cost[j] * x[j];
    CHECK(std::abs(z - optimum) <= 1e-6 * scale);
    const double tol = 1e-6;
    const test::kkt_violations v = test::kkt_report(p, s, tol);
    CAPTURE(v.primal_at);
    CAPTURE(v.reduced_cost_at);
    CAPTURE(v.dual_sign_column_at);
    CAPTURE(v.dual_sign_row_at);
    CHECK(v.primal <= tol);            // rows and bounds of the original problem
    CHECK(v.reported_activity <= tol); // the solver's row activity is A x
    CHECK(v.reduced_cost <= tol);      // the solver's reduced costs are c - A'y
    CHECK(v.dual_sign_column <= tol);  // dual feasibility and complementary slackness, columns
    CHECK(v.dual_sign_row <= tol);     // and rows
}

} // namespace

// A few seconds or less each (bench/lp, 2 shared cores): in the default suite.
TEST_CASE("Netlib large czprob") { check_netlib_large("czprob"); }
TEST_CASE("Netlib large nesm") { check_netlib_large("nesm"); }
TEST_CASE("Netlib large perold") { check_netlib_large("perold"); }
TEST_CASE("Netlib large sctap3") { check_netlib_large("sctap3"); }
TEST_CASE("Netlib large ship12l") { check_netlib_large("ship12l"); }
TEST_CASE("Netlib large woodw") { check_netlib_large("woodw"); }
// pilot (about 8 s): the scaled optimum was 2.3e-6 (relative) above the known -557.48973
// (Netlib's CPLEX value) while its KKT report passed at 1e-6; the unscaled check of the
// simplex (docs/lp-engine.md, "Scaling") now re-solves with tighter tolerances and
// reaches it. In the default suite so that this stays fixed.
TEST_CASE("Netlib large pilot") { check_netlib_large("pilot"); }

// 5 to 110 s each on the same machine. dfl001, fit2p and maros-r7 have no test:
// the simplex stops at bench/lp's 120 s limit on them (bench/README.md).
TEST_SUITE("long") {
    TEST_CASE("Netlib large 25fv47") { check_netlib_large("25fv47"); }
    TEST_CASE("Netlib large 80bau3b") { check_netlib_large("80bau3b"); }
    TEST_CASE("Netlib large bnl2") { check_netlib_large("bnl2"); }
    TEST_CASE("Netlib large cycle") { check_netlib_large("cycle"); }
    TEST_CASE("Netlib large d2q06c") { check_netlib_large("d2q06c"); }
    TEST_CASE("Netlib large degen3") { check_netlib_large("degen3"); }
    TEST_CASE("Netlib large greenbea") { check_netlib_large("greenbea"); }
    TEST_CASE("Netlib large pilot87") { check_netlib_large("pilot87"); }
}
