#pragma once
/// Sketch mode (seed 001): 3D curl-noise particles drawn with a brush on a depth plane under
/// the pointer, an orbit camera, and the hand, eraser, freeze and pause tools on keys.
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/command.hpp"
#include "input.hpp"
#include "input/gamepad.hpp"
#include "pie_menu.hpp"
#include "io/sketch_scene.hpp"
#include "palette.hpp"
#include "render/billboard_renderer.hpp"
#include "render/orbit_camera.hpp"
#include "sim_runner.hpp"
#include "sketch3d/sketch.hpp"
#include "symmetry_ui.hpp"
#include "tip_preview.hpp"

namespace flowsculpt::studio {

/// What the renderer and the panel need from the sketch, copied on the sim thread.
struct SketchFrame {
  std::vector<float> x, y, z;
  std::vector<std::uint32_t> rgba;
  std::vector<std::uint8_t> flags;
  std::uint8_t active_mask = 1;
  std::size_t active = 0;
  sketch3d::ToolState tools;
  sketch3d::SourceValues sources;  ///< the modulation sources now (the matrix's meters)
  sketch3d::Preset settings;
  bool paused = false, frozen = false;
};

/// The engine side (sim thread): a sketch3d::Sketch, driven through a session::History on
/// the sketch's own step, behind SimRunner's Model interface.
class SketchModel {
 public:
  using Frame = SketchFrame;
  SketchModel(sketch3d::Sketch sketch, std::string scene_path)
      : sketch_(std::move(sketch)),
        history_(sketch_, {.tick = double(sketch_.step_seconds())}),
        scene_path_(std::move(scene_path)) {}
  core::Status apply(const core::Command& c);
  void tick() { history_.advance_to(history_.time() + double(sketch_.step_seconds())); }
  double time() const { return history_.time(); }
  core::Status undo();
  core::Status redo();
  bool can_undo() const { return history_.can_undo(); }
  bool can_redo() const { return history_.can_redo(); }
  std::uint64_t revision() const { return history_.revision(); }
  std::size_t replay(const session::Session& s);
  std::size_t open(const session::Session& s);
  session::Session session() const { return history_.session(scene_path_); }
  void publish(SketchFrame& f) const;
  const sketch3d::Sketch& sketch() const { return sketch_; }
  std::uint64_t state_hash() const { return sketch_.state_hash(); }

 private:
  void refresh_frozen();  // from the live stream's last freeze Command

  sketch3d::Sketch sketch_;
  session::History<sketch3d::Sketch> history_;  // after sketch_: it holds a reference
  std::string scene_path_;
  bool frozen_ = false;
};

/// The scene path a Sketch session names when the studio runs on the default volume.
inline constexpr const char* kDefaultSketchScene = "sketch:default";

class SketchMode {
 public:
  /// `file`: the sketch scene (engine settings, preset, camera); the default is an empty
  /// volume. `preset_dirs`: where presets are looked for (the panel lists the first's).
  SketchMode(io::SketchSceneFile file, std::vector<std::string> preset_dirs);
  /// The user's own presets: saved to and listed from `dir` (also one of preset_dirs).
  void set_user_preset_dir(std::string dir);
  /// The renderer, and the scene's background image when it has one (docs/rendering.md).
  core::Status init_gl() {
    core::Status st = renderer_.init();
    if (const auto& im = file_.background_image; st.ok() && im)
      st = renderer_.set_background_image(im->w, im->h, im->rgba);
    return st;
  }
  void set_active(bool active) { runner_.set_active(active); }
  void handle(const FrameInput& input);
  void toggle_pause();
  bool paused() const { return runner_.front().frame.paused; }
  void draw(int fb_w, int fb_h);
  void toolbar();
  void panel();
  std::string hud() const;
  /// The gamepad in the Flystick's roles (input::GamepadMapper); (px, py) is the pointer
  /// [framebuffer px], which the right stick moves.
  void gamepad(const input::GamepadActions& a, const FrameInput& in, double dt, double& px, double& py);
  /// The slices of the pie menu in this mode.
  std::vector<PieItem> pie_items();
  /// The palette's colours as the pie menu's swatches (a click picks one; colour_panel.cpp).
  std::vector<PieSwatch> pie_swatches();
  void toggle_eraser();
  /// Preview mode (seed 001 §5.2.1's request: inspect without altering): only the picture is
  /// drawn (no tool spheres, cursor or cone) and the pointer and gamepad neither draw nor use
  /// tools; orbit, pan and zoom still work.
  void set_preview(bool on);
  /// The picture's style (the panel's Look: style, exposure, fog, floor; the picture only).
  const render::BillboardStyle& style() const { return style_; }
  render::BillboardStyle& style() { return style_; }
  /// The pen's pressure in [0, 1] (0: no pen): the pressure modulation source of brush
  /// Commands, unless the gamepad's trigger gives one.
  void set_pen_pressure(float p) { pen_pressure_ = p; }
  /// The microphone's music levels (level, low, mid, high in [0, 1]): the music sources of
  /// the modulation matrix, sent with brush and blow Commands.
  void set_music(const std::array<float, 4>& levels) { audio_ = levels; }
  /// A Command from another input (the hand tracker), applied at the current time.
  void send_external(core::Command c) { send(std::move(c)); }
  /// Blowing ([seed001 §4.5.2]) at `level` ≥ 0 from the viewer along the view direction; sends
  /// kBlow when the level or the camera changed (at most 20 times a second), and 0 once when
  /// it stops.
  void blow(float level, double wall_time);
  /// Undo in the middle of a brush stroke first ends it, so the whole stroke goes and the
  /// rest of the drag paints nothing.
  void undo() {
    end_gesture();
    runner_.push_undo();
  }
  /// Ends an open brush stroke (before undo, opening a session, the pie menu taking the input).
  void end_gesture() {
    if (brushing_) send({.kind = core::CommandKind::kBrushEnd});
    brushing_ = false;
  }
  void redo() { runner_.push_redo(); }
  bool can_undo() const { return runner_.front().info.can_undo; }
  bool can_redo() const { return runner_.front().info.can_redo; }
  void restore(session::Session s) { runner_.push_replay(std::move(s)); }
  /// Opens a saved session in place of the current work.
  void open(session::Session s) {
    end_gesture();
    runner_.push_open(std::move(s));
  }
  /// The session (copied on the sim thread, in order with the Commands) handed to `done` there.
  void with_session(std::function<void(session::Session)> done) {
    runner_.push_task([done = std::move(done)](const SketchModel& m) { done(m.session()); });
  }
  /// Plays a Command stream from now at its own times (a scene's stream, a script).
  void play(std::vector<core::Command> commands) { runner_.push_script(std::move(commands)); }
  /// Copies the particles on the sim thread, then writes them as OBJ (or binary PLY) to a new
  /// file in the XDG Documents folder on the exporter's thread.
  void export_points(bool ply, class Exporter& exporter);
  auto latest_session() const { return runner_.latest_session(); }
  /// The scene path its sessions name (the file, or kDefaultSketchScene).
  std::string scene_path() const { return file_.path.empty() ? kDefaultSketchScene : file_.path; }
  void stop() { runner_.stop(); }
  /// After stop(): the History's whole session.
  session::Session session() const;
  /// After stop(): the sketch's state hash (0 when it could not be built).
  std::uint64_t state_hash() const { return runner_.model() ? runner_.model()->state_hash() : 0; }

 private:
  void send(core::Command c);
  // The modulation matrix (modulation_panel.cpp): a window of source → target cells (K).
  void modulation_window();
  void modulation_cell(sketch3d::ModSource s, sketch3d::ModTarget t, const sketch3d::Preset& settings);
  // Colour (colour_panel.cpp): palette on keys 1–9, recolour brush (C), hue/saturation/brightness.
  void colour_panel();
  void palette_row();
  void pick_colour(core::Rgba8 c);
  bool colour_key(const InputEvent& e);  ///< 1–9, Shift+1–9, C, K; true when it took the event
  void recolor_at_tip(bool on);
  void toggle_recolor();
  /// A brush Command at the tip with the current modulation sources (joystick, pressure).
  core::Command brush(core::CommandKind kind) const;
  void param_sliders(std::string_view section);  ///< "": every section
  void tool_looks();
  void look_panel();  ///< style, exposure, fog and floor of the picture
  void preset_buttons();
  /// The hovered preset button's tooltip: its live picture and description, then `what`.
  void preset_tip(const std::string& name, const char* what);
  void send_color();
  /// The hand sphere(s) at the tip: hand 0, and with both_hands_ hand 1 at mirrored(tip).
  void send_hands(bool on);
  core::Vec3 mirrored(core::Vec3 p) const;
  void symmetry_guides() const;
  /// The view ray through pixel (px, py) and where it meets the brush's depth plane.
  void pointer_ray(double px, double py, int fb_w, int fb_h, core::Vec3& dir, core::Vec3& tip) const;

  io::SketchSceneFile file_;
  std::vector<std::string> preset_dirs_;
  std::vector<std::string> preset_names_;
  std::string user_preset_dir_;
  std::vector<std::string> user_preset_names_;
  char save_name_[65] = "";
  char save_description_[160] = "";
  std::string save_status_;
  void save_preset_ui();
  static std::vector<std::string> list_presets(const std::string& dir);
  SimRunner<SketchModel> runner_;
  render::BillboardRenderer renderer_;
  render::OrbitCamera camera_;
  render::BillboardStyle style_;
  float depth_ = 0.0f;  ///< brush plane offset from the target's depth along the view [m]
  core::Vec3 tip_{}, dir_{0, 0, -1};
  bool brushing_ = false, orbiting_ = false, panning_ = false, erasing_ = false, hand_ = false;
  bool both_hands_ = false;      ///< Shift+H: hand 1 mirrors hand 0 across the view's centre
  SymmetryControls symmetry_{true, {0.5f * (file_.volume.lo.x + file_.volume.hi.x),
                                    0.5f * (file_.volume.lo.y + file_.volume.hi.y),
                                    0.5f * (file_.volume.lo.z + file_.volume.hi.z)}};
  bool eraser_toggled_ = false;  ///< the eraser stays on without E held (pie menu, gamepad B)
  bool preview_ = false;         ///< only the picture; no drawing (set_preview)
  core::Vec2 joystick_{};        ///< the modulation sources sent with brush Commands
  float blow_sent_ = 0.0f;       ///< the last blow level sent
  double blow_sent_at_ = -1e9;
  core::Vec3 blow_apex_{}, blow_axis_{};
  float pressure_ = 0.0f, pen_pressure_ = 0.0f;
  std::array<float, 4> audio_{};  ///< the microphone's music levels (set_music)
  core::Command blow_sources_{};  ///< joystick, pressure and audio of the last blow sent
  bool show_modulation_ = false;  ///< the modulation matrix window (K)
  Palette palette_;
  bool recoloring_ = false, recolor_toggled_ = false;
  float recolor_strength_ = 0.5f;
  float hsb_[3] = {0, 0, 0};      ///< the pending hue / saturation / brightness adjustment
  static constexpr int kOutline = 0, kSolid = 1, kHidden = 2;
  int hand_look_ = kOutline, eraser_look_ = kOutline;
  double drag_x_ = 0, drag_y_ = 0;
  core::Vec3 last_sent_{};
  sketch3d::Preset ui_settings_;
  float ui_color_[3] = {1, 1, 1};
  sketch3d::PresetLoader preset_loader_;  ///< the presets the tooltips show (preset_dirs_)
  SketchTipPreview tip_preview_;          ///< the tooltips' live pictures
};

}  // namespace flowsculpt::studio
