# boneless::contours: contour fitting (dissertation chapter 8): camera and contour files,
# silhouette extraction, HMM correspondence, the match-and-deform loop, benchmark scores.
add_library(boneless_contours STATIC
  camera.cpp
  contours_io.cpp
  correspondence.cpp
  deformer.cpp
  fit.cpp
  overlay.cpp
  pose_case.cpp
  scoring.cpp
  silhouette.cpp
  viterbi.cpp)
add_library(boneless::contours ALIAS boneless_contours)
target_include_directories(boneless_contours PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(boneless_contours PUBLIC boneless::core boneless::solver boneless::preview
  nlohmann_json::nlohmann_json)
