// A simplex basis as plain data: the status of every column and every row's
// logical; used for warm starts, snapshots and restores.
#pragma once

#include <vector>

namespace scanplan::lp {

enum class basis_status : unsigned char {
    basic,
    at_lower, ///< nonbasic at its lower bound (also used for fixed variables)
    at_upper, ///< nonbasic at its upper bound
    at_zero,  ///< nonbasic free variable held at zero
};

/// Status of each structural column and of each row's logical variable
/// (the row activity). A valid basis has exactly num_rows basic entries.
struct basis {
    std::vector<basis_status> col_status;
    std::vector<basis_status> row_status;

    bool empty() const { return col_status.empty() && row_status.empty(); }
    int basic_count() const {
        int k = 0;
        for (auto s : col_status) k += s == basis_status::basic;
        for (auto s : row_status) k += s == basis_status::basic;
        return k;
    }
    friend bool operator==(const basis&, const basis&) = default;
};

} // namespace scanplan::lp
