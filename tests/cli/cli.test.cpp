// Tests of the scanplan program: exit codes, JSON output and error messages
// that name the file, line and problem (run as a child process).
#include <doctest/doctest.h>

#ifdef SCANPLAN_CLI // built only with the scanplan program

#include <nlohmann/json.hpp>

#include "../support/independent_checks.hpp"
#include "../support/known_answers.hpp"
#include "../support/run_process.hpp"
#include "../support/temp_dir.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

namespace {

struct run_result {
    int exit_code;
    std::string out; ///< stdout, then stderr when asked for
};

/// Runs the scanplan program; `with_stderr` appends stderr to `out`, else drops it.
run_result run(const std::string& arguments, bool with_stderr = true) {
    const auto r = scanplan::test::run_process(std::string(SCANPLAN_CLI) + " " + arguments);
    return {r.exit_code, with_stderr ? r.out + r.err : r.out};
}

/// stdout only (for JSON).
run_result run_stdout(const std::string& arguments) { return run(arguments, false); }

/// A JSON file the program wrote (a plan), parsed; the test stops when it cannot be opened.
nlohmann::json read_json_file(const std::string& path) {
    std::ifstream in(path);
    REQUIRE_MESSAGE(in.good(), "cannot open " << path);
    return nlohmann::json::parse(in);
}

} // namespace

TEST_CASE("scanplan solve --json on Netlib afiro") {
    const auto r = run_stdout("solve " + scanplan::test::data_path("netlib/afiro.mps.gz") + " --json");
    REQUIRE(r.exit_code == 0);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["status"] == "optimal");
    CHECK(j["objective"].get<double>() == doctest::Approx(-4.6475314286e+02).epsilon(1e-9));
    CHECK(j["iterations"].get<long long>() > 0);
    CHECK(j.contains("time_s"));
}

TEST_CASE("scanplan solve --json on a MIP reports nodes, bound and gap") {
    const auto r = run_stdout("solve " + scanplan::test::data_path("miplib3/p0033.mps.gz") + " --json");
    REQUIRE(r.exit_code == 0);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["status"] == "optimal");
    CHECK(j["objective"].get<double>() == doctest::Approx(3089));
    CHECK(j["bound"].get<double>() == doctest::Approx(3089));
    CHECK(j["gap"].get<double>() == doctest::Approx(0.0));
    CHECK(j["nodes"].get<long long>() >= 1);
}

TEST_CASE("bad MPS input: exit code 2 and a message naming the file, line and problem") {
    struct bad_case {
        const char* file;
        const char* id;
        const char* where;
    };
    const bad_case cases[] = {
        {"mps_unknown_row.mps", "mps.unknown_row", "mps_unknown_row.mps:7"},
        {"mps_bad_number.mps", "mps.bad_number", "mps_bad_number.mps:6"},
        {"mps_duplicate_entry.mps", "mps.duplicate_entry", "mps_duplicate_entry.mps:7"},
        {"mps_missing_columns.mps", "mps.missing_section", "mps_missing_columns.mps:"},
        {"mps_truncated.mps", "mps.missing_endata", "mps_truncated.mps:"},
        {"mps_garbage.mps", "parse_error.mps", "mps_garbage.mps:"},
    };
    for (const auto& c : cases) {
        CAPTURE(c.file);
        const auto r = run("solve " + scanplan::test::data_path(std::string("bad/") + c.file));
        CHECK(r.exit_code == 2);
        CHECK(r.out.find(c.id) != std::string::npos);
        CHECK(r.out.find(c.where) != std::string::npos);
        CHECK(r.out.find("scanplan: error:") != std::string::npos);
    }
    const auto missing = run("solve /nonexistent/file.mps");
    CHECK(missing.exit_code == 2);
    CHECK(missing.out.find("/nonexistent/file.mps") != std::string::npos);
}

TEST_CASE("usage errors: unknown commands and flags, nonsense values") {
    CHECK(run("frobnicate").exit_code == 2);
    CHECK(run("solve").exit_code == 2);
    const auto flag = run("solve " + scanplan::test::data_path("netlib/afiro.mps.gz") + " --bogus");
    CHECK(flag.exit_code == 2);
    CHECK(flag.out.find("--bogus") != std::string::npos);
    const auto value = run("solve " + scanplan::test::data_path("netlib/afiro.mps.gz") + " --time-limit -3");
    CHECK(value.exit_code == 2);
    CHECK(value.out.find("--time-limit") != std::string::npos);
}

TEST_CASE("an infeasible LP exits with its own code") {
    const scanplan::test::temp_dir dir;
    const std::string path = dir.file("infeasible.mps");
    FILE* f = std::fopen(path.c_str(), "w");
    REQUIRE(f != nullptr);
    std::fputs("NAME INF\nROWS\n N COST\n G R1\n L R2\nCOLUMNS\n X COST 1 R1 1\n X R2 1\nRHS\n RHS R1 2 R2 1\nENDATA\n", f);
    std::fclose(f);
    const auto r = run_stdout("solve " + path + " --json");
    CHECK(r.exit_code == 3);
    CHECK(nlohmann::json::parse(r.out)["status"] == "infeasible");
}

#endif // SCANPLAN_CLI

#ifdef SCANPLAN_CLI
TEST_CASE("scanplan tsp --json on ulysses16 returns the optimal tour") {
    const auto r = run_stdout("tsp " + scanplan::test::data_path("tsplib/ulysses16.tsp") + " --json");
    REQUIRE(r.exit_code == 0);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["status"] == "optimal");
    CHECK(j["length"].get<long long>() == 6859);
    CHECK(j["tour"].size() == 16);
    CHECK(j.contains("nodes"));
    CHECK(j.contains("time_s"));
}

TEST_CASE("bad TSPLIB input: exit code 2 with the line") {
    const scanplan::test::temp_dir dir;
    const std::string path = dir.file("scanplan_cli_bad.tsp");
    FILE* f = std::fopen(path.c_str(), "w");
    REQUIRE(f != nullptr);
    std::fputs("NAME : bad\nTYPE : TSP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\n2 1.2.3 0\n3 1 1\nEOF\n", f);
    std::fclose(f);
    const auto r = run("tsp " + path);
    CHECK(r.exit_code == 2);
    CHECK(r.out.find("scanplan_cli_bad.tsp:7") != std::string::npos);
}
#endif

#ifdef SCANPLAN_CLI
TEST_CASE("scanplan plan --method onestep is never worse than twostep on the bundled scene") {
    // Proving OneStep optimal here takes minutes; stopped early it still starts from TwoStep's plan.
    const auto one = run_stdout("plan --method onestep --json --quiet --time-limit 10");
    const auto two = run_stdout("plan --method twostep --json --quiet --time-limit 60");
    CHECK((one.exit_code == 0 || one.exit_code == 5));
    REQUIRE(two.exit_code == 0);
    const auto a = nlohmann::json::parse(one.out), b = nlohmann::json::parse(two.out);
    CHECK(a["method"] == "onestep");
    CHECK(a["optimal"] == (one.exit_code == 0));
    CHECK(a["standpoints"].get<int>() == b["standpoints"].get<int>());
    CHECK(a["tour_length"].get<double>() <= b["tour_length"].get<double>() + 1e-9);
}

TEST_CASE("scanplan plan on the bundled scene writes a plan file of the spec") {
    const scanplan::test::temp_dir dir;
    const std::string out = dir.file("plan.geojson");
    const auto r = run_stdout("plan --method twostep --json --quiet -o " + out);
    REQUIRE(r.exit_code == 0);
    const auto summary = nlohmann::json::parse(r.out);
    CHECK(summary["method"] == "twostep");
    CHECK_FALSE(summary.contains("stages")); // only auto has stages
    CHECK(summary["optimal"] == true);
    CHECK(summary["standpoints"].get<int>() >= 1);
    const auto plan = read_json_file(out);
    CHECK(plan["type"] == "FeatureCollection");
    int standpoints = 0, routes = 0, candidates = 0;
    for (const auto& feature : plan["features"]) {
        const std::string role = feature["properties"]["role"];
        standpoints += role == "standpoint";
        routes += role == "route";
        candidates += role == "candidate";
    }
    CHECK(standpoints == summary["standpoints"].get<int>());
    CHECK(routes == 1);
    CHECK(candidates == 1);
    CHECK(plan["summary"]["tour_length"].get<double>() == doctest::Approx(summary["tour_length"].get<double>()));
}

TEST_CASE("scanplan plan --redundancy 3: the plan file's registration network is after-pruning-3-edge-connected") {
    const scanplan::test::temp_dir dir;
    const std::string out = dir.file("plan_r3.geojson");
    const auto r = run_stdout("plan --method twostep --redundancy 3 --json --quiet -o " + out);
    REQUIRE(r.exit_code == 0);
    const auto summary = nlohmann::json::parse(r.out);
    CHECK(summary["redundancy"] == 3);
    CHECK(summary["optimal"] == true);
    const auto plan = read_json_file(out);
    std::map<int, int> index; // standpoint id -> 0..
    std::vector<std::pair<int, int>> links;
    for (const auto& feature : plan["features"]) {
        const auto& p = feature["properties"];
        if (p["role"] != "registration") continue;
        const int a = p["a"].get<int>(), b = p["b"].get<int>();
        index.emplace(a, static_cast<int>(index.size()));
        index.emplace(b, static_cast<int>(index.size()));
        links.emplace_back(index[a], index[b]);
    }
    REQUIRE(!links.empty());
    CHECK(scanplan::test_support::pruned_edge_connectivity(static_cast<int>(index.size()), links) >= 3);
    const auto bad = run("plan --redundancy 0 --quiet");
    CHECK(bad.exit_code == 2);
    CHECK(bad.out.find("redundancy must be at least 1") != std::string::npos);
}

TEST_CASE("scanplan plan --refine: standpoints off the grid within the radius, the grid tour in the summary") {
    const scanplan::test::temp_dir dir;
    const std::string out = dir.file("refined.geojson");
    const auto r = run_stdout("plan --method twostep --refine --json --quiet -o " + out);
    REQUIRE(r.exit_code == 0);
    const auto summary = nlohmann::json::parse(r.out);
    REQUIRE(summary.contains("tour_length_grid"));
    const double grid_tour = summary["tour_length_grid"].get<double>(), tour = summary["tour_length"].get<double>();
    CHECK(tour <= grid_tour + 1e-9);
    const auto plan = read_json_file(out);
    const double grid = summary["parameters"]["grid_size"].get<double>();
    nlohmann::json candidates, first_position, route;
    std::map<int, nlohmann::json> position; // standpoint id -> where it stands
    int refined = 0, standpoints = 0;
    for (const auto& f : plan["features"]) {
        const std::string role = f["properties"]["role"];
        if (role == "candidate") candidates = f["geometry"]["coordinates"];
        if (role == "route") route = f["geometry"]["coordinates"];
        if (role == "standpoint") {
            REQUIRE(f["properties"].contains("refined"));
            refined += f["properties"]["refined"].get<bool>();
            position[f["properties"]["id"].get<int>()] = f["geometry"]["coordinates"];
            if (standpoints++ == 0) first_position = f["geometry"]["coordinates"];
        }
    }
    CHECK(refined >= 1);
    for (const auto& [id, at] : position) { // within one grid step of its candidate
        const auto& c = candidates.at(static_cast<std::size_t>(id));
        CHECK(std::hypot(at[0].get<double>() - c[0].get<double>(), at[1].get<double>() - c[1].get<double>()) <= grid + 1e-9);
    }
    REQUIRE(route.size() >= 2);
    CHECK(route.front() == first_position);
    for (const auto& f : plan["features"])
        if (f["properties"]["role"] == "registration") { // links join where the standpoints stand
            CHECK(f["geometry"]["coordinates"][0] == position.at(f["properties"]["a"].get<int>()));
            CHECK(f["geometry"]["coordinates"][1] == position.at(f["properties"]["b"].get<int>()));
        }
    CHECK(run("plan --refine-radius 1 --quiet").exit_code == 2);
    CHECK(run("plan --refine --refine-radius -1 --quiet").exit_code == 2);
}

namespace {

struct interrupted_run {
    int exit_code = -1;
    long ms_to_exit = -1; ///< from SIGINT to the process's exit
    std::string log;      ///< the planner's stderr
};

/// Starts `arguments` in the background, waits until its stderr holds `ready` (the
/// planner says which stage it is in; polled every 50 ms, at most 15 minutes, so a
/// slow or loaded machine only waits longer), then sends SIGINT and times the exit.
interrupted_run interrupt_when(const std::string& arguments, const std::string& ready, const scanplan::test::temp_dir& dir) {
    const std::string log = dir.file("stderr.log");
    const std::string script = dir.file("interrupt.sh");
    {
        std::ofstream sh(script);
        sh << "\"" << SCANPLAN_CLI << "\" " << arguments << " >/dev/null 2>\"" << log << "\" & pid=$!\n"
           << "i=0\n"
           << "until grep -qF -- '" << ready << "' \"" << log << "\"; do\n"
           << "  kill -0 $pid 2>/dev/null || { wait $pid; echo \"ended $?\"; exit 0; }\n"
           << "  i=$((i + 1)); [ $i -gt 18000 ] && { kill -KILL $pid; echo timeout; exit 0; }\n"
           << "  sleep 0.05\n"
           << "done\n"
           << "t0=$(date +%s%N); kill -INT $pid; wait $pid; rc=$?; t1=$(date +%s%N)\n"
           << "echo \"$rc $(( (t1 - t0) / 1000000 ))\"\n";
    }
    const auto r = scanplan::test::run_process("sh " + script);
    interrupted_run out;
    out.log = scanplan::test::read_text_file(log);
    INFO("driver: " << r.out << "planner stderr:\n" << out.log);
    REQUIRE_MESSAGE(std::sscanf(r.out.c_str(), "%d %ld", &out.exit_code, &out.ms_to_exit) == 2,
                    "the planner ended or hung before it printed '" << ready << "'");
    return out;
}

} // namespace

TEST_CASE("Ctrl-C during a long OneStep solve: a clean stop within a second and a complete plan file") {
    // OneStep on waterloo_c spends minutes in its search; SIGINT comes once OneStep has
    // logged its tour bounds, which it does after its TwoStep start plan is in hand.
    const scanplan::test::temp_dir dir;
    const std::string plan_path = dir.file("interrupted.geojson");
    const auto r = interrupt_when("plan " + scanplan::test::data_path("scenes/waterloo_c.geojson") +
                                      " --method onestep -o " + plan_path,
                                  "tour bounds:", dir);
    INFO(r.log);
    CHECK(r.exit_code == 5);
    MESSAGE("stopped " << r.ms_to_exit << " ms after SIGINT");
    CHECK(r.ms_to_exit < 1500);
    const auto plan = read_json_file(plan_path); // complete: it parses
    const auto& summary = plan["summary"];
    CHECK(summary["optimal"] == false);
    CHECK(summary["status"] == "interrupted");
    int standpoints = 0;
    for (const auto& f : plan["features"])
        if (f["properties"]["role"] == "standpoint") ++standpoints;
    CHECK(standpoints == summary["standpoints"].get<int>());
    CHECK(standpoints > 0);
}

TEST_CASE("Ctrl-C during any stage of auto: exit 5, the best plan so far, the stage that produced it") {
    struct stage_case {
        const char* stage;      // the stage SIGINT lands in
        const char* arguments;  // after the scene
        const char* scene;
        const char* ready;      // the log line that says the stage is running
    };
    // TwoStep's redundancy-2 count on waterloo_a takes minutes; LocalSearch with 10^5 passes does
    // too; OneStep logs its tour bounds when its search starts.
    const stage_case cases[] = {
        {"twostep", " --redundancy 2", "waterloo_a", "auto: stage twostep started"},
        {"localsearch", " --ls-iterations 100000", "waterloo_c", "auto: stage localsearch started"},
        {"onestep", "", "waterloo_c", "tour bounds:"},
    };
    for (int which = 0; which < 3; ++which) {
        const auto& c = cases[which];
        const std::string stage = c.stage;
        CAPTURE(stage);
        const scanplan::test::temp_dir dir;
        const std::string plan_path = dir.file("interrupted.geojson");
        const auto r = interrupt_when("plan " + scanplan::test::data_path(std::string("scenes/") + c.scene + ".geojson") +
                                          c.arguments + " -o " + plan_path,
                                      c.ready, dir);
        INFO(r.log);
        CHECK(r.exit_code == 5);
        MESSAGE(stage << ": stopped " << r.ms_to_exit << " ms after SIGINT");
        CHECK(r.ms_to_exit < 5000); // a clean stop, not a finished stage (OneStep's LP build takes seconds on a loaded machine)
        const auto plan = read_json_file(plan_path);
        const auto& s = plan["summary"];
        CHECK(s["method"] == "auto");
        CHECK(s["status"] == "interrupted");
        CHECK(s["optimal"] == false);
        // twostep, localsearch, [twostep again while the count is unproven, localsearch], onestep
        const int stages = static_cast<int>(s["stages"].size());
        REQUIRE(stages >= 3);
        REQUIRE(stages <= 5);
        const int at = which < 2 ? which : stages - 1;
        CHECK(s["stages"][at]["name"] == stage);
        CHECK(s["stages"][at]["ran"] == true);
        CHECK(s["stages"][at]["status"] == "interrupted");
        for (int later = at + 1; later < stages; ++later) {
            CHECK(s["stages"][later]["ran"] == false);
            CHECK(s["stages"][later]["note"].get<std::string>().find("stopped") != std::string::npos);
        }
        int stage_index = -1; // the stage that produced the plan: this one or an earlier one
        for (int k = 0; k < stages; ++k)
            if (s["stages"][k]["produced"].get<bool>()) stage_index = k;
        REQUIRE(stage_index >= 0);
        CHECK(stage_index <= at);
        CHECK(s["stage"] == s["stages"][stage_index]["name"]);
        int standpoints = 0;
        for (const auto& f : plan["features"])
            if (f["properties"]["role"] == "standpoint") ++standpoints;
        CHECK(standpoints == s["standpoints"].get<int>());
        CHECK(standpoints > 0);
        for (int k = 0; k < at; ++k) { // the best so far: no finished stage had a better plan
            const auto& st = s["stages"][k];
            CHECK(st["standpoints"].get<int>() >= standpoints);
            if (st["standpoints"].get<int>() == standpoints)
                CHECK(st["tour_length"].get<double>() >= s["tour_length"].get<double>() - 1e-9);
        }
    }
}

TEST_CASE("Ctrl-C while the geometry is computed: exit 5, the message, and no file") {
    // delft_oldtown's geometry takes about 20 s; SIGINT comes once the planner says it started.
    const scanplan::test::temp_dir dir;
    const std::string plan_path = dir.file("never.geojson"), svg_path = dir.file("never.svg");
    const auto r = interrupt_when("plan " + scanplan::test::data_path("scenes/delft_oldtown.geojson") + " -o " + plan_path +
                                      " --svg " + svg_path,
                                  "computing the geometry of", dir);
    INFO(r.log);
    CHECK(r.exit_code == 5);
    // No plan exists yet, so no bound on the stop's latency here (a stage ends its current
    // candidate first); it is measured and shown.
    MESSAGE("stopped " << r.ms_to_exit << " ms after SIGINT");
    CHECK(r.log.find("plan interrupted while computing the geometry; nothing written") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(plan_path));
    CHECK_FALSE(std::filesystem::exists(svg_path));
    std::size_t files = 0; // only the log and the driver script

    for (const auto& e : std::filesystem::directory_iterator(dir.path())) files += e.is_regular_file();
    CHECK(files == 2);
}

TEST_CASE("scanplan plan --method localsearch plans the bundled scene, an unknown method is refused") {
    const auto r = run_stdout("plan --method localsearch --json --quiet");
    REQUIRE(r.exit_code == 0);
    const auto summary = nlohmann::json::parse(r.out);
    CHECK(summary["method"] == "localsearch");
    CHECK(summary["optimal"] == false);
    CHECK(summary["standpoints"].get<int>() >= 1);
    const auto bad = run("plan --method anneal --quiet");
    CHECK(bad.exit_code == 2);
    CHECK(bad.out.find("anneal") != std::string::npos);
}

TEST_CASE("scanplan plan without --method runs auto: the stages in the summary and the report, never worse than TwoStep") {
    const scanplan::test::temp_dir dir;
    const std::string out = dir.file("auto.geojson");
    const auto r = run_stdout("plan --time-limit 10 --json --quiet -o " + out);
    const auto two = run_stdout("plan --method twostep --json --quiet");
    REQUIRE(two.exit_code == 0);
    const auto t = nlohmann::json::parse(two.out);
    REQUIRE((r.exit_code == 0 || r.exit_code == 5)); // 5: OneStep stopped at the limit
    const auto s = nlohmann::json::parse(r.out);
    CHECK(s["method"] == "auto");
    CHECK(s["optimal"] == (r.exit_code == 0));
    CHECK(s["time_s"].get<double>() <= 10.0 + 2.0);
    REQUIRE(s["stages"].size() == 3); // TwoStep proves the count: no second count search
    int produced = 0;
    double seconds = 0.0;
    for (const auto& st : s["stages"]) {
        seconds += st["seconds"].get<double>();
        if (st["produced"].get<bool>()) {
            ++produced;
            CHECK(st["name"] == s["stage"]);
            CHECK(st["standpoints"] == s["standpoints"]);
            CHECK(st["tour_length"].get<double>() == doctest::Approx(s["tour_length"].get<double>()));
        }
    }
    CHECK(produced == 1);
    CHECK(seconds <= s["time_s"].get<double>() + 1e-6);
    CHECK(s["stages"][0]["name"] == "twostep");
    CHECK(s["stages"][0]["ran"] == true);
    // TwoStep proves its count here, so auto has as few standpoints and a tour no longer.
    CHECK(s["standpoints"] == t["standpoints"]);
    CHECK(s["tour_length"].get<double>() <= t["tour_length"].get<double>() + 1e-9);
    CHECK(s["bound_tour_length"].get<double>() <= s["tour_length"].get<double>() + 1e-9);
    CHECK(read_json_file(out)["summary"]["stage"] == s["stage"]);
    // The text report names the stage of the plan and every stage's time.
    const auto text = run("plan --time-limit 3 --quiet", false);
    CHECK(text.out.find("method         auto (formulation default), plan from ") != std::string::npos);
    CHECK(text.out.find("stages         twostep ") != std::string::npos);
    CHECK(text.out.find("localsearch") != std::string::npos);
}
#endif

#ifdef SCANPLAN_CLI
TEST_CASE("scanplan inspect --json reports the geometry keys of the issue") {
    const auto r = run_stdout("inspect " + scanplan::test::data_path("scenes/waterloo_a.geojson") + " --json");
    REQUIRE(r.exit_code == 0);
    const auto j = nlohmann::json::parse(r.out);
    for (const char* key : {"candidates", "wall_length", "coverable_length", "uncoverable_length", "segments",
                            "registrability_edges", "seconds"})
        CHECK_MESSAGE(j.contains(key), key);
    // The data README gives about 468 candidates for waterloo_a at its own parameters.
    CHECK(j["candidates"].get<int>() == 468);
}

TEST_CASE("a scene that is not JSON is bad input") {
    const auto r = run("inspect " + scanplan::test::data_path("bad/mps_garbage.mps"));
    CHECK(r.exit_code == 2);
    CHECK(r.out.find("mps_garbage.mps") != std::string::npos);
}
#endif

#ifdef SCANPLAN_CLI
TEST_CASE("an infeasible scene is explained: conflict walls, components, and overlaps that make it feasible") {
    // The bundled office at overlaps no pair of standpoints can reach: no registrable pair, and no
    // single standpoint sees every wall.
    const scanplan::test::temp_dir dir;
    const std::string path = dir.file("infeasible_scene.geojson");
    const auto r = run_stdout("plan --min-wall-overlap 500 --min-floor-overlap 500 --quiet -o " + path);
    CHECK(r.exit_code == 3);
    const auto plan = read_json_file(path);
    const auto& s = plan["summary"];
    CHECK(s["status"] == "infeasible");
    CHECK_FALSE(s["reason"].get<std::string>().empty());
    int conflicts = 0, standpoints = 0;
    for (const auto& f : plan["features"]) {
        if (f["properties"]["role"] == "conflict") {
            ++conflicts;
            CHECK(f["properties"]["length"].get<double>() > 0.0);
            CHECK(f["properties"]["components"].size() >= 2);
        }
        if (f["properties"]["role"] == "standpoint") ++standpoints;
    }
    CHECK(conflicts == 1);
    CHECK(standpoints == 0);
    // The suggested overlaps really make the scene feasible.
    REQUIRE(s["feasible_overlaps"].is_object());
    const double wall = s["feasible_overlaps"]["min_wall_overlap"].get<double>();
    const double floor = s["feasible_overlaps"]["min_floor_overlap"].get<double>();
    CHECK(wall < 500.0);
    CHECK(floor < 500.0);
    char flags[128];
    std::snprintf(flags, sizeof flags, "plan --method twostep --min-wall-overlap %.6f --min-floor-overlap %.6f --json --quiet",
                  std::max(0.0, wall - 1e-5), std::max(0.0, floor - 1e-5)); // below the printed rounding
    const auto ok = run_stdout(flags);
    CHECK(ok.exit_code == 0);
}
#endif

#ifdef SCANPLAN_CLI
TEST_CASE("an infeasible scene under the normals rule: the hint is the rule's own, never the values in force, and it plans") {
    // The bundled office (L_min 8 m, A_min 10 m^2) plans with the overlap rule (the tests above);
    // requiring lambda_min >= 30 m of every pair's wall-normal scatter splits it.
    const scanplan::test::temp_dir dir;
    const std::string path = dir.file("normals_infeasible.geojson");
    const std::string rule = "--registrability normals --min-normal-eigenvalue 30";
    const auto r = run_stdout("plan " + rule + " --json --quiet -o " + path);
    REQUIRE(r.exit_code == 3);
    const auto s = nlohmann::json::parse(r.out);
    CHECK(s["status"] == "infeasible");
    CHECK(s["feasible_overlaps"].is_null()); // the overlap rule is not in force
    const auto& fp = s["feasible_parameters"];
    CHECK(fp["registrability"] == "normals");
    const nlohmann::json in_force = {{"min_wall_overlap", 8.0}, {"min_floor_overlap", 10.0}, {"min_normal_eigenvalue", 30.0}};
    CHECK(fp["in_force"] == in_force);
    REQUIRE(fp["suggested"].is_object());
    const auto& hint = fp["suggested"];
    // Never the set in force: every threshold lower (the scale is below 1).
    CHECK(hint != in_force);
    for (auto it = in_force.begin(); it != in_force.end(); ++it) {
        const std::string name = it.key();
        CAPTURE(name);
        REQUIRE(hint.contains(name));
        CHECK(hint[name].get<double>() < it.value().get<double>());
        CHECK(hint[name].get<double>() >= 0.0);
    }
    CHECK(fp["scale"].get<double>() < 1.0);
    CHECK(read_json_file(path)["summary"]["feasible_parameters"] == fp);

    // Applied, the hint plans (the exact values, as the JSON gives them).
    auto plan_with = [&](double wall, double floor, double eigenvalue) {
        char flags[256];
        std::snprintf(flags, sizeof flags,
                      "plan --method twostep --registrability normals --min-wall-overlap %.17g --min-floor-overlap %.17g "
                      "--min-normal-eigenvalue %.17g --json --quiet",
                      wall, floor, eigenvalue);
        return run_stdout(flags);
    };
    const auto ok = plan_with(hint["min_wall_overlap"].get<double>(), hint["min_floor_overlap"].get<double>(),
                              hint["min_normal_eigenvalue"].get<double>());
    REQUIRE(ok.exit_code == 0);
    const auto planned = nlohmann::json::parse(ok.out);
    CHECK(planned["status"] == "optimal");
    CHECK(planned["standpoints"].get<int>() >= 1);
    // A threshold lowered alone, the others in force, plans too; here lambda_min alone must help
    // (at lambda_min 0 the rule is the overlap rule, which plans).
    REQUIRE(fp["alone"]["min_normal_eigenvalue"].is_number());
    const double eigenvalue = fp["alone"]["min_normal_eigenvalue"].get<double>();
    CHECK(eigenvalue < 30.0);
    CHECK(plan_with(8.0, 10.0, eigenvalue).exit_code == 0);
    for (const char* name : {"min_wall_overlap", "min_floor_overlap"})
        if (fp["alone"][name].is_number()) {
            CAPTURE(name);
            nlohmann::json v = in_force;
            v[name] = fp["alone"][name];
            CHECK(plan_with(v["min_wall_overlap"].get<double>(), v["min_floor_overlap"].get<double>(), 30.0).exit_code == 0);
        }

    // The text report: the why line names the rule that splits the network; the hint is in flags.
    const auto text = run("plan " + rule + " --quiet");
    CHECK(text.exit_code == 3);
    CHECK(text.out.find("the normals rule's further test rejects") != std::string::npos);
    CHECK(text.out.find("feasible at    --min-wall-overlap ") != std::string::npos);
    CHECK(text.out.find("--min-normal-eigenvalue ") != std::string::npos);
}
#endif
