#include "io/background_json.hpp"

#include <string>
#include <utility>

namespace flowsculpt::io {
namespace json = core::json;

namespace {

constexpr const char* kBackgroundExpected =
    "a colour, {\"top\": colour, \"bottom\": colour} or {\"image\": \"file.png\"}";

}  // namespace

void read_background(const json::Node& n, const std::string& field, core::Rgba8& color,
                     core::Backdrop& backdrop, const BackgroundFiles* files) {
  using json::fail;
  using json::Kind;
  if (n.kind != Kind::kObject) {
    if (n.kind != Kind::kString && n.kind != Kind::kArray)
      json::fail_type(n, field, kBackgroundExpected);
    color = json::color(n, field);
    backdrop = {};
    return;
  }
  const json::Obj o(n, field, {"top", "bottom", "image", "color"}, kBackgroundExpected);
  if (const json::Node* image = o.get("image")) {
    if (o.get("top") != nullptr || o.get("bottom") != nullptr)
      fail(image->pos, o.child("image"), "an image background takes no \"top\" or \"bottom\"");
    if (image->kind != Kind::kString) json::fail_type(*image, o.child("image"), "a file name");
    if (image->str.empty() || image->str.size() > 4096 ||
        image->str.find('\0') != std::string::npos)
      fail(image->pos, o.child("image"), "must be a file name of 1..4096 bytes without NUL");
    backdrop = {core::Backdrop::Kind::kImage, {0, 0, 0, 255}, image->str};
    if (files != nullptr) {
      std::filesystem::path p(image->str);
      if (p.is_relative()) p = files->dir / p;
      core::Result<Image> img = read_image(p.string());
      if (!img.ok())
        fail(image->pos, o.child("image"),
             "cannot read image \"" + json::printable(image->str, 200) +
                 "\": " + img.error().message);
      *files->image = std::make_shared<const Image>(std::move(img).value());
    }
    if (const json::Node* c = o.get("color")) color = json::color(*c, o.child("color"));
    return;
  }
  if (o.get("color") != nullptr)
    fail(o.get("color")->pos, o.child("color"),
         "\"color\" goes with \"image\"; a plain colour is \"background\": \"#rrggbb\"");
  const json::Node& top = o.require("top", "a colour");
  const json::Node& bottom = o.require("bottom", "a colour");
  color = json::color(top, o.child("top"));
  backdrop = {core::Backdrop::Kind::kGradient, json::color(bottom, o.child("bottom")), {}};
}

std::string background_json(core::Rgba8 color, const core::Backdrop& backdrop) {
  switch (backdrop.kind) {
    case core::Backdrop::Kind::kGradient:
      return "{\"top\": " + json::color_text(color) +
             ", \"bottom\": " + json::color_text(backdrop.bottom) + "}";
    case core::Backdrop::Kind::kImage: {
      std::string s = "{\"image\": ";
      json::put_string(s, backdrop.image);
      return s + ", \"color\": " + json::color_text(color) + "}";
    }
    case core::Backdrop::Kind::kColor:
      break;
  }
  return json::color_text(color);
}

}  // namespace flowsculpt::io
