# The geometry layer (scanplan::geometry): CGAL scene geometry and the scene
# reader. Included from the top-level CMakeLists.txt after the other layers.
find_package(CGAL REQUIRED)
find_package(Boost REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
scanplan_add_layer(geometry DEPENDS scanplan_core Eigen3::Eigen CGAL::CGAL nlohmann_json::nlohmann_json Boost::headers)
