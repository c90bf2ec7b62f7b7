// linear_expr: an affine expression  sum_j coef_j * x_j + constant, kept eagerly
// in normal form, with the arithmetic operators, sum() and dot().
#pragma once

#include "../core/error.hpp"
#include "var.hpp"

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <ranges>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace scanplan {

class model;

/// One term coef * v of a linear_expr.
struct linear_term {
    var v;
    double coef = 0.0;
    friend bool operator==(const linear_term&, const linear_term&) = default;
};

namespace detail {

[[noreturn]] inline void throw_foreign_var(std::uint32_t a, std::uint32_t b, std::string_view where) {
    throw invalid_argument("model.foreign_var", std::string(where) + ": combines variables of model #" +
                                                    std::to_string(a) + " and model #" + std::to_string(b));
}

inline void check_var_handle(var v, std::string_view where) {
    if (!v.valid())
        throw invalid_argument("model.invalid_var", std::string(where) + ": variable handle refers to no model");
}

class term_collector;

} // namespace detail

/// An affine expression over the variables of one model, always in normal
/// form: terms sorted by variable index, one term per variable, no zero
/// coefficient (a term that cancels to exactly 0 is dropped), plus a constant.
/// The expression belongs to the model of its terms; combining terms of two
/// models throws invalid_argument "model.foreign_var". An expression without
/// terms (a constant, `0 * x`, or terms that cancelled) belongs to no model.
///
/// Complexity (n, m = numbers of terms):
///  - `e += c * x`, `e += x`: O(1) amortized when x's index is not below the
///    largest index in e (loops over variables in creation order), otherwise
///    O(log n) search plus an O(n) shift (`c * x` allocates a one-term
///    temporary; `e.add_term(x, c)` does the same without it);
///  - `e += f`, `e + f`: O(n + m) (O(m) when f's indices all follow e's);
///  - `e *= c`, `-e`: O(n);
///  - sum(), dot(), from_terms(): collect, then one stable sort and merge,
///    O(N log N) for N collected terms. Use these to build large expressions
///    whose variables come in no particular order.
class linear_expr {
public:
    linear_expr() noexcept = default;
    /// A constant expression (implicit: `linear_expr e = 0;`).
    linear_expr(double constant) noexcept : constant_(constant) {}
    /// The expression 1 * v (implicit: a var can stand wherever an expression is expected).
    linear_expr(var v) : linear_expr(v, 1.0) {}
    linear_expr(var v, double coef) {
        detail::check_var_handle(v, "linear_expr");
        if (coef != 0.0) terms_.push_back({v, coef});
    }

    /// Sums the given terms (any order, repeats allowed) plus constant. O(n log n).
    static linear_expr from_terms(std::vector<linear_term> terms, double constant = 0.0);

    /// The terms, sorted by variable index, with distinct variables and nonzero coefficients.
    std::span<const linear_term> terms() const noexcept { return terms_; }
    std::size_t size() const noexcept { return terms_.size(); }
    /// True when there are no terms (the constant may still be nonzero).
    bool empty() const noexcept { return terms_.empty(); }
    double constant() const noexcept { return constant_; }
    void set_constant(double c) noexcept { constant_ = c; }
    /// Id of the model the terms belong to; 0 when there are no terms.
    std::uint32_t model_id() const noexcept { return terms_.empty() ? 0 : terms_.front().v.model_id(); }
    /// Coefficient of v (0 if absent). O(log n).
    double coefficient(var v) const noexcept {
        auto it = find(v.index());
        return it != terms_.end() && it->v == v ? it->coef : 0.0;
    }
    /// constant + sum coef_j * values[index_j]; throws if values is too short.
    double evaluate(std::span<const double> values) const {
        if (!terms_.empty() && static_cast<std::size_t>(terms_.back().v.index()) >= values.size())
            throw invalid_argument("model.no_value", "linear_expr::evaluate: " + std::to_string(values.size()) +
                                                         " values for a variable of index " +
                                                         std::to_string(terms_.back().v.index()));
        double s = constant_;
        for (const linear_term& t : terms_) s += t.coef * values[static_cast<std::size_t>(t.v.index())];
        return s;
    }

    void reserve(std::size_t n) { terms_.reserve(n); }
    void clear() noexcept {
        terms_.clear();
        constant_ = 0.0;
    }

    /// Adds coef * v (see the class comment for the cost).
    linear_expr& add_term(var v, double coef) {
        detail::check_var_handle(v, "linear_expr");
        check_model(v.model_id());
        if (coef == 0.0) return *this;
        if (terms_.empty() || terms_.back().v.index() < v.index()) {
            terms_.push_back({v, coef});
            return *this;
        }
        auto it = find(v.index());
        if (it != terms_.end() && it->v.index() == v.index()) {
            it->coef += coef;
            if (it->coef == 0.0) terms_.erase(it);
        } else {
            terms_.insert(it, {v, coef});
        }
        return *this;
    }

    linear_expr& operator+=(double c) noexcept {
        constant_ += c;
        return *this;
    }
    linear_expr& operator-=(double c) noexcept {
        constant_ -= c;
        return *this;
    }
    linear_expr& operator+=(var v) { return add_term(v, 1.0); }
    linear_expr& operator-=(var v) { return add_term(v, -1.0); }
    linear_expr& operator+=(const linear_expr& e) { return add_scaled(e, 1.0); }
    linear_expr& operator-=(const linear_expr& e) { return add_scaled(e, -1.0); }
    linear_expr& operator+=(linear_expr&& e) {
        if (terms_.empty() && !e.terms_.empty()) {
            terms_ = std::move(e.terms_);
            constant_ += e.constant_;
            return *this;
        }
        return add_scaled(e, 1.0);
    }
    /// Scales every coefficient and the constant; terms that underflow to 0 are dropped.
    linear_expr& operator*=(double c) {
        for (linear_term& t : terms_) t.coef *= c;
        std::erase_if(terms_, [](const linear_term& t) { return t.coef == 0.0; });
        constant_ *= c;
        return *this;
    }
    /// Divides every coefficient and the constant; throws "model.division_by_zero" for c == 0.
    linear_expr& operator/=(double c) {
        if (c == 0.0) throw invalid_argument("model.division_by_zero", "linear_expr: division by zero");
        for (linear_term& t : terms_) t.coef /= c;
        std::erase_if(terms_, [](const linear_term& t) { return t.coef == 0.0; });
        constant_ /= c;
        return *this;
    }

    /// Same terms and constant (`==` builds a constraint, so equality is spelt out).
    bool identical(const linear_expr& o) const noexcept { return constant_ == o.constant_ && terms_ == o.terms_; }

private:
    friend class model;
    friend class detail::term_collector;

    std::vector<linear_term>::iterator find(std::int32_t index) noexcept {
        return std::lower_bound(terms_.begin(), terms_.end(), index,
                                [](const linear_term& t, std::int32_t i) { return t.v.index() < i; });
    }
    std::vector<linear_term>::const_iterator find(std::int32_t index) const noexcept {
        return std::lower_bound(terms_.begin(), terms_.end(), index,
                                [](const linear_term& t, std::int32_t i) { return t.v.index() < i; });
    }

    void check_model(std::uint32_t id) const {
        const std::uint32_t mine = model_id();
        if (mine != 0 && id != 0 && mine != id) detail::throw_foreign_var(mine, id, "linear_expr");
    }

    /// *this += scale * e, scale being +1 or -1 (exact). O(n + m).
    linear_expr& add_scaled(const linear_expr& e, double scale) {
        check_model(e.model_id());
        const double c = e.constant_;
        if (e.terms_.size() == 1) {
            const linear_term t = e.terms_.front();
            add_term(t.v, scale * t.coef);
        } else if (!e.terms_.empty()) {
            if (terms_.empty() || terms_.back().v.index() < e.terms_.front().v.index()) {
                terms_.reserve(terms_.size() + e.terms_.size());
                for (std::size_t k = 0, n = e.terms_.size(); k < n; ++k)
                    terms_.push_back({e.terms_[k].v, scale * e.terms_[k].coef});
            } else {
                std::vector<linear_term> out;
                out.reserve(terms_.size() + e.terms_.size());
                auto a = terms_.cbegin(), ae = terms_.cend();
                auto b = e.terms_.cbegin(), be = e.terms_.cend();
                while (a != ae && b != be) {
                    if (a->v.index() < b->v.index()) {
                        out.push_back(*a++);
                    } else if (b->v.index() < a->v.index()) {
                        out.push_back({b->v, scale * b->coef});
                        ++b;
                    } else {
                        const double s = a->coef + scale * b->coef;
                        if (s != 0.0) out.push_back({a->v, s});
                        ++a;
                        ++b;
                    }
                }
                out.insert(out.end(), a, ae);
                for (; b != be; ++b) out.push_back({b->v, scale * b->coef});
                terms_ = std::move(out);
            }
        }
        constant_ += scale * c;
        return *this;
    }

    /// Re-tags every term with another model id (model::clone).
    void rebind(std::uint32_t model_id) noexcept {
        for (linear_term& t : terms_) t.v = var(model_id, t.v.index());
    }

    std::vector<linear_term> terms_;
    double constant_ = 0.0;
};

namespace detail {

/// Gathers terms in any order (checking they share one model) and builds the
/// normal form with one stable sort and merge: O(N log N). Repeated variables
/// are summed in the order they were added, so the result is deterministic.
class term_collector {
public:
    void reserve(std::size_t n) { terms_.reserve(n); }
    void add(double c) noexcept { constant_ += c; }
    void add(var v, double coef = 1.0) {
        check_var_handle(v, "sum");
        check_model(v.model_id());
        if (coef != 0.0) terms_.push_back({v, coef});
    }
    void add(const linear_term& t, double scale = 1.0) { add(t.v, scale * t.coef); }
    void add(const linear_expr& e, double scale = 1.0) {
        check_model(e.model_id());
        for (const linear_term& t : e.terms_) terms_.push_back({t.v, scale * t.coef});
        constant_ += scale * e.constant_;
    }

    linear_expr finish() && {
        std::stable_sort(terms_.begin(), terms_.end(),
                         [](const linear_term& a, const linear_term& b) { return a.v.index() < b.v.index(); });
        std::size_t out = 0;
        for (std::size_t k = 0; k < terms_.size();) {
            linear_term t = terms_[k++];
            while (k < terms_.size() && terms_[k].v.index() == t.v.index()) t.coef += terms_[k++].coef;
            if (t.coef != 0.0) terms_[out++] = t;
        }
        terms_.resize(out);
        linear_expr e;
        e.terms_ = std::move(terms_);
        e.constant_ = constant_;
        return e;
    }

private:
    void check_model(std::uint32_t id) {
        if (id == 0) return;
        if (model_ == 0) model_ = id;
        else if (id != model_) throw_foreign_var(model_, id, "sum");
    }

    std::vector<linear_term> terms_;
    double constant_ = 0.0;
    std::uint32_t model_ = 0;
};

/// What sum() accepts as an element: var, linear_expr, linear_term or a number.
template <class T>
concept summable = requires(term_collector& c, T&& t) { c.add(std::forward<T>(t)); };

/// What dot() accepts as an element of its first range.
template <class T>
concept scalable = requires(term_collector& c, T&& t, double s) { c.add(std::forward<T>(t), s); };

} // namespace detail

/// Builds a large expression from terms added in any order, repeats allowed:
///
///     scanplan::linear_expr_builder length;
///     for (edge e : edges) length.add(y[e], cost[e]);
///     m.set_objective(std::move(length).finish());
///
/// add(var, coef), add(linear_term), add(linear_expr, scale), add(number);
/// finish() makes the normal form with one stable sort and merge, O(N log N).
/// Throws "model.foreign_var" when the terms mix models.
using linear_expr_builder = detail::term_collector;

inline linear_expr linear_expr::from_terms(std::vector<linear_term> terms, double constant) {
    detail::term_collector c;
    c.reserve(terms.size());
    for (const linear_term& t : terms) c.add(t);
    c.add(constant);
    return std::move(c).finish();
}

// --- arithmetic -------------------------------------------------------------
// Every combination of var, linear_expr and double is spelt out, so that no
// expression goes through a surprising conversion; var * var, linear_expr *
// linear_expr and number / var do not compile.

inline linear_expr operator-(linear_expr e) {
    e *= -1.0;
    return e;
}
inline linear_expr operator-(var v) { return linear_expr(v, -1.0); }
inline linear_expr operator+(linear_expr e) { return e; }
inline linear_expr operator+(var v) { return linear_expr(v); }

inline linear_expr operator+(linear_expr a, const linear_expr& b) {
    a += b;
    return a;
}
inline linear_expr operator+(linear_expr a, var b) {
    a += b;
    return a;
}
inline linear_expr operator+(var a, linear_expr b) {
    b += a;
    return b;
}
inline linear_expr operator+(linear_expr a, double b) {
    a += b;
    return a;
}
inline linear_expr operator+(double a, linear_expr b) {
    b += a;
    return b;
}
inline linear_expr operator+(var a, var b) {
    linear_expr e(a);
    e += b;
    return e;
}
inline linear_expr operator+(var a, double b) {
    linear_expr e(a);
    e += b;
    return e;
}
inline linear_expr operator+(double a, var b) {
    linear_expr e(b);
    e += a;
    return e;
}

inline linear_expr operator-(linear_expr a, const linear_expr& b) {
    a -= b;
    return a;
}
inline linear_expr operator-(linear_expr a, var b) {
    a -= b;
    return a;
}
inline linear_expr operator-(var a, linear_expr b) {
    b *= -1.0;
    b += a;
    return b;
}
inline linear_expr operator-(linear_expr a, double b) {
    a -= b;
    return a;
}
inline linear_expr operator-(double a, linear_expr b) {
    b *= -1.0;
    b += a;
    return b;
}
inline linear_expr operator-(var a, var b) {
    linear_expr e(a);
    e -= b;
    return e;
}
inline linear_expr operator-(var a, double b) {
    linear_expr e(a);
    e -= b;
    return e;
}
inline linear_expr operator-(double a, var b) {
    linear_expr e(b, -1.0);
    e += a;
    return e;
}

inline linear_expr operator*(linear_expr a, double b) {
    a *= b;
    return a;
}
inline linear_expr operator*(double a, linear_expr b) {
    b *= a;
    return b;
}
inline linear_expr operator*(var a, double b) { return linear_expr(a, b); }
inline linear_expr operator*(double a, var b) { return linear_expr(b, a); }

inline linear_expr operator/(linear_expr a, double b) {
    a /= b;
    return a;
}
inline linear_expr operator/(var a, double b) {
    linear_expr e(a);
    e /= b;
    return e;
}

// --- sum and dot --------------------------------------------------------------

/// Sum of a range of var, linear_expr, linear_term or numbers. O(N log N) in
/// the number N of terms collected. Throws "model.foreign_var" if the
/// elements mix models.
template <std::ranges::input_range R>
    requires detail::summable<std::ranges::range_reference_t<R>>
linear_expr sum(R&& range) {
    detail::term_collector c;
    if constexpr (std::ranges::sized_range<R>) c.reserve(static_cast<std::size_t>(std::ranges::size(range)));
    for (auto&& e : range) c.add(std::forward<decltype(e)>(e));
    return std::move(c).finish();
}

/// Sum of f(element) over a range; f returns a var, linear_expr, linear_term
/// or number, e.g. `sum(points, [&](int p) { return w[p] * x[p]; })`. O(N log N).
template <std::ranges::input_range R, class F>
    requires std::invocable<F&, std::ranges::range_reference_t<R>> &&
             detail::summable<std::invoke_result_t<F&, std::ranges::range_reference_t<R>>>
linear_expr sum(R&& range, F f) {
    detail::term_collector c;
    if constexpr (std::ranges::sized_range<R>) c.reserve(static_cast<std::size_t>(std::ranges::size(range)));
    for (auto&& e : range) c.add(std::invoke(f, std::forward<decltype(e)>(e)));
    return std::move(c).finish();
}

inline linear_expr sum(std::initializer_list<var> vars) { return sum(std::span<const var>(vars.begin(), vars.size())); }
inline linear_expr sum(std::initializer_list<linear_expr> exprs) {
    return sum(std::span<const linear_expr>(exprs.begin(), exprs.size()));
}

/// sum_k coefs[k] * vars[k] (vars may also hold linear_expr). Throws
/// "model.size_mismatch" if the ranges differ in length. O(N log N).
template <std::ranges::input_range V, std::ranges::input_range C>
    requires detail::scalable<std::ranges::range_reference_t<V>> &&
             std::convertible_to<std::ranges::range_reference_t<C>, double>
linear_expr dot(V&& vars, C&& coefs) {
    if constexpr (std::ranges::sized_range<V> && std::ranges::sized_range<C>) {
        if (static_cast<std::size_t>(std::ranges::size(vars)) != static_cast<std::size_t>(std::ranges::size(coefs)))
            throw invalid_argument("model.size_mismatch", "dot: " + std::to_string(std::ranges::size(vars)) +
                                                              " variables but " +
                                                              std::to_string(std::ranges::size(coefs)) +
                                                              " coefficients");
    }
    detail::term_collector c;
    if constexpr (std::ranges::sized_range<V>) c.reserve(static_cast<std::size_t>(std::ranges::size(vars)));
    auto v = std::ranges::begin(vars);
    auto ve = std::ranges::end(vars);
    auto k = std::ranges::begin(coefs);
    auto ke = std::ranges::end(coefs);
    for (; v != ve && k != ke; ++v, ++k) c.add(*v, static_cast<double>(*k));
    if (v != ve || k != ke) throw invalid_argument("model.size_mismatch", "dot: ranges differ in length");
    return std::move(c).finish();
}

inline linear_expr dot(std::initializer_list<var> vars, std::initializer_list<double> coefs) {
    return dot(std::span<const var>(vars.begin(), vars.size()), std::span<const double>(coefs.begin(), coefs.size()));
}

} // namespace scanplan
