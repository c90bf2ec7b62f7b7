// Test support: the integer columns of an LP problem as the 0/1 mask the MIP
// driver, its presolve and its separators take (tests/mip/presolve, tests/mip/clique).
#pragma once

#include <scanplan/lp/lp_problem.hpp>

#include <vector>

namespace scanplan::test_support {

inline std::vector<char> integer_mask(const lp::lp_problem& p) {
    std::vector<char> is_int(p.num_cols());
    for (int j = 0; j < p.num_cols(); ++j) is_int[j] = p.col_kind[j] == lp::var_kind::integer;
    return is_int;
}

} // namespace scanplan::test_support
