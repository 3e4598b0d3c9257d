# irk::geometry: proximity for VPCM (FCL, libccd, OctoMap, assimp). The target exists so that apps
# and tests can link it today; its sources arrive with the geometry issue, and it joins the exported
# package (irk::geometry) then.
add_library(irk_geometry INTERFACE)
add_library(irk::geometry ALIAS irk_geometry)
target_link_libraries(irk_geometry INTERFACE irk::irk)
