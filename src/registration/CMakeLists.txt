# Placeholder until the registration module lands: an empty interface target so dependents configure.
add_library(polyskel_registration INTERFACE)
add_library(polyskel::registration ALIAS polyskel_registration)
target_link_libraries(polyskel_registration INTERFACE polyskel::core)
