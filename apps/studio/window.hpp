#pragma once
/// The studio's one window: GLFW with an OpenGL 3.3 core context (libepoxy) and Dear ImGui on
/// it. Its input arrives as a list of events per UI frame (input.hpp).
#include "core/noncopyable.hpp"
#include <cstdint>
#include <vector>

#include "core/error.hpp"
#include "input.hpp"

struct GLFWwindow;

namespace flowsculpt::studio {

/// Collects GLFW's events between frames (installed before ImGui's, which chains to them).
struct EventSink {
  FrameInput frame;
  double x = 0, y = 0;
  double scale_x = 1, scale_y = 1;  // window → framebuffer pixels
  InputEvent make(InputEvent::Type type) const;
};

class Window : core::NonCopyable {
 public:
  Window() = default;
  /// Closes ImGui and the window: after everything that holds GL objects is gone.
  ~Window();

  /// Opens a `w` × `h` window titled "flowsculpt-studio" with ImGui on it; its context stays
  /// current. Error: one line (no display, no OpenGL 3.3 core).
  core::Status open(int w, int h);
  /// Moves the window's top-left corner to (x, y) [screen px] (a window manager may differ).
  void set_position(int x, int y);
  /// The window's position and size now [screen px].
  void geometry(int& x, int& y, int& w, int& h) const;
  /// Takes the events that arrived since the last call: this frame's input, with the pointer
  /// and the framebuffer size (at least 1 × 1) now.
  FrameInput& poll();
  /// The framebuffer size at the last poll() [px] (0 while minimized).
  int fb_w() const { return fb_w_; }
  int fb_h() const { return fb_h_; }
  /// Window → framebuffer pixels at the last poll() (ImGui works in window pixels).
  double scale_x() const { return events_.scale_x; }
  double scale_y() const { return events_.scale_y; }
  /// The menus' scale: the monitor's content scale (glfwGetWindowContentScale, e.g. 2 on a
  /// HiDPI screen) over window → framebuffer pixels, at least 1; fonts and sizes follow it.
  float ui_scale() const { return ui_scale_; }
  bool focused() const;
  /// Escape (or the window's close button): the loop ends after this frame.
  void request_close();
  bool close_requested() const;
  /// Starts an ImGui frame (between this and ImGui::Render the menus are built).
  void begin_ui();
  /// Draws the ImGui frame over the picture in the default framebuffer.
  void draw_ui();
  void swap();

 private:
  GLFWwindow* window_ = nullptr;  // open, with ImGui on it
  EventSink events_;
  int fb_w_ = 0, fb_h_ = 0;
  float ui_scale_ = 1.0f;
};

/// The window's back buffer as RGBA8, top row first, opaque.
std::vector<std::uint8_t> read_back_buffer(int w, int h);

}  // namespace flowsculpt::studio
