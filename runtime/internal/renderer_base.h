// Shared machinery of both render targets: pipelines, mesh buffers, per-frame-in-flight
// resources and the draw() sequence. Targets (offscreen_renderer.cpp, window_renderer.cpp)
// supply the colour image of each frame and what happens after rendering (copy / present).
#pragma once

#include <array>
#include <chrono>
#include <memory>
#include <optional>

#include "core/thread_pool.h"
#include "runtime/internal/contact_shadow.h"
#include "runtime/normals.h"
#include "runtime/renderer.h"
#include "runtime/internal/vk_context.h"

namespace boneless::runtime {

constexpr int kFramesInFlight = 2;

// std140 mirror of `Frame` in shaders/common.glsl.
struct FrameUniforms {
  float view_proj[16];
  float camera_pos[4], light_dir[4], base_color[4], material[4], ground[4], shadow_grid[4], viewport[4],
      ground_color[4], background[4];
  float occlusion[kShadowGrid * kShadowGrid];
};

struct TargetImage {
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  std::uint32_t index = 0;  // swapchain image index (window)
};

class RendererBase : public Renderer {
 public:
  void set_mesh(std::size_t vertex_count, std::span<const Tri> triangles, std::span<const Vec2f> uvs,
                const RgbaImage& texture) override;
  void set_ground_height(float y) override { ground_y_ = y; }
  FrameTimings draw(std::span<const Vec3f> positions, std::span<const Vec3f> markers, const Camera& camera) override;
  void set_overlay_text(const std::string& text) override { overlay_text_ = text; }
  void present_not_before(std::chrono::steady_clock::time_point time) override { present_time_ = time; }
  void finish() override;
  std::uint32_t width() const override { return extent_.width; }
  std::uint32_t height() const override { return extent_.height; }
  RendererOptions& options() override { return options_; }
  bool wireframe_supported() const override { return ctx_->wireframe_supported(); }
  std::string device_name() const override { return ctx_->device_name(); }
  std::uint64_t validation_errors() const override { return ctx_->validation_errors(); }
  std::uint64_t validation_warnings() const override { return ctx_->validation_warnings(); }

 protected:
  explicit RendererBase(const RendererOptions& options);
  ~RendererBase() override;
  // Called by the target's constructor once the context and colour format are known.
  void init(std::unique_ptr<VkContext> ctx, VkFormat color_format, VkExtent2D extent);
  void destroy_base();  // idempotent; also safe after a partial init()
  bool initialized() const { return ctx_ != nullptr; }
  // (Re)creates the per-frame depth images for extent_.
  void create_depth_images();

  // Target hooks. acquire: the image to render into this frame (nullopt: skip the frame);
  // called after the slot's fence wait. wait_semaphore: what the submit waits on (or null).
  virtual std::optional<TargetImage> acquire(int slot) = 0;
  virtual VkSemaphore wait_semaphore(int slot) { return VK_NULL_HANDLE; }
  virtual VkSemaphore signal_semaphore(const TargetImage& image) { return VK_NULL_HANDLE; }
  // Records the transition of the target image into COLOR_ATTACHMENT_OPTIMAL.
  virtual void begin_target(VkCommandBuffer cmd, int slot, const TargetImage& image) = 0;
  // Records what follows rendering (copy for readback, transition to present).
  virtual void end_target(VkCommandBuffer cmd, int slot, const TargetImage& image) = 0;
  // After the submit (present for the window).
  virtual void after_submit(int slot, const TargetImage& image) {}

  // Sleeps until the time given to present_not_before() (once per draw; later calls return at
  // once). Targets call it just before the frame reaches the screen; draw() calls it last.
  void wait_for_present_time();

  VkContext& ctx() { return *ctx_; }
  VkDevice device() const { return ctx_->device(); }

  RendererOptions options_;
  VkExtent2D extent_{0, 0};
  VkFormat color_format_ = VK_FORMAT_UNDEFINED;
  int slot_ = 0;          // frame-in-flight slot of the next draw
  int last_slot_ = -1;    // slot of the last submitted frame
  std::array<VkFence, kFramesInFlight> fences_{};

 private:
  struct FrameResources {
    VkCommandPool pool = VK_NULL_HANDLE;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    Buffer vertices, uniforms, markers, overlay;
    Image depth;
    VkDescriptorSet graphics_set = VK_NULL_HANDLE, compute_set = VK_NULL_HANDLE;
  };
  void create_pipelines();
  void create_static_resources();
  void upload_texture(const RgbaImage& texture);
  void write_descriptor_sets();
  void ensure_host_buffer(Buffer& b, VkDeviceSize size, VkBufferUsageFlags usage);
  Buffer upload_device_buffer(const void* data, VkDeviceSize size, VkBufferUsageFlags usage);
  void fill_uniforms(FrameUniforms& u, std::span<const Vec3f> positions, const BoundingBox& box,
                     const Camera& camera);
  // The character's pipeline this frame: back faces culled when the mesh is closed and the
  // camera outside its box (options.cull_closed), else none culled.
  VkPipeline choose_mesh_pipeline(std::span<const Vec3f> positions, const BoundingBox& box, const Camera& camera);
  void record(VkCommandBuffer cmd, int slot, const TargetImage& target, VkPipeline mesh_pipeline,
              std::size_t marker_count, std::size_t overlay_vertices);

  std::unique_ptr<VkContext> ctx_;
  std::unique_ptr<ThreadPool> pool_;
  std::array<FrameResources, kFramesInFlight> frames_{};
  VkDescriptorSetLayout graphics_layout_ = VK_NULL_HANDLE, compute_layout_ = VK_NULL_HANDLE;
  VkDescriptorPool descriptor_pool_ = VK_NULL_HANDLE;
  VkPipelineLayout graphics_pipeline_layout_ = VK_NULL_HANDLE, compute_pipeline_layout_ = VK_NULL_HANDLE;
  VkPipeline mesh_pipeline_ = VK_NULL_HANDLE, wire_pipeline_ = VK_NULL_HANDLE, ground_pipeline_ = VK_NULL_HANDLE,
             shadow_pipeline_ = VK_NULL_HANDLE, marker_pipeline_ = VK_NULL_HANDLE, overlay_pipeline_ = VK_NULL_HANDLE,
             normals_pipeline_ = VK_NULL_HANDLE;
  // The mesh pipeline with back faces culled: front faces counter-clockwise / clockwise.
  VkPipeline mesh_cull_pipeline_ = VK_NULL_HANDLE, mesh_cull_cw_pipeline_ = VK_NULL_HANDLE;
  VkSampler sampler_ = VK_NULL_HANDLE;
  Image texture_;
  bool has_texture_ = false;
  Buffer indices_, uvs_, adjacency_;
  std::size_t vertex_count_ = 0, index_count_ = 0;
  bool closed_ = false;  // closed_and_oriented(triangles), or welded at the first draw
  int winding_ = 0;      // 1 closed outward, -1 closed inside out, 2 open or no volume, 0 not known yet
  VertexNormals normals_;
  std::optional<float> ground_y_;
  float ground_half_extent_ = 0, shadow_falloff_ = 0;
  std::string overlay_text_;
  std::optional<std::chrono::steady_clock::time_point> present_time_;
  double present_wait_ms_ = 0;
};

}  // namespace boneless::runtime
