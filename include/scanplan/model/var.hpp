// var: the handle of a model variable (model id + column index, never a pointer)
// and var_type, the kind of values a variable may take.
#pragma once

#include "../lp/lp_problem.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string_view>
#include <vector>

namespace scanplan {

using lp::inf;

enum class var_type : unsigned char { continuous, integer, binary };

constexpr std::string_view to_string(var_type t) noexcept {
    switch (t) {
    case var_type::continuous: return "continuous";
    case var_type::integer: return "integer";
    case var_type::binary: return "binary";
    }
    return "unknown";
}

/// Handle of one variable of a `scanplan::model`: the model's id and the
/// variable's index (its column in the lowered lp_problem). A small value type:
/// copy it freely; it stays valid as long as its model lives, and the model
/// rejects handles of other models (scanplan.invalid_argument.model.foreign_var).
///
/// `==` and `std::hash` compare handles; ordering is by (model id, index) through
/// `std::less<var>` (std::map / std::set work). The relational operators
/// `<=`, `>=` are not comparisons: with model/constraint.hpp they build
/// constraints, e.g. `x <= y`. A default-constructed var refers to no model.
class var {
public:
    constexpr var() noexcept = default;
    /// Made by `model`; build one by hand only to name a column of a known model.
    constexpr explicit var(std::uint32_t model_id, std::int32_t index) noexcept : model_id_(model_id), index_(index) {}

    /// Id of the owning model; 0 for a default-constructed handle.
    constexpr std::uint32_t model_id() const noexcept { return model_id_; }
    /// Column index within the owning model, from 0 in creation order; -1 if none.
    constexpr std::int32_t index() const noexcept { return index_; }
    /// False for a default-constructed handle.
    constexpr bool valid() const noexcept { return model_id_ != 0 && index_ >= 0; }

    friend constexpr bool operator==(var a, var b) noexcept = default;

private:
    std::uint32_t model_id_ = 0;
    std::int32_t index_ = -1;
};

/// The columns of vs in the lowered lp_problem, in order: for parts of the
/// engine that index a point by column (the graph separators, heuristics).
inline std::vector<int> columns_of(std::span<const var> vs) {
    std::vector<int> out;
    out.reserve(vs.size());
    for (var v : vs) out.push_back(v.index());
    return out;
}

} // namespace scanplan

template <>
struct std::hash<scanplan::var> {
    std::size_t operator()(scanplan::var v) const noexcept {
        return std::hash<std::uint64_t>{}((std::uint64_t{v.model_id()} << 32) |
                                          static_cast<std::uint32_t>(v.index()));
    }
};

template <>
struct std::less<scanplan::var> {
    constexpr bool operator()(scanplan::var a, scanplan::var b) const noexcept {
        return a.model_id() != b.model_id() ? a.model_id() < b.model_id() : a.index() < b.index();
    }
};
