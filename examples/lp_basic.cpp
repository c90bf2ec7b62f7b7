// lp_basic: model a small LP with the DSL, solve it, and read values and
// duals by handle. Run as a test: exits non-zero if the known optimum is missed.
#include <scanplan/model.hpp>

#include <cmath>
#include <cstdio>

int main() {
    // A furniture workshop: tables earn 3, chairs 2 (per unit);
    // wood: table 1, chair 1, 4 available; labour: table 1, chair 3, 6 available;
    // at most 3 tables fit the shop.
    scanplan::model m("workshop");
    const scanplan::var tables = m.add_continuous(0, 3, "tables");
    const scanplan::var chairs = m.add_continuous(0, scanplan::inf, "chairs");
    const scanplan::constraint wood = m.add_constraint(tables + chairs <= 4, "wood");
    const scanplan::constraint labour = m.add_constraint(tables + 3 * chairs <= 6, "labour");
    m.set_objective(3 * tables + 2 * chairs, scanplan::objective_sense::maximize, "profit");

    const scanplan::solution s = scanplan::solve(m);
    std::printf("status %s, profit %g: %g tables, %g chairs\n", std::string(scanplan::to_string(s.status())).c_str(),
                s.objective_value(), s.value(tables), s.value(chairs));
    std::printf("shadow prices: wood %g, labour %g\n", s.dual(wood), s.dual(labour));

    // Known answer: 3 tables and 1 chair, profit 11.
    const bool ok = s.status() == scanplan::termination::optimal && std::abs(s.objective_value() - 11) < 1e-9 &&
                    std::abs(s.value(tables) - 3) < 1e-9 && std::abs(s.value(chairs) - 1) < 1e-9;
    return ok ? 0 : 1;
}
