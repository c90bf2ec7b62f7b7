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
    /// [m] floor overlap A_pq: a point of one V(p)'s boundary closer than this
    /// to another V(q)'s boundary lies on it (a wall both see bounds the
    /// intersection once).
    double floor_boundary = 1e-7;
    /// relative tolerance of double-precision prefilters before exact predicates.
    double filter = 1e-9;
};

} // namespace scanplan::geometry
