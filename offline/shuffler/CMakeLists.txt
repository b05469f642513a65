# boneless::shuffler: Shuffler (dissertation chapter 7): segmentation into nearly convex parts
# (convex hull, convexity error, the growing loop, merging), the Princeton Segmentation
# Benchmark's .seg files and scores. Depends on core only.
add_library(boneless_shuffler STATIC
  convex_hull.cpp
  convexity.cpp
  face_graph.cpp
  growing_part.cpp
  grow_loop.cpp
  merge.cpp
  refine.cpp
  seg_file.cpp
  seg_scores.cpp
  segment.cpp
  units.cpp)
add_library(boneless::shuffler ALIAS boneless_shuffler)
target_include_directories(boneless_shuffler PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(boneless_shuffler PUBLIC boneless::core)
