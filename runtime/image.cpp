// PNG writing and image reading through Debian's libstb (implementations live in libstb.so).
#include "runtime/image.h"

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "core/atomic_file.h"
#include "core/error.h"

namespace boneless::runtime {
namespace {

void append_bytes(void* context, void* data, int size) {
  auto* out = static_cast<std::string*>(context);
  out->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
}

}  // namespace

void write_png(const RgbaImage& image, const std::filesystem::path& path) {
  if (image.empty() || image.pixels.size() != std::size_t(image.width) * image.height * 4)
    throw InputError(path.string(), "", "image to write is empty or its pixel array has the wrong size");
  std::string bytes;
  const int ok = stbi_write_png_to_func(&append_bytes, &bytes, static_cast<int>(image.width),
                                        static_cast<int>(image.height), 4, image.pixels.data(),
                                        static_cast<int>(image.width * 4));
  if (!ok || bytes.empty()) throw InputError(path.string(), "", "PNG encoding failed");
  write_file_atomically(path, bytes);
}

RgbaImage decode_image(const std::uint8_t* data, std::size_t size, const std::string& name) {
  int w = 0, h = 0, channels = 0;
  if (size > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw InputError(name, "", "image file too large");
  stbi_uc* pixels = stbi_load_from_memory(data, static_cast<int>(size), &w, &h, &channels, 4);
  if (!pixels) throw InputError(name, "", std::string("cannot decode image: ") + stbi_failure_reason());
  RgbaImage image;
  image.width = static_cast<std::uint32_t>(w);
  image.height = static_cast<std::uint32_t>(h);
  image.pixels.assign(pixels, pixels + std::size_t(w) * h * 4);
  stbi_image_free(pixels);
  return image;
}

RgbaImage read_image(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open image file");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) throw InputError(path.string(), "", "image file is empty");
  return decode_image(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), path.string());
}

}  // namespace boneless::runtime
