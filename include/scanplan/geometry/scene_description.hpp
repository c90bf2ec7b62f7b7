// The scene as the geometry layer takes it: boundary, obstacles, restricted
// areas and fixed standpoints in a local metric frame, plus parameters.
#pragma once

#include "point.hpp"
#include "scene_parameters.hpp"

#include <string>
#include <vector>

namespace scanplan::geometry {

/// One input polygon and where it came from (feature index in the file, -1 if none).
struct scene_polygon_input {
    polygon shape;
    bool observe = true;
    int feature = -1;
};

struct scene_description {
    std::string name;
    scene_polygon_input boundary;                 ///< outer ring of P; its holes act as obstacles
    std::vector<scene_polygon_input> obstacles;   ///< holes of P (merged where they overlap)
    std::vector<scene_polygon_input> restricted;  ///< no standpoint, no travel; never observed
    std::vector<point> fixed;                     ///< standpoints every plan must contain
    std::vector<int> fixed_features;              ///< feature index of each fixed point
    scene_parameters parameters;
};

} // namespace scanplan::geometry
