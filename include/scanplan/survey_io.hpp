// Umbrella header of the survey_io layer: the survey's files (scenes, footprints
// from GeoJSON and OSM, AGPLIB polygons, plans as GeoJSON and SVG), above scan and geometry.
#pragma once

#include "survey_io/agplib.hpp"
#include "survey_io/footprints.hpp"
#include "survey_io/plan_svg.hpp"
#include "survey_io/plan_writer.hpp"
#include "survey_io/scene.hpp"
#include "survey_io/scene_svg.hpp"
