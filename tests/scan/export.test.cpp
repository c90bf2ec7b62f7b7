// Tests of scan/export_model.hpp and scan/import_solution.hpp: the exported
// OneStep MILP solves to OneStep's optimum, and solutions come back as plans.
#include <doctest/doctest.h>

#include "../support/grid_scene.hpp"

#include <scanplan/io/mps.hpp>
#include <scanplan/io/solution_file.hpp>
#include <scanplan/mip/branch_and_cut.hpp>
#include <scanplan/scan/export_model.hpp>
#include <scanplan/scan/import_solution.hpp>
#include <scanplan/scan/planner.hpp>

#include <cmath>
#include <sstream>
#include <string>

using namespace scanplan;

namespace {

using scanplan::test::grid_scene;

struct solved_export {
    scan::exported_model em;
    std::vector<double> x;
    double objective = 0;
};

/// Exports, writes MPS, reads it back (the file is what other solvers get) and
/// solves it with plain branch-and-cut: no separators, the model is complete.
solved_export solve_exported(const geometry::scene_geometry& g, const scan::plan_options& opt) {
    solved_export s{scan::export_one_step_model(g, opt), {}, 0};
    std::ostringstream os;
    io::write_mps(s.em.problem, os);
    const lp::lp_problem back = io::parse_mps(os.str(), "exported");
    mip::branch_and_cut<> bc(back);
    REQUIRE(bc.solve() == termination::optimal);
    s.x = bc.solution();
    s.objective = bc.objective();
    return s;
}

/// The solution in CBC's -solu format (every column, as CBC prints them).
std::string cbc_solution(const lp::lp_problem& p, const std::vector<double>& x, double objective,
                         const std::string& status = "Optimal") {
    std::ostringstream os;
    os.precision(17);
    os << status << " - objective value " << objective << "\n";
    for (int j = 0; j < p.num_cols(); ++j) os << "      " << j << " " << p.col_names[j] << "    " << x[j] << "    0\n";
    return os.str();
}

} // namespace

TEST_CASE("the exported model solves to OneStep's optimum (known answers, closed and open tours)") {
    // Walls seen only from 0 (0,0), 3 (3,0) and 11 (3,2): the only 6-node connected set is the L
    // 0-1-2-3-7-11; closed tour = its hull perimeter 5 + sqrt(13), open tour = 5.
    const auto g = grid_scene({{0}, {3}, {11}});
    for (bool closed : {true, false}) {
        CAPTURE(closed);
        scan::plan_options opt;
        opt.method = scan::plan_method::onestep;
        opt.closed_tour = closed;
        const auto s = solve_exported(g, opt);
        CHECK(s.em.weight == 100.0); // 1 + 12 * hypot(3, 2) = 44.3 -> 100
        const auto d = scan::decode_objective(s.objective, s.em.weight);
        CHECK(d.free_standpoints == 6);
        const double want = closed ? 5.0 + std::sqrt(13.0) : 5.0;
        CHECK(d.tour_length == doctest::Approx(want).epsilon(1e-9));
        const scan::plan one = scan::solve_one_step(g, opt);
        CHECK(one.standpoints.size() == 6);
        CHECK(one.tour_length == doctest::Approx(d.tour_length).epsilon(1e-9));

        // Round trip through CBC's solution format.
        const auto sol = io::parse_solver_solution(cbc_solution(s.em.problem, s.x, s.objective), "mem.sol");
        CHECK(sol.format == "cbc");
        const scan::plan p = scan::plan_from_solution(g, opt, sol);
        CHECK(p.status == termination::optimal);
        CHECK(p.optimal);
        CHECK(p.standpoints.size() == 6);
        CHECK(p.tour_length == doctest::Approx(want).epsilon(1e-9));
        CHECK(p.closed_tour == closed);
        std::vector<int> sorted = p.standpoints;
        std::sort(sorted.begin(), sorted.end());
        CHECK(sorted == std::vector<int>{0, 1, 2, 3, 7, 11});
        if (!closed) CHECK((p.standpoints.front() == 0 || p.standpoints.front() == 11));
    }
}

TEST_CASE("exported models: fixed points, a lone standpoint, and redundancy 2 refused") {
    {
        const auto g = [] {
            auto g = grid_scene({{0}, {3}});
            g.fixed = {8}; // (0,2): 8-4-0-1-2-3
            return g;
        }();
        scan::plan_options opt;
        const auto s = solve_exported(g, opt);
        const auto d = scan::decode_objective(s.objective, s.em.weight);
        CHECK(d.free_standpoints == 5); // plus the fixed one
        const scan::plan one = scan::solve_one_step(g, opt);
        CHECK(one.standpoints.size() == 6);
        CHECK(d.tour_length == doctest::Approx(one.tour_length).epsilon(1e-9));
    }
    for (bool closed : {true, false}) {
        const auto g = grid_scene({{5, 6}, {5, 9}}); // 5 alone covers both
        scan::plan_options opt;
        opt.closed_tour = closed;
        const auto s = solve_exported(g, opt);
        CHECK(s.objective == doctest::Approx(s.em.weight)); // one standpoint, length 0
        const auto p = scan::plan_from_solution(g, opt, io::parse_solver_solution(cbc_solution(s.em.problem, s.x, s.objective)));
        CHECK(p.standpoints == std::vector<int>{5});
        CHECK(p.tour_length == 0.0);
    }
    scan::plan_options two;
    two.redundancy = 2;
    try {
        (void)scan::export_one_step_model(grid_scene({{0}}), two);
        FAIL("redundancy 2 exported");
    } catch (const invalid_argument& e) {
        CHECK(e.id() == "scanplan.invalid_argument.scan.export_redundancy");
    }
}

TEST_CASE("imported solutions are checked: subtours, uncovered walls, bad values, objective") {
    const auto g = grid_scene({{0}, {3}, {11}});
    scan::plan_options opt;
    auto expect = [&](const std::string& text, const std::string& what, const std::string& line) {
        CAPTURE(text);
        try {
            (void)scan::plan_from_solution(g, opt, io::parse_solver_solution(text, "s.sol"));
            FAIL("accepted");
        } catch (const parse_error& e) {
            CHECK(std::string(e.what()).find(what) != std::string::npos);
            CHECK(std::string(e.what()).find("s.sol" + line) != std::string::npos);
        }
    };
    // Two 3-cycles 0-1-2 and 3-7-11 (each degree 2): a valid cover, but two tours.
    const double c = 2 + std::sqrt(5.0) + 2 * std::sqrt(2.0) + 2;
    std::ostringstream two;
    two << "Optimal - objective value " << 600 + c << "\n";
    int k = 0;
    for (const char* x : {"x0", "x1", "x2", "x3", "x7", "x11", "y0_1", "y1_2", "y0_2", "y3_7", "y7_11", "y3_11"})
        two << "  " << k++ << " " << x << " 1 0\n";
    expect(two.str(), "single tour", ":");
    // The L without 11: the wall seen only from 11 is not observed.
    expect("Optimal - objective value 500\n 0 x0 1 0\n 1 x1 1 0\n 2 x2 1 0\n 3 x3 1 0\n 4 x7 1 0\n"
           " 5 y0_1 1 0\n 6 y1_2 1 0\n 7 y2_3 1 0\n 8 y3_7 1 0\n 9 y0_7 1 0\n",
           "observed by no chosen standpoint", ":");
    expect("Optimal - objective value 1\n 0 x0 0.5 0\n", "not an integer", ":2");
    expect("Optimal - objective value 1\n 0 x0 1 0\n 1 x99 1 0\n", "only 12 candidates", ":3");
    expect("Optimal - objective value 1\n 0 x0 1 0\n 1 y0_1 1 0\n", "not chosen", ":3");
    expect("Stopped on time (no integer solution - continuous used) - objective value 3\n", "no solution", ":1");
    expect("garbage\n", "not a CBC solution", ":1");
    // The right plan with a wrong objective.
    expect("Optimal - objective value 123\n 0 x0 1 0\n 1 x1 1 0\n 2 x2 1 0\n 3 x3 1 0\n 4 x7 1 0\n 5 x11 1 0\n"
           " 6 y0_1 1 0\n 7 y1_2 1 0\n 8 y2_3 1 0\n 9 y3_7 1 0\n 10 y7_11 1 0\n 11 y0_11 1 0\n",
           "does not match", ":1");
    // ... and with the right one it is accepted.
    const auto p = scan::plan_from_solution(
        g, opt,
        io::parse_solver_solution("Stopped on time - objective value " + std::to_string(600 + 5 + std::sqrt(13.0)) +
                                  "\n 0 x0 1 0\n 1 x1 1 0\n 2 x2 1 0\n 3 x3 1 0\n 4 x7 1 0\n 5 x11 1 0\n"
                                  " 6 y0_1 1 0\n 7 y1_2 1 0\n 8 y2_3 1 0\n 9 y3_7 1 0\n 10 y7_11 1 0\n 11 y0_11 1 0\n"));
    CHECK(p.status == termination::time_limit);
    CHECK_FALSE(p.optimal);
    CHECK(p.tour_length == doctest::Approx(5 + std::sqrt(13.0)));
}

TEST_CASE("HiGHS solution files are read too") {
    const auto s = io::parse_solver_solution("Model status\nOptimal\n\n# Primal solution values\nFeasible\nObjective 3.5\n"
                                             "# Columns 2\nx0 1\ny0_1 0\n# Rows 1\nR0 1\n\n# Dual solution values\nNone\n",
                                             "h.sol");
    CHECK(s.format == "highs");
    CHECK(s.optimal);
    CHECK(s.has_solution);
    CHECK(s.objective == 3.5);
    CHECK(s.values.at("x0") == 1.0);
    CHECK(s.line_of.at("y0_1") == 9);
    CHECK(s.values.size() == 2);
}
