// The Vulkan instance, device and queue the renderer runs on, plus small buffer/image helpers.
// Internal to runtime/ (public headers never include Vulkan). Requires Vulkan 1.3 with
// dynamic rendering and synchronization2; picks a discrete GPU over integrated over CPU.
#pragma once

#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace boneless::runtime {

// Throws std::runtime_error("<what>: <VkResult name>") when result is an error.
void vk_check(VkResult result, const char* what);
const char* vk_result_name(VkResult result);

struct Buffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  void* mapped = nullptr;  // non-null for host-visible buffers (persistently mapped)
  VkDeviceSize size = 0;
};

struct Image {
  VkImage image = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkExtent2D extent{0, 0};
};

struct ContextOptions {
  bool validation = false;              // enable VK_LAYER_KHRONOS_validation + counting messenger
  bool synchronization_validation = false;
  std::vector<const char*> instance_extensions;  // e.g. from glfwGetRequiredInstanceExtensions
  bool need_swapchain = false;
};

class VkContext {
 public:
  // Throws std::runtime_error naming the fix (apt-get install mesa-vulkan-drivers) when there is
  // no Vulkan loader/driver or no device supporting Vulkan 1.3.
  explicit VkContext(const ContextOptions& options);
  ~VkContext();
  VkContext(const VkContext&) = delete;
  VkContext& operator=(const VkContext&) = delete;

  // After the surface exists (window path): picks the device that can present to it. Must be
  // called exactly once, before any other use; surface may be VK_NULL_HANDLE (offscreen).
  void pick_device(VkSurfaceKHR surface);

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical() const { return physical_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  std::uint32_t queue_family() const { return family_; }
  bool wireframe_supported() const { return fill_mode_non_solid_; }
  const std::string& device_name() const { return device_name_; }

  std::uint64_t validation_errors() const { return errors_.load(); }
  std::uint64_t validation_warnings() const { return warnings_.load(); }

  // Buffer in host-visible memory (mapped) when host_visible, else device-local. readback:
  // prefer host-cached memory (the CPU reads it).
  Buffer create_buffer(VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible, bool readback = false);
  void destroy(Buffer& b);
  // 2D image with one mip level and a view (aspect from the format).
  Image create_image(VkExtent2D extent, VkFormat format, VkImageUsageFlags usage);
  void destroy(Image& image);

  // Records with `record` into a one-time command buffer, submits and waits.
  template <typename F>
  void submit_now(F&& record);

 private:
  std::uint32_t memory_type(std::uint32_t bits, VkMemoryPropertyFlags wanted) const;
  bool has_memory_type(std::uint32_t bits, VkMemoryPropertyFlags wanted) const;
  static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT types,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data, void* self);
  VkCommandBuffer begin_one_time();
  void end_one_time(VkCommandBuffer cmd);

  ContextOptions options_;
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  VkCommandPool one_time_pool_ = VK_NULL_HANDLE;
  std::uint32_t family_ = 0;
  bool fill_mode_non_solid_ = false;
  std::string device_name_;
  VkPhysicalDeviceMemoryProperties memory_{};
  std::atomic<std::uint64_t> errors_{0}, warnings_{0};
};

template <typename F>
void VkContext::submit_now(F&& record) {
  VkCommandBuffer cmd = begin_one_time();
  record(cmd);
  end_one_time(cmd);
}

// A synchronization2 image layout transition over the whole image (colour or depth aspect).
void transition(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage,
                VkAccessFlags2 dst_access);

// Records the copy of a colour image (COLOR_ATTACHMENT_OPTIMAL, left in TRANSFER_SRC_OPTIMAL)
// into a host-visible buffer of extent.width * extent.height * 4 bytes, made visible to host reads.
void copy_color_image_to_host(VkCommandBuffer cmd, VkImage image, VkExtent2D extent, VkBuffer buffer);

}  // namespace boneless::runtime
