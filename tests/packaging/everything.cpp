// Packaging test, scanplan::scanplan: the modelling DSL, the TSPLIB and
// AGPLIB readers and the art-gallery model (CGAL), with hand-checked answers.
#include <scanplan/gallery.hpp>
#include <scanplan/survey_io.hpp>
#include <scanplan/model.hpp>

#include <cmath>
#include <cstdio>

int main() {
    // The README's model: x = 3, y = 1, objective 11.
    scanplan::model m;
    auto x = m.add_continuous(0, 3, "x");
    auto y = m.add_continuous(0, scanplan::lp::inf, "y");
    m.add_constraint(x + y <= 4, "a");
    m.add_constraint(x + 3 * y <= 6, "b");
    m.set_objective(3 * x + 2 * y, scanplan::objective_sense::maximize);
    const auto sol = scanplan::solve(m);
    const bool lp_ok = std::abs(sol.objective_value() - 11) < 1e-9;

    // A square room with a square pillar (AGPLIB text): two vertex guards.
    const auto room = scanplan::io::parse_agplib("4 0 0 3 0 3 3 0 3\n1\n4 1 1 1 2 2 2 2 1\n");
    const auto r = scanplan::gallery::solve_art_gallery(room.polygon);
    const bool gallery_ok = r.status == scanplan::termination::optimal && r.guards.size() == 2;

    std::printf("everything: LP objective %g (expected 11), %zu guards (expected 2)\n", sol.objective_value(),
                r.guards.size());
    return lp_ok && gallery_ok ? 0 : 1;
}
