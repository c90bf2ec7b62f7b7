# The refinement layer (scanplan::refine): off-grid standpoint refinement with
# NLopt over the geometry layer. Included from the top-level CMakeLists.txt.
find_package(NLopt REQUIRED)
scanplan_add_layer(refine DEPENDS scanplan_scan scanplan_geometry NLopt::nlopt)
