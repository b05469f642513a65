// The Vulkan 1.3 renderer (dynamic rendering, synchronization2): one interface, two targets.
//  - kOffscreen: renders into an image with no surface (headless, tests, video); read_pixels()
//    returns the last frame as RGBA8.
//  - kWindow: a GLFW window with a swapchain (resize, minimise, vsync = FIFO, else MAILBOX or
//    IMMEDIATE; out-of-date / suboptimal swapchains are recreated).
// Per frame the caller hands new vertex positions; they go into a host-visible vertex buffer
// owned by that frame in flight (2 in flight), normals are recomputed (CPU thread pool or a
// compute shader), and the mesh is drawn with Blinn-Phong shading over a ground plane with a soft
// contact shadow, optional wireframe, markers as screen-space discs and a text overlay.
//
// Shading (mesh.frag), for tests that reproduce it: with N the interpolated unit normal (flipped
// towards the viewer on back faces), L = -light_dir, V towards the eye, H = normalize(L + V):
//   c = albedo * (ambient + diffuse * max(N.L, 0)) + specular * (N.L > 0 ? max(N.H, 0)^shininess : 0)
//   output = clamp(c, 0, 1)^(1/2.2) per channel, albedo = base_color (times the texture with UVs).
// Not thread-safe: use from one thread (GLFW requires the main thread for the window).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/types.h"
#include "runtime/camera.h"
#include "runtime/image.h"

namespace boneless::runtime {

enum class RenderTarget { kOffscreen, kWindow };
enum class NormalsMode { kCpu, kCompute };
// How the window reaches the screen. kAuto: kShm on a CPU Vulkan device (lavapipe) when the X
// server has MIT-SHM but no DRI3 (Xvfb, most remote/virtual servers), where Mesa's WSI would send
// each frame through the X socket; the swapchain otherwise. kShm: render into our own image and
// XShmPutImage it (falls back to the swapchain when the server or visual cannot take it).
enum class WindowPresent { kAuto, kSwapchain, kShm };

struct Shading {
  Vec3f base_color{0.78f, 0.72f, 0.66f};
  Vec3f light_dir{-0.35f, -0.85f, -0.4f};  // direction light travels; normalised by the renderer
  float ambient = 0.22f, diffuse = 0.78f, specular = 0.18f, shininess = 48.0f;
  Vec3f background{0.13f, 0.14f, 0.16f};   // linear; the clear colour is its gamma encoding
  Vec3f ground_color{0.55f, 0.56f, 0.58f};
  float shadow_strength = 0.85f;            // 0 disables the contact shadow
};

struct RendererOptions {
  bool validation = false;                 // VK_LAYER_KHRONOS_validation with a counting messenger
  bool synchronization_validation = false; // also the layer's synchronization validation
  bool vsync = true;                       // window swapchain: FIFO; off: MAILBOX, else IMMEDIATE
  WindowPresent present = WindowPresent::kAuto;
  std::string title = "boneless";
  NormalsMode normals = NormalsMode::kCpu;
  unsigned normal_threads = 0;             // CPU normals: threads (0 = hardware concurrency)
  bool ground = true;
  bool wireframe = false;                  // ignored where fillModeNonSolid is unsupported
  bool markers = true;
  // Cull the character's back faces when its mesh is closed and consistently oriented and the
  // camera is outside its bounding box: the same image for about half the rasterisation work.
  bool cull_closed = true;
  bool readback = true;                    // offscreen: copy every frame for read_pixels()
  float marker_size_px = 9.0f;
  Shading shading;
};

// Milliseconds spent in one draw() call on the calling thread.
struct FrameTimings {
  double wait_ms = 0;     // waiting for this frame slot's previous GPU work (and image acquire)
  double normals_ms = 0;  // positions upload + normals (CPU) or upload + dispatch record (compute)
  double record_ms = 0;   // command recording and submission (and present)
  double total_ms = 0;    // the whole draw() call
  bool presented = true;  // false when skipped (window minimised / swapchain being recreated)
  bool culled = false;    // the character's back faces were culled (RendererOptions::cull_closed)
  double present_wait_ms = 0;  // held back for present_not_before() (included in total_ms)
};

// Keys the window reports to the player (GLFW key codes are not exposed).
enum class Key { kSpace, kRight, kPeriod, kR, kHome, kPlus, kMinus, kM, kW, kEscape, kQ };

class Renderer {
 public:
  // Creates the instance, device and target. Throws std::runtime_error with a one-line message:
  // no Vulkan device (names `apt-get install mesa-vulkan-drivers`), no display for a window, ...
  static std::unique_ptr<Renderer> create(RenderTarget target, std::uint32_t width, std::uint32_t height,
                                          const RendererOptions& options = {});
  virtual ~Renderer() = default;

  // Sets the mesh topology (triangles index the positions given to draw()), per-vertex UVs
  // (empty, or one per vertex) and an RGBA8 base-colour texture (empty: none). Waits for the
  // GPU. Throws std::invalid_argument if a triangle index is >= vertex_count or uvs mismatch.
  virtual void set_mesh(std::size_t vertex_count, std::span<const Tri> triangles, std::span<const Vec2f> uvs,
                        const RgbaImage& texture) = 0;
  // Height (y) of the ground plane; by default the lowest y of the first drawn frame.
  virtual void set_ground_height(float y) = 0;

  // Draws one frame: positions (vertex_count of them) and markers (world points, may be empty).
  // Throws std::invalid_argument on a wrong position count.
  virtual FrameTimings draw(std::span<const Vec3f> positions, std::span<const Vec3f> markers, const Camera& camera) = 0;
  // The next draw() renders at once but does not put its frame on screen (window) or return
  // (offscreen) before `time`: a real-time player submits early and the frame still appears at
  // its due time, so a slow frame has more than one period to finish. Applies to one draw.
  virtual void present_not_before(std::chrono::steady_clock::time_point time) = 0;
  // Text drawn at the top left of the following frames (ASCII, '\n' separates lines).
  virtual void set_overlay_text(const std::string& text) = 0;

  // Waits for the GPU, then returns the last frame drawn as RGBA8 (offscreen: when it was
  // copied, i.e. options.readback or capture_next_frame(); window: the last frame drawn after
  // capture_next_frame(), a copy of the swapchain image). Empty when there is no such frame.
  virtual RgbaImage read_pixels() = 0;
  // The next frame drawn is also copied to host memory for read_pixels().
  virtual void capture_next_frame() = 0;
  // Waits until the GPU is idle.
  virtual void finish() = 0;

  virtual std::uint32_t width() const = 0;
  virtual std::uint32_t height() const = 0;
  virtual RendererOptions& options() = 0;
  virtual bool wireframe_supported() const = 0;
  virtual std::string device_name() const = 0;
  // Validation messages counted so far (0 when validation is off).
  virtual std::uint64_t validation_errors() const = 0;
  virtual std::uint64_t validation_warnings() const = 0;

  // Window target (no-ops / defaults offscreen): processes events; applies mouse orbit (left
  // drag), pan (right or middle drag) and zoom (wheel) to `camera`; returns keys pressed since
  // the last call.
  virtual std::vector<Key> poll_events(Camera& camera) { return {}; }
  virtual bool should_close() const { return false; }
  // Window target: true when frames reach the screen through MIT-SHM (see WindowPresent).
  virtual bool presents_through_shm() const { return false; }
  // Resizes the window (tests; users resize with the mouse). Offscreen: recreates the image.
  virtual void resize(std::uint32_t width, std::uint32_t height) = 0;
};

}  // namespace boneless::runtime
