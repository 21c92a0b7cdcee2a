# Placeholder until the polycut module lands: an empty interface target so dependents configure.
add_library(polyskel_polycut INTERFACE)
add_library(polyskel::polycut ALIAS polyskel_polycut)
target_link_libraries(polyskel_polycut INTERFACE polyskel::core)
