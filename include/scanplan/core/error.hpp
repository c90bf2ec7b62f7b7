// Exceptions for misuse and bad input, each with a stable id in its message.
// Solver outcomes (infeasible, unbounded, limits) are statuses, never exceptions.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace scanplan {

/// Base of every exception scanplan throws. `what()` reads
/// "[scanplan.<kind>.<id>] <where>: <reason>"; `id()` is the stable part.
class error : public std::runtime_error {
public:
    error(std::string kind, std::string id, const std::string& message)
        : std::runtime_error("[scanplan." + kind + "." + id + "] " + message),
          id_("scanplan." + kind + "." + std::move(id)) {}
    /// Stable identifier, e.g. "scanplan.parse_error.mps.unknown_row".
    const std::string& id() const noexcept { return id_; }

private:
    std::string id_;
};

/// A function was called with arguments that break its contract.
class invalid_argument : public error {
public:
    invalid_argument(std::string id, const std::string& message)
        : error("invalid_argument", std::move(id), message) {}
};

/// A file could not be opened or read.
class io_error : public error {
public:
    io_error(std::string id, const std::string& file, const std::string& reason)
        : error("io_error", std::move(id), file + ": " + reason), file_(file) {}
    const std::string& file() const noexcept { return file_; }

private:
    std::string file_;
};

/// Input text is malformed; names the file and line (line 0 = whole file).
class parse_error : public error {
public:
    parse_error(std::string id, const std::string& file, std::size_t line, const std::string& reason)
        : error("parse_error", std::move(id), where(file, line).append(": ").append(reason)),
          file_(file), line_(line) {}
    const std::string& file() const noexcept { return file_; }
    std::size_t line() const noexcept { return line_; }

private:
    static std::string where(const std::string& file, std::size_t line) { // built by append: no GCC 12 -Wrestrict noise
        std::string w = file;
        if (line > 0) w.append(":").append(std::to_string(line));
        return w;
    }

    std::string file_;
    std::size_t line_;
};

} // namespace scanplan
