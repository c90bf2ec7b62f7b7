// custom_separator: a user separator holding a constraint family lazily.
// Choose scanner standpoints of greatest value within a setup-time budget,
// where some pairs of standpoints conflict (too close to both be used).
// The conflicts are not rows of the model: the separator adds them only when
// a candidate solution violates them. Run as a test: exits non-zero unless
// branch-and-cut finds the optimum that brute force finds.
#include <scanplan/mip.hpp>
#include <scanplan/model.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace {

/// x_u + x_v <= 1 for every conflicting pair (u, v); x_a + x_b + x_c <= 1
/// for every triangle of conflicts, as a cut that strengthens the LP.
/// Columns are addressed by index: var::index() of the model's variables.
class conflict_separator {
public:
    conflict_separator(int n, std::vector<std::pair<int, int>> edges) : n_(n), edges_(std::move(edges)) {
        std::vector<std::vector<char>> adj(n, std::vector<char>(n, 0));
        for (auto [u, v] : edges_) adj[u][v] = adj[v][u] = 1;
        for (int a = 0; a < n; ++a)
            for (int b = a + 1; b < n; ++b)
                for (int c = b + 1; c < n; ++c)
                    if (adj[a][b] && adj[b][c] && adj[a][c]) triangles_.push_back({a, b, c});
    }

    std::string name() const { return "conflicts"; }

    /// Feasible for the whole family? Called on every candidate incumbent.
    bool check(std::span<const double> x) const {
        for (auto [u, v] : edges_)
            if (x[u] + x[v] > 1.0 + tol) return false;
        return true;
    }

    /// An integral point failed check(): add at least one violated constraint.
    void enforce(const scanplan::mip::separation_point& p, scanplan::mip::cut_sink& sink) const {
        for (auto [u, v] : edges_)
            if (p.x[u] + p.x[v] > 1.0 + tol) {
                const int idx[] = {u, v};
                const double val[] = {1.0, 1.0};
                sink.add(idx, val, -scanplan::inf, 1.0);
            }
    }

    /// A fractional point: optionally add violated valid inequalities.
    void separate(const scanplan::mip::separation_point& p, scanplan::mip::cut_sink& sink) const {
        for (auto [a, b, c] : triangles_)
            if (p.x[a] + p.x[b] + p.x[c] > 1.0 + tol) {
                const int idx[] = {a, b, c};
                const double val[] = {1.0, 1.0, 1.0};
                sink.add(idx, val, -scanplan::inf, 1.0);
            }
        for (auto [u, v] : edges_)
            if (p.x[u] + p.x[v] > 1.0 + tol) {
                const int idx[] = {u, v};
                const double val[] = {1.0, 1.0};
                sink.add(idx, val, -scanplan::inf, 1.0);
            }
    }

    int size() const { return n_; }

private:
    struct triangle {
        int a, b, c;
    };
    static constexpr double tol = 1e-6;
    int n_;
    std::vector<std::pair<int, int>> edges_;
    std::vector<triangle> triangles_;
};
static_assert(scanplan::mip::separator<conflict_separator>);

} // namespace

int main() {
    // 16 candidate standpoints: value (wall length seen), setup minutes, conflicts.
    const std::vector<double> value = {9, 7, 6, 8, 5, 9, 4, 7, 6, 8, 5, 7, 6, 9, 4, 8};
    const std::vector<double> minutes = {6, 4, 3, 5, 2, 6, 2, 4, 3, 5, 3, 4, 3, 6, 2, 5};
    const double budget = 30;
    const std::vector<std::pair<int, int>> conflicts = {
        {0, 1}, {1, 2}, {0, 2}, {2, 3}, {3, 4}, {4, 5}, {3, 5}, {5, 6}, {6, 7}, {7, 8}, {6, 8},
        {8, 9}, {9, 10}, {10, 11}, {9, 11}, {11, 12}, {12, 13}, {13, 14}, {12, 14}, {14, 15}, {15, 0}, {1, 9}};
    const int n = static_cast<int>(value.size());

    scanplan::model m("standpoints");
    const std::vector<scanplan::var> x = m.add_vars(n, 0, 1, scanplan::var_type::binary, "x");
    m.add_constraint(scanplan::dot(x, minutes) <= budget, "budget");
    m.set_objective(scanplan::dot(x, value), scanplan::objective_sense::maximize, "value");

    conflict_separator conflicts_family(n, conflicts);
    scanplan::mip::mip_options opt;
    const scanplan::solution s = scanplan::solve(m, opt, conflicts_family);

    // Brute force over all 2^16 subsets.
    double best = 0;
    for (int mask = 0; mask < (1 << n); ++mask) {
        double v = 0, t = 0;
        bool ok = true;
        for (auto [a, b] : conflicts) ok = ok && !((mask >> a & 1) && (mask >> b & 1));
        for (int i = 0; i < n; ++i)
            if (mask >> i & 1) {
                v += value[i];
                t += minutes[i];
            }
        if (ok && t <= budget) best = std::max(best, v);
    }

    std::printf("status %s, value %g (brute force %g); chosen:", std::string(scanplan::to_string(s.status())).c_str(),
                s.objective_value(), best);
    if (s.has_values())
        for (int i = 0; i < n; ++i)
            if (s.value(x[i]) > 0.5) std::printf(" %d", i);
    std::printf("\n");

    // The same model through the driver itself, to read the separator's statistics.
    scanplan::mip::branch_and_cut<> bc(m.lower(), opt);
    bc.add_separator(conflicts_family); // referenced, not copied: must outlive solve()
    const scanplan::termination t = bc.solve();
    const scanplan::mip::separator_statistics& st = bc.separator_stats()[0];
    std::printf("%s: %lld lazy rows, %lld cuts; separator '%s': %lld checks, %lld enforce, %lld separate calls\n",
                std::string(scanplan::to_string(t)).c_str(), static_cast<long long>(bc.statistics().lazy),
                static_cast<long long>(bc.statistics().cuts), st.name.c_str(), static_cast<long long>(st.check_calls),
                static_cast<long long>(st.enforce_calls), static_cast<long long>(st.separate_calls));

    const bool ok = s.status() == scanplan::termination::optimal && std::abs(s.objective_value() - best) < 1e-6 &&
                    conflicts_family.check(s.values()) && s.value(scanplan::dot(x, minutes)) <= budget + 1e-6 &&
                    t == scanplan::termination::optimal && std::abs(bc.objective() - best) < 1e-6;
    return ok ? 0 : 1;
}
