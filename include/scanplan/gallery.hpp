// Umbrella header of the gallery layer: the art-gallery model (fewest guards
// that see a polygon with holes, exact; needs CGAL through geometry/).
#pragma once

#include "gallery/art_gallery.hpp"
