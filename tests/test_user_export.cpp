// Where the studio's exports go (XDG user directories) and that a name never overwrites a file;
// the rolling clip of the last seconds.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/user_export.hpp"
#include "support/files.hpp"

namespace fs = std::filesystem;
using namespace flowsculpt;

namespace {
class UserExport : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_ / "config");
    setenv("HOME", dir_.c_str(), 1);
    setenv("XDG_CONFIG_HOME", (dir_ / "config").c_str(), 1);
    unsetenv("XDG_PICTURES_DIR");
    unsetenv("XDG_VIDEOS_DIR");
  }
  const flowsculpt::test::ScratchDir scratch_{"user_export"};  ///< the test's folder
  const fs::path dir_ = scratch_.path();
};
}  // namespace

TEST_F(UserExport, XdgUserDirsFileThenEnvironmentThenFallback) {
  EXPECT_EQ(io::xdg_user_dir("PICTURES", "Pictures"), dir_ / "Pictures");  // no user-dirs.dirs
  std::ofstream(dir_ / "config" / "user-dirs.dirs") << "# written by xdg-user-dirs-update\n"
                                                       "XDG_DESKTOP_DIR=\"$HOME/Schreibtisch\"\n"
                                                       "XDG_PICTURES_DIR=\"$HOME/Bilder\"\n"
                                                       "XDG_VIDEOS_DIR=\"/srv/media/videos\"\n"
                                                       "XDG_DOCUMENTS_DIR=\"$HOME/\"\n";
  EXPECT_EQ(io::xdg_user_dir("PICTURES", "Pictures"), dir_ / "Bilder");
  EXPECT_EQ(io::xdg_user_dir("VIDEOS", "Videos"), fs::path("/srv/media/videos"));
  // "$HOME/" alone is how xdg-user-dirs disables a folder: the fallback is used.
  EXPECT_EQ(io::xdg_user_dir("DOCUMENTS", "Documents"), dir_ / "Documents");
  setenv("XDG_PICTURES_DIR", (dir_ / "shots").c_str(), 1);
  EXPECT_EQ(io::xdg_user_dir("PICTURES", "Pictures"), dir_ / "shots");
  setenv("XDG_PICTURES_DIR", "relative/path", 1);  // not absolute: ignored
  EXPECT_EQ(io::xdg_user_dir("PICTURES", "Pictures"), dir_ / "Bilder");
}

TEST_F(UserExport, ClaimedNamesNeverOverwrite) {
  const fs::path out = dir_ / "Pictures" / "flowsculpt";
  auto a = io::claim_unique(out, "shot", "png");
  ASSERT_TRUE(a) << a.error().message;
  EXPECT_EQ(a.value(), out / "shot.png");
  std::ofstream(a.value()) << "precious";
  auto b = io::claim_unique(out, "shot", "png");
  ASSERT_TRUE(b);
  EXPECT_EQ(b.value(), out / "shot-2.png");
  auto c = io::claim_unique(out, "shot", "png");
  ASSERT_TRUE(c);
  EXPECT_EQ(c.value(), out / "shot-3.png");
  std::ifstream in(out / "shot.png");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "precious");
  // A folder that cannot be made: a clear error naming it.
  std::ofstream(dir_ / "file") << "x";
  auto bad = io::claim_unique(dir_ / "file" / "sub", "shot", "png");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find((dir_ / "file" / "sub").string()), std::string::npos) << bad.error().message;
}

TEST_F(UserExport, SaveNewRemovesTheNameWhenWritingFails) {
  auto ok = io::save_new(dir_ / "out", "txt", [](const std::string& p) {
    std::ofstream(p) << "hello";
    return core::Status{};
  });
  ASSERT_TRUE(ok);
  EXPECT_EQ(fs::file_size(ok.value()), 5u);
  EXPECT_EQ(ok.value().filename().string().rfind("flowsculpt-", 0), 0u);
  auto failed = io::save_new(dir_ / "out", "bin", [](const std::string&) { return core::Status{core::Error{"disk full"}}; });
  ASSERT_FALSE(failed);
  EXPECT_EQ(failed.error().message, "disk full");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "out")) files += e.path().extension() == ".bin";
  EXPECT_EQ(files, 0);
}

TEST(ClipRecorder, KeepsTheLastSecondsAtItsRateAndHalvesWideFrames) {
  io::ClipRecorder clip(2.0, 10.0, std::size_t(64) << 20, 100);
  std::vector<std::uint8_t> rgba(std::size_t(240) * 60 * 4);
  for (std::size_t k = 0; k < rgba.size(); k += 4) rgba[k] = 200, rgba[k + 1] = 100, rgba[k + 2] = 50;
  int added = 0;
  for (int f = 0; f < 600; ++f) {  // 10 s of a 60 fps UI
    const double t = f / 60.0;
    if (clip.due(t)) clip.add(240, 60, rgba, t), ++added;
  }
  EXPECT_NEAR(added, 100, 1);  // 10 s at 10 fps
  const auto frames = clip.frames();
  EXPECT_NEAR(double(frames.size()), 21.0, 1.0);  // the last 2 s
  ASSERT_FALSE(frames.empty());
  EXPECT_GE(frames.front()->t, frames.back()->t - 2.0 - 1e-9);
  EXPECT_GT(frames.back()->t, 9.8);
  EXPECT_EQ(frames.back()->w, 60);  // 240 → 120 → 60 ≤ 100
  EXPECT_EQ(frames.back()->h, 14);  // 60 / 4 = 15, even: 14
  EXPECT_EQ(frames.back()->rgb[0], 200);
  EXPECT_EQ(frames.back()->rgb[1], 100);
  EXPECT_EQ(frames.back()->rgb[2], 50);
  // The memory bound wins over the seconds.
  io::ClipRecorder small(100.0, 10.0, std::size_t(60) * 14 * 3 * 5, 100);
  for (int f = 0; f < 50; ++f) small.add(240, 60, rgba, f * 0.1);
  EXPECT_EQ(small.frames().size(), 5u);
}
