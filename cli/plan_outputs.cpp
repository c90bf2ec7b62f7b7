// The GPX and HTML report writers of cli/plan_outputs.hpp, in a translation unit of their
// own (no CGAL): coordinates through PROJ (cli/crs.hpp), the map from survey_io/plan_svg.hpp.
#include "plan_outputs.hpp"

#include "crs.hpp"

#include <scanplan/core/error.hpp>
#include <scanplan/io/detail/atomic_file.hpp>
#include <scanplan/survey_io/plan_svg.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>

namespace scanplan::cli {

namespace {

std::string esc(const std::string& s) { return io::detail::xml_escape(s); }

std::string num(double v, int digits) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", digits, v);
    return b;
}

std::string crs_name(const nlohmann::json& crs) {
    if (crs.is_object() && crs.contains("properties") && crs["properties"].is_object() && crs["properties"].contains("name") &&
        crs["properties"]["name"].is_string())
        return crs["properties"]["name"].get<std::string>();
    return {};
}

std::array<double, 2> scene_xy(const output_frame& f, geometry::point q) {
    if (f.to_scene) return f.to_scene(q);
    return {q.x, q.y};
}

double polyline_length(const std::vector<geometry::point>& l) {
    double s = 0;
    for (std::size_t i = 1; i < l.size(); ++i) s += geometry::distance(l[i - 1], l[i]);
    return s;
}

/// Length of leg k (standpoint k -> k + 1, the last back to the first when closed).
double leg_length(const scan::plan& p, const geometry::scene_geometry& g, std::size_t k) {
    const auto& sp = p.standpoints;
    const std::size_t next = (k + 1) % sp.size();
    if (p.refined && k < p.refined->legs.size() && p.refined->legs[k].size() >= 2) return polyline_length(p.refined->legs[k]);
    if (g.routes.size() == g.candidates.size() && !g.routes.distance.empty()) {
        const double d = g.routes(sp[k], sp[next]);
        if (d < geometry::geodesic_routes::unreachable) return d;
    }
    return geometry::distance(io::detail::standpoint_position(p, g, k), io::detail::standpoint_position(p, g, next));
}

} // namespace

void progress_recorder::line(std::string_view text, double seconds) {
    // Header: "        nodes       open        incumbent ..."; rows: mark, nodes, open, incumbent|-, bound, gap, cuts, time.
    if (text.find("incumbent") != std::string_view::npos && text.find("bound") != std::string_view::npos) {
        ++solve_;
        return;
    }
    if (solve_ < 0 || text.size() < 2 || (text[0] != '*' && text[0] != ' ')) return;
    std::istringstream in{std::string(text.substr(1))};
    std::string nodes, open, inc, bound, gap;
    if (!(in >> nodes >> open >> inc >> bound >> gap)) return;
    auto number = [](const std::string& s, double& v) {
        char* end = nullptr;
        v = std::strtod(s.c_str(), &end);
        return end && *end == '\0' && std::isfinite(v);
    };
    double n = 0, o = 0;
    if (!number(nodes, n) || !number(open, o)) return;
    progress_point pt;
    pt.solve = solve_;
    pt.seconds = seconds;
    if (!number(bound, pt.bound)) return;
    pt.has_incumbent = inc != "-" && number(inc, pt.incumbent);
    if (inc != "-" && !pt.has_incumbent) return;
    points_.push_back(pt);
}

void write_gpx_file(const std::string& path, const scan::plan& p, const geometry::scene_geometry& g, const output_frame& f,
                    const std::string& name) {
    const std::string crs = crs_name(f.crs);
    if (crs.empty() && !f.geographic)
        throw invalid_argument("gpx.no_crs", "--gpx needs the scene's CRS: the scene is in an unnamed local frame "
                                             "(give it a crs member, or pass --crs EPSG:N)");
    std::unique_ptr<wgs84_transform> to_wgs84;
    if (!f.geographic) to_wgs84 = std::make_unique<wgs84_transform>(crs);
    auto lonlat = [&](geometry::point q) {
        const auto s = scene_xy(f, q);
        return to_wgs84 ? (*to_wgs84)(s[0], s[1]) : s;
    };
    auto attrs = [&](geometry::point q) {
        const auto ll = lonlat(q);
        char b[96];
        std::snprintf(b, sizeof b, "lat=\"%.9f\" lon=\"%.9f\"", ll[1], ll[0]);
        return std::string(b);
    };
    std::ostringstream os;
    os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       << "<gpx version=\"1.1\" creator=\"scanplan\" xmlns=\"http://www.topografix.com/GPX/1/1\">\n"
       << "<metadata><name>" << esc(name) << "</name></metadata>\n";
    for (std::size_t k = 0; k < p.standpoints.size(); ++k)
        os << "<wpt " << attrs(io::detail::standpoint_position(p, g, k)) << "><name>" << (k + 1) << "</name><desc>standpoint "
           << (k + 1) << " of " << p.standpoints.size() << " (candidate " << p.standpoints[k] << ")</desc></wpt>\n";
    if (!p.standpoints.empty()) {
        os << "<trk><name>route</name><desc>" << num(p.tour_length, 2) << " m, " << (p.closed_tour ? "closed" : "open")
           << "</desc><trkseg>\n";
        for (const auto& q : io::detail::route_polyline(p, g)) os << "<trkpt " << attrs(q) << "/>\n";
        os << "</trkseg></trk>\n";
    }
    os << "</gpx>\n";
    const std::string text = os.str();
    io::detail::write_file_atomically(path, "gpx.write", [&](std::ostream& out) { out << text; });
}

namespace {

/// One panel per branch-and-cut run: incumbent (solid, steps) and bound (dashed) over time.
std::string progress_svg(const std::vector<progress_point>& pts) {
    std::ostringstream os;
    int solves = 0;
    for (const auto& q : pts) solves = std::max(solves, q.solve + 1);
    const double W = 640, H = 200, L = 70, R = 20, T = 24, B = 34;
    for (int s = 0; s < solves; ++s) {
        std::vector<progress_point> v;
        for (const auto& q : pts)
            if (q.solve == s) v.push_back(q);
        if (v.empty()) continue;
        double t0 = v.front().seconds, t1 = v.back().seconds, lo = v.front().bound, hi = lo;
        for (const auto& q : v) {
            lo = std::min(lo, q.bound), hi = std::max(hi, q.bound);
            if (q.has_incumbent) lo = std::min(lo, q.incumbent), hi = std::max(hi, q.incumbent);
        }
        if (t1 - t0 < 1e-3) t1 = t0 + 1e-3;
        if (hi - lo < 1e-9) hi = lo + 1, lo -= 1;
        auto X = [&](double t) { return L + (W - L - R) * (t - t0) / (t1 - t0); };
        auto Y = [&](double y) { return T + (H - T - B) * (hi - y) / (hi - lo); };
        os << "<svg class=\"plot\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << ' ' << H << "\">\n"
           << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
           << "\" fill=\"#fafafa\" stroke=\"#999\"/>\n"
           << "<text x=\"" << L << "\" y=\"16\" font-size=\"13\">solve " << (s + 1) << ": incumbent (solid) and bound (dashed)</text>\n"
           << "<text x=\"" << L - 6 << "\" y=\"" << T + 4 << "\" font-size=\"11\" text-anchor=\"end\">" << num(hi, 2) << "</text>\n"
           << "<text x=\"" << L - 6 << "\" y=\"" << H - B << "\" font-size=\"11\" text-anchor=\"end\">" << num(lo, 2) << "</text>\n"
           << "<text x=\"" << L << "\" y=\"" << H - B + 16 << "\" font-size=\"11\">" << num(t0, 2) << " s</text>\n"
           << "<text x=\"" << W - R << "\" y=\"" << H - B + 16 << "\" font-size=\"11\" text-anchor=\"end\">" << num(t1, 2)
           << " s</text>\n";
        std::string bound, inc;
        std::optional<double> last, last_bound;
        for (const auto& q : v) { // steps: a value holds until the next line
            if (last_bound) bound += num(X(q.seconds), 1) + "," + num(Y(*last_bound), 1) + " ";
            bound += num(X(q.seconds), 1) + "," + num(Y(q.bound), 1) + " ";
            last_bound = q.bound;
            if (q.has_incumbent) {
                if (last) inc += num(X(q.seconds), 1) + "," + num(Y(*last), 1) + " ";
                inc += num(X(q.seconds), 1) + "," + num(Y(q.incumbent), 1) + " ";
                last = q.incumbent;
            }
        }
        if (last) inc += num(X(t1), 1) + "," + num(Y(*last), 1);
        bound += num(X(t1), 1) + "," + num(Y(v.back().bound), 1); // held to the end (one point draws nothing)
        os << "<polyline fill=\"none\" stroke=\"#c05000\" stroke-width=\"2\" stroke-dasharray=\"5 3\" points=\"" << bound << "\"/>\n";
        if (!inc.empty()) os << "<polyline fill=\"none\" stroke=\"#1f4e9c\" stroke-width=\"2\" points=\"" << inc << "\"/>\n";
        os << "</svg>\n";
    }
    return os.str();
}

/// The plan's SVG, made fit to sit inside HTML (no XML declaration, no namespace URL).
std::string inline_svg(const scan::plan& p, const geometry::scene_geometry& g, const std::string& title) {
    io::plan_svg_options so;
    so.title = title;
    std::ostringstream s;
    io::write_plan_svg(s, p, g, so);
    std::string svg = s.str();
    if (svg.rfind("<?xml", 0) == 0) svg.erase(0, svg.find("?>") + 2);
    for (const std::string attr : {" xmlns=\"http://www.w3.org/2000/svg\"", " xmlns:xlink=\"http://www.w3.org/1999/xlink\""})
        for (std::size_t at; (at = svg.find(attr)) != std::string::npos;) svg.erase(at, attr.size());
    return svg;
}

} // namespace

void write_report_file(const std::string& path, const scan::plan& p, const geometry::scene_geometry& g, const output_frame& f,
                       const report_input& in) {
    const auto& sp = p.standpoints;
    const std::size_t n = sp.size();
    // Links of each standpoint in the registration network.
    std::vector<std::vector<int>> links(n);
    auto order_of = [&](int c) { return static_cast<int>(std::find(sp.begin(), sp.end(), c) - sp.begin()); };
    for (const auto& l : p.registration) {
        const int a = order_of(l.a), b = order_of(l.b);
        if (a < static_cast<int>(n) && b < static_cast<int>(n)) links[a].push_back(b + 1), links[b].push_back(a + 1);
    }
    // Wall each standpoint observes, and the part no other standpoint of the plan observes.
    std::vector<char> on(g.candidates.size(), 0);
    for (int c : sp) on[c] = 1;
    std::vector<double> seen(n, 0), alone(n, 0);
    for (const auto& s : g.segments) {
        int count = 0, who = -1;
        for (int c : s.observers)
            if (on[c]) ++count, who = c;
        for (std::size_t k = 0; k < n; ++k)
            if (std::binary_search(s.observers.begin(), s.observers.end(), sp[k])) seen[k] += s.length;
        if (count == 1) alone[order_of(who)] += s.length;
    }
    const std::string crs = crs_name(f.crs);
    const std::string frame_text = !crs.empty() ? crs : f.geographic ? "longitude/latitude (WGS 84)" : "unnamed local frame (metres)";

    std::ostringstream os;
    os << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>scanplan: " << esc(in.title)
       << "</title>\n<style>\nbody{font-family:sans-serif;margin:1.5em;color:#222}table{border-collapse:collapse;margin:0.5em 0 1.5em}"
          "td,th{border:1px solid #bbb;padding:2px 8px;text-align:right}th{background:#eee}td.l,th.l{text-align:left}"
          "h2{margin-top:1.2em}.map svg{max-width:100%;height:auto}\n</style>\n</head>\n<body>\n"
       << "<h1>Survey plan: " << esc(in.title) << "</h1>\n";
    const auto& s = in.summary;
    auto sv = [&](const char* key, int digits) {
        return s.contains(key) && s[key].is_number() ? num(s[key].get<double>(), digits) : std::string("-");
    };
    os << "<table id=\"summary\">\n"
       << "<tr><th class=\"l\">scene</th><td class=\"l\">" << esc(in.scene_file) << "</td></tr>\n"
       << "<tr><th class=\"l\">coordinates</th><td class=\"l\">" << esc(frame_text) << "</td></tr>\n"
       << "<tr><th class=\"l\">status</th><td class=\"l\">" << esc(s.value("status", std::string())) << "</td></tr>\n"
       << "<tr><th class=\"l\">method</th><td class=\"l\">" << esc(std::string(scan::to_string(p.method))) << "</td></tr>\n"
       << "<tr><th class=\"l\">standpoints</th><td>" << n << " (lower bound " << num(std::ceil(p.bound_standpoints - 1e-6), 0)
       << ")</td></tr>\n"
       << "<tr><th class=\"l\">tour length</th><td>" << num(p.tour_length, 2) << " m, " << (p.closed_tour ? "closed" : "open")
       << " (lower bound " << num(p.bound_tour_length, 2) << " m)</td></tr>\n"
       << "<tr><th class=\"l\">optimal</th><td>" << (p.optimal ? "yes" : "no") << " (gap " << esc(sv("gap", 4)) << ")</td></tr>\n"
       << "<tr><th class=\"l\">uncoverable wall</th><td>" << num(g.uncoverable_length, 3) << " m</td></tr>\n"
       << "<tr><th class=\"l\">unobserved wall</th><td>" << esc(sv("unobserved_length", 4)) << " m, longest stretch "
       << esc(sv("longest_unobserved", 4)) << " m</td></tr>\n"
       << "<tr><th class=\"l\">solve time</th><td>" << num(p.time_s, 2) << " s</td></tr>\n</table>\n";
    os << "<h2>Map</h2>\n<div class=\"map\">\n" << inline_svg(p, g, in.title) << "</div>\n";
    os << "<h2>Route</h2>\n<table id=\"route\">\n<tr><th>#</th><th>candidate</th><th>x</th><th>y</th><th>leg [m]</th>"
          "<th>cumulative [m]</th><th class=\"l\">registered with</th><th>wall observed [m]</th><th>observed by it alone [m]</th></tr>\n";
    double cumulative = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const double leg = k == 0 ? 0.0 : leg_length(p, g, k - 1);
        cumulative += leg;
        const auto xy = scene_xy(f, io::detail::standpoint_position(p, g, k));
        const int digits = f.geographic ? 7 : 2;
        std::string l;
        std::vector<int> sorted = links[k];
        std::sort(sorted.begin(), sorted.end());
        for (int o : sorted) l += (l.empty() ? "" : ", ") + std::to_string(o);
        os << "<tr class=\"standpoint\"><td>" << (k + 1) << "</td><td>" << sp[k] << "</td><td>" << num(xy[0], digits) << "</td><td>"
           << num(xy[1], digits) << "</td><td>" << (k == 0 ? std::string("-") : num(leg, 2)) << "</td><td>" << num(cumulative, 2)
           << "</td><td class=\"l\">" << l << "</td><td>" << num(seen[k], 2) << "</td><td>" << num(alone[k], 2) << "</td></tr>\n";
    }
    if (p.closed_tour && n > 1) {
        const double leg = leg_length(p, g, n - 1);
        cumulative += leg;
        os << "<tr><td class=\"l\" colspan=\"4\">back to 1</td><td>" << num(leg, 2) << "</td><td>" << num(cumulative, 2)
           << "</td><td></td><td></td><td></td></tr>\n";
    }
    os << "</table>\n<h2>Parameters</h2>\n<table id=\"parameters\">\n";
    if (s.contains("parameters") && s["parameters"].is_object())
        for (const auto& [k, v] : s["parameters"].items())
            os << "<tr><th class=\"l\">" << esc(k) << "</th><td>" << esc(v.is_string() ? v.get<std::string>() : v.dump()) << "</td></tr>\n";
    os << "</table>\n<h2>Solver progress</h2>\n";
    if (in.progress.empty()) os << "<p>No branch-and-cut progress was logged (the plan was found without a search log).</p>\n";
    else
        os << "<p>Each branch-and-cut run of the solve (the standpoint count, then the tour) as its log shows it: the "
              "incumbent and the run's own bound over the seconds since the solve started. The lower bounds in the summary "
              "above may be stronger (a tour bound computed beside the search).</p>\n<div id=\"progress\">\n"
           << progress_svg(in.progress) << "</div>\n";
    os << "</body>\n</html>\n";
    const std::string text = os.str();
    io::detail::write_file_atomically(path, "report.write", [&](std::ostream& out) { out << text; });
}

} // namespace scanplan::cli
