// The window target: a GLFW window with a Vulkan swapchain. Handles resize and minimise,
// recreates out-of-date / suboptimal swapchains, vsync on = FIFO, off = MAILBOX else IMMEDIATE.
// One acquire semaphore per frame in flight, one render-finished semaphore per swapchain image.
//
// Present through MIT-SHM (options.present, auto on a CPU device with an X server lacking DRI3,
// e.g. lavapipe under Xvfb): Mesa's X11 WSI then has no shared-memory path and sends every frame
// as an XPutImage request through the socket (3.7 MB at 1280x720: about 8 ms of kernel copies in
// the client and 20+ ms in the X server per frame, measured). Instead each frame is rendered into
// an image of ours, copied into a host-visible buffer in the same submission, and after its fence
// written into a shared-memory XImage that XShmPutImage hands to the server without a copy
// through the socket. The frame is on screen when draw() returns (no extra latency).
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "runtime/internal/renderer_base.h"

// X11 last: its macros (Success, None, Status ...) clash with Eigen's names.
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <X11/extensions/XShm.h>
#include <sys/ipc.h>
#include <sys/shm.h>

// From <GLFW/glfw3native.h>, declared here: with GLFW_EXPOSE_NATIVE_X11 that header also
// includes Xrandr.h, which Debian's libglfw3-dev does not pull in.
extern "C" Display* glfwGetX11Display(void);
extern "C" Window glfwGetX11Window(GLFWwindow* window);

namespace boneless::runtime {
namespace {

bool g_x_error = false;
int record_x_error(Display*, XErrorEvent*) {
  g_x_error = true;
  return 0;
}

class WindowRenderer final : public RendererBase {
 public:
  WindowRenderer(std::uint32_t width, std::uint32_t height, const RendererOptions& options) : RendererBase(options) {
    std::unique_ptr<VkContext> ctx;
    try {
      open(width, height, options, ctx);
    } catch (...) {
      release(ctx.get());  // the destructor does not run for a constructor that throws
      throw;
    }
  }

  ~WindowRenderer() override { release(nullptr); }

 private:
  void open(std::uint32_t width, std::uint32_t height, const RendererOptions& options, std::unique_ptr<VkContext>& ctx) {
    if (!glfwInit())
      throw std::runtime_error(
          "cannot open a window: no display (set DISPLAY, run under xvfb-run, or use `boneless render` for video)");
    glfw_ = true;
    if (!glfwVulkanSupported())
      throw std::runtime_error(
          "no Vulkan loader/driver for the window: install one (on Debian/Ubuntu: apt-get install mesa-vulkan-drivers)");
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    window_ = glfwCreateWindow(static_cast<int>(width), static_cast<int>(height), options.title.c_str(), nullptr, nullptr);
    if (!window_) throw std::runtime_error("cannot create a GLFW window (is a display available?)");
    glfwSetWindowUserPointer(window_, this);
    glfwSetFramebufferSizeCallback(window_, [](GLFWwindow* w, int, int) { self(w)->resized_ = true; });
    glfwSetKeyCallback(window_, &WindowRenderer::on_key);
    glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int) {
      auto* r = self(w);
      if (button >= 0 && button < 3) r->buttons_[button] = action == GLFW_PRESS;
      glfwGetCursorPos(w, &r->cursor_x_, &r->cursor_y_);
    });
    glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) {
      auto* r = self(w);
      const float dx = static_cast<float>(x - r->cursor_x_), dy = static_cast<float>(y - r->cursor_y_);
      if (r->buttons_[GLFW_MOUSE_BUTTON_LEFT]) r->orbit_dx_ += dx, r->orbit_dy_ += dy;
      if (r->buttons_[GLFW_MOUSE_BUTTON_RIGHT] || r->buttons_[GLFW_MOUSE_BUTTON_MIDDLE]) r->pan_dx_ += dx, r->pan_dy_ += dy;
      r->cursor_x_ = x, r->cursor_y_ = y;
    });
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double dy) { self(w)->scroll_ += static_cast<float>(dy); });

    std::uint32_t n = 0;
    const char** exts = glfwGetRequiredInstanceExtensions(&n);
    if (!exts) throw std::runtime_error("GLFW found no Vulkan surface extension for this display");
    ContextOptions co;
    co.validation = options.validation || options.synchronization_validation;
    co.synchronization_validation = options.synchronization_validation;
    co.instance_extensions.assign(exts, exts + n);
    co.need_swapchain = true;
    ctx = std::make_unique<VkContext>(co);
    vk_check(glfwCreateWindowSurface(ctx->instance(), window_, nullptr, &surface_), "glfwCreateWindowSurface");
    ctx->pick_device(surface_);
    const VkFormat format = choose_format(ctx->physical());
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    instance_ = ctx->instance();
    init(std::move(ctx), format, {std::max(1u, static_cast<std::uint32_t>(fw)), std::max(1u, static_cast<std::uint32_t>(fh))});
    for (auto& s : acquired_) s = make_semaphore();
    if (want_shm(options)) shm_ = create_shm_targets();
    if (!shm_) create_swapchain();
  }

  // MIT-SHM presentation: asked for, or auto on a CPU device when the X server has MIT-SHM
  // but no DRI3 (Mesa's WSI falls back to XPutImage through the socket there).
  bool want_shm(const RendererOptions& options) {
    if (options.present == WindowPresent::kSwapchain) return false;
    Display* dpy = glfwGetX11Display();
    if (!dpy || !XShmQueryExtension(dpy)) return false;
    if (options.present == WindowPresent::kShm) return true;
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(ctx().physical(), &props);
    int op = 0, ev = 0, err = 0;
    return props.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU && !XQueryExtension(dpy, "DRI3", &op, &ev, &err);
  }

  // (Re)creates the shared-memory XImage, the colour image and the readback buffer per frame in
  // flight for extent_. False (nothing created) when the visual is not 24/32-bit BGRX or the
  // server refuses the segment.
  bool create_shm_targets() {
    destroy_shm_targets();
    if (color_format_ != VK_FORMAT_B8G8R8A8_UNORM) return false;  // the XImage is BGRX in memory
    Display* dpy = glfwGetX11Display();
    const Window win = glfwGetX11Window(window_);
    XWindowAttributes wa;
    if (!XGetWindowAttributes(dpy, win, &wa) || wa.depth < 24 || wa.visual->red_mask != 0xff0000 ||
        wa.visual->green_mask != 0xff00 || wa.visual->blue_mask != 0xff)
      return false;
    XImage* img = XShmCreateImage(dpy, wa.visual, static_cast<unsigned>(wa.depth), ZPixmap, nullptr, &shm_info_,
                                  extent_.width, extent_.height);
    if (!img) return false;
    if (img->bits_per_pixel != 32) {
      XDestroyImage(img);
      return false;
    }
    shm_info_.shmid = shmget(IPC_PRIVATE, std::size_t(img->bytes_per_line) * img->height, IPC_CREAT | 0600);
    if (shm_info_.shmid < 0) {
      XDestroyImage(img);
      return false;
    }
    shm_info_.shmaddr = img->data = static_cast<char*>(shmat(shm_info_.shmid, nullptr, 0));
    shm_info_.readOnly = False;
    g_x_error = false;
    auto* old = XSetErrorHandler(record_x_error);
    const bool attached = XShmAttach(dpy, &shm_info_) && (XSync(dpy, False), !g_x_error);
    XSetErrorHandler(old);
    shmctl(shm_info_.shmid, IPC_RMID, nullptr);  // freed once both sides detach
    if (!attached) {
      shmdt(shm_info_.shmaddr);
      img->data = nullptr;
      XDestroyImage(img);
      return false;
    }
    shm_image_ = img;
    shm_gc_ = XCreateGC(dpy, win, 0, nullptr);
    for (int i = 0; i < kFramesInFlight; ++i) {
      shm_colors_[i] = ctx().create_image(extent_, color_format_,
                                          VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
      shm_readback_[i] = ctx().create_buffer(VkDeviceSize(extent_.width) * extent_.height * 4,
                                             VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, true);
    }
    can_capture_ = true;
    return true;
  }

  void destroy_shm_targets() {
    if (!initialized()) return;
    for (int i = 0; i < kFramesInFlight; ++i) {
      ctx().destroy(shm_colors_[i]);
      ctx().destroy(shm_readback_[i]);
    }
    if (shm_image_) {
      Display* dpy = glfwGetX11Display();
      XSync(dpy, False);  // the server is done with the segment
      XShmDetach(dpy, &shm_info_);
      XSync(dpy, False);
      shmdt(shm_info_.shmaddr);
      shm_image_->data = nullptr;
      XDestroyImage(shm_image_);
      shm_image_ = nullptr;
      XFreeGC(dpy, shm_gc_);
    }
  }

  // Resizes the shm targets to the window's framebuffer; false when minimised.
  bool recreate_shm() {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    if (fw <= 0 || fh <= 0) return false;
    finish();
    extent_ = {static_cast<std::uint32_t>(fw), static_cast<std::uint32_t>(fh)};
    create_depth_images();
    resized_ = false;
    if (!create_shm_targets()) throw std::runtime_error("cannot recreate the MIT-SHM window image");
    return true;
  }

  // Releases whatever exists, in order: swapchain objects, surface (before its instance), the
  // device and instance, the window, GLFW. `local`: the context when init() has not taken it.
  void release(VkContext* local) {
    if (initialized()) {
      finish();
      destroy_shm_targets();
      destroy_swapchain_images();
      if (swapchain_) vkDestroySwapchainKHR(device(), swapchain_, nullptr);
      for (auto& s : acquired_)
        if (s) vkDestroySemaphore(device(), s, nullptr);
      ctx().destroy(capture_);
      vkDestroySurfaceKHR(instance_, surface_, nullptr);
      destroy_base();
    } else if (local && surface_) {
      vkDestroySurfaceKHR(local->instance(), surface_, nullptr);
    }
    surface_ = VK_NULL_HANDLE;
    if (window_) glfwDestroyWindow(window_);
    window_ = nullptr;
    if (glfw_) glfwTerminate();
    glfw_ = false;
  }

 public:

  RgbaImage read_pixels() override {
    finish();
    return captured_;
  }

  void capture_next_frame() override { capture_requested_ = true; }

  std::vector<Key> poll_events(Camera& camera) override {
    glfwPollEvents();
    if (orbit_dx_ != 0 || orbit_dy_ != 0) camera.orbit(orbit_dx_, orbit_dy_);
    if (pan_dx_ != 0 || pan_dy_ != 0) camera.pan(pan_dx_, pan_dy_, static_cast<float>(extent_.height));
    if (scroll_ != 0) camera.zoom(scroll_);
    orbit_dx_ = orbit_dy_ = pan_dx_ = pan_dy_ = scroll_ = 0;
    std::vector<Key> keys;
    keys.swap(keys_);
    return keys;
  }

  bool should_close() const override { return glfwWindowShouldClose(window_); }
  bool presents_through_shm() const override { return shm_; }

  void resize(std::uint32_t width, std::uint32_t height) override {
    glfwSetWindowSize(window_, static_cast<int>(width), static_cast<int>(height));
    resized_ = true;
  }

 protected:
  std::optional<TargetImage> acquire(int slot) override {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    if (fw == 0 || fh == 0) return std::nullopt;  // minimised
    if (shm_) {
      if ((resized_ || static_cast<std::uint32_t>(fw) != extent_.width ||
           static_cast<std::uint32_t>(fh) != extent_.height) && !recreate_shm())
        return std::nullopt;
      return TargetImage{shm_colors_[slot].image, shm_colors_[slot].view, static_cast<std::uint32_t>(slot)};
    }
    if (!swapchain_ || resized_ || static_cast<std::uint32_t>(fw) != extent_.width ||
        static_cast<std::uint32_t>(fh) != extent_.height) {
      if (!recreate()) return std::nullopt;
    }
    std::uint32_t index = 0;
    VkResult r = vkAcquireNextImageKHR(device(), swapchain_, UINT64_MAX, acquired_[slot], VK_NULL_HANDLE, &index);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) {
      recreate();
      return std::nullopt;
    }
    if (r == VK_SUBOPTIMAL_KHR) resized_ = true;  // present this one, recreate afterwards
    else vk_check(r, "vkAcquireNextImageKHR");
    return TargetImage{images_[index], views_[index], index};
  }

  VkSemaphore wait_semaphore(int slot) override { return shm_ ? VK_NULL_HANDLE : acquired_[slot]; }
  VkSemaphore signal_semaphore(const TargetImage& image) override {
    return shm_ ? VK_NULL_HANDLE : rendered_[image.index];
  }

  void begin_target(VkCommandBuffer cmd, int slot, const TargetImage& image) override {
    transition(cmd, image.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
               VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, 0,
               VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  }

  void end_target(VkCommandBuffer cmd, int slot, const TargetImage& image) override {
    capturing_ = capture_requested_ && can_capture_;
    if (shm_) {
      copy_color_image_to_host(cmd, image.image, extent_, shm_readback_[slot].buffer);
      return;
    }
    if (!capturing_) {
      transition(cmd, image.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                 VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                 VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_NONE, 0);
      return;
    }
    const VkDeviceSize bytes = VkDeviceSize(extent_.width) * extent_.height * 4;
    if (!capture_.buffer || capture_.size < bytes) {
      ctx().destroy(capture_);
      capture_ = ctx().create_buffer(bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, true);
    }
    copy_color_image_to_host(cmd, image.image, extent_, capture_.buffer);
    transition(cmd, image.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
               VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_PIPELINE_STAGE_2_COPY_BIT, 0, VK_PIPELINE_STAGE_2_NONE, 0);
  }

  // MIT-SHM present: waits for this frame, copies it into the shared XImage (after the server
  // has finished reading the previous one) and, at the present_not_before() time, hands it to
  // the server.
  void present_shm(int slot) {
    vk_check(vkWaitForFences(device(), 1, &fences_[slot], VK_TRUE, UINT64_MAX), "vkWaitForFences");
    Display* dpy = glfwGetX11Display();
    XSync(dpy, False);  // the previous XShmPutImage has been executed: the segment is free
    const auto* src = static_cast<const std::uint8_t*>(shm_readback_[slot].mapped);
    const std::size_t row = std::size_t(extent_.width) * 4;
    for (std::uint32_t y = 0; y < extent_.height; ++y)
      std::memcpy(shm_image_->data + std::size_t(y) * shm_image_->bytes_per_line, src + y * row, row);
    wait_for_present_time();
    XShmPutImage(dpy, glfwGetX11Window(window_), shm_gc_, shm_image_, 0, 0, 0, 0, extent_.width, extent_.height,
                 False);
    XFlush(dpy);
    if (capturing_) keep_capture(src);
  }

  void keep_capture(const std::uint8_t* src) {
    captured_.width = extent_.width;
    captured_.height = extent_.height;
    captured_.pixels.resize(std::size_t(extent_.width) * extent_.height * 4);
    const bool bgra = color_format_ == VK_FORMAT_B8G8R8A8_UNORM || color_format_ == VK_FORMAT_B8G8R8A8_SRGB;
    for (std::size_t i = 0; i < captured_.pixels.size(); i += 4) {
      captured_.pixels[i + 0] = src[i + (bgra ? 2 : 0)];
      captured_.pixels[i + 1] = src[i + 1];
      captured_.pixels[i + 2] = src[i + (bgra ? 0 : 2)];
      captured_.pixels[i + 3] = 255;
    }
    capture_requested_ = capturing_ = false;
  }

  void after_submit(int slot, const TargetImage& image) override {
    if (shm_) {
      present_shm(slot);
      return;
    }
    if (capturing_) {
      // Rare (screenshots): wait for this frame and keep its pixels as RGBA.
      vk_check(vkWaitForFences(device(), 1, &fences_[slot], VK_TRUE, UINT64_MAX), "vkWaitForFences");
      keep_capture(static_cast<const std::uint8_t*>(capture_.mapped));
    }
    wait_for_present_time();  // the GPU keeps rendering meanwhile
    VkPresentInfoKHR present{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    present.waitSemaphoreCount = 1;
    present.pWaitSemaphores = &rendered_[image.index];
    present.swapchainCount = 1;
    present.pSwapchains = &swapchain_;
    present.pImageIndices = &image.index;
    VkResult r = vkQueuePresentKHR(ctx().queue(), &present);
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) resized_ = true;
    else vk_check(r, "vkQueuePresentKHR");
  }

 private:
  static WindowRenderer* self(GLFWwindow* w) { return static_cast<WindowRenderer*>(glfwGetWindowUserPointer(w)); }

  static void on_key(GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
    auto* r = self(w);
    switch (key) {
      case GLFW_KEY_SPACE: r->keys_.push_back(Key::kSpace); break;
      case GLFW_KEY_RIGHT: r->keys_.push_back(Key::kRight); break;
      case GLFW_KEY_PERIOD: r->keys_.push_back(Key::kPeriod); break;
      case GLFW_KEY_R: r->keys_.push_back(Key::kR); break;
      case GLFW_KEY_HOME: r->keys_.push_back(Key::kHome); break;
      case GLFW_KEY_EQUAL:
      case GLFW_KEY_KP_ADD: r->keys_.push_back(Key::kPlus); break;
      case GLFW_KEY_MINUS:
      case GLFW_KEY_KP_SUBTRACT: r->keys_.push_back(Key::kMinus); break;
      case GLFW_KEY_M: r->keys_.push_back(Key::kM); break;
      case GLFW_KEY_W: r->keys_.push_back(Key::kW); break;
      case GLFW_KEY_ESCAPE: r->keys_.push_back(Key::kEscape); break;
      case GLFW_KEY_Q: r->keys_.push_back(Key::kQ); break;
      default: break;
    }
  }

  VkSemaphore make_semaphore() {
    VkSemaphoreCreateInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore s;
    vk_check(vkCreateSemaphore(device(), &info, nullptr, &s), "vkCreateSemaphore");
    return s;
  }

  VkFormat choose_format(VkPhysicalDevice physical) {
    std::uint32_t n = 0;
    vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface_, &n, nullptr);
    std::vector<VkSurfaceFormatKHR> formats(n);
    vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface_, &n, formats.data());
    if (formats.empty()) throw std::runtime_error("Vulkan: the window surface offers no format");
    for (const auto& f : formats)
      if ((f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM) &&
          f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
        color_space_ = f.colorSpace;
        return f.format;
      }
    color_space_ = formats[0].colorSpace;
    return formats[0].format;
  }

  VkPresentModeKHR choose_present_mode() {
    if (options_.vsync) return VK_PRESENT_MODE_FIFO_KHR;
    std::uint32_t n = 0;
    vkGetPhysicalDeviceSurfacePresentModesKHR(ctx().physical(), surface_, &n, nullptr);
    std::vector<VkPresentModeKHR> modes(n);
    vkGetPhysicalDeviceSurfacePresentModesKHR(ctx().physical(), surface_, &n, modes.data());
    for (VkPresentModeKHR want : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
      if (std::find(modes.begin(), modes.end(), want) != modes.end()) return want;
    return VK_PRESENT_MODE_FIFO_KHR;
  }

  // Creates the swapchain for the current surface size; false when the window is minimised.
  bool create_swapchain() {
    VkSurfaceCapabilitiesKHR caps;
    vk_check(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx().physical(), surface_, &caps),
             "vkGetPhysicalDeviceSurfaceCapabilitiesKHR");
    VkExtent2D extent = caps.currentExtent;
    if (extent.width == UINT32_MAX) {
      int fw = 0, fh = 0;
      glfwGetFramebufferSize(window_, &fw, &fh);
      extent.width = std::clamp(static_cast<std::uint32_t>(fw), caps.minImageExtent.width, caps.maxImageExtent.width);
      extent.height = std::clamp(static_cast<std::uint32_t>(fh), caps.minImageExtent.height, caps.maxImageExtent.height);
    }
    if (extent.width == 0 || extent.height == 0) return false;
    std::uint32_t count = caps.minImageCount + 1;
    if (caps.maxImageCount > 0) count = std::min(count, caps.maxImageCount);
    can_capture_ = (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) != 0;

    VkSwapchainKHR old = swapchain_;
    VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    info.surface = surface_;
    info.minImageCount = count;
    info.imageFormat = color_format_;
    info.imageColorSpace = color_space_;
    info.imageExtent = extent;
    info.imageArrayLayers = 1;
    info.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | (can_capture_ ? VK_IMAGE_USAGE_TRANSFER_SRC_BIT : 0);
    info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.preTransform = caps.currentTransform;
    info.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                              ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                              : static_cast<VkCompositeAlphaFlagBitsKHR>(caps.supportedCompositeAlpha &
                                                                         -caps.supportedCompositeAlpha);
    info.presentMode = choose_present_mode();
    info.clipped = VK_TRUE;
    info.oldSwapchain = old;
    vk_check(vkCreateSwapchainKHR(device(), &info, nullptr, &swapchain_), "vkCreateSwapchainKHR");
    if (old) vkDestroySwapchainKHR(device(), old, nullptr);

    std::uint32_t n = 0;
    vkGetSwapchainImagesKHR(device(), swapchain_, &n, nullptr);
    images_.resize(n);
    vkGetSwapchainImagesKHR(device(), swapchain_, &n, images_.data());
    for (VkImage image : images_) {
      VkImageViewCreateInfo v{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
      v.image = image;
      v.viewType = VK_IMAGE_VIEW_TYPE_2D;
      v.format = color_format_;
      v.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
      VkImageView view;
      vk_check(vkCreateImageView(device(), &v, nullptr, &view), "vkCreateImageView");
      views_.push_back(view);
      rendered_.push_back(make_semaphore());
    }
    const bool size_changed = extent.width != extent_.width || extent.height != extent_.height;
    extent_ = extent;
    if (size_changed) create_depth_images();
    resized_ = false;
    return true;
  }

  void destroy_swapchain_images() {
    for (VkImageView v : views_) vkDestroyImageView(device(), v, nullptr);
    for (VkSemaphore s : rendered_) vkDestroySemaphore(device(), s, nullptr);
    views_.clear();
    rendered_.clear();
    images_.clear();
  }

  bool recreate() {
    finish();
    destroy_swapchain_images();
    return create_swapchain();
  }

  GLFWwindow* window_ = nullptr;
  bool glfw_ = false;
  VkInstance instance_ = VK_NULL_HANDLE;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkColorSpaceKHR color_space_ = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
  std::vector<VkImage> images_;
  std::vector<VkImageView> views_;
  std::vector<VkSemaphore> rendered_;
  std::array<VkSemaphore, kFramesInFlight> acquired_{};
  bool resized_ = false, can_capture_ = false, capture_requested_ = false, capturing_ = false;
  bool shm_ = false;  // MIT-SHM presentation instead of the swapchain
  XShmSegmentInfo shm_info_{};
  XImage* shm_image_ = nullptr;
  GC shm_gc_{};
  std::array<Image, kFramesInFlight> shm_colors_{};
  std::array<Buffer, kFramesInFlight> shm_readback_{};
  Buffer capture_;
  RgbaImage captured_;
  std::vector<Key> keys_;
  bool buttons_[3] = {false, false, false};
  double cursor_x_ = 0, cursor_y_ = 0;
  float orbit_dx_ = 0, orbit_dy_ = 0, pan_dx_ = 0, pan_dy_ = 0, scroll_ = 0;
};

}  // namespace

std::unique_ptr<Renderer> make_window_renderer(std::uint32_t width, std::uint32_t height,
                                               const RendererOptions& options) {
  return std::make_unique<WindowRenderer>(width, height, options);
}

}  // namespace boneless::runtime
