// The flowsculpt program as a user runs it: headless renders, and clear errors for bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/files.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;

using flowsculpt::test::fresh_temp_dir;
using flowsculpt::test::Ran;
using flowsculpt::test::run_cli;
using flowsculpt::test::scene_path;

TEST(Cli, RendersPngFramesAndPlayableMp4) {
  const fs::path dir = fresh_temp_dir("cli_render");
  const Ran r =
      run_cli("render " + scene_path("violent.json") + " --frames 12 --size 320x240 --out " +
              (dir / "frames").string() + " --video " + (dir / "out.mp4").string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (int f = 0; f < 12; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", f);
    EXPECT_TRUE(fs::exists(dir / "frames" / name)) << name;
  }
  const std::string probe =
      flowsculpt::test::run_shell(
          "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
          "stream=codec_name,width,height,pix_fmt,nb_read_frames -of default=nw=1 " +
          (dir / "out.mp4").string())
          .output;
  EXPECT_NE(probe.find("codec_name=h264"), std::string::npos) << probe;
  EXPECT_NE(probe.find("width=320"), std::string::npos) << probe;
  EXPECT_NE(probe.find("height=240"), std::string::npos) << probe;
  EXPECT_NE(probe.find("pix_fmt=yuv420p"), std::string::npos) << probe;
  EXPECT_NE(probe.find("nb_read_frames=12"), std::string::npos) << probe;
  // Not a terminal: no progress bar noise, one summary line.
  EXPECT_EQ(r.output.find('\r'), std::string::npos);
}

TEST(Cli, ShippedScenesAllLoad) {
  for (const char* name :
       {"heart.json", "dambreak.json", "tank.json", "obstacles.json", "violent.json"}) {
    const fs::path dir = fresh_temp_dir(std::string("cli_ship_") + name);
    const Ran r =
        run_cli("render " + scene_path(name) + " --frames 1 --size 64x48 --out " + dir.string());
    EXPECT_EQ(r.code, 0) << name << ": " << r.output;
  }
}

TEST(Cli, PlaysACommandStreamAndShowsControls) {
  const fs::path dir = fresh_temp_dir("cli_heart");
  const Ran r =
      run_cli("render " + scene_path("heart.json") + " --commands " + scene_path("heart.jsonl") +
              " --show-controls --frames 2 --size 96x96 --out " + dir.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "frame_00001.png"));
}

TEST(Cli, BadCommandStreamGivesOneLineWithFileAndLine) {
  const fs::path dir = fresh_temp_dir("cli_badcmd");
  const fs::path bad = dir / "bad.jsonl";
  std::ofstream(bad) << "# a demo\n{\"t\": 0, \"cmd\": \"attract\", \"on\": true}\n"
                        "{\"t\": 0.5, \"cmd\": \"viscosity\", \"value\": 1.5}\n";
  const Ran r = run_cli("render " + scene_path("heart.json") + " --commands " + bad.string() +
                        " --frames 1 --out " + (dir / "o").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find(bad.string() + ":3:41: value:"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(fs::exists(dir / "o")) << "nothing is written for a stream that does not load";
}

TEST(Cli, BadSceneGivesOneLineWithFileLineAndField) {
  const fs::path dir = fresh_temp_dir("cli_bad");
  const fs::path bad = dir / "bad.json";
  std::ofstream(bad) << "{\n  \"container\": {\"min\": [0, 0], \"max\": [1, 1]},\n"
                        "  \"spacing\": 0.02,\n  \"physics\": {\"viscosity\": 3},\n"
                        "  \"fluid\": [{\"box\": {\"min\": [0, 0], \"max\": [0.4, 0.8]}}]\n}\n";
  const Ran r = run_cli("render " + bad.string() + " --frames 1 --out " + (dir / "o").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find(bad.string() + ":4:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("physics.viscosity"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(fs::exists(dir / "o")) << "nothing is written for a scene that does not load";
}

TEST(Cli, MissingFileAndBadArgumentsFailCleanly) {
  Ran r = run_cli("render /nonexistent/scene.json --frames 1 --out /tmp/x");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("/nonexistent/scene.json"), std::string::npos) << r.output;
  r = run_cli("render " + scene_path("violent.json") + " --frames 1 --size 12x-3 --out /tmp/x");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("--size"), std::string::npos) << r.output;
  r = run_cli("render " + scene_path("violent.json") +
              " --frames 1 --size 321x240 --video /tmp/x.mp4");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("even"), std::string::npos) << r.output;
  r = run_cli("render " + scene_path("violent.json") + " --frames 0 --out /tmp/x");
  EXPECT_NE(r.code, 0);
  r = run_cli("bench --sizes 12,abc");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("--sizes"), std::string::npos) << r.output;
}

// The 3D sketch scenes (seed 001): rendered headless from their own Command streams, with the
// last frame exported as OBJ and PLY, and a broken stream named by file and line.
TEST(Cli, RendersASketchSceneAndExportsItsPoints) {
  const fs::path dir = fresh_temp_dir("cli_sketch");
  // 75 frames at 30 fps: 2.5 s; the stroke is drawn and the hand has started to push it.
  const Ran r =
      run_cli("render " + scene_path("sketch-push.json") + " --frames 75 --size 160x120 --out " +
              (dir / "frames").string() + " --video " + (dir / "out.mp4").string() + " --obj " +
              (dir / "s.obj").string() + " --ply " + (dir / "s.ply").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "frames" / "frame_00074.png"));
  EXPECT_GT(fs::file_size(dir / "out.mp4"), 1000u);
  // One vertex line per active particle: the stroke's 1.4 m at density 30 (27000/m).
  std::ifstream obj(dir / "s.obj");
  std::string line;
  std::size_t vertices = 0;
  while (std::getline(obj, line)) vertices += line.rfind("v ", 0) == 0;
  EXPECT_NEAR(double(vertices), 27000.0 * 1.4, 0.05 * 27000.0 * 1.4);
  // PLY: the header names the same count.
  std::ifstream ply(dir / "s.ply", std::ios::binary);
  std::string header;
  std::size_t count = 0;
  while (std::getline(ply, header) && header != "end_header")
    if (header.rfind("element vertex ", 0) == 0) count = std::stoul(header.substr(15));
  EXPECT_EQ(count, vertices);
}

TEST(Cli, BadSketchStreamIsNamedByFileAndLine) {
  const fs::path dir = fresh_temp_dir("cli_sketch_bad");
  {
    std::ofstream s(dir / "bad.json");
    s << "{\"sketch\": {\"commands\": \"bad.jsonl\"}, \"duration\": 1}\n";
    std::ofstream c(dir / "bad.jsonl");
    c << "{\"t\": 0, \"cmd\": \"brush_begin\", \"pos\": [0, 1, 0], \"dir\": [0, 0, -1]}\n"
      << "{\"t\": 0.1, \"cmd\": \"brush_extend\", \"pos\": [0, 1], \"dir\": [0, 0, -1]}\n";
  }
  const Ran r = run_cli("render " + (dir / "bad.json").string() + " --out " + (dir / "f").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("bad.jsonl:2:42: pos: has 2 numbers"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "f" / "frame_00000.png"));
  // A bad value in the scene itself names the scene file, line and column.
  {
    std::ofstream s(dir / "bad2.json");
    s << "{\"sketch\": {\"cell_size\": -1}}\n";
  }
  const Ran r2 =
      run_cli("render " + (dir / "bad2.json").string() + " --out " + (dir / "f").string());
  EXPECT_NE(r2.code, 0);
  EXPECT_NE(r2.output.find("bad2.json:1:"), std::string::npos) << r2.output;
  EXPECT_NE(r2.output.find("sketch.cell_size"), std::string::npos) << r2.output;
}

// --style and --exposure choose a sketch's look on the command line (docs/rendering.md); a bad
// value, in the scene or on the command line, is one line naming it and writes nothing.
TEST(Cli, SketchStyleAndExposureOptions) {
  const fs::path dir = fresh_temp_dir("cli_sketch_style");
  {
    std::ofstream s(dir / "s.json");
    s << "{\"sketch\": {\"commands\": \"s.jsonl\", \"capacity\": 100000},\n"
         " \"view\": {\"size\": [96, 96], \"distance\": 1.5, \"ground\": {}}, \"duration\": 0.2}\n";
    std::ofstream c(dir / "s.jsonl");
    c << "{\"t\": 0, \"cmd\": \"brush_begin\", \"pos\": [-0.4, 1, 0], \"dir\": [0, 0, -1]}\n";
    for (int k = 1; k <= 8; ++k)
      c << "{\"t\": " << 0.02 * k << ", \"cmd\": \"brush_extend\", \"pos\": [" << -0.4 + 0.1 * k
        << ", 1, 0], \"dir\": [0, 0, -1]}\n";
    c << "{\"t\": 0.17, \"cmd\": \"brush_end\"}\n";
  }
  const auto render = [&](const std::string& name, const std::string& options) {
    const Ran r = run_cli("render " + (dir / "s.json").string() + " --frames 6 --out " +
                          (dir / name).string() + " " + options);
    EXPECT_EQ(r.code, 0) << options << ": " << r.output;
    return flowsculpt::test::read_text(dir / name / "frame_00005.png");
  };
  const std::string glow = render("glow", "");
  EXPECT_FALSE(glow.empty());
  EXPECT_EQ(render("glow2", "--style glow"), glow) << "the scene's style is glow";
  EXPECT_NE(render("lit", "--style lit"), glow);
  EXPECT_NE(render("paint", "--style paint"), glow);
  EXPECT_NE(render("bright", "--exposure 3"), glow);

  Ran r = run_cli("render " + (dir / "s.json").string() + " --style neon --out " +
                  (dir / "x").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("--style"), std::string::npos) << r.output;
  r = run_cli("render " + (dir / "s.json").string() + " --exposure 0 --out " +
              (dir / "x").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("--exposure"), std::string::npos) << r.output;
  r = run_cli("render " + scene_path("violent.json") + " --style lit --frames 1 --out " +
              (dir / "x").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("--style: a 3D sketch scene option"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "x"));

  // An unknown style in the scene file: one line with file, line, column and field.
  std::ofstream(dir / "bad.json") << "{\"sketch\": {},\n \"view\": {\"style\": \"neon\"}}\n";
  r = run_cli("render " + (dir / "bad.json").string() + " --out " + (dir / "y").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(
      r.output.find((dir / "bad.json").string() +
                    ":2:20: view.style: unknown style \"neon\" (expected \"glow\", \"paint\" or "
                    "\"lit\")"),
      std::string::npos)
      << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(fs::exists(dir / "y"));
}

TEST(Cli, SoakDrivesBothEnginesAndChecksThem) {
  // A short soak: random seeded Commands into both engines through History, checked every
  // second (a NaN, an escape or a count over its cap fails it: exit status 1).
  const Ran r = run_cli(
      "soak --minutes 0.1 --check-seconds 1 --particles-2d 1000 --capacity-3d 20000 --seed 7");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("non-finite checks 0, escapes 0, over cap 0"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("soak: passed"), std::string::npos) << r.output;
  const std::size_t commands = std::strtoul(
      r.output.substr(r.output.rfind("\n", r.output.find(" commands (")) + 1).c_str(), nullptr, 10);
  EXPECT_GT(commands, 10u) << "Commands were applied";
  EXPECT_EQ(run_cli("soak --minutes 0").code, 105) << "CLI11 refuses a duration out of range";
}

/// Whether the last frame of `render SCENE --frames N` changes with `sets` (--set ...).
void expect_set_changes_the_last_frame(const std::string& scene, int frames, const std::string& sets) {
  const fs::path dir = fresh_temp_dir("cli_set_" + scene);
  const std::string render = "render " + scene_path(scene) + " --frames " + std::to_string(frames) +
                             " --size 64x48 --out ";
  ASSERT_EQ(run_cli(render + (dir / "plain").string()).code, 0);
  const Ran set = run_cli(render + (dir / "set").string() + " " + sets);
  ASSERT_EQ(set.code, 0) << set.output;
  char last[32];
  std::snprintf(last, sizeof last, "frame_%05d.png", frames - 1);
  const std::string plain = flowsculpt::test::read_text(dir / "plain" / last);
  ASSERT_FALSE(plain.empty());
  EXPECT_TRUE(plain != flowsculpt::test::read_text(dir / "set" / last)) << scene << ": " << sets << " changed nothing";
}

TEST(Cli, SetChangesWhatIsRenderedIn2DAnd3D) {
  // 2D: the liquid falls upward instead of down.
  expect_set_changes_the_last_frame("violent.json", 6, "--set gravity_y=40 --set viscosity=0.001");
  // 3D: ragged small eddies instead of broad currents (the scene's stream does not set it).
  expect_set_changes_the_last_frame("sketch-swirl.json", 40, "--set fluid_turbulence=1");
}

TEST(Cli, BadSetIsOneLineNamingTheOptionAndWritesNothing) {
  const fs::path dir = fresh_temp_dir("cli_set_bad");
  struct Case {
    std::string scene, set, says;
  };
  const Case cases[] = {
      {"heart.json", "atraction=5", "flowsculpt render: --set atraction=5: unknown parameter \"atraction\""},
      {"heart.json", "attraction=5000",
       "flowsculpt render: --set attraction=5000: attraction: must be in [-1000, 1000] m/s^2, got 5000"},
      {"heart.json", "attraction", "flowsculpt render: --set attraction: expected NAME=VALUE"},
      {"heart.json", "brush_size=0.1",
       "flowsculpt render: --set brush_size: a 3D sketch parameter; this is a 2D scene"},
      {"sketch-swirl.json", "fluid_settling=0.5",
       "flowsculpt render: --set fluid_settling=0.5: fluid_settling: must be 0 or 1, got 0.5"},
      {"sketch-swirl.json", "attraction=5",
       "flowsculpt render: --set attraction: a 2D liquid parameter; this is a 3D sketch scene"},
  };
  for (const Case& k : cases) {
    const fs::path out = dir / "o";
    const Ran r = run_cli("render " + scene_path(k.scene) + " --frames 1 --set " + k.set +
                          " --out " + out.string() + " --video " + (dir / "v.mp4").string());
    EXPECT_NE(r.code, 0) << k.set;
    EXPECT_EQ(r.output.rfind(k.says, 0), 0u) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(out)) << k.set << ": nothing is written";
    EXPECT_FALSE(fs::exists(dir / "v.mp4")) << k.set << ": nothing is written";
  }
}
