# Offline asset stages, one folder each (DESIGN.md): they depend on core, meshio, assets and
# solver, and draw their --png pictures through preview/.
add_subdirectory(preview)
add_subdirectory(markers)
add_subdirectory(pyramid)
add_subdirectory(crossparam)
add_subdirectory(contours)
add_subdirectory(shuffler)
