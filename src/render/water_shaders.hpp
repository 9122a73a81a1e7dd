#pragma once
/// GLSL 330 core sources of the screen-space liquid surface (render/water_renderer.hpp): the
/// field splat, the separable smoothing, the surface composite and the spray droplets. Private
/// to water_renderer.cpp; kept apart so that the C++ reads in one screen.
namespace flowsculpt::render::water_glsl {

// One instanced quad per particle (the splat renderer's layout) plus the velocity, which the
// foam needs. Positions are world metres; u_center/u_scale map them to clip space.
// After kSplatInputs2D (u_px_to_ndc is of the target being drawn).
inline constexpr const char* kParticleVsMain = R"(
layout(location = 4) in float a_vx;
layout(location = 5) in float a_vy;
uniform float u_extent_px;  // half-size of the quad [px of that target]
uniform vec2 u_foam_speed;  // spray: speeds where droplets start to whiten and are white [m/s]
uniform sampler2D u_liquid; // spray: the smoothed field (extra), to find isolated particles
uniform float u_iso;
uniform int u_cull_inside;  // 1: spray (skip particles inside the surface)
out vec2 v_local;
flat out vec4 v_color;
flat out float v_foam;
flat out float v_fade;
flat out vec2 v_velocity;
void main() {
  vec2 c = (vec2(a_x, a_y) - u_center) * u_scale;
  v_color = a_color;
  v_velocity = vec2(a_vx, a_vy);
  v_foam = smoothstep(u_foam_speed.x, u_foam_speed.y, length(v_velocity));
  v_fade = 1.0;
  if (u_cull_inside == 1) {
    float d = textureLod(u_liquid, c * 0.5 + 0.5, 0.0).w;
    v_fade = 1.0 - smoothstep(0.7 * u_iso, u_iso, d);
  }
  v_local = a_corner * u_extent_px;
  // A particle inside the surface goes outside the clip volume: no fragments.
  gl_Position = v_fade > 0.0 ? vec4(c + v_local * u_px_to_ndc, 0.0, 1.0) : vec4(2.0, 2.0, 2.0, 1.0);
}
)";

// The field: each particle adds w(r) = k (1 - r²/R²)³ (normalized so that a rest lattice sums
// to 1) times its colour and velocity moments. Additive blending into two float targets:
//   field = (Σ w·rgb, Σ w + solid)   extra = (Σ w·v, Σ w·|v|², Σ w)
// so that field.a is the liquid and the solids together (one fetch for the surface) and
// extra.w the liquid alone.
inline constexpr const char* kFieldFs = R"(#version 330 core
in vec2 v_local;
flat in vec4 v_color;
flat in float v_foam;
flat in float v_fade;
flat in vec2 v_velocity;
uniform float u_radius_px;  // kernel radius R [field texels]
uniform float u_norm;       // k
layout(location = 0) out vec4 o_field;
layout(location = 1) out vec4 o_extra;
void main() {
  vec2 p = v_local / u_radius_px;
  float q = 1.0 - dot(p, p);
  if (q <= 0.0) discard;
  float w = q * q * q * u_norm;
  o_field = vec4(v_color.rgb * w, w);
  o_extra = vec4(v_velocity * w, dot(v_velocity, v_velocity) * w, w);
}
)";

// The solids (walls, obstacles) into the field at density 1, replacing the liquid's kernel
// tails there: the liquid meets them without a free surface (no rim, no shallow band).
inline constexpr const char* kSolidVs = R"(#version 330 core
layout(location = 0) in vec2 a_pos;
uniform vec2 u_center;
uniform vec2 u_scale;
void main() { gl_Position = vec4((a_pos - u_center) * u_scale, 0.0, 1.0); }
)";

inline constexpr const char* kSolidFs = R"(#version 330 core
layout(location = 0) out vec4 o_field;
layout(location = 1) out vec4 o_extra;
void main() {
  o_field = vec4(0.0, 0.0, 0.0, 1.0);
  o_extra = vec4(0.0);
}
)";

// One direction of the separable Gaussian over both field targets, borders clamped. Plain
// texel fetches: on a software rasterizer a bilinear fetch costs four of them.
inline constexpr const char* kBlurFs = R"(#version 330 core
uniform sampler2D u_a;
uniform sampler2D u_b;
uniform ivec2 u_dir;
uniform int u_taps;
uniform float u_w[17];
layout(location = 0) out vec4 o_a;
layout(location = 1) out vec4 o_b;
void main() {
  ivec2 size = textureSize(u_a, 0) - 1;
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 a = texelFetch(u_a, p, 0) * u_w[0];
  vec4 b = texelFetch(u_b, p, 0) * u_w[0];
  for (int k = 1; k <= u_taps; ++k) {
    ivec2 p1 = clamp(p + u_dir * k, ivec2(0), size);
    ivec2 p2 = clamp(p - u_dir * k, ivec2(0), size);
    a += (texelFetch(u_a, p1, 0) + texelFetch(u_a, p2, 0)) * u_w[k];
    b += (texelFetch(u_b, p1, 0) + texelFetch(u_b, p2, 0)) * u_w[k];
  }
  o_a = a;
  o_b = b;
}
)";

// Shared by the composite and the spray: colour conversions and the water shading. Colours in
// the framebuffer are premultiplied and sRGB-encoded; light is added in linear space.
inline constexpr const char* kShadeGlsl = R"(
vec3 srgb_to_linear(vec3 c) {
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(0.04045, c));
}
vec3 linear_to_srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}
vec4 decode(vec4 p) {
  return p.a > 0.0 ? vec4(srgb_to_linear(p.rgb / p.a) * p.a, p.a) : vec4(0.0);
}
vec4 encode(vec4 p) {
  return p.a > 0.0 ? vec4(linear_to_srgb(p.rgb / p.a) * p.a, p.a) : vec4(0.0);
}
uniform sampler2D u_scene;   // the background and solids as drawn, premultiplied sRGB
uniform sampler2D u_field;   // smoothed (Σ w·rgb, Σ w + solid), with mipmaps
uniform sampler2D u_extra;   // smoothed (Σ w·v, Σ w·|v|², Σ w), with mipmaps
uniform vec2 u_screen;       // framebuffer size [px]
uniform vec3 u_light;        // unit vector to the light (+x right, +y up, +z to the viewer)
uniform float u_absorption;
uniform float u_scatter;
uniform float u_specular;
uniform float u_shininess;
uniform vec3 u_env_top;      // linear colours reflected from above and below
uniform vec3 u_env_bottom;
uniform vec3 u_foam_color;
uniform float u_rim_shade;   // dye: colour at the rim as a multiple of the body's

// Water at a pixel: surface normal n, thickness tau (0 at the rim, ~1 in a deep body), the
// liquid's linear colour at unit thickness, refraction offset per unit of n.xy [px].
// Premultiplied linear RGBA.
vec4 shade_water(vec3 n, float tau, vec3 tint, float refract_px) {
  // Refraction: the picture behind, looked up against the normal. refract_px is 0 next to a
  // wall or obstacle: those lie in the liquid's plane, not behind it (else every wet wall
  // would tint the liquid grey).
  vec2 look = clamp((gl_FragCoord.xy - n.xy * refract_px) / u_screen, vec2(0.0), vec2(1.0));
  vec4 behind = decode(texture(u_scene, look));
  vec3 T = exp(log(clamp(tint, vec3(0.003), vec3(1.0))) * (tau * u_absorption));  // Beer–Lambert
  float cos_v = clamp(n.z, 0.0, 1.0);
  float fresnel = 0.02 + 0.98 * pow(1.0 - cos_v, 5.0);  // Schlick 1994, water F0 = 0.02
  vec3 r = reflect(vec3(0.0, 0.0, -1.0), n);
  vec3 env = mix(u_env_bottom, u_env_top, smoothstep(-0.5, 0.7, r.y));
  vec3 h = normalize(u_light + vec3(0.0, 0.0, 1.0));
  float spec = u_specular * pow(max(dot(n, h), 0.0), u_shininess);
  // Light the liquid scatters back in its own colour: what it does not let through.
  float through = dot(T, vec3(1.0 / 3.0));
  vec3 body = tint * (u_scatter * (1.0 - through));
  float opacity = 1.0 - (1.0 - fresnel) * through;
  vec3 rgb = (1.0 - fresnel) * (T * behind.rgb + body) + fresnel * env + vec3(spec);
  float a = opacity + (1.0 - opacity) * behind.a;
  a = clamp(max(a, max(rgb.r, max(rgb.g, rgb.b))), 0.0, 1.0);
  return vec4(min(rgb, vec3(a)), a);
}

// Dye: the carried colour, shaded a little, darker toward the rim (x: 0 rim .. 1 body).
vec4 shade_dye(vec3 n, float x, vec3 tint) {
  vec3 h = normalize(u_light + vec3(0.0, 0.0, 1.0));
  float spec = 0.35 * u_specular * pow(max(dot(n, h), 0.0), u_shininess);
  float diffuse = 0.9 + 0.1 * dot(n, u_light) / max(u_light.z, 1e-3);
  vec3 rgb = tint * diffuse * mix(u_rim_shade, 1.0, x) + vec3(spec);
  return vec4(min(rgb, vec3(1.0)), 1.0);
}
)";

// The surface, full screen: threshold the smoothed field into an antialiased silhouette, a
// normal from its gradient, then the look's shading over the background.
inline constexpr const char* kCompositeFsHead = R"(#version 330 core
uniform vec2 u_foam_spread;    // velocity spread where foam starts and is full [m/s]
uniform vec2 u_deep;           // coarse density where the water starts to deepen, is deep
uniform float u_tint_lod;      // water: the colours blend over this mip level
uniform float u_dome;          // slope of the broad rounding of bodies (coarse gradient)
uniform vec2 u_field_texel;    // 1 / field size
uniform float u_field_step;    // framebuffer px per field texel
uniform float u_iso;
uniform float u_bevel_px;
uniform float u_refract_px;
uniform float u_coarse_lod;
uniform int u_look;            // 1 dye, 2 water
out vec4 o_color;
)";

inline constexpr const char* kCompositeFsMain = R"(
// The liquid and the solids together: where liquid meets a wall there is no free surface.
float total(vec2 uv, float lod) { return textureLod(u_field, uv, lod).a; }

void main() {
  // The framebuffer already holds the background and solids: pixels without liquid keep them.
  vec2 uv = gl_FragCoord.xy / u_screen;
  vec4 e = textureLod(u_extra, uv, 0.0);
  float liquid = e.w;
  if (liquid < 0.4 * u_iso) discard;
  vec4 f = textureLod(u_field, uv, 0.0);
  vec2 t = u_field_texel;
  float gx = total(uv + vec2(t.x, 0.0), 0.0) - total(uv - vec2(t.x, 0.0), 0.0);
  float gy = total(uv + vec2(0.0, t.y), 0.0) - total(uv - vec2(0.0, t.y), 0.0);
  vec2 g = vec2(gx, gy) / (2.0 * u_field_step);  // per framebuffer px, pointing inward
  float glen = length(g);
  float sd = (f.a - u_iso) / max(glen, 1e-6);    // distance inside the surface [px]
  // Coverage: one pixel of antialiasing across the iso line; liquid must be there (the
  // solids alone are no liquid; inside them the solids drawn over it hide the overlap).
  float cov = clamp(sd + 0.5, 0.0, 1.0) * smoothstep(0.4 * u_iso, u_iso, liquid);
  if (cov <= 0.0) discard;
  // A rounded bevel of radius u_bevel_px: height sqrt(1 - (1 - x)²), x = distance / bevel.
  float x = clamp(sd / u_bevel_px, 0.0, 1.0);
  float h = sqrt(x * (2.0 - x));
  float slope = min((1.0 - x) / max(h, 1e-3), 7.0);
  vec2 tilt = -slope * g / max(glen, 1e-6);
  vec3 tint = srgb_to_linear(clamp(f.rgb / liquid, 0.0, 1.0));
  vec4 c;
  if (u_look == 2) {
    float coarse = total(uv, u_coarse_lod);
    // A broad rounding over each body from the coarse field: wide, soft highlights that move
    // with the liquid and show no grain (the coarse field has none).
    vec2 tc = t * exp2(u_coarse_lod);
    tilt -= u_dome * vec2(total(uv + vec2(tc.x, 0.0), u_coarse_lod) - coarse,
                          total(uv + vec2(0.0, tc.y), u_coarse_lod) - coarse);
    // The colours blended wider than the surface (a dye diffusing in water).
    tint = srgb_to_linear(clamp(textureLod(u_field, uv, u_tint_lod).rgb /
                                max(textureLod(u_extra, uv, u_tint_lod).w, 1e-5), 0.0, 1.0));
    float solid = f.a - liquid;  // no refraction next to a wall
    float deep = smoothstep(u_deep.x, u_deep.y, coarse);
    c = shade_water(normalize(vec3(tilt, 1.0)), h * mix(0.3, 1.0, deep), tint,
                    u_refract_px * (1.0 - smoothstep(0.02, 0.25, solid)));
    // Foam where neighbouring liquid moves apart (trapped air, after Ihmsen et al. 2012): the
    // spread of the velocities under the kernel, sqrt(E|v|² - |E v|²).
    vec3 m = e.xyz / liquid;
    float spread = sqrt(max(m.z - dot(m.xy, m.xy), 0.0));
    float foam = smoothstep(u_foam_spread.x, u_foam_spread.y, spread) * (0.5 + 0.5 * (1.0 - x));
    c = mix(c, vec4(u_foam_color, 1.0), 0.85 * foam);
  } else {
    c = shade_dye(normalize(vec3(tilt, 1.0)), x, tint);
  }
  o_color = cov < 1.0 ? mix(texture(u_scene, uv), encode(c), cov) : encode(c);
}
)";

// Spray: isolated particles (outside the surface) as small droplets, premultiplied over.
inline constexpr const char* kSprayFsHead = R"(#version 330 core
in vec2 v_local;
flat in vec4 v_color;
flat in float v_foam;
flat in float v_fade;
uniform float u_radius_px;
uniform int u_look;
out vec4 o_color;
)";

inline constexpr const char* kSprayFsMain = R"(
void main() {
  float r = length(v_local);
  float cov = clamp(u_radius_px - r + 0.5, 0.0, 1.0) * v_fade * v_color.a;
  if (cov <= 0.0) discard;
  vec2 p = v_local / max(u_radius_px, 1.0);
  float z = sqrt(clamp(1.0 - dot(p, p), 0.0, 1.0));
  vec3 n = normalize(vec3(p, z + 0.05));
  vec3 tint = srgb_to_linear(v_color.rgb);
  vec4 c;
  if (u_look == 2) {
    c = shade_water(n, 0.6 + 0.6 * z, tint, 0.8 * u_radius_px);
    c = mix(c, vec4(u_foam_color, 1.0), 0.7 * v_foam);
  } else {
    c = shade_dye(n, z, tint);
  }
  o_color = encode(c) * cov;
}
)";

}  // namespace flowsculpt::render::water_glsl
