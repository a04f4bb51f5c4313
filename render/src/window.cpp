// See window.h.
#include "halogen/render/window.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include "halogen/render/context.h"
#include "halogen/render/gpu_resources.h"
#include "halogen/render/log.h"
#include "halogen/render/vk_check.h"

namespace halogen::render {
namespace {

bool glfw_started() {
  static const bool ok = [] {
    glfwSetErrorCallback([](int code, const char* msg) { HALOGEN_LOG_WARN("glfw error %d: %s", code, msg); });
    const bool init = glfwInit() == GLFW_TRUE;
    if (init) std::atexit(glfwTerminate);
    return init;
  }();
  return ok;
}

}  // namespace

bool display_available() {
  const char* x = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  if (!(x && *x) && !(w && *w)) return false;
  return glfw_started() && glfwVulkanSupported() == GLFW_TRUE;
}

std::vector<std::string> Window::required_instance_extensions() {
  if (!glfw_started()) throw Error("GLFW could not start (no display?)");
  uint32_t count = 0;
  const char** names = glfwGetRequiredInstanceExtensions(&count);
  if (!names) throw Error("GLFW found no Vulkan surface support on this display");
  return std::vector<std::string>(names, names + count);
}

Window::Window(const Context& ctx, const char* title, uint32_t width, uint32_t height) : ctx_(ctx) {
  if (!glfw_started()) throw Error("GLFW could not start (no display?)");
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  window_ = glfwCreateWindow(static_cast<int>(width), static_cast<int>(height), title, nullptr, nullptr);
  if (!window_) throw Error("GLFW could not create a window");
  glfwSetWindowUserPointer(window_, this);
  glfwSetFramebufferSizeCallback(window_, [](GLFWwindow* w, int, int) {
    static_cast<Window*>(glfwGetWindowUserPointer(w))->resized_ = true;
  });
  if (glfwCreateWindowSurface(ctx.instance(), window_, nullptr, &surface_) != VK_SUCCESS) {
    glfwDestroyWindow(window_);
    throw Error("could not create a Vulkan surface for the window (was the Context made with "
                "Window::required_instance_extensions()?)");
  }
  VkBool32 present = VK_FALSE;
  vkGetPhysicalDeviceSurfaceSupportKHR(ctx.physical_device(), ctx.queue_family(), surface_, &present);
  if (!present) {
    vkDestroySurfaceKHR(ctx.instance(), surface_, nullptr);
    glfwDestroyWindow(window_);
    throw Error("device '" + ctx.info().name + "' cannot present to this window");
  }
  // One acquire semaphore per frame that may be in flight, and one more: an acquire may reuse a
  // semaphore only once the submission that waited on it has run, and the renderer lets at most
  // kMaxFramesInFlight frames run ahead.
  VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  for (uint32_t i = 0; i <= kMaxFramesInFlight; ++i) {
    VkSemaphore s;
    HALOGEN_VK(vkCreateSemaphore(ctx.device(), &si, nullptr, &s));
    acquired_.emplace_back(ctx.device(), s);
  }
  create_swapchain();
}

Window::~Window() {
  vkDeviceWaitIdle(ctx_.device());
  destroy_swapchain();
  acquired_.clear();
  if (surface_) vkDestroySurfaceKHR(ctx_.instance(), surface_, nullptr);
  if (window_) glfwDestroyWindow(window_);
}

bool Window::should_close() const { return glfwWindowShouldClose(window_); }
void Window::poll() { glfwPollEvents(); }
void Window::wait_events() { glfwWaitEventsTimeout(0.1); }
void Window::request_close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }
void Window::set_size(uint32_t width, uint32_t height) {
  glfwSetWindowSize(window_, static_cast<int>(width), static_cast<int>(height));
}

bool Window::minimized() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return w == 0 || h == 0 || glfwGetWindowAttrib(window_, GLFW_ICONIFIED);
}

void Window::create_swapchain() {
  VkSurfaceCapabilitiesKHR caps;
  HALOGEN_VK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx_.physical_device(), surface_, &caps));
  uint32_t count = 0;
  vkGetPhysicalDeviceSurfaceFormatsKHR(ctx_.physical_device(), surface_, &count, nullptr);
  std::vector<VkSurfaceFormatKHR> formats(count);
  vkGetPhysicalDeviceSurfaceFormatsKHR(ctx_.physical_device(), surface_, &count, formats.data());
  if (formats.empty()) throw Error("the window surface offers no formats");
  // An sRGB format lets the output pass write linear values; UNORM would look too dark.
  auto it = std::find_if(formats.begin(), formats.end(), [](const VkSurfaceFormatKHR& f) {
    return (f.format == VK_FORMAT_B8G8R8A8_SRGB || f.format == VK_FORMAT_R8G8B8A8_SRGB) &&
           f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
  });
  const VkSurfaceFormatKHR chosen = it != formats.end() ? *it : formats[0];
  if (format_ != VK_FORMAT_UNDEFINED && chosen.format != format_)
    throw Error("the window surface changed format; the renderer's output pipeline no longer matches");
  format_ = chosen.format;
  color_space_ = chosen.colorSpace;

  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  extent_ = caps.currentExtent;
  if (extent_.width == UINT32_MAX) {
    extent_.width = std::clamp(static_cast<uint32_t>(fw), caps.minImageExtent.width, caps.maxImageExtent.width);
    extent_.height = std::clamp(static_cast<uint32_t>(fh), caps.minImageExtent.height, caps.maxImageExtent.height);
  }
  if (extent_.width == 0 || extent_.height == 0) return;  // minimised: no swapchain until restored

  VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  info.surface = surface_;
  info.minImageCount = caps.maxImageCount ? std::min(caps.minImageCount + 1, caps.maxImageCount) : caps.minImageCount + 1;
  info.imageFormat = format_;
  info.imageColorSpace = color_space_;
  info.imageExtent = extent_;
  info.imageArrayLayers = 1;
  capture_supported_ = (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) != 0;
  // A blit destination: dynamic resolution upscales a smaller render onto the image.
  transfer_dst_ = (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT) != 0;
  info.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | (capture_supported_ ? VK_IMAGE_USAGE_TRANSFER_SRC_BIT : 0) |
                    (transfer_dst_ ? VK_IMAGE_USAGE_TRANSFER_DST_BIT : 0);
  info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.preTransform = caps.currentTransform;
  info.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  info.presentMode = VK_PRESENT_MODE_FIFO_KHR;  // always available
  info.clipped = VK_TRUE;
  VkSwapchainKHR old = swapchain_;
  info.oldSwapchain = old;
  HALOGEN_VK(vkCreateSwapchainKHR(ctx_.device(), &info, nullptr, &swapchain_));
  if (old) vkDestroySwapchainKHR(ctx_.device(), old, nullptr);

  vkGetSwapchainImagesKHR(ctx_.device(), swapchain_, &count, nullptr);
  images_.resize(count);
  vkGetSwapchainImagesKHR(ctx_.device(), swapchain_, &count, images_.data());
  views_.clear();
  render_done_.clear();
  for (VkImage image : images_) {
    VkImageViewCreateInfo v{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    v.image = image;
    v.viewType = VK_IMAGE_VIEW_TYPE_2D;
    v.format = format_;
    v.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView view;
    HALOGEN_VK(vkCreateImageView(ctx_.device(), &v, nullptr, &view));
    views_.emplace_back(ctx_.device(), view);
    VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore s;
    HALOGEN_VK(vkCreateSemaphore(ctx_.device(), &si, nullptr, &s));
    render_done_.emplace_back(ctx_.device(), s);
  }
}

void Window::destroy_swapchain() {
  views_.clear();
  render_done_.clear();
  images_.clear();
  if (swapchain_) vkDestroySwapchainKHR(ctx_.device(), swapchain_, nullptr);
  swapchain_ = VK_NULL_HANDLE;
}

bool Window::draw(const std::function<void(const ExternalTarget&, uint32_t, uint32_t)>& render) {
  if (minimized()) return false;
  if (resized_ || !swapchain_) {
    resized_ = false;
    vkDeviceWaitIdle(ctx_.device());
    create_swapchain();
    if (!swapchain_) return false;
  }
  uint32_t index = 0;
  const VkSemaphore acquired = acquired_[next_acquire_];
  VkResult r = vkAcquireNextImageKHR(ctx_.device(), swapchain_, UINT64_MAX, acquired, VK_NULL_HANDLE, &index);
  if (r == VK_ERROR_OUT_OF_DATE_KHR) {
    resized_ = true;
    return false;
  }
  if (r != VK_SUBOPTIMAL_KHR) HALOGEN_VK(r);
  next_acquire_ = (next_acquire_ + 1) % static_cast<uint32_t>(acquired_.size());

  ExternalTarget target;
  target.image = images_[index];
  target.view = views_[index];
  target.final_layout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  target.wait = acquired;
  target.signal = render_done_[index];
  target.width = extent_.width;
  target.height = extent_.height;
  target.transfer_dst = transfer_dst_;
  render(target, extent_.width, extent_.height);
  if (capture_ && capture_supported_) {  // queued after the frame: its copy runs when the frame is done
    capture_ = false;
    const VkDeviceSize size = VkDeviceSize(extent_.width) * extent_.height * 4;
    Buffer readback(ctx_, size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    const VkImage image = images_[index];
    ctx_.submit_and_wait([&](VkCommandBuffer cmd) {
      image_barrier(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                    VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                    VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
      VkBufferImageCopy copy{};
      copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      copy.imageExtent = {extent_.width, extent_.height, 1};
      vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.handle(), 1, &copy);
      image_barrier(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                    VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                    VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE);
    });
    capture_image_.width = extent_.width;
    capture_image_.height = extent_.height;
    capture_image_.channels = 4;
    capture_image_.type = PixelType::u8;
    capture_image_.pixels.resize(size);
    std::memcpy(capture_image_.pixels.data(), readback.mapped(), size);
    if (format_ == VK_FORMAT_B8G8R8A8_SRGB || format_ == VK_FORMAT_B8G8R8A8_UNORM)
      for (std::size_t p = 0; p < size; p += 4) std::swap(capture_image_.pixels[p], capture_image_.pixels[p + 2]);
  }

  VkPresentInfoKHR present{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  VkSemaphore done = render_done_[index];
  present.waitSemaphoreCount = 1;
  present.pWaitSemaphores = &done;
  present.swapchainCount = 1;
  present.pSwapchains = &swapchain_;
  present.pImageIndices = &index;
  r = vkQueuePresentKHR(ctx_.queue(), &present);
  if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) {
    resized_ = true;
  } else {
    HALOGEN_VK(r);
  }
  return true;
}

}  // namespace halogen::render
