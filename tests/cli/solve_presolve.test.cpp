// `scanplan solve` of an LP with and without the presolve (--no-presolve): same status
// and optimum, the presolve's counts in the JSON and the summary (run as a child process).
#include <doctest/doctest.h>

#ifdef SCANPLAN_CLI // built only with the scanplan program

#include <nlohmann/json.hpp>

#include "../support/known_answers.hpp"
#include "../support/run_process.hpp"
#include "../support/temp_dir.hpp"

#include <fstream>
#include <string>

namespace {

std::string solve(const std::string& file, const std::string& flags, bool with_stderr = false) {
    const auto r = scanplan::test::run_process(std::string(SCANPLAN_CLI) + " solve " + scanplan::test::data_path(file) +
                                               " " + flags);
    REQUIRE(r.exit_code == 0);
    return with_stderr ? r.out + r.err : r.out;
}

} // namespace

TEST_CASE("scanplan solve presolves an LP by default, --no-presolve does not") {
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

TEST_CASE("scanplan solve: a presolve proof of infeasibility is checked by solving the original") {
    // x + y >= 5 with y <= 2 and the singleton row x <= 1: infeasible, found by the presolve.
    scanplan::test::temp_dir dir;
    const std::string file = (dir.path() / "inf.mps").string();
    std::ofstream(file) << "NAME          INF\nROWS\n N  COST\n G  R1\n L  R2\nCOLUMNS\n"
                           "    X         COST         1.0   R1           1.0\n"
                           "    X         R2           1.0\n"
                           "    Y         COST         1.0   R1           1.0\n"
                           "RHS\n    RHS       R1           5.0   R2           1.0\n"
                           "BOUNDS\n UP BND       Y            2.0\nENDATA\n";
    const auto r = scanplan::test::run_process(std::string(SCANPLAN_CLI) + " solve " + file + " --json");
    CHECK(r.exit_code == 3);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["status"] == "infeasible");
    CHECK(j["presolve"]["outcome"] == "infeasible");
    CHECK(j["presolve"]["fallback"].is_string());
    const auto off = scanplan::test::run_process(std::string(SCANPLAN_CLI) + " solve " + file + " --json --no-presolve");
    CHECK(off.exit_code == 3);
    CHECK(nlohmann::json::parse(off.out)["status"] == "infeasible");
}

TEST_CASE("scanplan solve: duplicate rows and columns are counted in the JSON and the summary") {
    // R2 = -2 R1 (x + 2y in [1.5, 3] after the merge), Z = 2 W with the cost ratio 2 (merged).
    scanplan::test::temp_dir dir;
    const std::string file = (dir.path() / "dup.mps").string();
    std::ofstream(file) << "NAME          DUP\nROWS\n N  COST\n G  R1\n L  R2\n L  R3\nCOLUMNS\n"
                           "    X         COST         1.0   R1           1.0\n"
                           "    X         R2          -2.0   R3           1.0\n"
                           "    Y         COST         1.0   R1           2.0\n"
                           "    Y         R2          -4.0\n"
                           "    W         COST        -1.0   R3           1.0\n"
                           "    Z         COST        -2.0   R3           2.0\n"
                           "RHS\n    RHS       R1           1.0   R2          -3.0\n"
                           "    RHS       R3           3.0\n"
                           "BOUNDS\n UP BND       W            2.0\n UP BND       Z            1.0\nENDATA\n";
    const auto r = scanplan::test::run_process(std::string(SCANPLAN_CLI) + " solve " + file + " --json");
    REQUIRE(r.exit_code == 0);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["status"] == "optimal");
    CHECK(j["objective"].get<double>() == doctest::Approx(0.75 - 3.0));
    CHECK(j["presolve"]["duplicate_rows"].get<int>() == 1);
    CHECK(j["presolve"]["duplicate_columns"].get<int>() == 1);
    CHECK(j["presolve"]["dominated_duplicate_columns"].get<int>() == 0);
    const auto t = scanplan::test::run_process(std::string(SCANPLAN_CLI) + " solve " + file);
    CHECK(t.out.find("duplicate rows 1, duplicate columns 1 (merged) and 0 (dominated)") != std::string::npos);
}

#endif
