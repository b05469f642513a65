// Renderer::create: picks the target implementation (offscreen_renderer.cpp / window_renderer.cpp).
#include "runtime/renderer.h"

#include <stdexcept>

namespace boneless::runtime {

std::unique_ptr<Renderer> make_offscreen_renderer(std::uint32_t width, std::uint32_t height,
                                                  const RendererOptions& options);
std::unique_ptr<Renderer> make_window_renderer(std::uint32_t width, std::uint32_t height,
                                               const RendererOptions& options);

std::unique_ptr<Renderer> Renderer::create(RenderTarget target, std::uint32_t width, std::uint32_t height,
                                           const RendererOptions& options) {
  if (width == 0 || height == 0 || width > 16384 || height > 16384)
    throw std::invalid_argument("renderer size must be between 1x1 and 16384x16384");
  if (target == RenderTarget::kWindow) return make_window_renderer(width, height, options);
  return make_offscreen_renderer(width, height, options);
}

}  // namespace boneless::runtime
