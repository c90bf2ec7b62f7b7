// `scanplan solve` of an LP with and without the presolve (--no-presolve): same status
// and optimum, the presolve's counts in the JSON and the summary (run as a child process).
#include <doctest/doctest.h>

#ifdef SCANPLAN_CLI // built only with the scanplan program

#include <nlohmann/json.hpp>

#include "../support/known_answers.hpp"
#include "../support/run_process.hpp"

#include <string>

namespace {

std::string solve(const std::string& file, const std::string& flags, bool with_stderr = false) {
    const auto r = scanplan::test::run_process(std::string(SCANPLAN_CLI) + " solve " + scanplan::test::data_path(file) +
                                               " " + flags);
    REQUIRE(r.exit_code == 0);
    return with_stderr ? r.out + r.err : r.out;
}

} // namespace

TEST_CASE("scanplan solve presolves an LP by default; --no-presolve does not") {
    // recipe: the presolve removes rows and columns (fixed columns, singleton rows).
    const auto on = nlohmann::json::parse(solve("netlib/recipe.mps.gz", "--json"));
    const auto off = nlohmann::json::parse(solve("netlib/recipe.mps.gz", "--json --no-presolve"));
    CHECK(on["status"] == "optimal");
    CHECK(off["status"] == "optimal");
    CHECK(on["objective"].get<double>() == doctest::Approx(-2.666160e+02).epsilon(1e-9));
    CHECK(off["objective"].get<double>() == doctest::Approx(-2.666160e+02).epsilon(1e-9));
    REQUIRE(on["presolve"].is_object());
    CHECK(off["presolve"].is_null());
    const auto& p = on["presolve"];
    CHECK(p["outcome"] == "reduced");
    CHECK(p["rows_removed"].get<int>() > 0);
    CHECK(p["columns_removed"].get<int>() > 0);
    CHECK(p["fallback"].is_null());
    CHECK(on["iterations"].get<long long>() ==
          p["reduced_iterations"].get<long long>() + p["final_iterations"].get<long long>());
    const std::string summary = solve("netlib/recipe.mps.gz", "");
    CHECK(summary.find("presolve    " + std::to_string(p["rows_removed"].get<int>()) + " rows, " +
                       std::to_string(p["columns_removed"].get<int>()) + " columns") != std::string::npos);
    CHECK(solve("netlib/recipe.mps.gz", "--no-presolve").find("presolve    off") != std::string::npos);
}

#endif
