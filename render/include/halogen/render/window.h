// Window: a GLFW window with a Vulkan surface and swapchain, for the sandbox's windowed mode.
// Everything else (Context, DeferredRenderer) is shared with headless mode; the renderer draws
// into the acquired swapchain image through DeferredRenderer::render_to(). Resizes recreate
// the swapchain; a minimised window (0x0) draws nothing until it is restored.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "halogen/render/deferred_renderer.h"
#include "halogen/render/host_image.h"
#include "halogen/render/vk_owned.h"

struct GLFWwindow;

namespace halogen::render {

class Context;

// True when a display server is reachable (X11 or Wayland) and GLFW can start on it.
bool display_available();

class Window {
 public:
  // The instance extensions a Context needs for a surface (call before making the Context).
  static std::vector<std::string> required_instance_extensions();

  Window(const Context& ctx, const char* title, uint32_t width, uint32_t height);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  VkFormat format() const { return format_; }
  uint32_t width() const { return extent_.width; }
  uint32_t height() const { return extent_.height; }
  bool should_close() const;
  bool minimized() const;
  void poll();
  void wait_events();
  void request_close();
  void set_size(uint32_t width, uint32_t height);  // for tests: programmatic resize
  GLFWwindow* glfw() const { return window_; }

  // Acquires a swapchain image, lets `render` fill it (the callback receives the target and the
  // current swapchain size), and presents it. Returns false when nothing was drawn (minimised
  // or swapchain out of date; it is recreated for the next call).
  bool draw(const std::function<void(const ExternalTarget&, uint32_t, uint32_t)>& render);

  // The next draw() also copies the finished image back (screenshots, tests); read it with
  // last_capture() (RGBA8, sRGB-encoded). Needs TRANSFER_SRC on the swapchain (asked for when
  // the surface allows it; capture_supported() says).
  void capture_next() { capture_ = true; }
  bool capture_supported() const { return capture_supported_; }
  const HostImage& last_capture() const { return capture_image_; }
  uint32_t image_count() const { return static_cast<uint32_t>(images_.size()); }

 private:
  void create_swapchain();
  void destroy_swapchain();

  const Context& ctx_;
  GLFWwindow* window_ = nullptr;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  VkColorSpaceKHR color_space_ = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
  VkExtent2D extent_{0, 0};
  std::vector<VkImage> images_;
  std::vector<OwnedImageView> views_;
  std::vector<OwnedSemaphore> render_done_;  // one per swapchain image
  std::vector<OwnedSemaphore> acquired_;  // a ring: kMaxFramesInFlight + 1
  uint32_t next_acquire_ = 0;
  bool resized_ = false;
  bool transfer_dst_ = false;  // the swapchain's images can be blit destinations
  bool capture_ = false;
  bool capture_supported_ = false;
  HostImage capture_image_;
};

}  // namespace halogen::render
