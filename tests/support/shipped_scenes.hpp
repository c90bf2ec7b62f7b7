// Test support (geometry tests): the scenes shipped in tests/data/scenes, read
// by the scene reader and, when asked for, with their computed geometry.
#pragma once

#include "known_answers.hpp"

#include <scanplan/geometry/compute_scene_geometry.hpp>
#include <scanplan/survey_io/scene.hpp>

#include <string>

namespace scanplan::test {

/// tests/data/scenes/<name>.geojson as a scene description (local frame).
inline geometry::scene_description shipped_scene(const std::string& name) {
    return io::read_scene(data_path("scenes/" + name + ".geojson")).description;
}

/// Its geometry with the default options.
inline geometry::scene_geometry shipped_geometry(const std::string& name) {
    return geometry::compute_scene_geometry(shipped_scene(name));
}

} // namespace scanplan::test
