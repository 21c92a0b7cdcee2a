# Placeholder until the skeleton module lands: an empty interface target so dependents configure.
add_library(polyskel_skeleton INTERFACE)
add_library(polyskel::skeleton ALIAS polyskel_skeleton)
target_link_libraries(polyskel_skeleton INTERFACE polyskel::core)
