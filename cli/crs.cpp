// PROJ behind cli/crs.hpp: CRS lookup (exists, projected) and the transform to WGS 84,
// in a translation unit of its own so that nothing else sees proj.h. PROJ (and the
// forty libraries it pulls in) is loaded on first use, so commands without a CRS start fast.
#include "crs.hpp"

#include <scanplan/core/error.hpp>

#include <proj.h>

#include <dlfcn.h>

#include <cctype>
#include <cmath>
#include <string>
#include <type_traits>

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

/// The PROJ functions the CLI calls, from the library the build found
/// (SCANPLAN_PROJ_LIBRARY, its soname), opened by the first command that needs a CRS.
struct proj_api {
    decltype(&::proj_context_create) context_create = nullptr;
    decltype(&::proj_context_destroy) context_destroy = nullptr;
    decltype(&::proj_log_level) log_level = nullptr;
    decltype(&::proj_create) create = nullptr;
    decltype(&::proj_create_crs_to_crs) create_crs_to_crs = nullptr;
    decltype(&::proj_normalize_for_visualization) normalize_for_visualization = nullptr;
    decltype(&::proj_destroy) destroy = nullptr;
    decltype(&::proj_get_type) get_type = nullptr;
    decltype(&::proj_get_name) get_name = nullptr;
    decltype(&::proj_trans) trans = nullptr;

    /// Throws scanplan::invalid_argument("crs.proj") when the library or a function is missing.
    static const proj_api& get() {
        static const proj_api api = load();
        return api;
    }

private:
    static proj_api load() {
        void* lib = dlopen(SCANPLAN_PROJ_LIBRARY, RTLD_NOW | RTLD_LOCAL);
        if (!lib) {
            const char* why = dlerror();
            throw invalid_argument("crs.proj", std::string("cannot load PROJ (" SCANPLAN_PROJ_LIBRARY "): ") + (why ? why : "?"));
        }
        proj_api a;
        auto bind = [lib](auto& fn, const char* name) {
            fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(lib, name));
            if (!fn) throw invalid_argument("crs.proj", std::string("PROJ (" SCANPLAN_PROJ_LIBRARY ") has no ") + name);
        };
        bind(a.context_create, "proj_context_create");
        bind(a.context_destroy, "proj_context_destroy");
        bind(a.log_level, "proj_log_level");
        bind(a.create, "proj_create");
        bind(a.create_crs_to_crs, "proj_create_crs_to_crs");
        bind(a.normalize_for_visualization, "proj_normalize_for_visualization");
        bind(a.destroy, "proj_destroy");
        bind(a.get_type, "proj_get_type");
        bind(a.get_name, "proj_get_name");
        bind(a.trans, "proj_trans");
        return a; // the library stays loaded for the life of the process
    }
};

struct context {
    const proj_api& api = proj_api::get();
    PJ_CONTEXT* ctx = api.context_create();
    context() { api.log_level(ctx, PJ_LOG_NONE); }
    ~context() { api.context_destroy(ctx); }
};

} // namespace

std::string check_projected_crs(const std::string& name) {
    context c;
    PJ* crs = c.api.create(c.ctx, name.c_str());
    if (!crs) return "PROJ knows no CRS '" + name + "'";
    const PJ_TYPE type = c.api.get_type(crs);
    std::string why;
    if (type != PJ_TYPE_PROJECTED_CRS) {
        const char* what = c.api.get_name(crs);
        why = "'" + name + "' (" + (what ? what : "?") + ") is not a projected CRS" +
              (type == PJ_TYPE_GEOGRAPHIC_2D_CRS || type == PJ_TYPE_GEOGRAPHIC_3D_CRS ? " (it is longitude/latitude)" : "");
    }
    c.api.destroy(crs);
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
        if (pj) c.api.destroy(pj);
    }
};

wgs84_transform::wgs84_transform(const std::string& name) : impl_(std::make_unique<impl>()) {
    const proj_api& api = impl_->c.api;
    PJ* raw = api.create_crs_to_crs(impl_->c.ctx, name.c_str(), "EPSG:4326", nullptr);
    if (!raw) throw invalid_argument("crs.transform", "PROJ has no transform from '" + name + "' to WGS 84");
    // Longitude first, whatever the axis order of EPSG:4326.
    impl_->pj = api.normalize_for_visualization(impl_->c.ctx, raw);
    api.destroy(raw);
    if (!impl_->pj) throw invalid_argument("crs.transform", "PROJ cannot order the axes of the transform from '" + name + "'");
}

wgs84_transform::~wgs84_transform() = default;

std::array<double, 2> wgs84_transform::operator()(double x, double y) const {
    PJ_COORD in{};
    in.xyzt = {x, y, 0.0, 0.0};
    const PJ_COORD out = impl_->c.api.trans(impl_->pj, PJ_FWD, in);
    if (!std::isfinite(out.xy.x) || !std::isfinite(out.xy.y))
        throw invalid_argument("crs.transform", "PROJ cannot transform (" + std::to_string(x) + ", " + std::to_string(y) + ") to WGS 84");
    return {out.xy.x, out.xy.y};
}

} // namespace scanplan::cli
