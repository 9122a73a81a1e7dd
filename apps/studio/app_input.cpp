// What comes in each UI frame: the app-wide keys, the gamepad, and the pen, the hand tracker
// and the microphone; the pointer's own events go to the mode on screen.
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdio>

#include "app.hpp"
#include "input/audio/blow_calibration.hpp"
#include "io/xdg.hpp"

namespace flowsculpt::studio {

// App-wide keys (controls.cpp lists them all for F1): Tab switches the mode, P pauses, V
// toggles the preview, F1 the help, N the panel, Escape closes the help or the pie, leaves the
// preview or quits, Ctrl+Z undoes, Ctrl+Shift+Z and Ctrl+Y redo. While the restore prompt is
// up the scene gets no input.
void App::handle_keys(const FrameInput& in, Actions& act) {
  const float ui_x = float(in.x / window_.scale_x()), ui_y = float(in.y / window_.scale_y());
  for (const InputEvent& e : in.events)
    if (e.type == InputEvent::Type::kKey && !e.press && e.code == GLFW_KEY_B) blowing_.blow_key = false;
  for (const InputEvent& e : in.events)
    if (e.type == InputEvent::Type::kKey && e.press && !in.keyboard_taken && !modes_.prompt) {
      const bool ctrl = e.mods & GLFW_MOD_CONTROL, shift = e.mods & GLFW_MOD_SHIFT;
      if (e.code == GLFW_KEY_M && !ctrl) {
        toggle_pie(ui_x, ui_y);
        continue;
      }
      if (e.code == GLFW_KEY_ESCAPE && pie_.is_open()) {
        pie_.close();
        continue;
      }
      if (e.code == GLFW_KEY_F1 || (e.code == GLFW_KEY_ESCAPE && show_help_)) {
        show_help_ = !show_help_;
        continue;
      }
      if (e.code == GLFW_KEY_N && !ctrl) show_panel_ = !show_panel_;
      if ((e.code == GLFW_KEY_V && !ctrl) || (e.code == GLFW_KEY_ESCAPE && preview_)) {
        act.preview = true;
        continue;
      }
      if (e.code == GLFW_KEY_TAB) act.switch_mode = true;
      if (e.code == GLFW_KEY_P && !ctrl) act.pause = true;
      if (e.code == GLFW_KEY_B && !ctrl) blowing_.blow_key = true;
      if (e.code == GLFW_KEY_S && ctrl) save_session_of(modes_.sketch_mode, "session");
      if (e.code == GLFW_KEY_F12 && !shift) want_screenshot_ = true;
      if (e.code == GLFW_KEY_F12 && shift) want_clip_ = true;
      if (e.code == GLFW_KEY_ESCAPE) window_.request_close();
      if (ctrl && e.code == GLFW_KEY_Z) (shift ? act.redo : act.undo) = true;
      if (ctrl && e.code == GLFW_KEY_Y) act.redo = true;
    }
}

/// The pie menu at (ui_x, ui_y) [UI px], or closed when it is open.
void App::toggle_pie(float ui_x, float ui_y) {
  if (pie_.is_open()) {
    pie_.close();
  } else {
    modes_.end_gesture();  // the menu takes the input
    pie_.open(ui_x, ui_y, pie_items(), modes_.pie_swatches());
  }
}

/// The gamepad's X opens the pie menu at its pointer; while it is open the left stick aims
/// and A chooses (instead of pausing).
void App::handle_gamepad_menu(input::GamepadActions& pa) {
  if (!modes_.prompt && pa.menu)
    toggle_pie(float(gamepad_.x / window_.scale_x()), float(gamepad_.y / window_.scale_y()));
  if (pie_.is_open()) {
    pie_.aim(pa.joystick.x, pa.joystick.y);
    if (pa.pause) pie_.pick();  // A chooses while the menu is open
    pa.pause = false;
  }
}

/// The pointer's events and the gamepad to the mode on screen.
void App::send_to_mode(const FrameInput& in, const input::GamepadActions& pa, Actions& act, double dt) {
  if (modes_.sketch_mode) {
    modes_.sketch.handle(in);
    modes_.sketch.gamepad(pa, in, dt, gamepad_.x, gamepad_.y);
    return;
  }
  modes_.shape.handle(in);
  const FrameInput g = gamepad_.shape_input(pa, in, dt);
  if (!g.events.empty()) modes_.shape.handle(g);
  if (pa.pause) act.pause = true;
}

/// The pen's pressure, the hand tracker's Commands and the blowing, to the mode on screen
/// (not while the restore question is up).
void App::update_devices(const FrameInput& in, double now_wall) {
  pen_.poll();
  modes_.sketch.set_pen_pressure(pen_.pressure());
  modes_.sketch.set_music(blowing_.mic ? blowing_.mic->music() : input::audio::MusicLevels{});
  {
    std::vector<core::Command> from_hands;
    hands_.set_focused(window_.focused());
    hands_.update(modes_.sketch_mode, from_hands);
    if (!modes_.prompt)
      for (core::Command& c : from_hands) modes_.send_external(std::move(c));
    if (!modes_.sketch_mode) modes_.shape.set_hand_overlay(hands_.overlay());
  }
  // Blowing: the microphone's strength (or B held), sent to the mode on screen.
  blowing_.check_mic();
  if (!modes_.prompt) {
    const float level = blowing_.level();
    if (modes_.sketch_mode) modes_.sketch.blow(level, now_wall);
    else modes_.shape.blow(level, in.x, in.y, in.fb_w, in.fb_h, now_wall);
  }
}

void App::toggle_preview() {
  preview_ = !preview_;
  if (preview_) pie_.close();
  modes_.sketch.set_preview(preview_);
}

void App::apply(const Actions& act) {
  if (act.preview) toggle_preview();
  if (act.pause) modes_.toggle_pause();
  // Undo/redo go through the mode's queue, in order with its Commands.
  if (act.undo) modes_.undo();
  if (act.redo) modes_.redo();
}

input::GamepadActions Gamepad::poll() {
  input::GamepadActions pa;
  int id = -1;
  for (int j = GLFW_JOYSTICK_1; j <= GLFW_JOYSTICK_LAST && id < 0; ++j)
    if (glfwJoystickIsGamepad(j)) id = j;
  GLFWgamepadstate gs;
  if (id >= 0 && glfwGetGamepadState(id, &gs)) {
    input::GamepadState st;
    for (int b = 0; b < 15; ++b) st.buttons[std::size_t(b)] = gs.buttons[b] == GLFW_PRESS;
    for (int a = 0; a < 6; ++a) st.axes[std::size_t(a)] = gs.axes[a];
    pa = mapper.update(st);
    if (!present) name = glfwGetGamepadName(id) ? glfwGetGamepadName(id) : "gamepad";
    present = true;
  } else if (present) {
    pa = mapper.release();  // unplugged: a held trigger ends its stroke
    present = false;
  }
  return pa;
}

void Gamepad::follow_mouse(double mouse_x, double mouse_y) {
  if (mouse_x != last_mouse_x || mouse_y != last_mouse_y) x = mouse_x, y = mouse_y;  // the mouse leads
  last_mouse_x = mouse_x, last_mouse_y = mouse_y;
}

FrameInput Gamepad::shape_input(const input::GamepadActions& a, const FrameInput& in, double dt) {
  FrameInput g;
  g.fb_w = in.fb_w, g.fb_h = in.fb_h;
  auto ev = [&](InputEvent::Type type, int code, bool press) {
    InputEvent e;
    e.type = type, e.code = code, e.press = press, e.x = x, e.y = y, e.synthetic = true;
    g.events.push_back(e);
  };
  if (a.look.x != 0.0f || a.look.y != 0.0f) {
    const double speed = 1.5 * in.fb_h * dt;
    x = std::clamp(x + a.look.x * speed, 0.0, double(in.fb_w - 1));
    y = std::clamp(y - a.look.y * speed, 0.0, double(in.fb_h - 1));
    ev(InputEvent::Type::kMove, 0, false);
  }
  if (a.draw_begin) ev(InputEvent::Type::kButton, GLFW_MOUSE_BUTTON_LEFT, true);
  if (a.draw_end) ev(InputEvent::Type::kButton, GLFW_MOUSE_BUTTON_LEFT, false);
  if (a.hand_begin) ev(InputEvent::Type::kKey, GLFW_KEY_SPACE, true);
  if (a.hand_end) ev(InputEvent::Type::kKey, GLFW_KEY_SPACE, false);
  g.x = x, g.y = y;
  return g;
}

Blowing::Blowing(const std::string& device, int rate) {
  if (device == "off") return;
  input::audio::MicOptions mic_options;
  mic_options.device = device;
  mic_options.rate = rate;
  // $XDG_CONFIG_HOME/flowsculpt/blow.json from `flowsculpt blow --calibrate`, when present.
  const std::string calibration = input::audio::apply_saved_calibration(
      io::xdg_app_dir("XDG_CONFIG_HOME", ".config"), mic_options.params);
  if (!calibration.empty()) std::fprintf(stderr, "flowsculpt-studio: %s\n", calibration.c_str());
  auto opened = input::audio::MicSource::open(mic_options);
  if (opened) {
    mic = std::move(opened).value();
    mic_line = "mic: " + mic->device_name();
  } else {
    std::fprintf(stderr, "flowsculpt-studio: %s (hold B to blow)\n", opened.error().message.c_str());
    mic_line = "mic: none";
  }
}

void Blowing::check_mic() {
  if (mic && !mic_failure_shown && mic->status().state == input::audio::MicState::kFailed) {
    std::fprintf(stderr, "flowsculpt-studio: %s\n", mic->status().message.c_str());
    mic_line = "mic: " + mic->status().message;
    mic_failure_shown = true;
  }
}

float Blowing::level() const { return std::max(blow_key ? blow_factor : 0.0f, mic ? mic->strength() : 0.0f); }

}  // namespace flowsculpt::studio
