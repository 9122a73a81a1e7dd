#pragma once
/// Shape mode (seed 000): the 2D liquid shaped by control particles. The pointer is the right
/// index fingertip (trajectories, lassos, the hand outline for touch); Space or the right
/// button is the left hand's clench; toolbar buttons send the other commands.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/command.hpp"
#include "core/view.hpp"
#include "core/view_frame.hpp"
#include "input.hpp"
#include "pie_menu.hpp"
#include "io/scene_json.hpp"
#include "render/look_renderer.hpp"
#include "sim_runner.hpp"
#include "symmetry_ui.hpp"
#include "tip_preview.hpp"
#include "sph2d/shape.hpp"

namespace flowsculpt::studio {

/// What the renderer and the panel need from the 2D engine, copied on the sim thread.
struct ShapeFrame {
  std::vector<float> x, y;
  std::vector<float> vx, vy;  ///< velocities [m/s]: the water look's foam
  std::vector<std::uint32_t> rgba;
  float spacing = 0.01f;
  core::Box2 container{};
  std::vector<std::vector<core::Vec2>> polygons;
  std::vector<float> cx, cy;
  std::vector<std::uint8_t> csel;
  std::vector<core::Vec2> lasso;
  sph2d::ShapeParams params;
  sph2d::Physics physics;  ///< the live viscosity and gravity
  bool attracting = false, scaling = false;
  float flow = 0.0f;
};

/// The engine side (sim thread): a ShapeEngine, driven through a session::History (record,
/// undo, redo), behind SimRunner's Model interface.
class ShapeModel {
 public:
  using Frame = ShapeFrame;
  ShapeModel(const sph2d::SceneDesc& scene, const sph2d::ShapeParams& params, std::string scene_path)
      : engine_(scene, {}, params), history_(engine_), scene_path_(std::move(scene_path)) {}
  core::Status apply(const core::Command& c) { return history_.record(c); }
  void tick() { history_.advance_to(history_.time() + kTick); }
  double time() const { return history_.time(); }
  core::Status undo() { return history_.undo(); }
  core::Status redo() { return history_.redo(); }
  bool can_undo() const { return history_.can_undo(); }
  bool can_redo() const { return history_.can_redo(); }
  std::uint64_t revision() const { return history_.revision(); }
  std::size_t replay(const session::Session& s) { return history_.replay(s); }
  std::size_t open(const session::Session& s) { return history_.open(s); }
  session::Session session() const { return history_.session(scene_path_); }
  void publish(ShapeFrame& f) const;
  std::uint64_t state_hash() const { return engine_.state_hash(); }

 private:
  sph2d::ShapeEngine engine_;
  session::History<sph2d::ShapeEngine> history_;  // after engine_: it holds a reference
  std::string scene_path_;
};

/// The UI side (UI thread): input → Commands, the toolbar and panel, drawing.
class ShapeMode {
 public:
  /// `scene_path`: the scene file, written into saved and autosaved sessions.
  ShapeMode(io::SceneFile file, std::string scene_path);
  /// The renderer, and the scene's background image when it has one (docs/rendering.md).
  core::Status init_gl() {
    core::Status st = renderer_.init();
    if (st.ok() && file_.background_image)
      st = renderer_.set_background_image(file_.background_image->w, file_.background_image->h,
                                          file_.background_image->rgba);
    return st;
  }
  void set_active(bool active) { runner_.set_active(active); }
  /// The part of the framebuffer the picture is framed in (what the toolbar and the panel do
  /// not cover) [framebuffer px]; the zoom and pan stay.
  void set_canvas(core::PixelRect area) { framing_.set_area(area); }
  /// The view's framing: the container fitted into the canvas, zoomed and panned.
  const core::FramedView2D& framing() const { return framing_; }
  /// How the liquid is drawn (the panel's Look; the picture only).
  core::Look2D look() const { return look_; }
  void set_look(core::Look2D look) { look_ = look; }
  void handle(const FrameInput& input);
  void toggle_pause() { runner_.set_clock_paused(!runner_.clock_paused()); }
  bool paused() const { return runner_.clock_paused(); }
  void draw(int fb_w, int fb_h);
  void toolbar();
  void panel();
  /// "particles 1600 | sim 60 ticks/s | t 1.25 s | tool: control stroke".
  std::string hud() const;
  /// The slices of the pie menu in this mode.
  std::vector<PieItem> pie_items();
  /// A Command from another input (the hand tracker), applied at the current time.
  void send_external(core::Command c) { send(std::move(c)); }
  /// Dots drawn over the liquid this frame: the tracked hands projected on the canvas
  /// ([seed000 §3]) [m].
  void set_hand_overlay(const std::vector<core::Vec2>& dots) { hand_dots_ = dots; }
  /// Blowing on the liquid at `level` ≥ 0 ([seed001 §4.5.2] in 2D): the cone's apex at the
  /// pointer (px, py) [framebuffer px], its axis toward the middle of the view. Sends kBlow on a
  /// change (at most 20 times a second), 0 once when it stops.
  void blow(float level, double px, double py, int fb_w, int fb_h, double wall_time);
  /// Undo in the middle of a drag first closes the open stroke (or touch), so the whole
  /// gesture goes and the rest of the drag draws nothing.
  void undo() {
    end_gesture();
    runner_.push_undo();
  }
  void redo() { runner_.push_redo(); }
  bool can_undo() const { return runner_.front().info.can_undo; }
  bool can_redo() const { return runner_.front().info.can_redo; }
  void restore(session::Session s) { runner_.push_replay(std::move(s)); }
  /// Ends an open stroke or touch (before undo, opening a session, the pie menu taking the
  /// input).
  void end_gesture();
  /// Opens a saved session in place of the current work.
  void open(session::Session s) {
    end_gesture();
    runner_.push_open(std::move(s));
  }
  /// The session (copied on the sim thread, in order with the Commands) handed to `done` there.
  void with_session(std::function<void(session::Session)> done) {
    runner_.push_task([done = std::move(done)](const ShapeModel& m) { done(m.session()); });
  }
  const std::string& scene_path() const { return scene_path_; }
  /// Plays a Command stream from now at its own times (a scene's stream, a script).
  void play(std::vector<core::Command> commands) { runner_.push_script(std::move(commands)); }
  /// The session for autosave (published by the sim thread) and its revision.
  auto latest_session() const { return runner_.latest_session(); }
  /// Stops the sim thread; then session() is the History's whole session.
  void stop() { runner_.stop(); }
  session::Session session() const;
  /// After stop(): the engine's state hash (0 when it could not be built).
  std::uint64_t state_hash() const { return runner_.model() ? runner_.model()->state_hash() : 0; }

 private:
  /// The scene's view (look, colours) placed as the framing says, over fb_w × fb_h.
  core::View2D fitted_view(int fb_w, int fb_h) const { return framing_.apply(file_.view, fb_w, fb_h); }
  core::Vec2 to_world(double px, double py) const { return framing_.to_world(px, py); }
  /// The wheel (zoom about the pointer; Ctrl: viscosity), the middle button or Space + left
  /// drag (pan) and Home (frame the container again). True when `e` was one of them.
  bool handle_view(const InputEvent& e, bool keyboard_taken);
  /// Sends attract on or off when the clench (Space or the right button held) changed.
  void update_clench();
  static constexpr double kZoomPerNotch = 1.2;
  void send(core::Command c);
  void touch_at(core::Vec2 p);
  void lift_touch();
  void liquid_sliders();
  void look_selector();

  io::SceneFile file_;
  std::string scene_path_;
  core::FramedView2D framing_;
  SimRunner<ShapeModel> runner_;
  render::LookRenderer2D renderer_;
  core::Look2D look_;        ///< the panel's look (starts as the scene's view.look)
  std::string look_error_;   ///< why the surface look could not draw (shown in the panel)
  // Pointer gestures.
  bool stroking_ = false;
  core::CommandTarget stroke_target_ = core::CommandTarget::kNone;
  std::vector<core::Vec2> stroke_;  // drawn so far (shown at once, before the engine has it)
  double last_px_ = 0, last_py_ = 0;
  bool space_held_ = false, right_held_ = false, attract_sent_ = false;
  bool panning_ = false;       ///< a middle or Space + left drag moves the view
  bool space_panned_ = false;  ///< Space started a pan: no clench until it is released
  bool space_key_ = false;     ///< the keyboard's Space is held (not the gamepad's trigger)
  double pan_x_ = 0, pan_y_ = 0;
  bool touch_mode_ = false, touching_ = false;
  bool both_hands_ = false;  ///< Shift at the touch press: hand 1 mirrors hand 0
  SymmetryControls symmetry_{false, {0.5f * (file_.scene.container.lo.x + file_.scene.container.hi.x),
                                     0.5f * (file_.scene.container.lo.y + file_.scene.container.hi.y), 0.0f}};
  // Toolbar/panel state.
  bool flow_on_ = false;
  float flow_speed_ = 0.3f;
  float visc_s_ = 0.0f, visc_max_ = 0.01f;
  bool wheel_viscosity_ = false;
  std::vector<core::Vec2> hand_dots_;
  float blow_sent_ = 0.0f;
  double blow_sent_at_ = -1e9;
  core::Vec2 blow_apex_{};  ///< viscosity_begin sent (by the wheel or the s slider)
  sph2d::ShapeParams ui_params_;
  sph2d::Physics ui_physics_;
  LiquidTipPreview tip_preview_;  ///< the panel tooltips' live pictures
  std::vector<std::uint32_t> overlay_rgba_;
  std::vector<float> overlay_x_, overlay_y_;
};

}  // namespace flowsculpt::studio
