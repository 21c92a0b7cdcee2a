# Placeholder until the render module lands: an empty interface target so dependents configure.
add_library(polyskel_render INTERFACE)
add_library(polyskel::render ALIAS polyskel_render)
target_link_libraries(polyskel_render INTERFACE polyskel::core)
