// Point export (seed 001 §4.6 "export option in the OBJ file format"; io/point_export): OBJ
// and binary PLY parsed back here value by value, atomic writes, and — when Blender is on
// PATH — what Blender 3.4's importers read from both files.
#include <gtest/gtest.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "io/point_export.hpp"
#include "sketch3d/brush.hpp"
#include "sketch3d/particles.hpp"
#include "support/files.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using flowsculpt::core::Rgba8;
using flowsculpt::core::Vec3;
using namespace flowsculpt::sketch3d;
using namespace flowsculpt::io;

namespace {

/// A population drawn with the brush, with every 7th particle erased (inactive) and ages set.
Particles sample_particles(std::size_t* active_out = nullptr) {
  BrushSettings st;
  st.size = 0.04f;
  st.density = 14.0f;
  st.modulations.push_back(
      {ModSource::kJoystickX, ModTarget::kColor, 1.0f, 0.0f, {250, 20, 90, 128}});
  Brush brush(st, 3);
  std::vector<ParticleInit> out;
  for (int i = 0; i <= 30; ++i) {
    TipSample s;
    s.time = i / 60.0;
    s.position = {0.02f * float(i) - 0.3f, 1.1f + 0.05f * std::sin(0.4f * float(i)), -0.7f};
    s.joystick_x = std::sin(0.3f * float(i));
    (void)brush.add_sample(s, out);
  }
  (void)brush.end_stroke(out);
  Particles p;
  for (const ParticleInit& q : out) p.push(q);
  std::size_t active = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.age[i] = 0.001f * float(i);
    if (i % 7 == 3) {
      p.flags[i] &= std::uint8_t(~kActive);
    } else {
      ++active;
    }
  }
  if (active_out) *active_out = active;
  return p;
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

float parse_float(const std::string& tok) {
  float v = 0;
  const auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  EXPECT_EQ(ec, std::errc()) << tok;
  EXPECT_EQ(p, tok.data() + tok.size()) << tok;
  return v;
}

// ------------------------------------------------------------------------------------------

TEST(ExportObj, EveryActiveParticleIsOneVertexWithItsColour) {
  std::size_t active = 0;
  const Particles p = sample_particles(&active);
  ASSERT_GT(active, 500u);
  ASSERT_LT(active, p.size());
  EXPECT_EQ(count_active(p), active);
  const auto lines = lines_of(to_obj(p));
  std::vector<std::string> v;
  for (const std::string& l : lines) {
    if (l.rfind("v ", 0) == 0) {
      v.push_back(l);
    } else {
      EXPECT_TRUE(l.empty() || l[0] == '#' || l.rfind("o ", 0) == 0) << l;  // no faces
    }
  }
  ASSERT_EQ(v.size(), active);
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.flags[i] & kActive)) continue;
    std::istringstream in(v[k++].substr(2));
    std::vector<std::string> tok;
    for (std::string t; in >> t;) tok.push_back(t);
    ASSERT_EQ(tok.size(), 6u);
    // Exact floats back (shortest round-trip text).
    EXPECT_EQ(parse_float(tok[0]), p.x[i]);
    EXPECT_EQ(parse_float(tok[1]), p.y[i]);
    EXPECT_EQ(parse_float(tok[2]), p.z[i]);
    const Rgba8 c = Rgba8::unpack(p.rgba[i]);
    const std::array<std::uint8_t, 3> ch = {c.r, c.g, c.b};
    for (int j = 0; j < 3; ++j) {
      const float f = parse_float(tok[3 + j]);
      EXPECT_GE(f, 0.0f);
      EXPECT_LE(f, 1.0f);
      EXPECT_EQ(std::lround(f * 255.0f), ch[j]) << "particle " << i;
    }
  }
}

TEST(ExportObj, WithoutColoursWritesPlainVertices) {
  Particles p;
  p.push({{1.5f, -2.25f, 1e-7f}, {}, {1, 2, 3, 4}, 0.5f});
  const auto lines = lines_of(to_obj(p, false));
  std::size_t n = 0;
  for (const std::string& l : lines) {
    if (l.rfind("v ", 0) == 0) {
      EXPECT_EQ(l, "v 1.5 -2.25 1e-07");
      ++n;
    }
  }
  EXPECT_EQ(n, 1u);
  // The header says what follows.
  EXPECT_EQ(lines[0], "# flowsculpt fluid sketch: 1 points, `v x y z` (metres)");
}

TEST(ExportPly, BinaryLittleEndianValuesComeBackExactly) {
  std::size_t active = 0;
  const Particles p = sample_particles(&active);
  const std::string ply = to_ply(p);
  const std::size_t end = ply.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  const std::string header = ply.substr(0, end + 11);
  const auto h = lines_of(header);
  const std::vector<std::string> want = {"ply",
                                         "format binary_little_endian 1.0",
                                         "",
                                         "element vertex " + std::to_string(active),
                                         "property float x",
                                         "property float y",
                                         "property float z",
                                         "property uchar red",
                                         "property uchar green",
                                         "property uchar blue",
                                         "property uchar alpha",
                                         "property float age",
                                         "end_header"};
  ASSERT_EQ(h.size(), want.size());
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (i == 2) {
      EXPECT_EQ(h[i].rfind("comment ", 0), 0u);
      continue;
    }
    EXPECT_EQ(h[i], want[i]);
  }
  for (char c : header) EXPECT_LT(static_cast<unsigned char>(c), 0x80u);  // ASCII header
  ASSERT_EQ(ply.size(), header.size() + 20 * active);

  const auto le_float = [&](std::size_t off) {
    const auto b = [&](std::size_t k) {
      return std::uint32_t(static_cast<unsigned char>(ply[off + k]));
    };
    const std::uint32_t u = b(0) | (b(1) << 8) | (b(2) << 16) | (b(3) << 24);
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  };
  std::size_t off = header.size();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.flags[i] & kActive)) continue;
    EXPECT_EQ(le_float(off), p.x[i]);
    EXPECT_EQ(le_float(off + 4), p.y[i]);
    EXPECT_EQ(le_float(off + 8), p.z[i]);
    const Rgba8 c = Rgba8::unpack(p.rgba[i]);
    EXPECT_EQ(static_cast<unsigned char>(ply[off + 12]), c.r);
    EXPECT_EQ(static_cast<unsigned char>(ply[off + 13]), c.g);
    EXPECT_EQ(static_cast<unsigned char>(ply[off + 14]), c.b);
    EXPECT_EQ(static_cast<unsigned char>(ply[off + 15]), c.a);
    EXPECT_EQ(le_float(off + 16), p.age[i]);
    off += 20;
  }
  EXPECT_EQ(off, ply.size());
}

TEST(Export, EmptyPopulationGivesValidEmptyFiles) {
  Particles p;
  p.push({});
  p.flags[0] = 0;  // erased
  EXPECT_EQ(to_ply(p).find("element vertex 0\n") != std::string::npos, true);
  EXPECT_EQ(to_ply(p).size(), to_ply(Particles{}).size());
  for (const std::string& l : lines_of(to_obj(p))) EXPECT_NE(l.rfind("v ", 0), 0u);
}

TEST(Export, FilesAreWrittenAtomically) {
  const fs::path dir = flowsculpt::test::fresh_temp_dir("export_atomic");
  const Particles p = sample_particles();
  const std::string obj = (dir / "sketch.obj").string();
  const std::string ply = (dir / "sketch.ply").string();
  ASSERT_TRUE(export_obj(obj, p).ok());
  ASSERT_TRUE(export_ply(ply, p).ok());
  EXPECT_EQ(flowsculpt::test::read_text(obj), to_obj(p));
  EXPECT_EQ(flowsculpt::test::read_text(ply), to_ply(p));
  // Replacing leaves exactly the two files (no temporaries).
  ASSERT_TRUE(export_obj(obj, Particles{}).ok());
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  EXPECT_EQ(n, 2u);
  // An unwritable place is an error naming the path, and nothing appears.
  const std::string bad = (dir / "no_such_dir" / "x.obj").string();
  const auto st = export_obj(bad, p);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message.rfind(bad + ": cannot write file: ", 0), 0u) << st.error().message;
  EXPECT_FALSE(fs::exists(dir / "no_such_dir"));
  fs::remove_all(dir);
}

// ------------------------------------------------------------------------------------------
// Blender (headless): what a 3D modelling application reads back (§4.6).

// The script prints "FSRESULT key=value" lines. No single quotes: it goes in '...' to the shell.
constexpr const char* kBlenderScript = R"PY(
import bpy
def out(k, v):
    print("FSRESULT " + k + "=" + str(v), flush=True)
def clear():
    for o in list(bpy.data.objects):
        bpy.data.objects.remove(o)
def mesh():
    obs = [o for o in bpy.context.scene.objects if o.type == "MESH"]
    return obs[0].data if obs else None
def color_attr(m):
    for a in m.attributes:
        if a.domain == "POINT" and a.data_type in ("FLOAT_COLOR", "BYTE_COLOR") and not a.name.startswith("."):
            return a
    return None
def report(tag, m):
    out(tag + "_verts", len(m.vertices) if m else -1)
    out(tag + "_faces", len(m.polygons) if m else -1)
    if not m or len(m.vertices) == 0:
        return
    c = m.vertices[0].co
    out(tag + "_co0", "%.9g,%.9g,%.9g" % (c[0], c[1], c[2]))
    a = color_attr(m)
    out(tag + "_has_color", 1 if a else 0)
    if a:
        c = a.data[0].color_srgb
        out(tag + "_color0", "%.6f,%.6f,%.6f" % (c[0], c[1], c[2]))
out("version", bpy.app.version_string)
if "obj" in dir(bpy.ops.import_scene):
    clear()
    bpy.ops.import_scene.obj(filepath=OBJ)
    report("obj_legacy", mesh())
if "obj_import" in dir(bpy.ops.wm):
    clear()
    bpy.ops.wm.obj_import(filepath=OBJ)
    report("obj_new", mesh())
clear()
if "ply_import" in dir(bpy.ops.wm):
    bpy.ops.wm.ply_import(filepath=PLY)
else:
    bpy.ops.import_mesh.ply(filepath=PLY)
report("ply", mesh())
try:
    from io_mesh_ply import import_ply
    spec, obj, tex = import_ply.read(PLY)
    el = [e for e in spec.specs if e.name == b"vertex"][0]
    v = obj[b"vertex"][0]
    out("ply_parsed_count", len(obj[b"vertex"]))
    out("ply_parsed_rgba0", ",".join(str(v[el.index(n)]) for n in (b"red", b"green", b"blue", b"alpha")))
    out("ply_parsed_age0", "%.9g" % v[el.index(b"age")])
except ImportError:
    out("ply_parsed_count", "unavailable")
)PY";

TEST(ExportBlender, Blender34ImportsPointsAndColours) {
  if (!flowsculpt::test::on_path("blender")) {
    GTEST_SKIP() << "blender is not on PATH: install it (apt-get install blender, listed in "
                    "scripts/install-deps.sh) to check what Blender imports from OBJ and PLY";
  }
  const fs::path dir = flowsculpt::test::fresh_temp_dir("export_blender");
  std::size_t active = 0;
  Particles p = sample_particles(&active);
  // Make the first exported particle's colour distinctive (straight from the brush it is
  // modulated, which is fine, but a fixed value keeps the check readable).
  p.rgba[0] = Rgba8{200, 40, 90, 255}.packed();
  p.age[0] = 0.625f;
  const std::string obj = (dir / "sketch.obj").string();
  const std::string ply = (dir / "sketch.ply").string();
  ASSERT_TRUE(export_obj(obj, p).ok());
  ASSERT_TRUE(export_ply(ply, p).ok());

  const std::string script =
      "OBJ = \"" + obj + "\"\nPLY = \"" + ply + "\"\n" + std::string(kBlenderScript);
  ASSERT_EQ(script.find('\''), std::string::npos);
  const auto [rc, text] = flowsculpt::test::run_shell(
      "timeout 90 blender -b --factory-startup --python-exit-code 3 "
      "--python-expr '" +
      script + "' 2>&1");
  ASSERT_EQ(rc, 0) << text;
  std::map<std::string, std::string> r;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    if (l.rfind("FSRESULT ", 0) != 0) continue;
    const std::size_t eq = l.find('=');
    r[l.substr(9, eq - 9)] = l.substr(eq + 1);
  }
  ASSERT_TRUE(r.count("version")) << text;
  for (const auto& [k, v] : r) std::cout << "[ blender  ] " << k << " = " << v << "\n";

  // Vertex coordinates arrive unchanged (the OBJ importers turn Y-up into Blender's Z-up by
  // rotating the object, not the vertices).
  const auto same_point = [&](const std::string& key) {
    ASSERT_TRUE(r.count(key)) << key;
    float c[3] = {};
    ASSERT_EQ(std::sscanf(r[key].c_str(), "%f,%f,%f", &c[0], &c[1], &c[2]), 3) << r[key];
    EXPECT_NEAR(c[0], p.x[0], 1e-6f) << key;
    EXPECT_NEAR(c[1], p.y[0], 1e-6f) << key;
    EXPECT_NEAR(c[2], p.z[0], 1e-6f) << key;
  };
  const auto colour_is = [&](const std::string& key) {
    ASSERT_TRUE(r.count(key)) << key;
    float c[3] = {};
    ASSERT_EQ(std::sscanf(r[key].c_str(), "%f,%f,%f", &c[0], &c[1], &c[2]), 3) << r[key];
    EXPECT_NEAR(c[0], 200.0f / 255.0f, 2e-3f) << key;
    EXPECT_NEAR(c[1], 40.0f / 255.0f, 2e-3f) << key;
    EXPECT_NEAR(c[2], 90.0f / 255.0f, 2e-3f) << key;
  };

  // OBJ, the legacy Python importer named by Blender 3.4 (bpy.ops.import_scene.obj): it keeps
  // vertex-only points (no faces needed) — the colours it ignores.
  if (r.count("obj_legacy_verts")) {
    EXPECT_EQ(r["obj_legacy_verts"], std::to_string(active));
    EXPECT_EQ(r["obj_legacy_faces"], "0");
    same_point("obj_legacy_co0");
  }
  // OBJ, the C++ importer (bpy.ops.wm.obj_import, 3.3+): points and the `v x y z r g b`
  // colours, as a point-domain colour attribute.
  ASSERT_TRUE(r.count("obj_new_verts") || r.count("obj_legacy_verts")) << text;
  if (r.count("obj_new_verts")) {
    EXPECT_EQ(r["obj_new_verts"], std::to_string(active));
    same_point("obj_new_co0");
    EXPECT_EQ(r["obj_new_has_color"], "1");
    colour_is("obj_new_color0");
  }
  // PLY: every point arrives; Blender 3.4's importer (bpy.ops.import_mesh.ply) builds vertex
  // colours only for faces, so for a point cloud its parser is asked for the colour directly.
  EXPECT_EQ(r["ply_verts"], std::to_string(active));
  same_point("ply_co0");
  if (r["ply_has_color"] == "1") {
    colour_is("ply_color0");  // newer Blenders (wm.ply_import) keep point colours
  }
  if (r["ply_parsed_count"] != "unavailable") {
    EXPECT_EQ(r["ply_parsed_count"], std::to_string(active));
    EXPECT_EQ(r["ply_parsed_rgba0"], "200,40,90,255");
    EXPECT_EQ(r["ply_parsed_age0"], "0.625");
  } else {
    EXPECT_EQ(r["ply_has_color"], "1") << "no way left to read the PLY colours back";
  }
  fs::remove_all(dir);
}

}  // namespace
