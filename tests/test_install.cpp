// Installs like a Linux application (docs/install.md): `cmake --install` to a prefix and the
// CPack .deb put both programs, the shipped scenes and presets, the desktop entry and the icon
// in place, and the programs find their data beside themselves (<prefix>/share/flowsculpt),
// never in the source tree they were built from. About 30 s on 2 cores (cpack and two short
// renders of the heart).
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "io/data_dir.hpp"
#include "io/png.hpp"
#include "support/files.hpp"
#include "support/process.hpp"

namespace {

namespace fs = std::filesystem;
using flowsculpt::test::on_path;
using flowsculpt::test::read_text;
using flowsculpt::test::run_shell;

const fs::path kBuild = FLOWSCULPT_BUILD_DIR;
const fs::path kSource = FLOWSCULPT_SOURCE_DIR;

/// `p` in single quotes for the shell (built by appends: g++ 12 warns falsely on "'" + s).
std::string q(const fs::path& p) {
  std::string s(1, '\'');
  s += p.string();
  s += '\'';
  return s;
}

/// The PNG's width and height from its IHDR chunk (0, 0 when it is not a PNG).
std::pair<std::uint32_t, std::uint32_t> png_size(const fs::path& p) {
  const std::string b = read_text(p);
  if (b.size() < 24 || b.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || b.compare(12, 4, "IHDR") != 0) return {0, 0};
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = v << 8 | std::uint8_t(b[at + k]);
    return v;
  };
  return {be32(16), be32(20)};
}

/// What a prefix (an install, an unpacked package's usr/) must hold.
void expect_installed_layout(const fs::path& prefix) {
  for (const char* program : {"bin/flowsculpt", "bin/flowsculpt-studio"}) {
    const fs::path p = prefix / program;
    EXPECT_TRUE(fs::is_regular_file(p)) << p;
    EXPECT_NE(fs::status(p).permissions() & fs::perms::owner_exec, fs::perms::none) << p;
  }
  EXPECT_FALSE(fs::exists(prefix / "bin/flowsculpt-studio-asan")) << "the leak-test build is not shipped";
  const fs::path data = prefix / "share/flowsculpt";
  for (const char* dir : {"scenes", "presets"})
    for (const auto& e : fs::directory_iterator(kSource / dir))
      EXPECT_TRUE(fs::is_regular_file(data / dir / e.path().filename())) << dir << "/" << e.path().filename();
  const fs::path desktop = prefix / "share/applications/flowsculpt-studio.desktop";
  const std::string entry = read_text(desktop);
  EXPECT_NE(entry.find("\nExec=flowsculpt-studio"), std::string::npos) << entry;
  EXPECT_NE(entry.find("\nIcon=flowsculpt-studio\n"), std::string::npos) << entry;
  if (on_path("desktop-file-validate")) {
    const auto v = run_shell("desktop-file-validate " + q(desktop) + " 2>&1");
    EXPECT_EQ(v.code, 0) << v.output;
    EXPECT_EQ(v.output, "") << "no warnings either";
  }
  const auto [w, h] = png_size(prefix / "share/icons/hicolor/256x256/apps/flowsculpt-studio.png");
  EXPECT_EQ(w, 256u);
  EXPECT_EQ(h, 256u);
}

/// Renders three frames of the heart from `prefix`'s flowsculpt in a folder of its own, by
/// the shipped names only, and checks the liquid is in the middle of the first frame.
void expect_renders_the_heart(const fs::path& prefix, const fs::path& work) {
  fs::create_directories(work);
  const auto r = run_shell("cd " + q(work) + " && " + q(prefix / "bin/flowsculpt") +
                           " render heart.json --commands heart.jsonl --frames 3 --size 96x96 --out frames 2>&1");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"frame_00000.png", "frame_00001.png", "frame_00002.png"})
    EXPECT_TRUE(fs::exists(work / "frames" / f)) << f;
  auto img = flowsculpt::io::read_png((work / "frames/frame_00000.png").string());
  ASSERT_TRUE(img.ok()) << img.error().message;
  auto at = [&](int x, int y) { return img.value().rgba[std::size_t(y * img.value().w + x) * 4 + 2]; };
  EXPECT_GT(std::abs(int(at(48, 48)) - int(at(2, 2))), 40) << "the pool in the middle, paper at the corner";
}

/// The studio from `prefix` with no display: it reads its default scene (the shipped heart)
/// before it opens the window, so the only complaint is the window.
void expect_studio_finds_its_scene(const fs::path& prefix, const fs::path& home) {
  const auto r = run_shell("cd / && env -u DISPLAY -u WAYLAND_DISPLAY HOME=" + q(home) + " XDG_CONFIG_HOME=" +
                           q(home / "config") + " XDG_STATE_HOME=" + q(home / "state") + " " +
                           q(prefix / "bin/flowsculpt-studio") + " --no-restore-prompt --mic off --hands off 2>&1");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("cannot open a window"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("heart.json"), std::string::npos) << r.output;
}

TEST(Install, ABuildTreeRunReadsTheSourceTreesData) {
  auto dir = flowsculpt::io::data_dir();
  ASSERT_TRUE(dir.ok()) << dir.error().message;
  EXPECT_EQ(fs::canonical(dir.value()), fs::canonical(kSource));
  EXPECT_EQ(flowsculpt::io::find_shipped("heart.json", "scenes"), (dir.value() / "scenes/heart.json").string());
  EXPECT_EQ(flowsculpt::io::find_shipped("no-such.json", "scenes"), "no-such.json") << "the reader says it is missing";
  EXPECT_EQ(flowsculpt::io::find_shipped("./heart.json", "scenes"), "./heart.json") << "a path is taken as given";
}

TEST(Install, CmakeInstallPutsProgramsDataDesktopEntryAndIconInPlace) {
  flowsculpt::test::ScratchDir scratch("install");
  const fs::path prefix = scratch.path() / "prefix";
  const auto installed = run_shell("cmake --install " + q(kBuild) + " --prefix " + q(prefix) + " 2>&1");
  ASSERT_EQ(installed.code, 0) << installed.output;
  expect_installed_layout(prefix);
  expect_renders_the_heart(prefix, scratch.path() / "work");
  expect_studio_finds_its_scene(prefix, scratch.path() / "home");
  // Without its data the installed program says where it looked: it never falls back to the
  // source tree it was built from.
  fs::rename(prefix / "share/flowsculpt", scratch.path() / "moved");
  const auto r = run_shell("cd " + q(scratch.path()) + " && " + q(prefix / "bin/flowsculpt") +
                           " render heart.json --frames 1 --out f 2>&1");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("heart.json"), std::string::npos) << r.output;
  const auto soak = run_shell(q(prefix / "bin/flowsculpt") + " soak --minutes 0.05 2>&1");
  EXPECT_NE(soak.code, 0);
  EXPECT_NE(soak.output.find("cannot find flowsculpt's data"), std::string::npos) << soak.output;
  EXPECT_NE(soak.output.find((prefix / "share/flowsculpt").string()), std::string::npos) << soak.output;
}

TEST(Install, DebPackageUnpacksAndRendersTheHeartFromItsOwnData) {
  for (const char* tool : {"cpack", "dpkg-deb", "dpkg-shlibdeps"})
    if (!on_path(tool)) GTEST_SKIP() << tool << " is not on PATH (dpkg-dev, cmake)";
  flowsculpt::test::ScratchDir scratch("deb");
  const auto packed = run_shell("cd " + q(scratch.path()) + " && cpack --config " + q(kBuild / "CPackConfig.cmake") +
                                " -B " + q(scratch.path() / "out") + " 2>&1");
  ASSERT_EQ(packed.code, 0) << packed.output;
  fs::path deb;
  int debs = 0;
  for (const auto& e : fs::directory_iterator(scratch.path() / "out"))
    if (e.path().extension() == ".deb") deb = e.path(), ++debs;
  ASSERT_EQ(debs, 1) << packed.output;
  EXPECT_EQ(deb.filename().string().rfind("flowsculpt_", 0), 0u) << deb;

  const auto fields = run_shell("dpkg-deb -f " + q(deb) + " Package Architecture Depends 2>&1");
  ASSERT_EQ(fields.code, 0) << fields.output;
  EXPECT_NE(fields.output.find("Package: flowsculpt\n"), std::string::npos) << fields.output;
  // Debian 12's libraries, found by dpkg-shlibdeps, and the Mesa drivers loaded at run time.
  for (const char* dep : {"libc6", "libglfw3", "libepoxy0", "libavcodec59", "libportaudio2", "libegl-mesa0",
                          "libgl1-mesa-dri"})
    EXPECT_NE(fields.output.find(dep), std::string::npos) << dep << " in " << fields.output;
  EXPECT_EQ(fields.output.find("-dev"), std::string::npos) << "no build packages: " << fields.output;

  const fs::path root = scratch.path() / "root";
  const auto unpacked = run_shell("dpkg-deb -x " + q(deb) + " " + q(root) + " 2>&1");
  ASSERT_EQ(unpacked.code, 0) << unpacked.output;
  expect_installed_layout(root / "usr");
  expect_renders_the_heart(root / "usr", scratch.path() / "work");
  expect_studio_finds_its_scene(root / "usr", scratch.path() / "home");
  if (on_path("apt-get")) {  // what `apt install ./flowsculpt_*.deb` would do, simulated
    const auto apt = run_shell("apt-get install -s " + q(deb) + " 2>&1");
    EXPECT_EQ(apt.code, 0) << apt.output;
    EXPECT_NE(apt.output.find("Inst flowsculpt"), std::string::npos) << apt.output;
  }
}

}  // namespace
