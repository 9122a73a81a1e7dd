#include "window.hpp"

#include <epoxy/gl.h>
// GLFW after epoxy (which provides the GL declarations).
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>

namespace flowsculpt::studio {

InputEvent EventSink::make(InputEvent::Type type) const {
  InputEvent e;
  e.type = type, e.x = x, e.y = y;
  e.over_ui = ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse;
  return e;
}

namespace {

EventSink* sink(GLFWwindow* w) { return static_cast<EventSink*>(glfwGetWindowUserPointer(w)); }

void on_cursor(GLFWwindow* w, double x, double y) {
  EventSink* s = sink(w);
  s->x = x * s->scale_x, s->y = y * s->scale_y;
  s->frame.events.push_back(s->make(InputEvent::Type::kMove));
}
void on_button(GLFWwindow* w, int button, int action, int mods) {
  EventSink* s = sink(w);
  InputEvent e = s->make(InputEvent::Type::kButton);
  e.code = button, e.press = action == GLFW_PRESS, e.mods = mods;
  s->frame.events.push_back(e);
}
void on_key(GLFWwindow* w, int key, int, int action, int mods) {
  if (action == GLFW_REPEAT) return;
  EventSink* s = sink(w);
  InputEvent e = s->make(InputEvent::Type::kKey);
  e.code = key, e.press = action == GLFW_PRESS, e.mods = mods;
  s->frame.events.push_back(e);
}
void on_scroll(GLFWwindow* w, double, double dy) {
  EventSink* s = sink(w);
  InputEvent e = s->make(InputEvent::Type::kScroll);
  e.scroll = dy;
  e.mods = (glfwGetKey(w, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS || glfwGetKey(w, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS)
               ? GLFW_MOD_CONTROL : 0;
  s->frame.events.push_back(e);
}

}  // namespace

core::Status Window::open(int w, int h) {
  if (!glfwInit()) return core::Error{"cannot open a window: GLFW could not initialize (is DISPLAY set?)"};
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(w, h, "flowsculpt-studio", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    return core::Error{"cannot open an OpenGL 3.3 core window"};
  }
  window_ = window;
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  glfwSetWindowUserPointer(window, &events_);
  glfwSetCursorPosCallback(window, on_cursor);
  glfwSetMouseButtonCallback(window, on_button);
  glfwSetKeyCallback(window, on_key);
  glfwSetScrollCallback(window, on_scroll);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
  ImGui::StyleColorsLight();
  // HiDPI: ImGui works in window pixels, so its font and sizes grow by the monitor's content
  // scale less what the window → framebuffer ratio already gives (macOS-style scaling).
  float cs_x = 1.0f, cs_y = 1.0f;
  glfwGetWindowContentScale(window, &cs_x, &cs_y);
  int win_w = 1, win_h = 1, buf_w = 1, buf_h = 1;
  glfwGetWindowSize(window, &win_w, &win_h);
  glfwGetFramebufferSize(window, &buf_w, &buf_h);
  const float ratio = win_w > 0 ? float(buf_w) / float(win_w) : 1.0f;
  ui_scale_ = std::clamp(std::max(cs_x, cs_y) / std::max(ratio, 1.0f), 1.0f, 4.0f);
  if (ui_scale_ > 1.0f) {
    ImFontConfig font;
    font.SizePixels = std::round(13.0f * ui_scale_);  // the default font, rasterized at the size
    ImGui::GetIO().Fonts->AddFontDefault(&font);
    ImGui::GetStyle().ScaleAllSizes(ui_scale_);
  }
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  return {};
}

Window::~Window() {
  if (!window_) return;
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

FrameInput& Window::poll() {
  int win_w, win_h;
  glfwGetWindowSize(window_, &win_w, &win_h);
  glfwGetFramebufferSize(window_, &fb_w_, &fb_h_);
  events_.scale_x = win_w > 0 ? double(fb_w_) / win_w : 1.0;
  events_.scale_y = win_h > 0 ? double(fb_h_) / win_h : 1.0;
  events_.frame.events.clear();
  glfwPollEvents();
  FrameInput& in = events_.frame;
  in.x = events_.x, in.y = events_.y, in.fb_w = std::max(fb_w_, 1), in.fb_h = std::max(fb_h_, 1);
  in.keyboard_taken = ImGui::GetIO().WantTextInput;
  return in;
}

void Window::set_position(int x, int y) { glfwSetWindowPos(window_, x, y); }
void Window::geometry(int& x, int& y, int& w, int& h) const {
  glfwGetWindowPos(window_, &x, &y);
  glfwGetWindowSize(window_, &w, &h);
}

bool Window::focused() const { return glfwGetWindowAttrib(window_, GLFW_FOCUSED) == GLFW_TRUE; }
void Window::request_close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }
bool Window::close_requested() const { return glfwWindowShouldClose(window_); }

void Window::begin_ui() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void Window::draw_ui() {
  glViewport(0, 0, fb_w_, fb_h_);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void Window::swap() { glfwSwapBuffers(window_); }

std::vector<std::uint8_t> read_back_buffer(int w, int h) {
  std::vector<std::uint8_t> rows(std::size_t(w) * h * 4), out(rows.size());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  const std::size_t stride = std::size_t(w) * 4;
  for (int y = 0; y < h; ++y)
    std::copy_n(rows.data() + std::size_t(h - 1 - y) * stride, stride, out.data() + std::size_t(y) * stride);
  for (std::size_t k = 3; k < out.size(); k += 4) out[k] = 255;
  return out;
}

}  // namespace flowsculpt::studio
