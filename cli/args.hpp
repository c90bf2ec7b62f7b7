// Command-line argument parsing for the scanplan program: positional
// arguments and --flags with values, with errors that name the flag.
#pragma once

#include <scanplan/core/error.hpp>

#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace scanplan::cli {

class args {
public:
    /// `valued` lists flags that take a value; `switches` those that do not.
    args(int argc, char** argv, int first, std::set<std::string> valued, std::set<std::string> switches) {
        for (int k = first; k < argc; ++k) {
            std::string a = argv[k];
            if (a.size() > 1 && a[0] == '-' && !(a.size() > 1 && (std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.'))) {
                std::string value;
                bool has_value = false;
                if (auto eq = a.find('='); eq != std::string::npos) {
                    value = a.substr(eq + 1);
                    a = a.substr(0, eq);
                    has_value = true;
                }
                if (valued.count(a)) {
                    if (!has_value) {
                        if (k + 1 >= argc) throw usage("flag " + a + " needs a value");
                        value = argv[++k];
                    }
                    flags_[a] = value;
                } else if (switches.count(a)) {
                    if (has_value) throw usage("flag " + a + " takes no value");
                    flags_[a] = "";
                } else {
                    throw usage("unknown flag " + a);
                }
            } else {
                positional_.push_back(a);
            }
        }
    }

    static scanplan::invalid_argument usage(const std::string& what) {
        return scanplan::invalid_argument("cli.usage", what);
    }

    const std::vector<std::string>& positional() const { return positional_; }
    bool has(const std::string& f) const { return flags_.count(f) > 0; }
    std::optional<std::string> get(const std::string& f) const {
        auto it = flags_.find(f);
        if (it == flags_.end()) return std::nullopt;
        return it->second;
    }

    /// A finite number, optionally required to be positive.
    double number(const std::string& f, double fallback, bool positive = false) const {
        auto v = get(f);
        if (!v) return fallback;
        double x = 0;
        auto [p, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
        if (ec != std::errc() || p != v->data() + v->size() || !std::isfinite(x))
            throw usage("flag " + f + " expects a number, got '" + *v + "'");
        if (positive && !(x > 0)) throw usage("flag " + f + " must be positive, got '" + *v + "'");
        return x;
    }

private:
    std::map<std::string, std::string> flags_;
    std::vector<std::string> positional_;
};

} // namespace scanplan::cli
