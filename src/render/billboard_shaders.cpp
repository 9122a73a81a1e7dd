#include "render/billboard_shaders.hpp"

#include "render/gl_program.hpp"
#include "render/ground.hpp"

namespace flowsculpt::render::shaders {

namespace {

// What every particle pass shares: the SoA attributes, the camera, and place(), which puts a
// point sprite of the particle's world-space diameter with perspective, widened by the pixel
// filter (EWA splatting, Zwicker et al. 2001) with the weight scaled so that the particle's
// total light is kept. Inactive particles and those behind the eye go to a point outside the
// clip volume, which is discarded before raster.
constexpr const char* kPointCommon = R"(
uniform mat4 u_view;
uniform mat4 u_proj;           // includes the guard band's shrink
uniform float u_radius;        // billboard radius [m]
uniform float u_px_per_m;      // pixels per metre at unit depth
uniform float u_filter_px2;    // squared pixel filter radius [px^2]
uniform float u_max_size_px;   // largest point size the implementation draws
uniform uint u_active_mask;
uniform vec2 u_fog;            // density [1/m] (0: none), view depth where it starts [m]
float fog_amount(float depth) {
  return u_fog.x > 0.0 ? 1.0 - exp(-u_fog.x * max(depth - u_fog.y, 0.0)) : 0.0;
}
// The sprite's view-space centre and weight; false for a particle that is not drawn.
bool place(out vec4 pv, out float weight) {
  pv = u_view * vec4(a_x, a_y, a_z, 1.0);
  float depth = -pv.z;
  weight = 0.0;
  if ((a_flags & u_active_mask) == 0u || a_color.a <= 0.0 || depth <= 0.0) {
    gl_PointSize = 1.0;
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
    return false;
  }
  float r_px = u_radius * u_px_per_m / depth;
  float r2 = r_px * r_px;
  float eff2 = r2 + u_filter_px2;
  gl_PointSize = min(2.0 * sqrt(eff2), u_max_size_px);
  gl_Position = u_proj * pv;
  weight = a_color.a * (r2 / eff2);
  return true;
}
)";

// sRGB values → linear light (IEC 61966-2-1), for the particle passes and the composite.
constexpr const char* kSrgbToLinearGlsl = R"(
vec3 srgb_to_linear(vec3 c) {
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), c));
}
)";

// Glow: the fog dims the light; paint: it mixes the pigment toward the fog colour.
constexpr const char* kGlowPaintMain = R"(
uniform int u_paint;
uniform vec3 u_fog_color;  // linear
flat out vec4 v_weighted;  // linear colour * weight, weight
void main() {
  vec4 pv;
  float w;
  if (!place(pv, w)) {
    v_weighted = vec4(0.0);
    return;
  }
  float f = fog_amount(-pv.z);
  vec3 c = srgb_to_linear(a_color.rgb);
  if (u_paint != 0) {
    c = mix(c, u_fog_color, f);
  } else {
    w *= 1.0 - f;
  }
  v_weighted = vec4(c * w, w);
}
)";

// The sprite keeps its place on screen; only its depth moves back by u_layer [m].
constexpr const char* kLitDepthMain = R"(
uniform float u_layer;
flat out float v_weight;
void main() {
  vec4 pv;
  float w;
  v_weight = 0.0;
  if (!place(pv, w)) return;
  v_weight = w;
  vec4 back = u_proj * vec4(pv.xy, pv.z - u_layer, 1.0);
  gl_Position.z = back.z / back.w * gl_Position.w;
}
)";

constexpr const char* kLitMain = R"(
flat out vec4 v_albedo;  // linear colour, weight
flat out float v_fog;
void main() {
  vec4 pv;
  float w;
  v_albedo = vec4(0.0);
  v_fog = 0.0;
  if (!place(pv, w)) return;
  v_albedo = vec4(srgb_to_linear(a_color.rgb), w);
  v_fog = fog_amount(-pv.z);
}
)";

std::string point_vs(const char* main) {
  return std::string(kParticleInputs3D) + kPointCommon + kSrgbToLinearGlsl + main;
}

}  // namespace

std::string glow_paint_vs() { return point_vs(kGlowPaintMain); }
std::string lit_depth_vs() { return point_vs(kLitDepthMain); }
std::string lit_vs() { return point_vs(kLitMain); }

// Soft radial falloff (1 - r^2)^2: 1 at the centre, 0 with zero slope at the rim.
const char* const kGlowPaintFs = R"(#version 330 core
flat in vec4 v_weighted;
out vec4 o_color;
void main() {
  vec2 local = 2.0 * gl_PointCoord - 1.0;
  float r2 = dot(local, local);
  if (r2 >= 1.0) discard;
  float f = 1.0 - r2;
  o_color = v_weighted * (f * f);
}
)";

// Only a particle's core, where its weighted falloff reaches 1/4, claims the pixel: a faint
// rim or a faint particle does not hide what is behind it.
const char* const kLitDepthFs = R"(#version 330 core
flat in float v_weight;
void main() {
  vec2 local = 2.0 * gl_PointCoord - 1.0;
  float f = 1.0 - dot(local, local);
  if (f <= 0.0 || v_weight * f * f < 0.25) discard;
}
)";

// A sphere impostor: the normal from the sprite coordinate, a key light from the upper left
// (in view space, so the sketch reads the same from every side of a turntable), an ambient
// term and a small specular highlight (Blinn-Phong); then the fog; weighted by the falloff.
const char* const kLitFs = R"(#version 330 core
flat in vec4 v_albedo;
flat in float v_fog;
uniform vec3 u_fog_color;  // linear
uniform float u_light;     // exposure / 0.5
out vec4 o_color;
const vec3 kKey = vec3(-0.4399, 0.6598, 0.6093);  // normalize(-0.45, 0.675, 0.623)
const float kAmbient = 0.32, kDiffuse = 0.82, kSpecular = 0.22, kShininess = 28.0;
void main() {
  vec2 local = 2.0 * gl_PointCoord - 1.0;
  float r2 = dot(local, local);
  if (r2 >= 1.0) discard;
  vec3 n = vec3(local.x, -local.y, sqrt(1.0 - r2));
  float diffuse = max(dot(n, kKey), 0.0);
  float spec = pow(max(dot(n, normalize(kKey + vec3(0.0, 0.0, 1.0))), 0.0), kShininess);
  vec3 c = u_light * (v_albedo.rgb * (kAmbient + kDiffuse * diffuse) + kSpecular * spec);
  c = mix(c, u_fog_color, v_fog);
  float f = 1.0 - r2;
  float w = v_albedo.a * f * f;
  o_color = vec4(c * w, w);
}
)";

// Tone mapping and compositing (BillboardStyle::look), back to front: the background (the
// colour u_background, or with u_backdrop_on the gradient or image that BackgroundPass drew
// into u_backdrop: premultiplied sRGB values, one texel per pixel), the floor, the particles'
// layer, each premultiplied "over" what is under it (per channel for the glow, whose screen
// blend is an over with alpha T); sRGB-encoded. An opaque background
// gives an opaque frame; a translucent one (alpha 0 for `render --alpha`) gives premultiplied
// alpha (docs/rendering.md, "Alpha and backgrounds"): the glow as its render over black in
// sRGB values with alpha = its brightest channel ("over" or "screen" it in sRGB values), paint
// and lit as their colour with alpha = their coverage (composite in linear light), each over
// the floor and the background at their opacity.
std::string composite_fs() {
  return std::string(R"(#version 330 core
uniform sampler2D u_hdr;
uniform int u_guard;        // guard band width of the summed buffer [px]
uniform vec4 u_background;  // linear colour, opacity
uniform int u_backdrop_on;  // 1: the background is u_backdrop's texel instead
uniform sampler2D u_backdrop;
uniform float u_exposure;
uniform float u_whitening;
uniform int u_mode;         // 0 glow, 1 paint, 2 lit
uniform float u_lit_coverage;
uniform vec2 u_fog;         // density [1/m], view depth where it starts [m]
uniform sampler2D u_depth;  // lit: the depth pass (cores pushed back by the layer)
uniform vec2 u_clip;        // near, far clip [m]
uniform vec3 u_halo;        // lit: depth gap [m] that counts as in front, radius [px], strength
out vec4 o_color;
float view_depth(ivec2 p) {
  float z = 2.0 * texelFetch(u_depth, p, 0).r - 1.0;
  return 2.0 * u_clip.x * u_clip.y / (u_clip.y + u_clip.x - z * (u_clip.y - u_clip.x));
}
// How much of a particle pixel's neighbourhood (three rings of 8, the nearer ones weighing
// more) lies well in front of it, 0..1 (1: half of it, as beside a straight edge): the far
// side of a depth edge is darkened, as unsharp masking of the depth buffer does (Luft et al.
// 2006), so a near stroke reads in front of the one it crosses.
float depth_halo(ivec2 p) {
  float c = view_depth(p);
  if (c >= 0.99 * u_clip.y) return 0.0;  // no particle core here
  float occ = 0.0;
  for (int k = 0; k < 8; ++k) {
    float a = 0.7853982 * float(k) + 0.3926991 * float(k & 1);
    vec2 d = vec2(cos(a), sin(a)) * u_halo.y;
    occ += 0.5 * clamp((c - view_depth(p + ivec2(round(d)))) / u_halo.x - 1.0, 0.0, 1.0);
    occ += 0.75 * clamp((c - view_depth(p + ivec2(round(0.6 * d)))) / u_halo.x - 1.0, 0.0, 1.0);
    occ += clamp((c - view_depth(p + ivec2(round(0.3 * d)))) / u_halo.x - 1.0, 0.0, 1.0);
  }
  return min(occ / 9.0, 1.0);
}
float fog_amount(float depth) {
  return u_fog.x > 0.0 ? 1.0 - exp(-u_fog.x * max(depth - u_fog.y, 0.0)) : 0.0;
}
vec3 linear_to_srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
)") + kSrgbToLinearGlsl + R"(
// This pixel's background: linear colour (straight), opacity.
vec4 background_at(ivec2 p) {
  if (u_backdrop_on == 0) return u_background;
  vec4 b = texelFetch(u_backdrop, p, 0);
  return b.a > 0.0 ? vec4(srgb_to_linear(min(b.rgb / b.a, vec3(1.0))), b.a) : vec4(0.0);
}
)" + kGroundGlsl +
         R"(
void main() {
  vec4 acc = max(texelFetch(u_hdr, ivec2(gl_FragCoord.xy) + u_guard, 0), vec4(0.0));
  vec4 floor_px = ground_layer(gl_FragCoord.xy);
  vec4 bg = background_at(ivec2(gl_FragCoord.xy));
  vec3 under = floor_px.rgb + (1.0 - floor_px.a) * bg.rgb;
  // The same, premultiplied by the background's opacity (for a translucent frame).
  vec3 under_c = floor_px.rgb + (1.0 - floor_px.a) * bg.rgb * bg.a;
  float under_a = floor_px.a + (1.0 - floor_px.a) * bg.a;
  vec3 layer, alpha;  // premultiplied colour and its alpha
  if (u_mode == 0) {
    vec3 l = acc.rgb * u_exposure;
    float m = max(max(l.r, l.g), l.b);
    vec3 keep_hue = m > 0.0 ? l * ((1.0 - exp(-m)) / m) : vec3(0.0);
    vec3 per_channel = vec3(1.0) - exp(-l);
    layer = mix(keep_hue, per_channel, u_whitening);
    alpha = layer;
  } else {
    float k = u_mode == 1 ? u_exposure : u_lit_coverage;
    float a = 1.0 - exp(-k * acc.a);
    vec3 c = acc.a > 0.0 ? min(acc.rgb / acc.a, vec3(1.0)) : vec3(0.0);
    if (u_mode == 2) c *= 1.0 - u_halo.z * depth_halo(ivec2(gl_FragCoord.xy) + u_guard);
    layer = c * a;
    alpha = vec3(a);
  }
  if (bg.a >= 1.0) {
    o_color = vec4(linear_to_srgb(layer + (vec3(1.0) - alpha) * under), 1.0);
  } else if (u_mode == 0) {
    vec3 s = linear_to_srgb(layer);
    float a = max(max(s.r, s.g), s.b);
    vec3 u = under_a > 0.0 ? linear_to_srgb(under_c / under_a) * under_a : vec3(0.0);
    o_color = vec4(s + u * (1.0 - a), a + under_a * (1.0 - a));
  } else {
    float a = alpha.r;
    float total_a = a + under_a * (1.0 - a);
    vec3 total_c = layer + under_c * (1.0 - a);
    o_color = vec4(total_a > 0.0 ? linear_to_srgb(total_c / total_a) * total_a : vec3(0.0), total_a);
  }
}
)";
}

// Tool overlays: a unit mesh placed by u_xform (centre xyz, scale w), or world-space lines
// with u_xform = (0, 0, 0, 1).
const char* const kOverlayVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_view_proj;
uniform vec4 u_xform;
out vec3 v_world;
out vec3 v_normal;
void main() {
  v_world = u_xform.xyz + u_xform.w * a_pos;
  v_normal = a_pos;
  gl_Position = u_view_proj * vec4(v_world, 1.0);
}
)";

// Shaded 1: alpha rises towards the silhouette (a translucent bubble with a visible outline);
// shaded 2: an opaque ball lit from the eye; unshaded: flat colour. Output is premultiplied.
const char* const kOverlayFs = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
uniform vec4 u_color;
uniform vec3 u_eye;
uniform int u_shaded;
out vec4 o_color;
void main() {
  vec3 c = u_color.rgb;
  float a = u_color.a;
  if (u_shaded == 2) {  // solid: opaque, lit from the eye
    float facing = abs(dot(normalize(v_normal), normalize(u_eye - v_world)));
    a = 0.92;
    c *= 0.45 + 0.55 * facing;
  } else if (u_shaded != 0) {
    float facing = abs(dot(normalize(v_normal), normalize(u_eye - v_world)));
    float rim = (1.0 - facing) * (1.0 - facing);
    a = clamp(a * (0.6 + 2.4 * rim), 0.0, 1.0);
    c *= 0.82 + 0.18 * facing;
  }
  o_color = vec4(c * a, a);
}
)";

}  // namespace flowsculpt::render::shaders
