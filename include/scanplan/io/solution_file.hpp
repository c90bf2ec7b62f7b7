// Reading other solvers' solution files (CBC's -solu output, HiGHS's solution
// file) into a status, an objective value and column values by name.
#pragma once

#include "../core/error.hpp"
#include "../lp/solver_solution.hpp"
#include "detail/text_fields.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

/// \file
/// CBC (`cbc model.mps -solve -solu out.sol`): a status line, then one line
/// per column (all, or the nonzero ones, depending on CBC's printingOptions),
/// columns not listed are 0:
///
///     Optimal - objective value 3089.00000000
///           0 C157                   1                     171
///     **    7 C164                 0.5                       0   (a value CBC flags as infeasible)
///
/// The status is the text before " - objective value" ("Optimal", "Stopped
/// on time", "Stopped on nodes", "Infeasible", "Integer infeasible", ...).
///
/// HiGHS (`highs --solution_file out.sol`, write_solution_style raw): lines
/// "Model status", the status ("Optimal", "Time limit reached", ...), then
/// "# Primal solution values", "Feasible"/"None", "Objective <v>", "# Columns
/// <n>" and n lines "<name> <value>" ("# Rows" and the duals after are ignored).

namespace scanplan::io {

using lp::solver_solution; // plain data in lp/, so that scan/ reads solutions without io/

namespace detail {

inline bool parse_double(const std::string& s, double& v) {
    if (s.empty()) return false;
    const char* b = s.data();
    if (*b == '+') ++b;
    auto [p, ec] = std::from_chars(b, s.data() + s.size(), v);
    if (ec == std::errc() && p == s.data() + s.size()) return true;
    // inf / -inf / nan as some solvers print them
    if (s == "inf" || s == "+inf" || s == "Infinity") return v = INFINITY, true;
    if (s == "-inf" || s == "-Infinity") return v = -INFINITY, true;
    return false;
}

} // namespace detail

/// Parses a CBC or HiGHS solution file's text (detected by its first line).
namespace detail {

/// What the status text says beyond optimal: a proof of infeasibility ("infeasible", but
/// not "no integer solution found"), or the limit a solution stopped at (time, nodes).
inline void classify_status(solver_solution& s) {
    const std::string st = lower_case(s.status);
    s.proved_infeasible = !s.has_solution && st.find("infeasible") != std::string::npos && st.find("no integer") == std::string::npos;
    s.stopped_by = s.optimal                            ? termination::optimal
                   : st.find("time") != std::string::npos ? termination::time_limit
                   : st.find("node") != std::string::npos ? termination::node_limit
                                                          : termination::feasible;
}

} // namespace detail

inline solver_solution parse_solver_solution(const std::string& text, const std::string& file = "<string>") {
    solver_solution s;
    s.file = file;
    std::vector<std::string> lines;
    {
        std::istringstream is(text);
        for (std::string l; std::getline(is, l);) {
            if (!l.empty() && l.back() == '\r') l.pop_back();
            lines.push_back(l);
        }
    }
    std::size_t first = 0;
    while (first < lines.size() && detail::fields_of(lines[first]).empty()) ++first;
    if (first == lines.size()) throw parse_error("solution.empty", file, 0, "the solution file is empty");
    auto fail = [&](std::size_t i, const std::string& why) { throw parse_error("solution.bad_line", file, i + 1, why); };
    auto set_value = [&](std::size_t i, const std::string& name, double v) {
        if (!std::isfinite(v)) fail(i, "column '" + name + "' has a non-finite value");
        if (s.values.count(name)) fail(i, "column '" + name + "' appears twice");
        s.values[name] = v;
        s.line_of[name] = i + 1;
    };

    if (lines[first] == "Model status") { // HiGHS
        s.format = "highs";
        if (first + 1 >= lines.size()) fail(first, "'Model status' without the status line");
        s.status = lines[first + 1];
        const std::string st = detail::lower_case(s.status);
        s.optimal = st == "optimal";
        std::size_t i = first + 2;
        bool feasible = false, columns = false;
        for (; i < lines.size(); ++i) {
            const auto f = detail::fields_of(lines[i]);
            if (f.empty()) continue;
            if (lines[i] == "# Primal solution values") {
                if (i + 1 < lines.size()) feasible = detail::fields_of(lines[i + 1]) == std::vector<std::string>{"Feasible"};
                continue;
            }
            if (f[0] == "Objective" && f.size() == 2) {
                if (!detail::parse_double(f[1], s.objective)) fail(i, "bad objective value '" + f[1] + "'");
                continue;
            }
            if (f.size() == 3 && f[0] == "#" && f[1] == "Columns") {
                double count = 0;
                if (!detail::parse_double(f[2], count) || count < 0 || count != std::floor(count))
                    fail(i, "bad column count '" + f[2] + "'");
                const auto k = static_cast<std::size_t>(count);
                if (i + k >= lines.size()) fail(lines.size() - 1, "the file ends inside the Columns section (" + f[2] + " columns announced)");
                for (std::size_t j = 1; j <= k; ++j) {
                    const auto g = detail::fields_of(lines[i + j]);
                    double v = 0;
                    if (g.size() != 2 || !detail::parse_double(g[1], v)) fail(i + j, "expected '<name> <value>'");
                    set_value(i + j, g[0], v);
                }
                columns = true;
                break;
            }
        }
        s.has_solution = feasible && columns;
        if (s.optimal && !columns) fail(lines.size() - 1, "no '# Columns' section");
        detail::classify_status(s);
        return s;
    }

    // CBC
    s.format = "cbc";
    const std::string& head = lines[first];
    const std::string marker = " - objective value ";
    const auto at = head.find(marker);
    if (at == std::string::npos)
        fail(first, "not a CBC solution ('<status> - objective value <v>') nor a HiGHS one ('Model status')");
    s.status = head.substr(0, at);
    {
        const auto f = detail::fields_of(head.substr(at + marker.size()));
        if (f.size() != 1 || !detail::parse_double(f[0], s.objective)) fail(first, "bad objective value in '" + head + "'");
    }
    const std::string st = detail::lower_case(s.status);
    s.optimal = st == "optimal";
    s.has_solution = st.find("infeasible") == std::string::npos && st.find("unbounded") == std::string::npos &&
                     st.find("no integer solution") == std::string::npos;
    for (std::size_t i = first + 1; i < lines.size(); ++i) {
        auto f = detail::fields_of(lines[i]);
        if (f.empty()) continue;
        if (f[0] == "**") f.erase(f.begin());
        double index = 0, v = 0;
        if (f.size() < 3 || f.size() > 4 || !detail::parse_double(f[0], index) || !detail::parse_double(f[2], v))
            fail(i, "expected '<index> <name> <value> [<reduced cost>]'");
        set_value(i, f[1], v);
    }
    detail::classify_status(s);
    return s;
}

/// Reads a solution file (io_error when it cannot be read).
inline solver_solution read_solver_solution(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw io_error("file.open_failed", path, "cannot open for reading");
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw io_error("file.read_failed", path, "read failed");
    return parse_solver_solution(ss.str(), path);
}

} // namespace scanplan::io
