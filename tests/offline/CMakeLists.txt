# Tests of the offline stages, one folder each.
add_subdirectory(preview)
add_subdirectory(markers)
add_subdirectory(pyramid)
add_subdirectory(crossparam)
add_subdirectory(contours)
add_subdirectory(shuffler)
