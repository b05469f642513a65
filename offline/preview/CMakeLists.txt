# boneless::preview: the software rasteriser (orthographic, flat shaded, z-buffered) and PNG
# writing that every offline stage's --png picture uses.
find_library(BONELESS_STB_LIBRARY NAMES stb REQUIRED)  # Debian libstb-dev: stb_image_write
add_library(boneless_preview STATIC preview.cpp)
add_library(boneless::preview ALIAS boneless_preview)
target_include_directories(boneless_preview PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(boneless_preview PUBLIC boneless::core PRIVATE ${BONELESS_STB_LIBRARY})
