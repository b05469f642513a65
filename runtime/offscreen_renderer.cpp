// The offscreen target: one colour image and one host-visible readback buffer per frame in
// flight; a frame is copied to its readback buffer in its own command buffer (every frame with
// options.readback, else only after capture_next_frame()).
#include <cstring>

#include "runtime/internal/renderer_base.h"

namespace boneless::runtime {
namespace {

constexpr VkFormat kColorFormat = VK_FORMAT_R8G8B8A8_UNORM;

class OffscreenRenderer final : public RendererBase {
 public:
  OffscreenRenderer(std::uint32_t width, std::uint32_t height, const RendererOptions& options)
      : RendererBase(options) {
    ContextOptions co;
    co.validation = options.validation || options.synchronization_validation;
    co.synchronization_validation = options.synchronization_validation;
    auto ctx = std::make_unique<VkContext>(co);
    ctx->pick_device(VK_NULL_HANDLE);
    init(std::move(ctx), kColorFormat, {width, height});
    create_targets();
  }

  ~OffscreenRenderer() override {
    finish();
    destroy_targets();
    destroy_base();
  }

  RgbaImage read_pixels() override {
    RgbaImage image;
    if (last_slot_ < 0 || !copied_[last_slot_]) return image;
    vk_check(vkWaitForFences(device(), 1, &fences_[last_slot_], VK_TRUE, UINT64_MAX), "vkWaitForFences");
    image.width = extent_.width;
    image.height = extent_.height;
    image.pixels.resize(std::size_t(extent_.width) * extent_.height * 4);
    std::memcpy(image.pixels.data(), readback_[last_slot_].mapped, image.pixels.size());
    return image;
  }

  void capture_next_frame() override { capture_requested_ = true; }

  void resize(std::uint32_t width, std::uint32_t height) override {
    if (width == 0 || height == 0) throw std::invalid_argument("Renderer::resize: zero size");
    finish();
    destroy_targets();
    extent_ = {width, height};
    create_depth_images();
    create_targets();
    last_slot_ = -1;
  }

 protected:
  std::optional<TargetImage> acquire(int slot) override { return TargetImage{colors_[slot].image, colors_[slot].view}; }

  void begin_target(VkCommandBuffer cmd, int slot, const TargetImage& image) override {
    transition(cmd, image.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
               VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT, 0,
               VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  }

  void end_target(VkCommandBuffer cmd, int slot, const TargetImage& image) override {
    copied_[slot] = options_.readback || capture_requested_;
    capture_requested_ = false;
    if (!copied_[slot]) return;  // the image is simply rendered again next time
    copy_color_image_to_host(cmd, image.image, extent_, readback_[slot].buffer);
  }

 private:
  void create_targets() {
    for (int i = 0; i < kFramesInFlight; ++i) {
      colors_[i] = ctx().create_image(extent_, kColorFormat,
                                      VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
      readback_[i] = ctx().create_buffer(VkDeviceSize(extent_.width) * extent_.height * 4,
                                         VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, true);
    }
  }
  void destroy_targets() {
    for (int i = 0; i < kFramesInFlight; ++i) {
      ctx().destroy(colors_[i]);
      ctx().destroy(readback_[i]);
    }
  }

  std::array<Image, kFramesInFlight> colors_{};
  std::array<Buffer, kFramesInFlight> readback_{};
  std::array<bool, kFramesInFlight> copied_{};
  bool capture_requested_ = false;
};

}  // namespace

std::unique_ptr<Renderer> make_offscreen_renderer(std::uint32_t width, std::uint32_t height,
                                                  const RendererOptions& options) {
  return std::make_unique<OffscreenRenderer>(width, height, options);
}

}  // namespace boneless::runtime
