// flowsculpt-studio end to end under Xvfb (no GPU: Mesa llvmpipe through GLX): the app starts,
// scripted input arrives as real X events (xdotool, XTEST), and the screenshot and recorded
// session show what the script did. Skipped when Xvfb or xdotool is not installed.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/command.hpp"
#include "core/parallel.hpp"
#include "io/command_stream.hpp"
#include "io/png.hpp"
#include "io/preset_json.hpp"
#include "input/leap_ws/test_ws_server.hpp"
#include "io/scene_json.hpp"
#include "io/sketch_scene.hpp"
#include "session/history.hpp"
#include "session/player.hpp"
#include "sketch3d/sketch.hpp"
#include "sph2d/shape.hpp"
#include "support/files.hpp"
#include "support/leap_poses.hpp"
#include "support/pixels.hpp"
#include "support/process.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using flowsculpt::core::Command;
using flowsculpt::core::CommandKind;
using flowsculpt::core::CommandTarget;
using flowsculpt::test::on_path;

pid_t spawn(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env) {
  std::vector<std::string> env_strings(extra_env);
  for (char** e = environ; *e; ++e) env_strings.emplace_back(*e);
  std::vector<char*> args, envp;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  for (auto& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), envp.data()) != 0) return -1;
  return pid;
}

/// Waits up to `seconds` for the process; returns its exit code, or -1 (killed) on timeout.
int wait_exit(pid_t pid, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (std::chrono::steady_clock::now() < end) {
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

/// The Shape view of the last launch, as its --ready-file says ("shape-view S X0 Y0": S pixels
/// per metre, (X0, Y0) the pixel of the world origin): the container framed left of the panel.
struct ShapeView {
  double scale = 960, x0 = 0, y0 = 780;
};
ShapeView g_view;

class Studio : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!on_path("Xvfb") || !on_path("xdotool")) return;
    for (int n = 40 + getpid() % 50; n < 200; ++n) {
      if (fs::exists("/tmp/.X11-unix/X" + std::to_string(n)) || fs::exists("/tmp/.X" + std::to_string(n) + "-lock"))
        continue;
      display_ = n;
      break;
    }
    xvfb_ = spawn({"Xvfb", ":" + std::to_string(display_), "-screen", "0", "1280x800x24", "-nolisten", "tcp"}, {});
    for (int k = 0; k < 100 && !fs::exists("/tmp/.X11-unix/X" + std::to_string(display_)); ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  static void TearDownTestSuite() {
    if (xvfb_ > 0) kill(xvfb_, SIGTERM), wait_exit(xvfb_, 5);
    xvfb_ = -1;
  }

  void SetUp() override {
    if (!on_path("Xvfb") || !on_path("xdotool"))
      GTEST_SKIP() << "Xvfb or xdotool is not on PATH (scripts/install-deps.sh installs both)";
    ASSERT_GT(xvfb_, 0) << "Xvfb did not start";
    scratch_.emplace("studio");
    dir_ = scratch_->path();
    // A small liquid: 20 x 20 particles in a weightless unit box, seen whole.
    scene_ = (dir_ / "small.json").string();
    std::ofstream(scene_) << R"({"name": "studio test", "container": {"min": [0, 0], "max": [1, 1]},
      "spacing": 0.01, "physics": {"rest_density": 1000, "gravity": [0, 0], "viscosity": 1e-4},
      "fluid": [{"box": {"min": [0.25, 0.35], "max": [0.45, 0.55]}, "color": "#2a6fb0"}],
      "view": {"center": [0.5, 0.5], "width": 1.0, "size": [960, 600], "fps": 60}, "duration": 5})";
  }
  std::string display() const {
    std::string d(1, ':');  // (":" + to_string trips g++ 12's false -Wrestrict)
    return d += std::to_string(display_);
  }
  /// Runs xdotool with `args` on the test display.
  void xdo(const std::string& args) const {
    ASSERT_EQ(std::system(("DISPLAY=" + display() + " xdotool " + args).c_str()), 0) << args;
  }
  /// The test's own autosave folder ($XDG_STATE_HOME/flowsculpt).
  fs::path state_dir() const { return dir_ / "state" / "flowsculpt"; }
  /// Starts the studio with `args`, waits for its window and lets it draw a few frames. Its
  /// XDG_STATE_HOME is the test's folder; without a --restore in `args` it never offers one.
  pid_t launch(std::vector<std::string> args) {
    if (!prompt_ && std::find(args.begin(), args.end(), "--restore") == args.end())
      args.emplace_back("--no-restore-prompt");
    args.insert(args.begin(), binary_);
    const fs::path ready = dir_ / "ready";
    fs::remove(ready);
    for (const char* a : {"--size", "960x600", "--screenshot", "", "--save-session", "", "--ready-file", ""})
      args.emplace_back(a);
    args[args.size() - 5] = (dir_ / "shot.png").string();
    args[args.size() - 3] = (dir_ / "session.jsonl").string();
    args[args.size() - 1] = ready.string();
    if (!sized_) args.erase(args.end() - 8, args.end() - 6);  // the remembered size
    // Its own XDG_CONFIG_HOME too: the remembered settings (studio.json) are the test's.
    std::vector<std::string> env = {"DISPLAY=" + display(), "LIBGL_ALWAYS_SOFTWARE=1",
                                    "XDG_STATE_HOME=" + (dir_ / "state").string(),
                                    "XDG_CONFIG_HOME=" + (dir_ / "config").string()};
    env.insert(env.end(), extra_env_.begin(), extra_env_.end());
    const pid_t pid = spawn(args, env);
    EXPECT_GT(pid, 0);
    const int found = std::system(("DISPLAY=" + display() +
                                   " timeout 20 xdotool search --sync --onlyvisible --name flowsculpt-studio >/dev/null")
                                      .c_str());
    EXPECT_EQ(found, 0) << "the studio window did not appear";
    // Input only once the studio has drawn its first frames (it says so with --ready-file).
    for (int k = 0; k < 300 && !fs::exists(ready); ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_TRUE(fs::exists(ready)) << "the studio did not get ready within 30 s";
    std::string tag;
    std::istringstream(flowsculpt::test::read_text(ready)) >> tag >> g_view.scale >> g_view.x0 >> g_view.y0;
    EXPECT_EQ(tag, "shape-view") << "the ready file names the Shape view";
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    return pid;
  }
  /// Starts the studio in Sketch mode and opens the pie menu (key m) with the pointer at
  /// 300, 300.
  pid_t launch_with_the_pie_open() {
    const pid_t pid = launch({"--scene", scene_, "--mode", "sketch"});
    xdo("mousemove 300 300");
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    xdo("key m");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    return pid;
  }
  /// A left-button drag through `points` (window pixels; the window sits at the screen origin).
  void drag(const std::vector<std::pair<int, int>>& points, const std::string& modifier = "") {
    xdo("mousemove " + std::to_string(points[0].first) + " " + std::to_string(points[0].second));
    // Let the studio see the pointer arrive (a frame or more) before the button goes down.
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    if (!modifier.empty()) xdo("keydown " + modifier);
    xdo("mousedown 1");
    for (std::size_t k = 1; k < points.size(); ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(40));
      xdo("mousemove " + std::to_string(points[k].first) + " " + std::to_string(points[k].second));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(80));
    xdo("mouseup 1");
    if (!modifier.empty()) xdo("keyup " + modifier);
  }
  /// Escape, then the exit code (the app saves its screenshot and session first).
  int quit(pid_t pid) {
    xdo("key Escape");
    return wait_exit(pid, 20);
  }
  flowsculpt::io::Image shot() const {
    auto img = flowsculpt::io::read_png((dir_ / "shot.png").string());
    EXPECT_TRUE(img.ok()) << (img.ok() ? "" : img.error().message);
    return img.ok() ? img.value() : flowsculpt::io::Image{};
  }
  flowsculpt::session::Session full_session(const std::string& name) const {
    auto s = flowsculpt::io::load_session((dir_ / name).string());
    EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
    return s.ok() ? s.value() : flowsculpt::session::Session{};
  }
  std::vector<Command> session(const std::string& name) const {
    auto s = flowsculpt::io::load_command_stream((dir_ / name).string());
    EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
    return s.ok() ? s.value() : std::vector<Command>{};
  }

  /// A run that crashed with one stroke (begin, extend, end) in its autosave, 2.5 s in.
  void fake_crash() const {
    fs::create_directories(state_dir());
    flowsculpt::session::Session s;
    s.scene_path = scene_;
    s.commands = {{.t = 0.5, .kind = CommandKind::kStrokeBegin, .target = CommandTarget::kControl, .point = {0.2f, 0.25f}},
                  {.t = 0.6, .kind = CommandKind::kStrokeExtend, .point = {0.4f, 0.25f}},
                  {.t = 0.7, .kind = CommandKind::kStrokeEnd}};
    s.action_starts = {0};
    s.time = 2.5;
    ASSERT_TRUE(flowsculpt::io::save_session((state_dir() / "autosave.jsonl").string(), s).ok());
    std::ofstream(state_dir() / "running") << "";
  }

  bool prompt_ = false;  ///< launch() lets the studio offer a crashed run's autosave
  bool sized_ = true;    ///< launch() gives --size 960x600 (else the remembered size)
  std::vector<std::string> extra_env_;  ///< more NAME=value for the studio (before the test's own)
  std::string binary_ = FLOWSCULPT_STUDIO;  ///< what launch() starts
  static inline int display_ = 99;
  static inline pid_t xvfb_ = -1;
  std::optional<flowsculpt::test::ScratchDir> scratch_;  ///< the test's folder, kept if it fails
  fs::path dir_;
  std::string scene_;
};

struct Px {
  int r, g, b;
};
Px at(const flowsculpt::io::Image& img, int x, int y) {
  const flowsculpt::core::Rgba8 p = flowsculpt::test::pixel_at(img.rgba, img.w, x, y);
  return {p.r, p.g, p.b};
}
int distance(Px a, Px b) { return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b); }

// World (x, y) [m] to window pixels by the last launch's Shape view.
std::pair<int, int> px(float x, float y) {
  return {int(std::lround(g_view.x0 + x * g_view.scale)), int(std::lround(g_view.y0 - y * g_view.scale))};
}

TEST_F(Studio, ShapeStrokeIsRecordedAndDrawnWithTheFluidInPlace) {
  const pid_t pid = launch({"--scene", scene_});
  std::vector<std::pair<int, int>> path;
  for (int k = 0; k <= 8; ++k) path.push_back(px(0.15f + 0.05f * k, 0.25f));  // under the fluid
  drag(path);
  xdo("keydown space");  // the left hand's clench: attract
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  xdo("keyup space");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(quit(pid), 0);

  const std::vector<Command> cmds = session("session.jsonl");
  std::size_t begin = cmds.size(), extends = 0, end = cmds.size(), attract_on = cmds.size(), attract_off = cmds.size();
  for (std::size_t k = 0; k < cmds.size(); ++k) {
    const Command& c = cmds[k];
    if (c.kind == CommandKind::kStrokeBegin && begin == cmds.size()) {
      begin = k;
      EXPECT_EQ(c.target, CommandTarget::kControl);
      EXPECT_NEAR(c.point.x, 0.15f, 0.005f);
      EXPECT_NEAR(c.point.y, 0.25f, 0.005f);
    }
    if (c.kind == CommandKind::kStrokeExtend) {
      ++extends;
      EXPECT_NEAR(c.point.y, 0.25f, 0.005f);
    }
    if (c.kind == CommandKind::kStrokeEnd) end = k;
    if (c.kind == CommandKind::kAttract) (c.on ? attract_on : attract_off) = k;
  }
  ASSERT_LT(begin, cmds.size()) << "no stroke_begin recorded";
  EXPECT_GE(extends, 4u);
  ASSERT_LT(end, cmds.size());
  EXPECT_LT(begin, end);
  EXPECT_NEAR(cmds[end - 1].point.x, 0.55f, 0.005f) << "the stroke ends where the drag ended";
  EXPECT_LT(end, attract_on);
  EXPECT_LT(attract_on, attract_off) << "Space pressed then released";

  const auto img = shot();
  ASSERT_EQ(img.w, 960);
  ASSERT_EQ(img.h, 600);
  const Px paper{246, 244, 240};
  const auto [fx, fy] = px(0.35f, 0.45f);
  EXPECT_GT(distance(at(img, fx, fy), paper), 60) << "fluid at the centre of the liquid's box";
  const Px fluid = at(img, fx, fy);
  EXPECT_GT(fluid.b, fluid.r + 30) << "the liquid is blue";
  const auto [bx, by] = px(0.1f, 0.45f);
  EXPECT_LT(distance(at(img, bx, by), paper), 8) << "paper where there is no liquid";
  // Control particles along the drawn path: orange (selected) or brown dots, in the scene
  // below the toolbar and left of the panel.
  int orange = 0, orange_elsewhere = 0;
  for (int y = 70; y < img.h; ++y)
    for (int x = 0; x < 620; ++x) {
      const Px p = at(img, x, y);
      if (p.r > 110 && p.r > p.g + 40 && p.g > p.b + 20 && p.b < 90)
        ++(std::abs(y - path[0].second) <= 6 ? orange : orange_elsewhere);
    }
  EXPECT_GT(orange, 30) << "control particles drawn along the stroke";
  EXPECT_LT(orange_elsewhere, orange / 2);
}

TEST_F(Studio, SketchStrokeIsRecordedAndPaintsAlongThePath) {
  const pid_t pid = launch({"--mode", "sketch"});
  std::vector<std::pair<int, int>> path;
  for (int x = 200; x <= 500; x += 30) path.push_back({x, 400});
  drag(path);
  xdo("mousemove 600 560");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(quit(pid), 0);

  const std::vector<Command> cmds = session("session.sketch.jsonl");
  int begins = 0, extends = 0, ends = 0;
  for (const Command& c : cmds) {
    begins += c.kind == CommandKind::kBrushBegin;
    extends += c.kind == CommandKind::kBrushExtend;
    ends += c.kind == CommandKind::kBrushEnd;
    if (c.kind == CommandKind::kBrushBegin || c.kind == CommandKind::kBrushExtend) {
      EXPECT_LT(c.direction.z, -0.5f) << "the brush points along the view ray (into the screen)";
    }
  }
  EXPECT_EQ(begins, 1);
  EXPECT_GE(extends, 5);
  EXPECT_EQ(ends, 1);
  EXPECT_TRUE(session("session.jsonl").empty()) << "nothing was done in Shape mode";

  const auto img = shot();
  ASSERT_EQ(img.w, 960);
  const Px gray{192, 192, 192};
  int changed = 0, total = 0;
  for (int x = 220; x <= 460; x += 4) {
    int best = 0;
    for (int y = 392; y <= 408; ++y) best = std::max(best, distance(at(img, x, y), gray));
    changed += best > 15, ++total;
  }
  EXPECT_GT(changed, total * 6 / 10) << changed << " of " << total << " columns show paint along the stroke";
  EXPECT_LT(distance(at(img, 100, 200), gray), 6) << "light gray background away from the stroke";
}

TEST_F(Studio, TabSwitchesModeAndPauseTurnsTheBackgroundDarkGray) {
  const pid_t pid = launch({"--scene", scene_});
  xdo("mousemove 100 560");
  xdo("key Tab");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  xdo("key p");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(quit(pid), 0);
  const auto img = shot();
  ASSERT_EQ(img.w, 960);
  EXPECT_LT(distance(at(img, 100, 200), Px{56, 56, 56}), 6) << "the paused sketch's dark gray";
  const std::vector<Command> cmds = session("session.sketch.jsonl");
  ASSERT_EQ(cmds.size(), 1u);
  EXPECT_EQ(cmds[0].kind, CommandKind::kPause);
  EXPECT_TRUE(cmds[0].on);
}

std::vector<float> stroke_begins(const flowsculpt::session::Session& s);

// Sketch mode's pie: Brush..., Fluid..., Tools..., Presets..., Pause, Freeze, Eraser, Export...
// clockwise from the top, 45° each, the ring 34..120 px around where it opened.
TEST_F(Studio, PieMenuOpensAtThePointerAndHighlightsTheSliceUnderIt) {
  const pid_t pid = launch_with_the_pie_open();
  xdo("mousemove 317 202");  // in the top slice, off its label
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  kill(pid, SIGTERM);  // quits like closing the window: the screenshot shows the open menu
  ASSERT_EQ(wait_exit(pid, 20), 0);
  const auto img = shot();
  ASSERT_EQ(img.w, 960);
  const Px hot = at(img, 317, 202);
  EXPECT_TRUE(hot.r > 200 && hot.g > 90 && hot.g < 150 && hot.b < 80) << "the slice under the pointer is orange: "
                                                                      << hot.r << "," << hot.g << "," << hot.b;
  for (auto [x, y] : {std::pair{317, 398}, std::pair{398, 317}, std::pair{202, 283}}) {  // bottom, right, left
    const Px p = at(img, x, y);
    EXPECT_LT(distance(p, Px{52, 56, 64}), 40) << "the other slices are dark at " << x << "," << y << ": " << p.r
                                               << "," << p.g << "," << p.b;
  }
  const Px gray = at(img, 100, 560);
  EXPECT_GT(distance(at(img, 300 + 200, 300), Px{52, 56, 64}), 100) << "outside the ring: the scene";
  EXPECT_GT(gray.r, 150) << "the sketch's light background where the menu is not";
  EXPECT_TRUE(session("session.sketch.jsonl").empty()) << "opening the menu sent nothing";
}

// V: preview mode shows only the picture (no toolbar, panel, HUD or brush cursor) and the
// pointer does not draw; Escape leaves it (without quitting) and the menus come back.
TEST_F(Studio, PreviewShowsOnlyThePictureAndTheMouseDoesNotDraw) {
  const pid_t pid = launch({"--mode", "sketch"});
  xdo("mousemove 450 300");
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  xdo("key v");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  drag({{250, 300}, {300, 300}, {350, 300}, {400, 300}, {450, 300}});
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  kill(pid, SIGTERM);  // quits like closing the window, in preview
  ASSERT_EQ(wait_exit(pid, 20), 0);
  const auto img = shot();
  ASSERT_EQ(img.w, 960);
  const Px gray{192, 192, 192};
  for (auto [x, y] : {std::pair{20, 12}, std::pair{480, 30}, std::pair{900, 300}, std::pair{800, 560},
                      std::pair{450, 300}, std::pair{300, 300}}) {  // toolbar, HUD, panel, cursor, stroke
    EXPECT_LT(distance(at(img, x, y), gray), 6) << "only the empty picture at " << x << "," << y;
  }
  for (const Command& c : session("session.sketch.jsonl"))
    EXPECT_NE(c.kind, CommandKind::kBrushBegin) << "the drag in preview drew nothing";

  // Escape leaves the preview and does not quit; the panel is back.
  const pid_t again = launch({"--mode", "sketch"});
  xdo("key v");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  xdo("key Escape");
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  int status = 0;
  EXPECT_EQ(waitpid(again, &status, WNOHANG), 0) << "Escape in preview did not quit";
  kill(again, SIGTERM);
  ASSERT_EQ(wait_exit(again, 20), 0);
  EXPECT_GT(distance(at(shot(), 900, 300), gray), 20) << "the settings panel is drawn again";
}

TEST_F(Studio, PieMenuSliceActsAndTheClickDoesNotReachTheScene) {
  const pid_t pid = launch_with_the_pie_open();
  xdo("mousemove 317 398");  // the bottom slice: Pause
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  xdo("click 1");
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  ASSERT_EQ(quit(pid), 0);  // the menu closed with the click: Escape quits
  const std::vector<Command> cmds = session("session.sketch.jsonl");
  ASSERT_EQ(cmds.size(), 1u) << "one pause, and no brush stroke from the click";
  EXPECT_EQ(cmds[0].kind, CommandKind::kPause);
  EXPECT_TRUE(cmds[0].on);
  EXPECT_LT(distance(at(shot(), 100, 200), Px{56, 56, 56}), 6) << "paused: dark gray";
}

TEST_F(Studio, ScreenshotsAndClipGoToTheXdgFoldersWithoutOverwriting) {
  const fs::path home = dir_ / "home";
  fs::create_directories(dir_ / "config");
  std::ofstream(dir_ / "config" / "user-dirs.dirs") << "XDG_PICTURES_DIR=\"$HOME/Bilder\"\n";
  extra_env_ = {"HOME=" + home.string(), "XDG_CONFIG_HOME=" + (dir_ / "config").string(),
                "XDG_VIDEOS_DIR=" + (dir_ / "vids").string()};
  const pid_t pid = launch({"--scene", scene_});
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // a second and a half of clip
  xdo("key F12");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  xdo("key F12");
  xdo("key shift+F12");
  const fs::path pictures = home / "Bilder" / "flowsculpt", videos = dir_ / "vids" / "flowsculpt";
  auto count = [](const fs::path& d, const std::string& ext) {
    int n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(d, ec)) n += e.path().extension() == ext && fs::file_size(e.path()) > 0;
    return n;
  };
  for (int k = 0; k < 200 && (count(pictures, ".png") < 2 || count(videos, ".mp4") < 1); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_EQ(quit(pid), 0);
  ASSERT_EQ(count(pictures, ".png"), 2) << "two screenshots, two names";
  for (const auto& e : fs::directory_iterator(pictures)) {
    EXPECT_EQ(e.path().filename().string().rfind("flowsculpt-", 0), 0u) << e.path();
    auto img = flowsculpt::io::read_png(e.path().string());
    ASSERT_TRUE(img.ok());
    EXPECT_EQ(img.value().w, 960);
    const Px paper{246, 244, 240};
    EXPECT_LT(distance(at(img.value(), 5, 5), paper), 8) << "the picture without the toolbar";
    const auto [fx, fy] = px(0.35f, 0.45f);
    EXPECT_GT(distance(at(img.value(), fx, fy), paper), 60) << "the liquid";
  }
  ASSERT_EQ(count(videos, ".mp4"), 1);
  const fs::path mp4 = fs::directory_iterator(videos)->path();
  const std::string probe = (dir_ / "probe.txt").string();
  ASSERT_EQ(std::system(("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
                         "stream=codec_name,width,height,nb_read_frames -of csv=p=0 '" + mp4.string() + "' > '" + probe + "'")
                            .c_str()),
            0);
  std::ifstream in(probe);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("h264,960,600,", 0), 0u) << line;
  EXPECT_GE(std::stoi(line.substr(line.rfind(',') + 1)), 20) << "at least 2/3 s at 30 fps: " << line;
}

/// A Sketch on the default volume the studio opens without a sketch scene, with `s` replayed
/// into it through a History (as the studio records it); an error when one is refused.
flowsculpt::core::Result<flowsculpt::sketch3d::Sketch> replayed_default_sketch(const flowsculpt::session::Session& s) {
  const flowsculpt::io::SketchSceneFile f;
  flowsculpt::sketch3d::EngineParams params;
  params.volume = f.volume, params.cell_size = f.cell_size, params.capacity = f.capacity;
  auto sketch = flowsculpt::sketch3d::Sketch::create(params, {}, f.seed);
  if (!sketch) return sketch.error();
  flowsculpt::session::History<flowsculpt::sketch3d::Sketch> history(sketch.value(),
                                                                    {.tick = double(sketch.value().step_seconds())});
  if (const std::size_t refused = history.replay(s); refused > 0)
    return flowsculpt::core::Error{std::to_string(refused) + " Commands refused"};
  return sketch;
}

TEST_F(Studio, SavedSessionsReplayHeadlessToTheAppsStateHash) {
  const std::string hashes = (dir_ / "hashes.txt").string();
  const pid_t pid = launch({"--scene", scene_, "--state-hash-file", hashes});
  std::vector<std::pair<int, int>> path;
  for (int k = 0; k <= 6; ++k) path.push_back(px(0.2f + 0.05f * k, 0.3f));
  drag(path);
  xdo("keydown space");
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  xdo("keyup space");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  xdo("key Tab");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  drag({{200, 300}, {260, 320}, {320, 300}, {380, 280}});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(quit(pid), 0);
  std::ifstream in(hashes);
  std::string shape_name, sketch_name, shape_hex, sketch_hex;
  in >> shape_name >> shape_hex >> sketch_name >> sketch_hex;
  ASSERT_EQ(shape_name, "shape");
  ASSERT_EQ(sketch_name, "sketch");

  // Shape: the scene file and the saved session, nothing of the app.
  const flowsculpt::session::Session shape_session = full_session("session.jsonl");
  ASSERT_GE(shape_session.commands.size(), 5u);
  auto scene = flowsculpt::io::load_scene(scene_);
  ASSERT_TRUE(scene.ok());
  flowsculpt::sph2d::ShapeEngine shape(scene.value().scene);
  flowsculpt::session::History<flowsculpt::sph2d::ShapeEngine> shape_history(shape);
  EXPECT_EQ(shape_history.replay(shape_session), 0u);
  char hex[32];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(shape.state_hash()));
  EXPECT_EQ(hex, shape_hex) << "Shape session replayed to t " << shape_session.time;

  // Sketch: the default volume the studio opens without a sketch scene.
  const flowsculpt::session::Session sketch_session = full_session("session.sketch.jsonl");
  ASSERT_GE(sketch_session.commands.size(), 3u);
  auto sketch = replayed_default_sketch(sketch_session);
  ASSERT_TRUE(sketch.ok());
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(sketch.value().state_hash()));
  EXPECT_EQ(hex, sketch_hex) << "Sketch session replayed to t " << sketch_session.time;
}

/// LeakSanitizer's report blocks ("Direct leak of ..." up to the blank line) whose allocation
/// stack names a function of ours: a frame "in NAME" that is not the allocator itself. Leaks of
/// Mesa's llvmpipe (two 56-byte blocks from swrast_dri.so at context creation, found with gdb),
/// whose frames have no symbols because the driver has no frame pointers, do not count.
std::vector<std::string> own_leaks(const std::string& report) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while ((at = report.find(" leak of ", at)) != std::string::npos) {
    const std::size_t start = report.rfind('\n', at) + 1, end = report.find("\n\n", at);
    const std::string block = report.substr(start, end == std::string::npos ? std::string::npos : end - start);
    bool ours = false;
    std::istringstream lines(block);
    for (std::string line; std::getline(lines, line) && !ours;) {
      // "    #3 0x55d0c0ffee00 in flowsculpt::studio::run(...) /work/main/apps/studio/studio.cpp:179"
      const std::size_t hash = line.find_first_not_of(' ');
      if (hash == std::string::npos || line[hash] != '#') continue;
      const std::size_t in = line.find(" in ");
      if (in == std::string::npos) continue;  // an address without a symbol
      const std::string name = line.substr(in + 4);
      ours = !(name.rfind("__interceptor_", 0) == 0 || name.rfind("operator new", 0) == 0 ||
               name.rfind("malloc", 0) == 0 || name.rfind("calloc", 0) == 0 || name.rfind("realloc", 0) == 0);
    }
    if (ours) out.push_back(block);
    at = end == std::string::npos ? report.size() : end;
  }
  return out;
}

// The issue's "exit is clean (no leaks under ASan)": the studio's own code built with
// AddressSanitizer + UBSan (flowsculpt-studio-asan) runs a session through both modes, the pie
// menu and an export, and exits without a sanitizer error or a leak of its own.
TEST_F(Studio, ExitIsCleanUnderAddressSanitizer) {
  const std::string asan = FLOWSCULPT_STUDIO_ASAN;
  if (asan.empty()) GTEST_SKIP() << "flowsculpt-studio-asan is not built (FLOWSCULPT_STUDIO_ASAN=OFF)";
  binary_ = asan;
  auto run = [&](bool control) {
    const std::string log = (dir_ / (control ? "asan-control.txt" : "asan.txt")).string();
    extra_env_ = {"ASAN_OPTIONS=detect_leaks=1:log_path=" + log, "LSAN_OPTIONS=exitcode=0",
                  "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1", "HOME=" + (dir_ / "home").string()};
    if (control) extra_env_.emplace_back("FLOWSCULPT_STUDIO_TEST_LEAK=1");
    const pid_t pid = launch({"--scene", scene_, "--frames", control ? "30" : "100000"});
    if (!control) {
      drag({{200, 300}, {260, 320}, {320, 300}});
      xdo("key m");
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      xdo("key m");
      xdo("key F12");
      xdo("key Tab");
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      drag({{200, 300}, {260, 320}, {320, 300}});
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      EXPECT_EQ(quit(pid), 0);
    } else {
      EXPECT_EQ(wait_exit(pid, 60), 0);
    }
    std::string report;
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename().string().rfind(fs::path(log).filename().string(), 0) == 0) {
        std::ifstream in(e.path());
        report.append(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
      }
    return report;
  };
  const std::string report = run(false);
  EXPECT_EQ(report.find("ERROR: AddressSanitizer"), std::string::npos) << report;
  EXPECT_EQ(report.find("runtime error"), std::string::npos) << report;
  const auto leaks = own_leaks(report);
  EXPECT_TRUE(leaks.empty()) << leaks.size() << " leaks of the studio's own:\n" << (leaks.empty() ? "" : leaks[0]);
  // The control: a block the studio leaks on purpose is found and attributed to main().
  const auto control = own_leaks(run(true));
  ASSERT_EQ(control.size(), 1u) << "the leak test did not see the planted leak";
  EXPECT_NE(control[0].find("main"), std::string::npos) << control[0];
}

TEST_F(Studio, CtrlZInTheMiddleOfADragUndoesTheWholeStrokeAndTheRestDrawsNothing) {
  const pid_t pid = launch({"--scene", scene_});
  const auto [x0, y0] = px(0.2f, 0.25f);
  xdo("mousemove " + std::to_string(x0) + " " + std::to_string(y0));
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  xdo("mousedown 1");
  for (int k = 1; k <= 4; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
    xdo("mousemove " + std::to_string(x0 + 20 * k) + " " + std::to_string(y0));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  xdo("key ctrl+z");
  for (int k = 5; k <= 8; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
    xdo("mousemove " + std::to_string(x0 + 20 * k) + " " + std::to_string(y0));
  }
  xdo("mouseup 1");
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  ASSERT_EQ(quit(pid), 0);
  const flowsculpt::session::Session s = full_session("session.jsonl");
  EXPECT_TRUE(s.commands.empty()) << s.commands.size() << " Commands left; the first: "
                                  << (s.commands.empty() ? "" : flowsculpt::io::to_json_line(s.commands[0]));
}

// The hand tracker in the studio: a Leap v6 service on 127.0.0.1 (TestWsServer) streams a right
// hand drawing with its index finger, then holding a fist; the studio's session has the
// control stroke (Table 1, row 3) and its screenshot the hand drawn over the liquid.
TEST_F(Studio, LeapHandDrawsAControlStrokeAndIsDrawnOverTheLiquid) {
  using flowsculpt::test::Hands;
  std::vector<flowsculpt::input::ServedMessage> script;
  Hands h;
  h.right = true;
  h.right_pose.fingers = ".I...";
  const double fps = 110.0;
  int index = 0;
  for (int k = 0; k < 80; ++k, ++index) {  // the index sweeps 100 mm to the right
    h.right_palm = {-150.0f + 1.25f * float(k), 200.0f, 0.0f};
    script.push_back(flowsculpt::input::ServedMessage::text(flowsculpt::test::frame_text(index, fps, h)));
  }
  h.right_pose.fingers = ".....";  // a fist: the stroke ends, the hand stays in view
  for (int k = 0; k < 2000; ++k, ++index)
    script.push_back(flowsculpt::input::ServedMessage::text(flowsculpt::test::frame_text(index, fps, h)));
  flowsculpt::input::TestWsServerOptions options;
  options.script = std::move(script);
  options.interval_s = 1.0 / fps;
  options.wait_for_client_message = true;
  auto server = flowsculpt::input::TestWsServer::start(options);
  ASSERT_TRUE(server.ok()) << server.error().message;
  const std::string url = "ws://127.0.0.1:" + std::to_string(server.value()->port()) + "/v6.json";
  const pid_t pid = launch({"--scene", scene_, "--hands", url});
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  ASSERT_EQ(quit(pid), 0);
  const std::vector<Command> cmds = session("session.jsonl");
  std::size_t begins = 0, extends = 0, ends = 0;
  for (const Command& c : cmds) {
    if (c.kind == CommandKind::kStrokeBegin) {
      ++begins;
      EXPECT_EQ(c.target, CommandTarget::kControl);
    }
    extends += c.kind == CommandKind::kStrokeExtend;
    ends += c.kind == CommandKind::kStrokeEnd;
  }
  EXPECT_EQ(begins, 1u);
  EXPECT_GE(extends, 5u);
  EXPECT_EQ(ends, 1u) << "the fist ends the stroke";
  // The hand (palm at −70 mm → canvas x ≈ 0.2) in pencil gray over the liquid's box.
  const auto img = shot();
  ASSERT_EQ(img.w, 960);
  int gray = 0;
  for (int y = px(0, 0.5625f).second; y < px(0, 0.4375f).second; ++y)
    for (int x = px(0.1f, 0).first; x < px(0.34f, 0).first; ++x) {
      const Px p = at(img, x, y);
      gray += p.r < 140 && p.g < 140 && p.b < 150 && std::abs(p.r - p.b) < 30;
    }
  EXPECT_GT(gray, 40) << "the tracked hand's dots";
}

TEST_F(Studio, CtrlSSavesTheSessionAndOpenSessionReopensItExactly) {
  extra_env_ = {"XDG_DOCUMENTS_DIR=" + (dir_ / "docs").string()};
  const std::string hashes = (dir_ / "hashes.txt").string();
  pid_t pid = launch({"--scene", scene_, "--state-hash-file", hashes});
  std::vector<std::pair<int, int>> path;
  for (int k = 0; k <= 6; ++k) path.push_back(px(0.2f + 0.05f * k, 0.3f));
  drag(path);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  xdo("key ctrl+s");
  const fs::path saved_dir = dir_ / "docs" / "flowsculpt";
  auto saved = [&] {
    std::vector<fs::path> out;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(saved_dir, ec))
      if (e.path().extension() == ".jsonl" && fs::file_size(e.path()) > 0) out.push_back(e.path());
    return out;
  };
  for (int k = 0; k < 100 && saved().empty(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(quit(pid), 0);
  ASSERT_EQ(saved().size(), 1u);
  const fs::path file = saved()[0];
  auto s = flowsculpt::io::load_session(file.string());
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s.value().scene_path, scene_);
  EXPECT_EQ(stroke_begins(s.value()).size(), 1u);

  // Reopened (its own scene: no --scene), it is the session, undo history and all.
  fs::remove(dir_ / "session.jsonl");
  pid = launch({"--open-session", file.string(), "--state-hash-file", hashes});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(quit(pid), 0);
  const flowsculpt::session::Session reopened = full_session("session.jsonl");
  EXPECT_EQ(reopened.commands, s.value().commands);
  EXPECT_EQ(reopened.action_starts, s.value().action_starts);
  EXPECT_GE(reopened.time, s.value().time);
}

TEST_F(Studio, HoldingBBlowsFromThePointerTowardTheMiddleWithoutAMicrophone) {
  const pid_t pid = launch({"--scene", scene_, "--mic", "off"});
  const auto [ax, ay] = px(0.1f, 0.45f);  // left of the liquid
  xdo("mousemove " + std::to_string(ax) + " " + std::to_string(ay));
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  xdo("keydown b");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  xdo("keyup b");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(quit(pid), 0);
  const std::vector<Command> cmds = session("session.jsonl");
  ASSERT_GE(cmds.size(), 2u);
  EXPECT_EQ(cmds.front().kind, CommandKind::kBlow);
  EXPECT_FLOAT_EQ(cmds.front().value, 1.0f);
  EXPECT_NEAR(cmds.front().position.x, 0.1f, 0.005f);
  EXPECT_NEAR(cmds.front().position.y, 0.45f, 0.005f);
  EXPECT_GT(cmds.front().direction.x, 0.99f) << "toward the middle of the view (0.5, 0.5)";
  EXPECT_EQ(cmds.back().kind, CommandKind::kBlow);
  EXPECT_EQ(cmds.back().value, 0.0f) << "released: blowing stops";
}

// Positions of the Sketch panel's preset fields for the ImGui default font at 960x600.
TEST_F(Studio, SavePresetWritesTheUsersPresetAndRefusesAShippedName) {
  extra_env_ = {"XDG_DATA_HOME=" + (dir_ / "share").string()};
  const pid_t pid = launch({"--scene", scene_, "--mode", "sketch"});
  auto save_as = [&](const std::string& name) {
    xdo("mousemove 700 151");
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    xdo("click --repeat 2 1");
    // Held for a few frames: ImGui 1.86 reads key state once per frame, so a press and
    // release within one slow (loaded llvmpipe) frame would be missed.
    for (const char* key : {"ctrl+a", "BackSpace"}) {
      xdo(std::string("keydown ") + key);
      std::this_thread::sleep_for(std::chrono::milliseconds(150));
      xdo(std::string("keyup ") + key);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    xdo("type --delay 60 " + name);
    xdo("mousemove 680 197");
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    xdo("click 1");
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
  };
  save_as("ink");     // shipped: refused
  save_as("my-ink");  // the user's
  const fs::path dir = dir_ / "share" / "flowsculpt" / "presets";
  // The save happens on the frame that sees the click: wait for it rather than for a fixed time.
  for (int k = 0; k < 100 && !fs::exists(dir / "my-ink.json"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_EQ(quit(pid), 0);
  EXPECT_FALSE(fs::exists(dir / "ink.json")) << "a shipped name is not saved over";
  ASSERT_TRUE(fs::exists(dir / "my-ink.json"));
  auto preset = flowsculpt::io::load_preset((dir / "my-ink.json").string());
  ASSERT_TRUE(preset.ok()) << preset.error().message;
  EXPECT_EQ(preset.value().brush.density, flowsculpt::sketch3d::Preset{}.brush.density) << "the settings in use";
}

/// Stroke begins recorded in `s` and the y of each [m].
std::vector<float> stroke_begins(const flowsculpt::session::Session& s) {
  std::vector<float> ys;
  for (const Command& c : s.commands)
    if (c.kind == CommandKind::kStrokeBegin) ys.push_back(c.point.y);
  return ys;
}

TEST_F(Studio, CtrlZUndoesTheLastStrokeAndCtrlShiftZRedoesIt) {
  const pid_t pid = launch({"--scene", scene_});
  std::vector<std::pair<int, int>> low, high;
  for (int k = 0; k <= 6; ++k) low.push_back(px(0.15f + 0.05f * k, 0.25f)), high.push_back(px(0.15f + 0.05f * k, 0.7f));
  const auto pause = [] { std::this_thread::sleep_for(std::chrono::milliseconds(600)); };
  drag(low);
  pause();
  drag(high);
  pause();
  xdo("key ctrl+z");  // the second stroke goes
  pause();
  xdo("key ctrl+shift+z");  // it comes back
  pause();
  xdo("key ctrl+z");  // and goes again
  pause();
  ASSERT_EQ(quit(pid), 0);

  // The saved session is the History's live stream: the first stroke only, as one action.
  const flowsculpt::session::Session s = full_session("session.jsonl");
  EXPECT_EQ(s.scene_path, scene_);
  const std::vector<float> begins = stroke_begins(s);
  ASSERT_EQ(begins.size(), 1u) << "one stroke left after undo, undo, redo";
  EXPECT_NEAR(begins[0], 0.25f, 0.005f) << "the first stroke is the one left";
  ASSERT_EQ(s.action_starts.size(), 1u);
  EXPECT_EQ(s.commands.back().kind, CommandKind::kStrokeEnd);
  for (const Command& c : s.commands) {
    if (c.kind == CommandKind::kStrokeExtend) {
      EXPECT_NEAR(c.point.y, 0.25f, 0.005f);
    }
  }
  EXPECT_FALSE(fs::exists(state_dir() / "running")) << "a clean exit removes the crash marker";
}

TEST_F(Studio, AutosaveOfAKilledRunIsRestoredWithRestore) {
  pid_t pid = launch({"--scene", scene_, "--autosave-seconds", "1"});
  std::vector<std::pair<int, int>> path;
  for (int k = 0; k <= 6; ++k) path.push_back(px(0.15f + 0.05f * k, 0.25f));
  drag(path);
  std::this_thread::sleep_for(std::chrono::milliseconds(3000));  // > the 1 s autosave + publish
  kill(pid, SIGKILL);
  wait_exit(pid, 5);
  ASSERT_TRUE(fs::exists(state_dir() / "running")) << "the killed run left its marker";
  ASSERT_TRUE(fs::exists(state_dir() / "autosave.jsonl"));
  auto autosaved = flowsculpt::io::load_session((state_dir() / "autosave.jsonl").string());
  ASSERT_TRUE(autosaved.ok()) << autosaved.error().message;
  ASSERT_EQ(stroke_begins(autosaved.value()).size(), 1u) << "the autosave holds the stroke";

  // Without a prompt the autosave is not restored: the new session is empty.
  pid = launch({"--scene", scene_});
  ASSERT_EQ(quit(pid), 0);
  EXPECT_TRUE(stroke_begins(full_session("session.jsonl")).empty());
  EXPECT_FALSE(fs::exists(state_dir() / "running"));

  // Kill again (the marker is back), then --restore replays the autosave without asking.
  pid = launch({"--scene", scene_, "--autosave-seconds", "1"});
  kill(pid, SIGKILL);
  wait_exit(pid, 5);
  pid = launch({"--restore"});  // no --scene: the session's own scene opens
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(quit(pid), 0);
  const flowsculpt::session::Session s = full_session("session.jsonl");
  EXPECT_EQ(s.scene_path, scene_);
  const std::vector<float> begins = stroke_begins(s);
  ASSERT_EQ(begins.size(), 1u) << "the restored session has the killed run's stroke";
  EXPECT_NEAR(begins[0], 0.25f, 0.005f);
  EXPECT_GE(s.time, autosaved.value().time);
}

TEST_F(Studio, BothModesAreAutosavedAndRestoredAfterAKill) {
  pid_t pid = launch({"--scene", scene_, "--autosave-seconds", "1"});
  std::vector<std::pair<int, int>> path;
  for (int k = 0; k <= 6; ++k) path.push_back(px(0.15f + 0.05f * k, 0.25f));
  drag(path);  // Shape
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  xdo("key Tab");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  drag({{200, 300}, {260, 320}, {320, 300}, {380, 280}});  // Sketch
  std::this_thread::sleep_for(std::chrono::milliseconds(3000));  // > the 1 s autosave + publish
  kill(pid, SIGKILL);
  wait_exit(pid, 5);
  auto shape = flowsculpt::io::load_session((state_dir() / "autosave.jsonl").string());
  auto sketch = flowsculpt::io::load_session((state_dir() / "autosave-sketch.jsonl").string());
  ASSERT_TRUE(shape.ok()) << shape.error().message;
  ASSERT_TRUE(sketch.ok()) << sketch.error().message;
  EXPECT_EQ(stroke_begins(shape.value()).size(), 1u) << "the Shape work survives the switch to Sketch";
  std::size_t brush = 0;
  for (const Command& c : sketch.value().commands) brush += c.kind == CommandKind::kBrushBegin;
  EXPECT_EQ(brush, 1u);

  pid = launch({"--scene", scene_, "--restore"});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(quit(pid), 0);
  EXPECT_EQ(stroke_begins(full_session("session.jsonl")).size(), 1u);
  brush = 0;
  for (const Command& c : session("session.sketch.jsonl")) brush += c.kind == CommandKind::kBrushBegin;
  EXPECT_EQ(brush, 1u) << "both modes restored";
}

// The modal's buttons, centred in the 960x600 window (for fake_crash()'s text: "3 Commands,
// t 2.5 s").
TEST_F(Studio, RestorePromptRestoresOrDiscardsTheCrashedSession) {
  fake_crash();
  prompt_ = true;
  pid_t pid = launch({"--scene", scene_});
  drag({px(0.2f, 0.7f), px(0.4f, 0.7f)});  // the prompt is up: the scene takes no stroke
  xdo("mousemove 199 317");  // Restore (hovered a few frames before the click)
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  xdo("click 1");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(quit(pid), 0);
  std::vector<float> begins = stroke_begins(full_session("session.jsonl"));
  ASSERT_EQ(begins.size(), 1u) << "Restore replays the autosave's stroke (and nothing else)";
  EXPECT_NEAR(begins[0], 0.25f, 0.005f);

  fake_crash();
  pid = launch({"--scene", scene_});
  xdo("mousemove 263 317");  // Discard (hovered a few frames before the click)
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  xdo("click 1");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(quit(pid), 0);
  EXPECT_TRUE(stroke_begins(full_session("session.jsonl")).empty()) << "Discard starts empty";
}

TEST_F(Studio, PourScenePlaysItsStreamWithAGrowingLiquidFramedWhole) {
  // The shipped pour scene at twice its spacing (a quarter of the particles), its own stream.
  auto pour = flowsculpt::io::load_scene(std::string(FLOWSCULPT_SOURCE_DIR) + "/scenes/pour.json");
  ASSERT_TRUE(pour.ok()) << pour.error().message;
  pour.value().scene.spacing *= 2.0f;
  // Splats: the framing check below counts the coral of the particles' own colour, and the
  // software-rendered water look would take CPU from the simulation on a 2-core machine.
  pour.value().view.look = flowsculpt::core::Look2D::kStripes;
  const std::string scene = (dir_ / "pour.json").string();
  ASSERT_TRUE(flowsculpt::io::save_scene(scene, pour.value()).ok());
  const std::string hashes = (dir_ / "hashes.txt").string();
  const pid_t pid = launch({"--scene", scene, "--play", std::string(FLOWSCULPT_SOURCE_DIR) + "/scenes/pour.jsonl",
                            "--state-hash-file", hashes});
  std::this_thread::sleep_for(std::chrono::milliseconds(4000));
  ASSERT_EQ(quit(pid), 0);

  // The played stream is the session; replayed headless it gives the app's state.
  const flowsculpt::session::Session played = full_session("session.jsonl");
  ASSERT_GE(played.commands.size(), 1u);
  EXPECT_EQ(played.commands[0].kind, CommandKind::kEmit);
  ASSERT_GT(played.time, 0.3) << "the simulation got past the start of the pour";
  flowsculpt::sph2d::ShapeEngine fresh(pour.value().scene);
  const std::uint32_t initial = fresh.solver().count();
  flowsculpt::session::History<flowsculpt::sph2d::ShapeEngine> history(fresh);
  flowsculpt::core::set_thread_count(1);  // the same bits; no spinning threads on a busy machine
  EXPECT_EQ(history.replay(played), 0u);
  flowsculpt::core::set_thread_count(0);
  EXPECT_GT(fresh.solver().count(), initial + 50) << "the liquid grew";
  std::ifstream in(hashes);
  std::string name, hex;
  in >> name >> hex;
  char want[32];
  std::snprintf(want, sizeof want, "%016llx", static_cast<unsigned long long>(fresh.state_hash()));
  EXPECT_EQ(hex, want) << "replayed to t " << played.time;

  // The square scene in the 960 x 600 window is framed whole: the coral jet shows, and so
  // does the container's floor (just below its min y, across its middle).
  const auto img = shot();
  ASSERT_EQ(img.w, 960);
  int coral = 0, floor = 0;
  for (int y = 0; y < img.h; ++y)
    for (int x = 0; x < img.w; ++x) {
      const Px p = at(img, x, y);
      coral += p.r > 180 && p.g > 80 && p.g < 150 && p.b < 120;
    }
  const flowsculpt::core::Box2 box = pour.value().scene.container;
  const int floor_y = px(0, box.lo.y - 0.011f).second;
  const int x0 = px(box.lo.x + 0.3f * box.width(), 0).first, x1 = px(box.lo.x + 0.7f * box.width(), 0).first;
  for (int x = x0; x < x1; ++x) {
    const Px p = at(img, x, floor_y);
    floor += std::abs(p.r - p.b) < 10 && p.r > 80 && p.r < 200;
  }
  EXPECT_GT(coral, 400) << "the poured liquid";
  EXPECT_GT(floor, 0.9 * (x1 - x0)) << "the container's floor, gray, at y " << floor_y;
}

TEST_F(Studio, FramesFlagScreenshotsAndExitsCleanly) {
  std::vector<std::string> args = {FLOWSCULPT_STUDIO, "--scene", scene_, "--frames", "5", "--size", "640x480",
                                   "--screenshot", (dir_ / "shot.png").string(), "--no-restore-prompt"};
  const pid_t pid = spawn(args, {"DISPLAY=" + display(), "LIBGL_ALWAYS_SOFTWARE=1",
                                 "XDG_STATE_HOME=" + (dir_ / "state").string()});
  ASSERT_EQ(wait_exit(pid, 30), 0);
  const auto img = shot();
  EXPECT_EQ(img.w, 640);
  EXPECT_EQ(img.h, 480);
}

TEST_F(Studio, BadSceneIsOneClearErrorAndNoWindow) {
  std::ofstream(dir_ / "bad.json") << "{\"container\": 3}";
  const std::string cmd = std::string("DISPLAY=") + display() + " XDG_STATE_HOME=" + (dir_ / "state").string() + " " + FLOWSCULPT_STUDIO + " --scene " +
                          (dir_ / "bad.json").string() + " 2>" + (dir_ / "err.txt").string();
  EXPECT_NE(std::system(cmd.c_str()), 0);
  std::ifstream err(dir_ / "err.txt");
  std::string line;
  std::getline(err, line);
  EXPECT_NE(line.find("bad.json"), std::string::npos) << line;
}

TEST_F(Studio, BadStreamOrSessionIsOneClearErrorAndNoWindow) {
  std::ofstream(dir_ / "bad.jsonl") << "not a command\n";
  for (const std::string flag : {"--play", "--open-session"}) {
    // (timeout: a window that opened anyway would wait for input)
    const std::string cmd = std::string("DISPLAY=") + display() + " XDG_STATE_HOME=" + (dir_ / "state").string() +
                            " timeout 30 " + FLOWSCULPT_STUDIO + " --scene " + scene_ + " " + flag + " " +
                            (dir_ / "bad.jsonl").string() + " 2>" + (dir_ / "err.txt").string();
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << flag;
    EXPECT_EQ(WEXITSTATUS(status), 1) << flag;
    std::ifstream err(dir_ / "err.txt");
    std::string line;
    std::getline(err, line);
    EXPECT_NE(line.find("bad.jsonl"), std::string::npos) << flag << ": " << line;
  }
}

TEST_F(Studio, FrameStatsAreReportedAtExitPastTheFirstTenFrames) {
  const std::string out = (dir_ / "out.txt").string();
  const std::string cmd = std::string("DISPLAY=") + display() + " LIBGL_ALWAYS_SOFTWARE=1 XDG_STATE_HOME=" +
                          (dir_ / "state").string() + " timeout 60 " + FLOWSCULPT_STUDIO + " --scene " + scene_ +
                          " --frames 40 --frame-stats --no-restore-prompt --mic off --hands off >" + out;
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("flowsculpt-studio: all: 30 UI frames, UI+render work per frame: mean "), std::string::npos)
      << text.str();
  EXPECT_NE(text.str().find("flowsculpt-studio: at exit: Shape | "), std::string::npos) << text.str();
}

/// The brush colours a session's "set brush_color_*" Commands gave, one per completed r, g, b.
std::vector<flowsculpt::core::Rgba8> brush_colours(const std::vector<Command>& cmds) {
  std::vector<flowsculpt::core::Rgba8> out;
  std::uint8_t rgb[3] = {0, 0, 0};
  for (const Command& c : cmds) {
    if (c.kind != CommandKind::kSetParam || c.name.rfind("brush_color_", 0) != 0) continue;
    const char ch = c.name.back();
    const auto v = std::uint8_t(std::lround(c.value * 255.0f));
    rgb[ch == 'r' ? 0 : ch == 'g' ? 1 : 2] = v;
    if (ch == 'b') out.push_back({rgb[0], rgb[1], rgb[2], 255});
  }
  return out;
}

TEST_F(Studio, PaletteKeysPickPinAndRecallColours) {
  const pid_t pid = launch({"--mode", "sketch"});
  xdo("mousemove 480 450");
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  const auto key = [&](const std::string& k) {
    xdo("key " + k);
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  };
  key("3");  // the third favourite: ochre
  drag({{300, 450}, {360, 450}, {420, 450}, {480, 450}});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  key("shift+7");  // pins the brush colour (ochre) on 7
  key("1");        // ink blue
  key("7");        // ochre again
  ASSERT_EQ(quit(pid), 0);
  const std::vector<Command> cmds = session("session.sketch.jsonl");
  const std::vector<flowsculpt::core::Rgba8> colours = brush_colours(cmds);
  const flowsculpt::core::Rgba8 ochre{204, 153, 51, 255}, ink{60, 120, 216, 255};
  ASSERT_EQ(colours.size(), 3u) << "3, 1 and 7 each set the brush colour; Shift+7 sets nothing";
  EXPECT_EQ(colours[0], ochre);
  EXPECT_EQ(colours[1], ink);
  EXPECT_EQ(colours[2], ochre) << "7 recalls the colour pinned there";
  const auto begin = std::find_if(cmds.begin(), cmds.end(), [](const Command& c) { return c.kind == CommandKind::kBrushBegin; });
  ASSERT_NE(begin, cmds.end());
  auto replayed = replayed_default_sketch(full_session("session.sketch.jsonl"));
  ASSERT_TRUE(replayed.ok()) << replayed.error().message;
  const auto& particles = replayed.value().engine().particles();
  ASSERT_GT(particles.size(), 50u);
  for (std::uint32_t c : particles.rgba) ASSERT_EQ(flowsculpt::core::Rgba8::unpack(c), ochre) << "painted in the picked colour";
}

/// Where the modulation matrix (G) shows the cell stroke speed → colour at 960x600 with ImGui's
/// default font [window px] (modulation_panel.cpp: the window at 20, 60, cells 64 px wide).
constexpr std::pair<int, int> kSpeedToColourCell{367, 179};

TEST_F(Studio, AModulationCellBindsAndTheNextStrokeEmitsTheModulatedColour) {
  const pid_t pid = launch({"--mode", "sketch"});
  // The pointer starts wherever the last test left it (over the panel, say): let a slow frame
  // see it over the scene before the button goes down.
  xdo("mousemove 250 470");
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  drag({{250, 470}, {300, 470}, {350, 470}, {400, 470}, {450, 470}});  // before: the brush colour
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // Slow frames under load: each step waits for a few of them (ImGui 1.86 reads the button's
  // state once per frame, so the button is held down over several).
  const auto frames = [](int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); };
  xdo("key g");  // the modulation matrix
  frames(1500);
  xdo("mousemove " + std::to_string(kSpeedToColourCell.first) + " " + std::to_string(kSpeedToColourCell.second));
  frames(800);
  xdo("mousedown 1");  // "+" in the cell stroke speed → colour
  frames(600);
  xdo("mouseup 1");
  frames(800);
  xdo("key k");
  frames(1000);
  xdo("mousemove 250 530");
  frames(600);
  drag({{250, 530}, {300, 530}, {350, 530}, {400, 530}, {450, 530}});  // after: speed tints it
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(quit(pid), 0);

  flowsculpt::session::Session s = full_session("session.sketch.jsonl");
  const auto bind = std::find_if(s.commands.begin(), s.commands.end(), [](const Command& c) { return c.kind == CommandKind::kModulate; });
  ASSERT_NE(bind, s.commands.end()) << "the click sent a modulate Command";
  EXPECT_EQ(bind->name, "velocity_to_color");
  EXPECT_EQ(bind->value, 1.0f);
  const std::size_t begins_before = std::size_t(std::count_if(s.commands.begin(), bind, [](const Command& c) { return c.kind == CommandKind::kBrushBegin; }));
  ASSERT_EQ(begins_before, 1u) << "one stroke before the binding, one after";
  const flowsculpt::core::Rgba8 base = flowsculpt::sketch3d::Preset{}.brush.color;
  const auto tinted = [&](const flowsculpt::session::Session& session) {
    auto sketch = replayed_default_sketch(session);
    EXPECT_TRUE(sketch.ok()) << sketch.error().message;
    std::size_t n = 0;
    if (sketch.ok())
      for (std::uint32_t c : sketch.value().engine().particles().rgba) n += flowsculpt::core::Rgba8::unpack(c) != base;
    return n;
  };
  EXPECT_GT(tinted(s), 100u) << "the stroke after the binding is tinted by its speed";
  const auto at = std::size_t(bind - s.commands.begin());
  std::erase(s.action_starts, at);  // the binding was an action of its own
  for (std::size_t& a : s.action_starts) a -= a > at;
  s.commands.erase(bind);
  EXPECT_EQ(tinted(s), 0u) << "without the binding nothing is";
}

}  // namespace

// ------------------------------------------------------------------------------------------
// The Shape view's framing, zoom and pan; the F1 help; the remembered settings.

namespace {

/// The stroke_begin points of a session, in order, and each stroke's last extend.
struct Strokes {
  std::vector<Command> begins, lasts;
};
Strokes strokes_of(const std::vector<Command>& cmds) {
  Strokes s;
  for (const Command& c : cmds) {
    if (c.kind == CommandKind::kStrokeBegin) s.begins.push_back(c), s.lasts.push_back(c);
    if (c.kind == CommandKind::kStrokeExtend && !s.lasts.empty()) s.lasts.back() = c;
  }
  return s;
}

/// What --list-controls prints: one row per control, its tab-separated cells.
std::vector<std::vector<std::string>> listed_controls() {
  const auto r = flowsculpt::test::run_shell(std::string(FLOWSCULPT_STUDIO) + " --list-controls");
  EXPECT_EQ(r.code, 0);
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> cells;
    std::istringstream cs(line);
    for (std::string cell; std::getline(cs, cell, '\t');) cells.push_back(cell);
    while (cells.size() < 5) cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

std::set<std::string> tokens(const std::string& text, const std::regex& re, int group = 0) {
  std::set<std::string> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
    out.insert((*it)[group].str());
  return out;
}

}  // namespace

TEST_F(Studio, TheDamBreakIsFramedLeftOfThePanelAndUnderTheToolbar) {
  const std::string scene = std::string(FLOWSCULPT_SOURCE_DIR) + "/scenes/dambreak.json";
  auto file = flowsculpt::io::load_scene(scene);
  ASSERT_TRUE(file.ok());
  const flowsculpt::core::Box2 box = file.value().scene.container;
  const pid_t pid = launch({"--scene", scene});
  ASSERT_EQ(quit(pid), 0);
  const auto [left, top] = px(box.lo.x, box.hi.y);
  const auto [right, bottom] = px(box.hi.x, box.lo.y);
  EXPECT_GE(left, 0);
  EXPECT_LE(right, 960 - 330) << "the right wall is left of the settings panel";
  EXPECT_GE(top, 30) << "the top is under the toolbar";
  EXPECT_LE(bottom, 600);
  EXPECT_TRUE(right - left > 0.93 * (960 - 330) || bottom - top > 0.93 * (600 - top))
      << "as large as the free area allows: " << left << ".." << right << " x " << top << ".." << bottom;
  // (The picture follows the same mapping: ShapeStrokeIsRecordedAndDrawnWithTheFluidInPlace
  // finds the small scene's liquid at px(); the dam break is still settling here.)
}

TEST_F(Studio, ZoomAndPanKeepDrawingUnderThePointerAndHomeFramesAgain) {
  const pid_t pid = launch({"--scene", scene_});
  const ShapeView v0 = g_view;
  const auto [x, y] = px(0.3f, 0.3f);
  auto stroke = [&](int sx, int sy) {
    std::vector<std::pair<int, int>> path;
    for (int k = 0; k <= 5; ++k) path.push_back({sx + 20 * k, sy});
    drag(path);
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
  };
  xdo("mousemove " + std::to_string(x) + " " + std::to_string(y));
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  for (int k = 0; k < 3; ++k) {  // three notches in, about the pointer
    xdo("click 4");
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
  }
  stroke(x, y);  // 1: starts where the pointer was before the zoom
  xdo("mousemove 400 200");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  xdo("mousedown 2");  // middle-drag: 60 px right, 40 px down
  for (int k = 1; k <= 4; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
    xdo("mousemove " + std::to_string(400 + 15 * k) + " " + std::to_string(200 + 10 * k));
  }
  xdo("mouseup 2");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  stroke(x, y);  // 2: the world moved with the pan
  xdo("keydown space");  // Space + left-drag pans too (30 px left); the clench it began ends
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  drag({{200, 300}, {190, 300}, {180, 300}, {170, 300}});
  xdo("keyup space");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  stroke(x, y);  // 3
  xdo("key Home");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  stroke(x, y - 50);  // 4: framed again
  xdo("keydown ctrl");  // Ctrl + wheel is still the viscosity
  xdo("click 4");
  xdo("keyup ctrl");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_EQ(quit(pid), 0);

  const std::vector<Command> cmds = session("session.jsonl");
  const Strokes s = strokes_of(cmds);
  ASSERT_EQ(s.begins.size(), 4u) << "the pans drew nothing";
  const double z = 1.2 * 1.2 * 1.2, s1 = v0.scale * z, tol = 2.0 / v0.scale;
  EXPECT_NEAR(s.begins[0].point.x, 0.3f, tol) << "after the zoom the touch lands at the cursor's world position";
  EXPECT_NEAR(s.begins[0].point.y, 0.3f, tol);
  EXPECT_NEAR(s.lasts[0].point.x - s.begins[0].point.x, 100.0 / s1, tol) << "100 px are 1/1.728 of what they were";
  EXPECT_NEAR(s.begins[1].point.x, 0.3 - 60.0 / s1, tol);
  EXPECT_NEAR(s.begins[1].point.y, 0.3 + 40.0 / s1, tol);
  EXPECT_NEAR(s.begins[2].point.x, 0.3 - 60.0 / s1 + 30.0 / s1, tol) << "Space + drag panned";
  EXPECT_NEAR(s.begins[3].point.x, 0.3f, tol) << "Home: framed as at the start";
  EXPECT_NEAR(s.begins[3].point.y, 0.3 + 50.0 / v0.scale, tol) << "50 px higher";
  int attract_on = 0, attract_off = 0, viscosity = 0;
  for (const Command& c : cmds) {
    if (c.kind == CommandKind::kAttract) ++(c.on ? attract_on : attract_off);
    viscosity += c.kind == CommandKind::kViscosity;
  }
  EXPECT_EQ(attract_on, attract_off) << "the clench Space began ended when it panned";
  EXPECT_GE(viscosity, 1) << "Ctrl + wheel";
}

TEST_F(Studio, F1ShowsTheControlsAndEscapeClosesThemWithoutQuitting) {
  // Dark text pixels over the picture, where the small scene has only paper and blue liquid.
  auto dark = [](const flowsculpt::io::Image& img) {
    int n = 0;
    for (int y = 80; y < 590; ++y)
      for (int x = 20; x < 600; ++x) {
        const Px p = at(img, x, y);
        n += p.r < 90 && p.g < 90 && p.b < 90;
      }
    return n;
  };
  pid_t pid = launch({"--scene", scene_});
  xdo("key F1");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGTERM);
  ASSERT_EQ(wait_exit(pid, 20), 0);
  EXPECT_GT(dark(shot()), 2000) << "the table of controls is drawn";

  pid = launch({"--scene", scene_});
  xdo("key F1");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  xdo("key Escape");  // closes the help only
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, WNOHANG), 0) << "Escape closed the help, not the studio";
  kill(pid, SIGTERM);
  ASSERT_EQ(wait_exit(pid, 20), 0);
  EXPECT_LT(dark(shot()), 100) << "the help is gone";
}

TEST(StudioControls, TheHelpNamesEveryKeyButtonAndGamepadActionTheStudioHandles) {
  const auto rows = listed_controls();
  ASSERT_GT(rows.size(), 20u);
  std::set<std::string> listed;
  for (const auto& r : rows) {
    EXPECT_TRUE(r[0] == "keys" || r[0] == "mouse" || r[0] == "gamepad") << r[0];
    EXPECT_FALSE(r[1].empty());
    EXPECT_FALSE(r[2].empty() && r[3].empty()) << r[1] << " does something in some mode";
    std::istringstream codes(r[4]);
    for (std::string c; codes >> c;) listed.insert(c);
  }
  // Every GLFW key, button and modifier the studio's sources test is named by some row.
  const fs::path dir = fs::path(FLOWSCULPT_SOURCE_DIR) / "apps" / "studio";
  std::string sources;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".cpp" && e.path().filename() != "controls.cpp")
      sources += flowsculpt::test::read_text(e.path());
  const std::set<std::string> handled = tokens(sources, std::regex("GLFW_(KEY|MOUSE_BUTTON|MOD)_[A-Z0-9_]+"));
  ASSERT_GT(handled.size(), 15u);
  for (const std::string& t : handled) EXPECT_TRUE(listed.count(t)) << t << " is handled but not in the help";
  // Every action of the gamepad mapper.
  const std::string pad = flowsculpt::test::read_text(fs::path(FLOWSCULPT_SOURCE_DIR) / "src/input/gamepad.hpp");
  const std::size_t from = pad.find('{', pad.find("struct GamepadActions {")) + 1, to = pad.find("\n};", from);
  ASSERT_NE(to, std::string::npos);
  std::string fields = std::regex_replace(pad.substr(from, to - from), std::regex("//[^\n]*"), "");
  const std::set<std::string> actions = tokens(fields, std::regex("([a-z_]+)\\s*(=[^,;]*)?[,;{]"), 1);
  ASSERT_GT(actions.size(), 10u);
  for (const std::string& a : actions) EXPECT_TRUE(listed.count(a)) << "gamepad " << a << " is not in the help";
  // And no row names something the studio no longer handles.
  for (const std::string& c : listed) EXPECT_TRUE(handled.count(c) || actions.count(c)) << c << " is stale";
}

TEST_F(Studio, WindowModePanelAndLooksAreRememberedInXdgConfigHome) {
  const fs::path config = dir_ / "config" / "flowsculpt" / "studio.json";
  pid_t pid = launch({"--scene", scene_});
  xdo("search --sync --onlyvisible --name flowsculpt-studio windowmove 30 40");
  xdo("key Tab");  // Sketch
  xdo("key n");    // the panel hidden
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(quit(pid), 0);
  std::string saved = flowsculpt::test::read_text(config);
  EXPECT_NE(saved.find("\"position\": [30, 40], \"size\": [960, 600]"), std::string::npos) << saved;
  EXPECT_NE(saved.find("\"mode\": \"sketch\""), std::string::npos) << saved;
  EXPECT_NE(saved.find("\"panel\": false"), std::string::npos) << saved;

  // Another size and looks in the file: the next run without --size, --mode or --scene opens
  // so, in Sketch without the panel, and writes back what it showed.
  std::ofstream(config) << R"({"window": {"position": [30, 40], "size": [800, 500]}, "mode": "sketch",
    "panel": false, "shape": {"look": "water"}, "sketch": {"style": "lit", "exposure": 0.7, "fog": 0.5, "floor": true}})";
  sized_ = false;
  pid = launch({});
  const auto geometry = flowsculpt::test::run_shell("DISPLAY=" + display() +
                                                    " xdotool search --onlyvisible --name flowsculpt-studio getwindowgeometry");
  EXPECT_NE(geometry.output.find("Position: 30,40"), std::string::npos) << geometry.output;
  ASSERT_EQ(quit(pid), 0);
  const auto img = shot();
  EXPECT_EQ(img.w, 800);
  EXPECT_EQ(img.h, 500);
  EXPECT_GT(distance(at(img, 700, 120), Px{230, 230, 230}), 30) << "the sketch's picture where the panel was";
  saved = flowsculpt::test::read_text(config);
  for (const char* s : {"\"size\": [800, 500]", "\"mode\": \"sketch\"", "\"look\": \"water\"", "\"style\": \"lit\"",
                        "\"exposure\": 0.7", "\"fog\": 0.5", "\"floor\": true"})
    EXPECT_NE(saved.find(s), std::string::npos) << s << " in " << saved;

  // A damaged file: one warning line naming where, then the defaults (here: no display, so
  // the window is the next and last complaint); under Xvfb it starts and writes a good file.
  std::ofstream(config) << "{\"window\": {\"size\": [100, 600]}}";
  const auto r = flowsculpt::test::run_shell("env -u DISPLAY XDG_CONFIG_HOME=" + (dir_ / "config").string() +
                                             " XDG_STATE_HOME=" + (dir_ / "state").string() + " " +
                                             FLOWSCULPT_STUDIO + " --no-restore-prompt --mic off --hands off 2>&1");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("studio.json:1:22: window.size[0]:"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 2) << r.output;
  sized_ = true;
  pid = launch({"--scene", scene_});
  ASSERT_EQ(quit(pid), 0);
  saved = flowsculpt::test::read_text(config);
  EXPECT_NE(saved.find("\"size\": [960, 600]"), std::string::npos) << saved;
  EXPECT_NE(saved.find("\"mode\": \"shape\""), std::string::npos) << saved;
}
namespace {
/// The values of every "set NAME" Command in `commands`, in order.
std::vector<float> set_values(const std::vector<Command>& commands, const std::string& name) {
  std::vector<float> v;
  for (const Command& c : commands)
    if (c.kind == CommandKind::kSetParam && c.name == name) v.push_back(c.value);
  return v;
}

TEST_F(Studio, PanelSliderReachesTheParameterTablesRangeEnds) {
  // "Pull strength" (attraction), the first row of the Shape panel, at y = 151 in any window
  // (toolbar, HUD, Look, the Shaping header above it); its slider spans x 782..937 in a 960 px
  // window (the panel's 330 px at the right, the label column as wide as the longest label).
  // The old panel stopped at ±200; the table, and so the panel, at ±1000.
  const pid_t pid = launch({"--scene", scene_});
  drag({{860, 151}, {900, 151}, {950, 151}, {959, 151}});
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  drag({{860, 151}, {800, 151}, {700, 151}, {640, 151}});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(quit(pid), 0);
  const std::vector<float> v = set_values(session("session.jsonl"), "attraction");
  ASSERT_FALSE(v.empty()) << "the slider sent no set Command";
  const auto* row = flowsculpt::core::find(flowsculpt::sph2d::shape_params(), "attraction");
  EXPECT_EQ(*std::max_element(v.begin(), v.end()), row->hi);
  EXPECT_EQ(v.back(), row->lo);
  for (const Command& c : session("session.jsonl"))
    EXPECT_NE(c.kind, CommandKind::kStrokeBegin) << "a drag on the panel drew a stroke";
}

/// What the last tooltip with pictures showed (FLOWSCULPT_STUDIO_TIP_REPORT, tip_preview.hpp):
/// the row or preset, each picture's rectangle and the tooltip window's [px], and how far its
/// run had played [s].
struct TipReport {
  std::string name;
  std::vector<std::array<int, 4>> pictures;
  std::array<int, 4> tip{};
  double t = -1;
};
TipReport tip_report(const fs::path& file) {
  TipReport r;
  if (!fs::exists(file)) return r;
  std::istringstream in(flowsculpt::test::read_text(file));
  int n = 0;
  in >> r.name >> n;
  r.pictures.resize(std::size_t(std::max(0, std::min(n, 2))));
  for (auto& rect : r.pictures) in >> rect[0] >> rect[1] >> rect[2] >> rect[3];
  std::string tip, t;
  in >> tip >> r.tip[0] >> r.tip[1] >> r.tip[2] >> r.tip[3] >> t >> r.t;
  EXPECT_TRUE(tip == "tip" && t == "t") << "the report ends with the tooltip's rectangle and time";
  return r;
}
/// Waits (up to 30 s) until the tooltip's run has played `from` to `to` seconds of its loop.
TipReport tip_played(const fs::path& file, double from, double to) {
  TipReport r;
  for (int k = 0; k < 300 && !(r.t >= from && r.t <= to); ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    r = tip_report(file);
  }
  EXPECT_GE(r.t, from) << "the preview did not play on (or no tooltip showed a picture)";
  return r;
}

/// Pixels of `rect` in `img` that `keep` accepts.
template <class Keep>
int count_in(const flowsculpt::io::Image& img, const std::array<int, 4>& rect, Keep keep) {
  int n = 0;
  for (int y = std::max(0, rect[1]); y < std::min(img.h, rect[3]); ++y)
    for (int x = std::max(0, rect[0]); x < std::min(img.w, rect[2]); ++x) n += keep(x, y) ? 1 : 0;
  return n;
}

TEST_F(Studio, HoveringASettingOrAPresetShowsItsLivePictureAboveTheText) {
  const fs::path report = dir_ / "tips.txt";
  extra_env_.push_back("FLOWSCULPT_STUDIO_TIP_REPORT=" + report.string());
  // Shape: the label "Pull strength" (attraction, y = 151; see the test above). Its tooltip
  // plays the tiny liquid at 2 and 200 m/s^2 side by side: a layer on the floor pulled up
  // into a stroke above it, weakly and hard.
  pid_t pid = launch({"--scene", scene_});
  xdo("mousemove 700 151");
  tip_played(report, 1.5, 3.5);  // pulled for over a second
  kill(pid, SIGTERM);  // quits like closing the window: the screenshot has the tooltip open
  ASSERT_EQ(wait_exit(pid, 20), 0);
  TipReport r = tip_report(report);
  EXPECT_EQ(r.name, "attraction");
  ASSERT_EQ(r.pictures.size(), 2u) << "low and high side by side";
  auto img = shot();
  for (const auto& rect : r.pictures) {
    EXPECT_EQ(rect[2] - rect[0], 160);
    EXPECT_EQ(rect[3] - rect[1], 120);
    EXPECT_GT(count_in(img, rect, [&](int x, int y) { const Px p = at(img, x, y); return p.b > p.r + 60; }), 150)
        << "blue liquid in the picture";
  }
  const auto& [a, b] = std::pair(r.pictures[0], r.pictures[1]);
  const int differ = count_in(img, a, [&](int x, int y) {
    return distance(at(img, x, y), at(img, b[0] + x - a[0], b[1] + y - a[1])) > 90;
  });
  EXPECT_GT(differ, 200) << "the weak and the hard pull look different";
  // The text stays, under the pictures: dark glyphs in the tooltip below them.
  const std::array<int, 4> below{r.tip[0], std::max(a[3], b[3]) + 20, r.tip[2], r.tip[3]};
  EXPECT_GT(count_in(img, below, [&](int x, int y) { const Px p = at(img, x, y); return p.r + p.g + p.b < 200; }), 100)
      << "the tooltip's text under the pictures";

  // Sketch: the first preset button ("honey", at the top of the panel). One picture: the
  // preset's stroke on the mode's light gray.
  fs::remove(report);
  pid = launch({"--scene", scene_, "--mode", "sketch"});
  xdo("mousemove 660 105");
  tip_played(report, 1.0, 3.5);  // the stroke is drawn by 0.7 s
  kill(pid, SIGTERM);
  ASSERT_EQ(wait_exit(pid, 20), 0);
  r = tip_report(report);
  EXPECT_EQ(r.name, "preset:honey");
  ASSERT_EQ(r.pictures.size(), 1u);
  img = shot();
  const auto& p = r.pictures[0];
  const Px ground = at(img, p[0] + 2, p[1] + 2);
  EXPECT_LT(distance(ground, {192, 192, 192}), 12) << "the mode's background behind the preview";
  EXPECT_GT(count_in(img, p, [&](int x, int y) { return distance(at(img, x, y), ground) > 40; }), 200)
      << "the preset's amber paint in the picture";
}

TEST_F(Studio, SetOptionIsRecordedAsSetCommandsOfEachMode) {
  const pid_t pid = launch({"--scene", scene_, "--set", "attraction=55", "--set", "fluid_settling=1"});
  ASSERT_EQ(quit(pid), 0);
  EXPECT_EQ(set_values(session("session.jsonl"), "attraction"), std::vector<float>{55.0f});
  EXPECT_EQ(set_values(session("session.sketch.jsonl"), "fluid_settling"), std::vector<float>{1.0f});
}

TEST_F(Studio, BadSetIsOneClearErrorAndNoWindow) {
  for (const std::string set : {"attraction=5000", "atraction=5", "attraction"}) {
    const std::string cmd = std::string("DISPLAY=") + display() + " XDG_STATE_HOME=" + (dir_ / "state").string() +
                            " timeout 30 " + FLOWSCULPT_STUDIO + " --scene " + scene_ + " --set " + set + " 2>" +
                            (dir_ / "err.txt").string();
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << set;
    EXPECT_EQ(WEXITSTATUS(status), 1) << set;
    const std::string err = flowsculpt::test::read_text(dir_ / "err.txt");
    EXPECT_EQ(err.rfind("flowsculpt-studio: --set " + set + ": ", 0), 0u) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
}
}  // namespace
// --- Both hands and symmetry (issue 17, items 5 and 7) -----------------------------------------

/// The default sketch the studio opens without a sketch scene, with `cmds` played to `t`.
flowsculpt::sketch3d::Sketch default_sketch_after(const std::vector<Command>& cmds, double t) {
  const flowsculpt::io::SketchSceneFile f;
  flowsculpt::sketch3d::EngineParams params;
  params.volume = f.volume, params.cell_size = f.cell_size, params.capacity = f.capacity;
  auto sketch = flowsculpt::sketch3d::Sketch::create(params, {}, f.seed);
  EXPECT_TRUE(sketch.ok());
  flowsculpt::session::Player(sketch.value(), cmds, "session").advance_to(t);
  return std::move(sketch).value();
}

/// How many active particles within 0.15 m of x = `at` (across) lie below y = `below` [m].
int count_below(const flowsculpt::sketch3d::Sketch& s, float at, float below) {
  const auto& p = s.engine().particles();
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    n += (p.flags[i] & flowsculpt::sketch3d::kActive) && std::fabs(p.x[i] - at) < 0.15f && p.y[i] < below;
  return n;
}

TEST_F(Studio, ShiftHPushesWithBothHandSpheresAtOnce) {
  // The paint comes from a script (a drag can miss its first frames on a loaded machine): a
  // stroke across the view at the target's height, y = 1 m, on the depth plane through it.
  const std::string script = (dir_ / "stroke.jsonl").string();
  {
    std::ofstream out(script);  // no curl noise: only the hands move the paint
    out << flowsculpt::io::to_json_line({.kind = CommandKind::kSetParam, .value = 0.0f, .name = "fluid_diffusion_speed"})
        << "\n";
    for (int k = 0; k <= 36; ++k)
      out << flowsculpt::io::to_json_line({.t = k / 60.0, .kind = k ? CommandKind::kBrushExtend : CommandKind::kBrushBegin,
                                           .position = {-0.9f + 0.05f * float(k), 1.0f, 0.0f}, .direction = {0, 0, -1}})
          << "\n";
    out << flowsculpt::io::to_json_line({.t = 0.62, .kind = CommandKind::kBrushEnd}) << "\n";
  }
  const pid_t pid = launch({"--mode", "sketch", "--play", script});
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the script has played
  xdo("mousemove 380 230");
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  xdo("keydown shift");
  xdo("keydown h");
  for (int y = 240; y <= 380; y += 7) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    xdo("mousemove 380 " + std::to_string(y));
  }
  xdo("keyup h");
  xdo("keyup shift");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(quit(pid), 0);

  const flowsculpt::session::Session s = full_session("session.sketch.jsonl");
  std::vector<Command> without_hands;
  int on[2] = {0, 0};
  float x[2] = {0, 0};
  for (const Command& c : s.commands) {
    if (c.kind != CommandKind::kHand) {
      without_hands.push_back(c);
      continue;
    }
    if (c.on) ++on[c.hand], x[c.hand] = c.position.x;
  }
  ASSERT_FALSE(without_hands.empty());
  ASSERT_EQ(without_hands.back().kind, CommandKind::kBrushEnd) << "the stroke is there before the hands";
  ASSERT_GE(on[0], 5) << "hand 0 followed the pointer";
  ASSERT_EQ(on[1], on[0]) << "hand 1 moved with it, in the same frames";
  EXPECT_GT(std::fabs(x[1] - x[0]), 0.2f) << "the two spheres are in two places";
  // Played headless: the hands pushed the stroke down where each of them went through it.
  const auto with = default_sketch_after(s.commands, s.time);
  const auto none = default_sketch_after(without_hands, s.time);
  // The stroke is 3 cm thick about y = 1 m: paint 2 cm below it was pushed there.
  for (int h : {0, 1}) {
    const int pushed = count_below(with, x[h], 0.965f), alone = count_below(none, x[h], 0.965f);
    EXPECT_GT(pushed, alone + 20) << "hand " << h << " at x = " << x[h] << " pushed paint down ("
                                  << pushed << " against " << alone << " without the hands)";
  }
}

TEST_F(Studio, KSetsRadialSymmetryAndAStrokeIsDrawnTwice) {
  const pid_t pid = launch({"--mode", "sketch"});
  xdo("mousemove 300 300");
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  xdo("key k");  // radial 1 → 2
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  drag({{250, 250}, {280, 250}, {310, 250}, {340, 250}, {370, 250}, {400, 250}});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(quit(pid), 0);
  const flowsculpt::session::Session s = full_session("session.sketch.jsonl");
  std::vector<Command> plain;
  int symmetry = 0;
  for (const Command& c : s.commands) {
    if (c.kind == CommandKind::kSymmetry) {
      ++symmetry;
      EXPECT_EQ(c.value, 2.0f);
      EXPECT_EQ(c.mirror, 0);
    } else {
      plain.push_back(c);
    }
  }
  ASSERT_EQ(symmetry, 1) << "one symmetry Command, recorded";
  ASSERT_FALSE(plain.empty()) << "the drag drew a stroke";
  const std::size_t twice = default_sketch_after(s.commands, s.commands.back().t).engine().active_count();
  const std::size_t once = default_sketch_after(plain, s.commands.back().t).engine().active_count();
  EXPECT_GT(once, 50u);
  EXPECT_EQ(twice, 2 * once);
}

// --- Colour: the pie menu's palette, the recolour brush, the hue shift (issue 17, item 4) ------

namespace {

/// A script for the default sketch: pause (nothing moves), then one stroke across the view at
/// the height y = 1 m on the depth plane z = 0, in the brush colour.
std::string paused_stroke_script(const fs::path& dir) {
  const std::string script = (dir / "stroke.jsonl").string();
  std::ofstream out(script);
  out << flowsculpt::io::to_json_line({.kind = CommandKind::kPause, .on = true}) << "\n";
  for (int k = 0; k <= 36; ++k)
    out << flowsculpt::io::to_json_line({.t = k / 60.0, .kind = k ? CommandKind::kBrushExtend : CommandKind::kBrushBegin,
                                         .position = {-0.9f + 0.05f * float(k), 1.0f, 0.0f}, .direction = {0, 0, -1}})
        << "\n";
  out << flowsculpt::io::to_json_line({.t = 0.62, .kind = CommandKind::kBrushEnd}) << "\n";
  return script;
}

/// The PNGs in `dir`, oldest name first (the studio names them by time, never overwriting).
std::vector<fs::path> pngs_in(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".png" && fs::file_size(e.path(), ec) > 0) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_F(Studio, APieSwatchPicksThePaletteColourAndTheClickDrawsNothing) {
  const pid_t pid = launch_with_the_pie_open();  // the pie at 300, 300; favourites on 1-5
  // Five swatches from the top, clockwise: the third (key 3, ochre) at -90 + 2·72 degrees.
  const float a = (-90.0f + 144.0f) * 3.14159265f / 180.0f;
  const int x = int(std::lround(300 + 142 * std::cos(a))), y = int(std::lround(300 + 142 * std::sin(a)));
  xdo("mousemove " + std::to_string(x) + " " + std::to_string(y));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  xdo("click 1");
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  ASSERT_EQ(quit(pid), 0);  // the menu closed with the click: Escape quits
  const std::vector<Command> cmds = session("session.sketch.jsonl");
  const std::vector<flowsculpt::core::Rgba8> colours = brush_colours(cmds);
  ASSERT_EQ(colours.size(), 1u) << "the click picked one colour";
  EXPECT_EQ(colours[0], (flowsculpt::core::Rgba8{204, 153, 51, 255})) << "ochre, the colour on key 3";
  for (const Command& c : cmds) EXPECT_NE(c.kind, CommandKind::kBrushBegin) << "and drew no stroke";
}

TEST_F(Studio, TheRecolourBrushRepaintsInsideItsSphereOnly) {
  const pid_t pid = launch({"--mode", "sketch", "--play", paused_stroke_script(dir_)});
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the script has played
  xdo("mousemove 600 150");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  xdo("key 3");  // ochre
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  xdo("keydown c");
  for (int y = 150; y <= 450; y += 10) {  // down across the stroke
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
    xdo("mousemove 600 " + std::to_string(y));
  }
  xdo("keyup c");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(quit(pid), 0);

  const flowsculpt::session::Session s = full_session("session.sketch.jsonl");
  std::vector<flowsculpt::core::Vec3> centres;
  for (const Command& c : s.commands)
    if (c.kind == CommandKind::kRecolor && c.on) centres.push_back(c.position);
  ASSERT_GE(centres.size(), 5u) << "the recolour brush followed the pointer";
  auto sketch = replayed_default_sketch(s);
  ASSERT_TRUE(sketch.ok()) << sketch.error().message;
  const float r = 0.5f * flowsculpt::sketch3d::Preset{}.brush.size;
  const flowsculpt::core::Rgba8 painted = flowsculpt::sketch3d::Preset{}.brush.color, ochre{204, 153, 51, 255};
  const auto& p = sketch.value().engine().particles();
  int inside = 0, outside = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.flags[i] & flowsculpt::sketch3d::kActive)) continue;
    float d = 1e9f;
    for (const auto& c : centres) d = std::min(d, length(flowsculpt::core::Vec3{p.x[i], p.y[i], p.z[i]} - c));
    const flowsculpt::core::Rgba8 now = flowsculpt::core::Rgba8::unpack(p.rgba[i]);
    if (d < 0.999f * r) {
      ++inside;
      ASSERT_NE(now, painted) << "particle " << i << " inside the sphere (" << d << " m from its centre) was repainted";
      EXPECT_GT(now.r, painted.r) << "towards ochre";
    } else if (d > 1.001f * r) {
      ++outside;
      ASSERT_EQ(now, painted) << "particle " << i << " outside the sphere (" << d << " m) kept its colour";
    }
  }
  EXPECT_GE(inside, 20) << "the sweep crossed the stroke";
  EXPECT_GE(outside, 100) << "most of the stroke lay outside it";
  EXPECT_NE(painted, ochre);
}

/// Where Sketch mode's settings panel shows the hue slider and "Apply to the sketch" at 960x600
/// with ImGui's default font [window px] (colour_panel.cpp, under the palette).
constexpr std::pair<int, int> kHueSlider{707, 326}, kApplyHsb{707, 395};

TEST_F(Studio, TheHueShiftChangesThePictureAndCtrlZGivesItBackBitForBit) {
  const fs::path pictures = dir_ / "pictures" / "flowsculpt";
  extra_env_ = {"XDG_PICTURES_DIR=" + (dir_ / "pictures").string()};
  const std::string hashes = (dir_ / "hashes.txt").string();
  const pid_t pid = launch({"--mode", "sketch", "--play", paused_stroke_script(dir_), "--state-hash-file", hashes});
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the script has played
  const auto frames = [](int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); };
  const auto click = [&](std::pair<int, int> at) {  // held over a few (slow) frames
    xdo("mousemove " + std::to_string(at.first) + " " + std::to_string(at.second));
    frames(500);
    xdo("mousedown 1");
    frames(400);
    xdo("mouseup 1");
    frames(400);
  };
  // F12 with the pointer in the same place each time (the brush cursor is part of the picture).
  const auto screenshot = [&](std::size_t nth) {
    xdo("mousemove 100 500");
    frames(500);
    xdo("key F12");
    for (int k = 0; k < 100 && pngs_in(pictures).size() < nth; ++k) frames(100);
  };
  screenshot(1);
  xdo("mousemove " + std::to_string(kHueSlider.first) + " " + std::to_string(kHueSlider.second));
  frames(500);
  xdo("keydown ctrl");  // Ctrl+click: type the value
  click(kHueSlider);
  xdo("keyup ctrl");
  xdo("key ctrl+a");
  xdo("type 120");
  xdo("key Return");
  frames(400);
  click(kApplyHsb);
  screenshot(2);
  xdo("key ctrl+z");
  frames(600);
  screenshot(3);
  ASSERT_EQ(quit(pid), 0);

  const std::vector<fs::path> shots = pngs_in(pictures);
  ASSERT_EQ(shots.size(), 3u) << "before, shifted, undone";
  std::vector<flowsculpt::io::Image> img;
  for (const fs::path& p : shots) {
    auto i = flowsculpt::io::read_png(p.string());
    ASSERT_TRUE(i.ok()) << p;
    img.push_back(i.value());
  }
  ASSERT_EQ(img[0].rgba.size(), img[1].rgba.size());
  std::size_t shifted = 0;
  for (int y = 0; y < img[0].h; ++y)
    for (int x = 0; x < img[0].w; ++x) shifted += distance(at(img[0], x, y), at(img[1], x, y)) > 30;
  EXPECT_GT(shifted, 200u) << "a hue shift of 120 degrees changes the stroke's colour on screen";
  EXPECT_TRUE(img[2].rgba == img[0].rgba) << "Ctrl+Z gives the picture back bit for bit";

  const flowsculpt::session::Session s = full_session("session.sketch.jsonl");
  for (const Command& c : s.commands) EXPECT_NE(c.kind, CommandKind::kAdjustColor) << "the shift was undone";
  std::ifstream in(hashes);
  std::string shape_name, shape_hex, sketch_name, sketch_hex;
  in >> shape_name >> shape_hex >> sketch_name >> sketch_hex;
  auto sketch = replayed_default_sketch(s);
  ASSERT_TRUE(sketch.ok()) << sketch.error().message;
  char hex[32];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(sketch.value().state_hash()));
  EXPECT_EQ(hex, sketch_hex) << "the undone state is the stroke's own, bit for bit";
}
