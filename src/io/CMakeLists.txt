# Placeholder until the io module lands: an empty interface target so dependents configure.
add_library(polyskel_io INTERFACE)
add_library(polyskel::io ALIAS polyskel_io)
target_link_libraries(polyskel_io INTERFACE polyskel::core)
