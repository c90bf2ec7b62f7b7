// Tolerances of the geometry layer: the only place where its length and
// resolution thresholds live (no literal epsilons in the algorithms).
#pragma once

namespace scanplan::geometry {

struct geometry_tolerances {
    /// [m] critical points closer than this along a wall are one point, and
    /// wall pieces shorter than this are dropped as measure-zero.
    double length = 1e-7;
    /// relative slack on the clearance of routing nodes and edges: a route
    /// keeps at least clearance * (1 - clearance_slack) from every wall.
    double clearance_slack = 1e-9;
    /// [m] corner nodes of the routing graph are pushed out to
    /// clearance * (1 + corner_push) so that they lie strictly in the routable region.
    double corner_push = 1e-6;
    /// [m] largest height of the horizontal bands that integrate floor areas
    /// (A_pq): exact x-spans on each band's centre line, band cuts at every
    /// wall vertex and candidate row.
    double floor_band = 0.1;
    /// [m] cell size of the floor raster of the floor faces.
    double floor_cell = 0.25;
    /// relative tolerance of double-precision prefilters before exact predicates.
    double filter = 1e-9;
};

} // namespace scanplan::geometry
