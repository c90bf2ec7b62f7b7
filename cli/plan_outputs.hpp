// The field outputs of `scanplan plan`: --gpx (standpoints and route in WGS 84) and --report
// (one self-contained HTML page: map, route table, parameters, solver progress plot).
#pragma once

#include <scanplan/geometry/scene_geometry.hpp>
#include <scanplan/survey_io/plan_writer.hpp>
#include <scanplan/scan/plan.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace scanplan::cli {

/// One progress line of a branch-and-cut log: incumbent and bound at a time.
struct progress_point {
    int solve = 0;             ///< which branch-and-cut run (a new log header starts the next)
    double seconds = 0;        ///< since the plan started (wall clock at the line)
    bool has_incumbent = false;
    double incumbent = 0, bound = 0;
};

/// Collects progress_points from the solver's log lines (mip::search_log's columns).
class progress_recorder {
public:
    /// `seconds`: the time of the line since the plan started.
    void line(std::string_view text, double seconds);
    const std::vector<progress_point>& points() const { return points_; }

private:
    std::vector<progress_point> points_;
    int solve_ = -1;
};

/// Where the plan's coordinates go: the scene's frame, as the writers need it.
struct output_frame {
    io::to_scene_fn to_scene;  ///< local -> the scene's own coordinates
    nlohmann::json crs;        ///< the scene's crs member (null: none)
    bool geographic = false;   ///< the scene is in longitude/latitude
};

/// Writes the standpoints (waypoints, in route order) and the route (a track) as GPX 1.1 in
/// WGS 84. Throws scanplan::invalid_argument("gpx.no_crs") when the scene names no CRS and is
/// not in longitude/latitude (its coordinates have no place on Earth), io_error on write failure.
void write_gpx_file(const std::string& path, const scan::plan& p, const geometry::scene_geometry& g, const output_frame& f,
                    const std::string& name);

struct report_input {
    std::string title;                     ///< scene name or file
    std::string scene_file;
    nlohmann::json summary;                ///< io::plan_summary
    std::vector<progress_point> progress;  ///< from the solver's log
};

/// Writes the HTML report (no external references: the SVG and the plot inline).
/// Throws scanplan::io_error("report.write") on failure.
void write_report_file(const std::string& path, const scan::plan& p, const geometry::scene_geometry& g, const output_frame& f,
                       const report_input& in);

} // namespace scanplan::cli
