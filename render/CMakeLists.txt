# Placeholder until the renderer lands: an empty library so the program links.
add_library(cddr_render INTERFACE)
