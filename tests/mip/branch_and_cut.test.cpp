// Tests of mip/branch_and_cut.hpp: MIPLIB 3 optima from the published table (proven), hierarchical
// objectives, statuses and starts, the pump and RENS/RINS and cuts aged out of the tree's LP against brute
// force (separators: separator.test.cpp).
#include <doctest/doctest.h>

#include <scanplan/io/mps.hpp>
#include <scanplan/mip.hpp>
#include <scanplan/model.hpp>

#include "../support/brute_force_mip.hpp"
#include "../support/known_answers.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <span>
#include <string_view>

using namespace scanplan;

namespace {

void check_miplib(const std::string& file) {
    const auto optima = test::known_optima("miplib3/");
    REQUIRE(optima.count(file) == 1);
    const double optimum = optima.at(file);
    const lp::lp_problem p = io::read_mps(test::data_path(file));
    mip::branch_and_cut<> bc(p);
    REQUIRE(bc.solve() == termination::optimal);
    REQUIRE(bc.has_solution());
    const double scale = std::max(1.0, std::abs(optimum));
    // The published figure to the digits it is written with (rgn: 82.1999 for 82.19999...).
    const double match = std::max(1e-6 * scale, test::known_units("miplib3/").at(file));
    CHECK(std::abs(bc.objective() - optimum) <= match);
    CHECK(std::abs(bc.bound() - bc.objective()) <= 1e-6 * scale); // proven
    // The incumbent satisfies every row, bound and integrality (checked here, not by the solver).
    const auto& x = bc.solution();
    std::vector<double> ax(p.num_rows(), 0.0);
    double z = p.objective_offset;
    for (int j = 0; j < p.num_cols(); ++j) {
        CHECK(x[j] >= p.col_lower[j] - 1e-6);
        CHECK(x[j] <= p.col_upper[j] + 1e-6);
        if (p.col_kind[j] == lp::var_kind::integer) CHECK(std::abs(x[j] - std::round(x[j])) <= 1e-6);
        z += p.cost[j] * x[j];
        for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k) ax[p.matrix.index[k]] += p.matrix.value[k] * x[j];
    }
    for (int i = 0; i < p.num_rows(); ++i) {
        const double s = 1.0 + std::abs(ax[i]);
        CHECK(ax[i] >= p.row_lower[i] - 1e-6 * s);
        CHECK(ax[i] <= p.row_upper[i] + 1e-6 * s);
    }
    CHECK(std::abs(z - optimum) <= match);
}


struct not_a_separator {
    std::string name() const { return "x"; }
};
static_assert(!mip::separator<not_a_separator>);

} // namespace

TEST_CASE("MIPLIB 3 p0033") { check_miplib("miplib3/p0033.mps.gz"); }
TEST_CASE("MIPLIB 3 flugpl") { check_miplib("miplib3/flugpl.mps.gz"); }
TEST_CASE("MIPLIB 3 enigma") { check_miplib("miplib3/enigma.mps.gz"); }
TEST_CASE("MIPLIB 3 egout") { check_miplib("miplib3/egout.mps.gz"); }
TEST_CASE("MIPLIB 3 mod008") { check_miplib("miplib3/mod008.mps.gz"); }
TEST_CASE("MIPLIB 3 stein27") { check_miplib("miplib3/stein27.mps.gz"); }
TEST_CASE("MIPLIB 3 lseu") { check_miplib("miplib3/lseu.mps.gz"); }
TEST_CASE("MIPLIB 3 p0282") { check_miplib("miplib3/p0282.mps.gz"); }
TEST_CASE("MIPLIB 3 p0201") { check_miplib("miplib3/p0201.mps.gz"); }
TEST_CASE("MIPLIB 3 bell5") { check_miplib("miplib3/bell5.mps.gz"); }
// The MIPLIB 3 instances added with bench/mip: those proven within a few seconds
// there (2 shared cores) here, those within its 40 s limit (bell3a: 40 s in a
// 60 s probe) in "long". No test for 10teams, cap6000, fixnet6, gesa2, pp08a,
// stein45: branch-and-cut does not prove them within 40 s (bench/README.md).
TEST_CASE("MIPLIB 3 air03") { check_miplib("miplib3/air03.mps.gz"); }
TEST_CASE("MIPLIB 3 gen") { check_miplib("miplib3/gen.mps.gz"); }
TEST_CASE("MIPLIB 3 gt2") { check_miplib("miplib3/gt2.mps.gz"); }
TEST_CASE("MIPLIB 3 khb05250") { check_miplib("miplib3/khb05250.mps.gz"); }
TEST_CASE("MIPLIB 3 misc06") { check_miplib("miplib3/misc06.mps.gz"); }
TEST_CASE("MIPLIB 3 rgn") { check_miplib("miplib3/rgn.mps.gz"); }
TEST_SUITE("long") {
    TEST_CASE("MIPLIB 3 bell3a") { check_miplib("miplib3/bell3a.mps.gz"); }
    TEST_CASE("MIPLIB 3 blend2") { check_miplib("miplib3/blend2.mps.gz"); }
    TEST_CASE("MIPLIB 3 fiber") { check_miplib("miplib3/fiber.mps.gz"); }
    TEST_CASE("MIPLIB 3 l152lav") { check_miplib("miplib3/l152lav.mps.gz"); }
    TEST_CASE("MIPLIB 3 mod010") { check_miplib("miplib3/mod010.mps.gz"); }
    TEST_CASE("MIPLIB 3 p0548") { check_miplib("miplib3/p0548.mps.gz"); }
    TEST_CASE("MIPLIB 3 qnet1") { check_miplib("miplib3/qnet1.mps.gz"); }
    TEST_CASE("MIPLIB 3 vpm1") { check_miplib("miplib3/vpm1.mps.gz"); }
}

TEST_CASE("a two-level objective gives what solving the levels by hand gives") {
    // Level 1: fewest items covering each of 4 demands; level 2: cheapest among those.
    // items cover sets: {0,1} c=5, {2,3} c=5, {0,2} c=1, {1,3} c=1, {0,1,2} c=9, {3} c=1
    const std::vector<std::vector<int>> covers = {{0, 1}, {2, 3}, {0, 2}, {1, 3}, {0, 1, 2}, {3}};
    const double cost[] = {5, 5, 1, 1, 9, 1};
    auto build = [&](model& m, std::vector<var>& x) {
        x = m.add_vars(covers.size(), 0, 1, var_type::binary, "x");
        for (int d = 0; d < 4; ++d) {
            linear_expr e;
            for (std::size_t k = 0; k < covers.size(); ++k)
                if (std::count(covers[k].begin(), covers[k].end(), d)) e += x[k];
            m.add_constraint(e >= 1);
        }
    };
    model m;
    std::vector<var> x;
    build(m, x);
    m.add_objective(sum(x), objective_sense::minimize, 2, 0, 0, "items");
    m.add_objective(dot(x, std::vector<double>(cost, cost + 6)), objective_sense::minimize, 1, 0, 0, "cost");
    const solution s = solve(m);
    REQUIRE(s.status() == termination::optimal);

    // By hand: level 1 alone, then level 2 with sum(x) <= z1.
    model a;
    std::vector<var> xa;
    build(a, xa);
    a.set_objective(sum(xa));
    const solution s1 = solve(a);
    REQUIRE(s1.status() == termination::optimal);
    CHECK(s1.objective_value() == doctest::Approx(2));
    a.add_constraint(sum(xa) <= s1.objective_value());
    a.set_objective(dot(xa, std::vector<double>(cost, cost + 6)));
    const solution s2 = solve(a);
    REQUIRE(s2.status() == termination::optimal);
    CHECK(s.objective_value() == doctest::Approx(s2.objective_value()));
    CHECK(s.objective_value() == doctest::Approx(2)); // {0,2} and {1,3}
    CHECK(s.value(sum(x)) == doctest::Approx(2));
}

TEST_CASE("objective tolerances do not compound across levels") {
    // min a (abs_tol 1, optimum 0), then max a, then max a: a may rise to 1, not further.
    model m;
    const var a = m.add_continuous(0, 10, "a");
    m.add_objective(linear_expr(a), objective_sense::minimize, 3, 1.0, 0.0, "low a");
    m.add_objective(linear_expr(a), objective_sense::maximize, 2, 0.0, 0.0, "high a");
    m.add_objective(linear_expr(a), objective_sense::maximize, 1, 0.0, 0.0, "higher a");
    const solution s = solve(m);
    REQUIRE(s.status() == termination::optimal);
    CHECK(s.value(a) == doctest::Approx(1.0));
}

TEST_CASE("infeasible MIPs, starts and limits") {
    {
        // 2x = 1 with x integer: LP feasible, integer infeasible.
        lp::lp_problem p;
        p.row_lower = {1};
        p.row_upper = {1};
        const int r0[] = {0};
        const double two[] = {2};
        p.add_column(1, 0, 10, r0, two, "x", lp::var_kind::integer);
        mip::branch_and_cut<> bc(p);
        CHECK(bc.solve() == termination::infeasible);
        CHECK_FALSE(bc.has_solution());
    }
    const lp::lp_problem p = io::read_mps(test::data_path("miplib3/p0033.mps.gz"));
    {
        // A start at the known optimum is accepted and stays optimal.
        mip::branch_and_cut<> first(p);
        REQUIRE(first.solve() == termination::optimal);
        mip::branch_and_cut<> bc(p);
        CHECK(bc.add_start(first.solution()));
        REQUIRE(bc.solve() == termination::optimal);
        CHECK(bc.objective() == doctest::Approx(3089));
        // An infeasible start is rejected.
        std::vector<double> bad(p.num_cols(), 1.0);
        mip::branch_and_cut<> bc2(p);
        CHECK_FALSE(bc2.add_start(bad));
    }
    {
        std::atomic<bool> stop{true};
        mip::mip_options o;
        o.lim.time = budget::until_stopped(&stop);
        mip::branch_and_cut<> bc(p, o);
        CHECK(bc.solve() == termination::interrupted);
    }
    {
        mip::mip_options o;
        o.lim.node_limit = 1;
        o.dive_every = 0;
        mip::branch_and_cut<> bc(p, o);
        const termination t = bc.solve();
        CHECK((t == termination::node_limit || t == termination::optimal));
        CHECK(bc.bound() <= 3089 + 1e-6);
    }
}

namespace {

/// A small random integer program: 6 to 10 columns in [0, 1] or [0, 2], three to six rows with
/// coefficients in -2..3 (a third of them equalities, as assignment rows are), costs in -5..5; the rows
/// hold at a random point of the bounds (so most are feasible), with slack 0..2 on the inequalities.
lp::lp_problem random_integer_program(std::mt19937& rng) {
    std::uniform_int_distribution<int> cols(6, 10), rows(3, 6), coef(-2, 3), cost(-5, 5), coin(0, 2);
    const int n = cols(rng), m = rows(rng);
    lp::lp_problem p;
    std::vector<std::vector<double>> a(m, std::vector<double>(n, 0.0));
    std::vector<double> up(n), x0(n);
    for (int j = 0; j < n; ++j) {
        up[j] = coin(rng) == 0 ? 2.0 : 1.0;
        x0[j] = std::uniform_int_distribution<int>(0, static_cast<int>(up[j]))(rng);
    }
    for (int i = 0; i < m; ++i) {
        double b = 0;
        for (int j = 0; j < n; ++j) {
            a[i][j] = coef(rng);
            b += a[i][j] * x0[j];
        }
        switch (coin(rng)) {
        case 0: p.row_lower.push_back(b); p.row_upper.push_back(b); break;
        case 1: p.row_lower.push_back(-lp::inf); p.row_upper.push_back(b + coin(rng)); break;
        default: p.row_lower.push_back(b - coin(rng)); p.row_upper.push_back(lp::inf); break;
        }
    }
    for (int j = 0; j < n; ++j) {
        std::vector<int> r;
        std::vector<double> v;
        for (int i = 0; i < m; ++i)
            if (a[i][j] != 0) {
                r.push_back(i);
                v.push_back(a[i][j]);
            }
        p.add_column(cost(rng), 0, up[j], r, v, "x" + std::to_string(j), lp::var_kind::integer);
    }
    return p;
}

/// Rows, bounds and integrality of p at x, checked here (not by the solver).
bool feasible_for(const lp::lp_problem& p, std::span<const double> x) {
    std::vector<double> ax(p.num_rows(), 0.0);
    for (int j = 0; j < p.num_cols(); ++j) {
        if (x[j] < p.col_lower[j] - 1e-9 || x[j] > p.col_upper[j] + 1e-9) return false;
        if (p.col_kind[j] == lp::var_kind::integer && std::abs(x[j] - std::round(x[j])) > 1e-9) return false;
        for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k) ax[p.matrix.index[k]] += p.matrix.value[k] * x[j];
    }
    for (int i = 0; i < p.num_rows(); ++i)
        if (ax[i] < p.row_lower[i] - 1e-9 || ax[i] > p.row_upper[i] + 1e-9) return false;
    return true;
}

/// The optimum over every integer point in the bounds (+inf when none is feasible).
double brute_force_optimum(const lp::lp_problem& p) {
    const int n = p.num_cols();
    std::vector<double> x(n, 0.0);
    double best = lp::inf;
    for (;;) {
        if (feasible_for(p, x)) best = std::min(best, mip::objective_at(p, x));
        int j = 0;
        while (j < n && x[j] >= p.col_upper[j]) x[j++] = 0.0;
        if (j == n) return best;
        x[j] += 1.0;
    }
}

} // namespace

TEST_CASE("feasibility pump, RENS and RINS on random integer programs: the brute-force optimum, every solution feasible") {
    std::mt19937 rng(4242);
    std::int64_t runs = 0;
    std::int64_t reported[3] = {0, 0, 0}, counted[3] = {0, 0, 0}; // pump, rens, rins
    for (int trial = 0; trial < 600; ++trial) {
        CAPTURE(trial);
        const lp::lp_problem p = random_integer_program(rng);
        const double best = brute_force_optimum(p);
        mip::mip_options o;
        o.presolve = trial % 2 == 0; // with it, the heuristics run in the presolved search: counted, not reported
        o.pump_rounds = (trial / 2) % 2 == 0 ? 200 : 0; // without the pump, RENS meets more problems without an incumbent
        o.rens_min_fixed = trial % 3 == 0 ? 0.0 : 0.5;
        o.gomory_cuts = trial % 5 != 0; // fewer cuts: more fractional roots
        o.rounding_heuristic = false;   // it would often find the first incumbent before these run
        std::int64_t got[3] = {0, 0, 0};
        o.on_incumbent = [&](std::span<const double> x, std::string_view source) {
            CHECK(feasible_for(p, x)); // checked here, whatever found it
            if (source == "pump") ++got[0];
            if (source == "rens") ++got[1];
            if (source == "rins") ++got[2];
        };
        mip::branch_and_cut<> bc(p, o);
        const termination t = bc.solve();
        const auto& st = bc.statistics();
        const std::int64_t stat[3] = {st.heuristic_solutions_pump, st.heuristic_solutions_rens, st.heuristic_solutions_rins};
        runs += st.submip_runs;
        for (int h = 0; h < 3; ++h) {
            if (!o.presolve) CHECK(got[h] == stat[h]);
            reported[h] += got[h];
            counted[h] += stat[h];
        }
        if (!std::isfinite(best)) {
            CHECK(t == termination::infeasible);
            continue;
        }
        REQUIRE(t == termination::optimal);
        CHECK(bc.objective() == doctest::Approx(best));
        CHECK(bc.bound() == doctest::Approx(best));
        CHECK(feasible_for(p, bc.solution()));
    }
    MESSAGE(runs << " sub-MIPs; incumbents (reported, counted): pump " << reported[0] << "/" << counted[0] << ", RENS "
                 << reported[1] << "/" << counted[1] << ", RINS " << reported[2] << "/" << counted[2]);
    CHECK(reported[0] > 0); // each heuristic finds solutions on some of them (so a broken one shows)
    CHECK(reported[1] > 0);
    CHECK(counted[0] > reported[0]); // ... in the presolved searches too
    CHECK(counted[1] > reported[1]);
}

namespace {

/// Valid inequalities found by enumeration, to fill the tree's LP with cuts: a_S x <= max over the feasible
/// points of a_S x, for random coefficient vectors a_S in {-1, 0, 1}, each added when a fractional point
/// violates it. Most are slack a few nodes later, so they age out (mip_options::tree_cut_age).
struct enumerated_cuts {
    const std::vector<std::vector<double>>* points;
    std::mt19937 rng{7};
    std::string name() const { return "enumerated"; }
    void separate(const mip::separation_point& pt, mip::cut_sink& sink) {
        if (pt.depth == 0) return; // below the root only: the root's slack cuts leave by another rule
        const int n = static_cast<int>(pt.x.size());
        for (int k = 0; k < 12; ++k) {
            std::vector<int> index;
            std::vector<double> value;
            for (int j = 0; j < n; ++j)
                if (const int c = std::uniform_int_distribution<int>(-1, 1)(rng); c != 0) index.push_back(j), value.push_back(c);
            if (index.empty()) continue;
            auto activity = [&](std::span<const double> x) {
                double a = 0.0;
                for (std::size_t t = 0; t < index.size(); ++t) a += value[t] * x[index[t]];
                return a;
            };
            double rhs = -lp::inf;
            for (const auto& x : *points) rhs = std::max(rhs, activity(x));
            if (std::isfinite(rhs) && activity(pt.x) > rhs + 1e-6) sink.add(index, value, -lp::inf, rhs);
        }
    }
};

} // namespace

TEST_CASE("cuts aged out of the tree's LP keep the brute-force optimum, and open nodes keep valid bases") {
    // Every node looks for cuts slack at its last node LP and takes them out (tree_cut_age 1, every node, any
    // number): the open nodes' stored bases are mapped to the rows left, or dropped when a removed row was
    // nonbasic in them. With the remapping left out, set_basis meets a basis of the wrong size and throws.
    std::mt19937 rng(515);
    std::int64_t aged = 0, lost = 0, nodes = 0;
    for (int trial = 0; trial < 800; ++trial) {
        CAPTURE(trial);
        const lp::lp_problem p = random_integer_program(rng);
        const auto points = test_support::feasible_points(p, 1.0);
        enumerated_cuts cuts{&points};
        mip::mip_options o;
        o.presolve = false;
        o.tree_cut_age = trial % 3 == 0 ? 2 : 1;
        o.tree_cut_purge_nodes = 1;
        o.tree_cut_purge_rows = 1;
        o.node_cut_rounds = 5;
        o.rounding_heuristic = false;
        o.pump_rounds = 0;
        o.gomory_cuts = o.knapsack_cuts = o.clique_cuts = o.cmir_cuts = false; // more nodes
        const mip::mip_statistics st = test_support::check_branch_and_cut_by_enumeration(
            p, o, points, [&](mip::branch_and_cut<>& bc) { bc.add_separator(cuts); });
        aged += st.cuts_aged_out;
        lost += st.warm_bases_lost;
        nodes += st.nodes;
    }
    MESSAGE(nodes << " nodes, " << aged << " cuts aged out, " << lost << " stored bases dropped");
    CHECK(aged > 200);
    CHECK(lost > 0);
}

