// Packaging test, scanplan::mip alone: a 0-1 knapsack solved by
// branch_and_cut, compared with its optimum found by hand.
#include <scanplan/mip.hpp>

#include <cmath>
#include <cstdio>
#include <string>

int main() {
    // max 10a + 13b + 7c + 8d  s.t.  4a + 6b + 3c + 5d <= 10, binary.
    // By hand: {a, b} weighs 10, value 23; {a, c} 17; {b, c} 20; {c, d} 15;
    // {a, d} 18; three items weigh >= 12. Optimum 23.
    scanplan::lp::lp_problem p;
    p.sense = scanplan::lp::objective_sense::maximize;
    p.add_row(-scanplan::lp::inf, 10.0);
    const double value[] = {10, 13, 7, 8}, weight[] = {4, 6, 3, 5};
    for (int j = 0; j < 4; ++j) {
        const int row[] = {0};
        const double w[] = {weight[j]};
        p.add_column(value[j], 0, 1, row, w, {}, scanplan::lp::var_kind::integer);
    }
    scanplan::mip::branch_and_cut<> bc(std::move(p));
    const auto t = bc.solve();
    std::printf("mip_only: %s, objective %g (expected 23)\n", std::string(scanplan::to_string(t)).c_str(), bc.objective());
    return t == scanplan::termination::optimal && std::abs(bc.objective() - 23) < 1e-9 ? 0 : 1;
}
