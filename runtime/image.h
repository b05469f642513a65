// RGBA8 images in host memory, and PNG files (stb_image / stb_image_write).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace boneless::runtime {

struct RgbaImage {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // width * height * 4 bytes, rows top to bottom

  bool empty() const { return width == 0 || height == 0; }
  const std::uint8_t* at(std::uint32_t x, std::uint32_t y) const { return &pixels[(std::size_t(y) * width + x) * 4]; }
};

// Writes a PNG through core/atomic_file.h (never a partial file). Throws InputError naming the
// path if the image is empty/inconsistent or writing fails.
void write_png(const RgbaImage& image, const std::filesystem::path& path);

// Reads PNG/JPEG/... (anything stb_image reads) as RGBA8. Throws InputError naming the file.
RgbaImage read_image(const std::filesystem::path& path);

// Decodes an image file already in memory (e.g. a glTF buffer view); `name` is for messages.
RgbaImage decode_image(const std::uint8_t* data, std::size_t size, const std::string& name);

}  // namespace boneless::runtime
