// PROJ behind cli/crs.hpp: CRS lookup (exists, projected) and the transform to WGS 84,
// in a translation unit of its own so that nothing else sees proj.h.
#include "crs.hpp"

#include <scanplan/core/error.hpp>

#include <proj.h>

#include <cctype>
#include <cmath>

namespace scanplan::cli {

namespace {

/// "urn:ogc:def:crs:EPSG::28992" or "EPSG:28992" -> 28992; 0 when neither.
long epsg_code(const std::string& v) {
    std::string upper;
    for (char c : v) upper += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    std::string digits;
    for (const char* prefix : {"URN:OGC:DEF:CRS:EPSG::", "EPSG:"})
        if (upper.rfind(prefix, 0) == 0) {
            digits = upper.substr(std::string(prefix).size());
            break;
        }
    if (digits.empty() || digits.size() > 9) return 0;
    for (char c : digits)
        if (!std::isdigit(static_cast<unsigned char>(c))) return 0;
    return std::stol(digits);
}

struct context {
    PJ_CONTEXT* ctx = proj_context_create();
    context() { proj_log_level(ctx, PJ_LOG_NONE); }
    ~context() { proj_context_destroy(ctx); }
};

} // namespace

std::string check_projected_crs(const std::string& name) {
    context c;
    PJ* crs = proj_create(c.ctx, name.c_str());
    if (!crs) return "PROJ knows no CRS '" + name + "'";
    const PJ_TYPE type = proj_get_type(crs);
    std::string why;
    if (type != PJ_TYPE_PROJECTED_CRS) {
        const char* what = proj_get_name(crs);
        why = "'" + name + "' (" + (what ? what : "?") + ") is not a projected CRS" +
              (type == PJ_TYPE_GEOGRAPHIC_2D_CRS || type == PJ_TYPE_GEOGRAPHIC_3D_CRS ? " (it is longitude/latitude)" : "");
    }
    proj_destroy(crs);
    return why;
}

nlohmann::json crs_member_from_flag(const std::string& flag, const std::string& value) {
    const long code = epsg_code(value);
    if (code <= 0) throw invalid_argument("cli.usage", "flag " + flag + " expects EPSG:N, got '" + value + "'");
    const std::string auth = "EPSG:" + std::to_string(code);
    if (auto why = check_projected_crs(auth); !why.empty()) throw invalid_argument("cli.usage", "flag " + flag + ": " + why);
    return {{"type", "name"}, {"properties", {{"name", "urn:ogc:def:crs:EPSG::" + std::to_string(code)}}}};
}

struct wgs84_transform::impl {
    context c;
    PJ* pj = nullptr;
    ~impl() {
        if (pj) proj_destroy(pj);
    }
};

wgs84_transform::wgs84_transform(const std::string& name) : impl_(std::make_unique<impl>()) {
    PJ* raw = proj_create_crs_to_crs(impl_->c.ctx, name.c_str(), "EPSG:4326", nullptr);
    if (!raw) throw invalid_argument("crs.transform", "PROJ has no transform from '" + name + "' to WGS 84");
    // Longitude first, whatever the axis order of EPSG:4326.
    impl_->pj = proj_normalize_for_visualization(impl_->c.ctx, raw);
    proj_destroy(raw);
    if (!impl_->pj) throw invalid_argument("crs.transform", "PROJ cannot order the axes of the transform from '" + name + "'");
}

wgs84_transform::~wgs84_transform() = default;

std::array<double, 2> wgs84_transform::operator()(double x, double y) const {
    const PJ_COORD out = proj_trans(impl_->pj, PJ_FWD, proj_coord(x, y, 0, 0));
    if (!std::isfinite(out.xy.x) || !std::isfinite(out.xy.y))
        throw invalid_argument("crs.transform", "PROJ cannot transform (" + std::to_string(x) + ", " + std::to_string(y) + ") to WGS 84");
    return {out.xy.x, out.xy.y};
}

} // namespace scanplan::cli
