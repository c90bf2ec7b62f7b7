// Umbrella header of the geometry layer (CGAL): scene polygon, candidate grid,
// visibility, coverage segments, overlaps, registrability and geodesic routes.
#pragma once

#include "geometry/candidate_grid.hpp"
#include "geometry/compute_scene_geometry.hpp"
#include "geometry/coverage_segments.hpp"
#include "geometry/coverage_tolerance.hpp"
#include "geometry/feasible_parameters.hpp"
#include "geometry/floor_faces.hpp"
#include "geometry/geometry_tolerances.hpp"
#include "geometry/kernel.hpp"
#include "geometry/overlaps.hpp"
#include "geometry/point.hpp"
#include "geometry/registrability.hpp"
#include "geometry/routing.hpp"
#include "geometry/scene_description.hpp"
#include "geometry/scene_geometry.hpp"
#include "geometry/scene_parameters.hpp"
#include "geometry/scene_region.hpp"
#include "geometry/visibility.hpp"
