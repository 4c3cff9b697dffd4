#include "shaders.h"

#include "pieces.h"

#include <algorithm>
#include <cmath>

namespace omnisim::render::detail {
namespace {

std::uint32_t Hash2(std::uint32_t x, std::uint32_t y) {
  std::uint32_t h = x * 0x8da6b343u ^ y * 0xd8163841u;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return h;
}

// Value noise with `cells` lattice cells across the tile, wrapping around; in [0, 1].
double TiledValueNoise(double u, double v, int cells, std::uint32_t salt) {
  const double x = u * cells, y = v * cells;
  const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
  const double fx = x - i, fy = y - j;
  const auto lattice = [&](int a, int b) {
    const auto wa = static_cast<std::uint32_t>(((a % cells) + cells) % cells);
    const auto wb = static_cast<std::uint32_t>(((b % cells) + cells) % cells);
    return (Hash2(wa + salt, wb) >> 8) / 16777216.0;
  };
  const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  const double top = lattice(i, j) + sx * (lattice(i + 1, j) - lattice(i, j));
  const double bottom = lattice(i, j + 1) + sx * (lattice(i + 1, j + 1) - lattice(i, j + 1));
  return top + sy * (bottom - top);
}

// The instance attributes and the face projection, shared by both scene vertex shaders.
const char* kSceneVertexCommon = R"(#version 450 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 i_row0;      // world_T_mesh, rows
layout(location = 3) in vec4 i_row1;
layout(location = 4) in vec4 i_row2;
layout(location = 5) in vec4 i_colour;    // linear rgb, emission
layout(location = 6) in vec4 i_material;  // variation, specular
layout(location = 7) in vec4 i_shape_u;   // grid: grading along u; annulus: inner / outer
layout(location = 8) in vec4 i_shape_v;   // grid: grading along v
layout(location = 9) in uint i_id;

uniform mat4 u_sensor_T_world;
uniform vec3 u_eye_sensor;       // viewpoint of the environment
uniform float u_warp_radius;     // conical mirror: horizontal push away from the axis, metres
uniform mat3 u_face_T_sensor;
uniform vec4 u_frustum;          // left, right, bottom, top (tangents)
uniform float u_near;

out vec3 v_world;
out vec3 v_normal;
out vec3 v_rel;                  // (warped) sensor-frame position relative to the viewpoint
flat out vec4 v_colour;
flat out vec4 v_material;
flat out uint v_id;
flat out vec4 v_paint;           // paint: centre xy, lateral direction xy (straight stripes)
flat out vec4 v_paint_shape;     // paint: half-width, mid radius (-1: straight), substrates

vec3 Warp(vec3 p_sensor) {
  float rho = length(p_sensor.xy);
  if (u_warp_radius > 0.0 && rho > 1e-9) p_sensor.xy *= 1.0 + u_warp_radius / rho;
  return p_sensor;
}

vec4 Project(vec3 rel) {
  vec3 q = u_face_T_sensor * rel;
  float sx = 2.0 / (u_frustum.y - u_frustum.x);
  float sy = 2.0 / (u_frustum.w - u_frustum.z);
  return vec4(sx * q.x - (u_frustum.y + u_frustum.x) / (u_frustum.y - u_frustum.x) * q.z,
              sy * q.y - (u_frustum.w + u_frustum.z) / (u_frustum.w - u_frustum.z) * q.z,
              u_near, q.z);
}

void PassMaterial() {
  v_colour = i_colour;
  v_material = i_material;
  v_id = i_id;
}
)";

// Lambert with ambient, a soft highlight, shade variation, emission, IR filter. Compile-time:
// LIGHTS (number of directional lights), VARIATION (shade variation on), SPECULAR (highlight
// on), IR_FILTER, GROUND_TRUTH. The atlas stores sqrt(radiance): a gamma of 2 that keeps 8 bits
// enough in the shadows and costs one sqrt (llvmpipe's sRGB conversions are slow); its alpha
// the light above saturation, (max channel - 1) / 15, for the sensor's bloom.
const char* kShading = R"(
uniform vec3 u_eye_world;
uniform float u_ambient;
uniform vec4 u_lights[LIGHTS + 1];  // unit direction towards the light (world), intensity
uniform float u_gain;               // 2^exposure_ev
uniform sampler2D u_shade_noise;    // tileable noise in [0, 1], repeating every kNoiseTile m

layout(location = 0) out vec4 o_colour;
#ifdef GROUND_TRUTH
layout(location = 1) out uint o_id;
layout(location = 2) out float o_distance;
#endif

#ifdef SHADOWS
// Shadows of the moving bodies' parts on the floor (RenderOptions::shadows; docs/rendering.md,
// "Shadows"). Per part, three vec4: its centre (world) and bounding radius; its orientation
// (world_q_part: x, y, z, w); its half-extents and shape (0 sphere, 1 box, 2 cylinder along
// the part's z). u_light_spread[i]: tan of light i's angular radius, the penumbra's growth per
// metre from the occluder to the floor.
// Per moving body, its parts' bounding sphere (centre, radius) and their range in u_occluders
// (first, count): a floor point tests the parts of the bodies whose sphere its ray passes.
uniform int u_body_count;
uniform vec4 u_bodies[MAX_OCCLUDERS];
uniform ivec2 u_body_parts[MAX_OCCLUDERS];
uniform vec4 u_occluders[3 * MAX_OCCLUDERS];
uniform float u_light_spread[LIGHTS + 1];

vec3 RotateInverse(vec4 q, vec3 v) {  // conj(q) * v * q
  vec3 t = 2.0 * cross(-q.xyz, v);
  return v + q.w * t + cross(-q.xyz, t);
}

float BoxDistance(vec3 x, vec3 h) {
  vec3 d = abs(x) - h;
  return length(max(d, 0.0)) + min(max(d.x, max(d.y, d.z)), 0.0);
}

float CylinderDistance(vec3 x, vec3 h) {
  vec2 d = vec2(length(x.xy) - h.x, abs(x.z) - h.z);
  return length(max(d, 0.0)) + min(max(d.x, d.y), 0.0);
}

// The fraction of light l (unit, towards the light) that reaches floor point p past the parts:
// per part, the ray's closest approach to it (the signed distance along the ray is convex for a
// convex part: a golden-section search finds its minimum, to 1 % of the part's size) against the penumbra's half-width
// there, as a linear ramp over the light's disc; the parts' coverages multiply.
float Visibility(vec3 p, vec3 l, float spread) {
  float visible = 1.0;
  for (int j = 0; j < u_body_count; ++j) {
    vec4 body = u_bodies[j];
    float t_b = dot(body.xyz - p, l);
    if (t_b + body.w <= 0.0 || length(body.xyz - p - t_b * l) >= body.w + max(t_b, 0.0) * spread + 1e-4) continue;
    ivec2 range = u_body_parts[j];
  for (int k = range.x; k < range.x + range.y; ++k) {
    vec4 centre = u_occluders[3 * k];
    float t_c = dot(centre.xyz - p, l);
    if (t_c <= 0.0) continue;
    float miss = length(centre.xyz - p - t_c * l);
    float w_c = max(t_c * spread, 1e-4);
    if (miss >= centre.w + w_c) continue;
    vec4 shape = u_occluders[3 * k + 2];
    float closest, w;
    if (shape.w < 0.5) {
      closest = miss - shape.x;
      w = w_c;
    } else {
      vec4 q = u_occluders[3 * k + 1];
      vec3 o = RotateInverse(q, p - centre.xyz), d = RotateInverse(q, l);
      float a = max(t_c - centre.w, 0.0), b = t_c + centre.w;
      const float g = 0.381966;
      float x1 = a + g * (b - a), x2 = b - g * (b - a);
      float f1 = shape.w < 1.5 ? BoxDistance(o + x1 * d, shape.xyz) : CylinderDistance(o + x1 * d, shape.xyz);
      float f2 = shape.w < 1.5 ? BoxDistance(o + x2 * d, shape.xyz) : CylinderDistance(o + x2 * d, shape.xyz);
      for (int it = 0; it < 10; ++it) {
        if (f1 < f2) {
          b = x2; x2 = x1; f2 = f1; x1 = a + g * (b - a);
          f1 = shape.w < 1.5 ? BoxDistance(o + x1 * d, shape.xyz) : CylinderDistance(o + x1 * d, shape.xyz);
        } else {
          a = x1; x1 = x2; f1 = f2; x2 = b - g * (b - a);
          f2 = shape.w < 1.5 ? BoxDistance(o + x2 * d, shape.xyz) : CylinderDistance(o + x2 * d, shape.xyz);
        }
      }
      closest = min(f1, f2);
      w = max(0.5 * (a + b) * spread, 1e-4);
    }
    visible *= clamp(0.5 + 0.5 * closest / w, 0.0, 1.0);
  }
    if (visible <= 0.0) break;
  }
  return visible;
}
#endif

// The light that reaches a surface at `world` with `normal`, whatever its colour: the diffuse
// sum (ambient included), the specular highlight and the shade noise in [-1, 1]. A paint
// texel's three surfaces (the stripe and the substrates either side) share it: one lighting
// evaluation (the lights, the shadows' search, the noise lookup) instead of three.
struct Lighting {
  float diffuse;
  float highlight;
  float noise;
};

Lighting LightAt(vec3 world, vec3 normal) {
  vec3 n = normalize(normal);
  vec3 view = normalize(u_eye_world - world);
  if (dot(n, view) < 0.0) n = -n;  // flat shapes are lit on the side seen
  Lighting light;
  light.diffuse = u_ambient;
  light.highlight = 0.0;
  for (int i = 0; i < LIGHTS; ++i) {
    vec3 l = u_lights[i].xyz;
    float ndl = max(dot(n, l), 0.0);
#ifdef SHADOWS
    if (ndl > 0.0 && n.z > 0.9 && world.z < SHADOW_RECEIVER_Z) ndl *= Visibility(world, l, u_light_spread[i]);
#endif
    light.diffuse += u_lights[i].w * ndl;
#ifdef SPECULAR
    if (ndl > 0.0) light.highlight += u_lights[i].w * pow(max(dot(n, normalize(l + view)), 0.0), 24.0);
#endif
  }
  light.noise = 0.0;
#ifdef VARIATION
  // The noise varies over the surface: in the world plane most nearly parallel to it (xy for
  // the floor, yz or xz for walls), not in world xy alone, which is constant up a wall.
  vec3 axis = abs(normal);
  vec2 st = axis.z >= max(axis.x, axis.y) ? world.xy : (axis.x >= axis.y ? world.yz : world.xz);
  light.noise = 2.0 * texture(u_shade_noise, st * NOISE_SCALE).r - 1.0;
#endif
  return light;
}

// The radiance of a surface of `colour` (rgb, emission) and `material` (variation, specular)
// under `light`.
vec3 Radiance(Lighting light, vec4 colour, vec4 material) {
  float shade = 1.0;
#ifdef VARIATION
  shade += material.x * light.noise;
#endif
  vec3 radiance = colour.rgb * (shade * light.diffuse + colour.a) + vec3(material.y * light.highlight);
#ifdef IR_FILTER
  const vec3 luma = vec3(0.2126, 0.7152, 0.0722);
  radiance = vec3(colour.a * max(dot(colour.rgb, luma), 0.25) + 0.03 * dot(radiance, luma));
#endif
  return radiance;
}

vec3 Radiance(vec3 world, vec3 normal, vec4 colour, vec4 material) {
  return Radiance(LightAt(world, normal), colour, material);
}

void Emit(vec3 radiance) {
  // Alpha: how far the brightest channel is above saturation, in 1/15ths (a bloom's source).
  vec3 exposed = radiance * u_gain;
  o_colour = vec4(sqrt(clamp(exposed, 0.0, 1.0)),
                  clamp((max(exposed.r, max(exposed.g, exposed.b)) - 1.0) / 15.0, 0.0, 1.0));
}

void Shade(vec3 world, vec3 normal, vec4 colour, vec4 material) {
  Emit(Radiance(world, normal, colour, material));
}
)";

}  // namespace

std::string SceneVertexShader() {
  return std::string(kSceneVertexCommon) + "const float kPaintFringe = " + std::to_string(kPaintFringeTexels) +
         ";\nconst float kMaxPaintFringe = " + std::to_string(kMaxPaintFringe) + ";\n" + R"(
uniform int u_kind;  // 0 plain mesh, 1 graded grid, 2 annulus, 4 paint
uniform vec2 u_texel_step;  // tangent units per texel of the face being drawn, along x and y

float Grade(float t, vec4 g) {  // g = (t_focus, k, s_focus, rho); k = 0: uniform
  if (g.y <= 0.0) return t;
  float x = t - g.x;
  return g.z + sign(x) * g.w * (exp(g.y * abs(x)) - 1.0);
}

// Paint (DrawKind::kPaint): a stripe of half-width h along the grid's u, or a ring of mid radius
// r on the annulus mesh, widened on each side by a fringe of kPaintFringe texels' footprint on
// the floor at that vertex (at most kMaxPaintFringe), so that every texel the stripe touches is
// drawn; the fragment shader weighs it by its coverage.
void PaintMain() {
  mat4 world_T_mesh = transpose(mat4(i_row0, i_row1, i_row2, vec4(0.0, 0.0, 0.0, 1.0)));
  float h = i_shape_v.x, r = i_shape_v.y;
  float side;
  vec3 local, lateral;
  if (r < 0.0) {
    side = a_position.y > 0.5 ? 1.0 : -1.0;
    local = vec3(Grade(a_position.x, i_shape_u) - 0.5, side * h, 0.0);
    lateral = normalize(mat3(world_T_mesh)[1]);
  } else {
    side = a_position.z > 0.5 ? -1.0 : 1.0;  // inner rim : outer rim
    local = vec3(a_position.xy * max(r + side * h, 0.0), 0.0);
    lateral = normalize(mat3(world_T_mesh) * vec3(a_position.xy, 0.0));
  }
  vec3 edge = (world_T_mesh * vec4(local, 1.0)).xyz;
  vec3 rel = Warp((u_sensor_T_world * vec4(edge, 1.0)).xyz) - u_eye_sensor;
  float dist = length(rel);
  float across = dot(mat3(u_sensor_T_world) * lateral, rel / max(dist, 1e-9));
  float fringe = min(kPaintFringe * max(u_texel_step.x, u_texel_step.y) * dist / max(sqrt(max(1.0 - across * across, 0.0)), 0.02),
                     kMaxPaintFringe);
  if (r >= 0.0 && side < 0.0) fringe = min(fringe, max(r - h, 0.0));  // the inner rim stops at the centre
  vec3 world = edge + side * fringe * lateral;
  v_world = world;
  v_normal = transpose(inverse(mat3(world_T_mesh))) * a_normal;
  v_rel = Warp((u_sensor_T_world * vec4(world, 1.0)).xyz) - u_eye_sensor;
  gl_Position = Project(v_rel);
  PassMaterial();
  v_paint = vec4(world_T_mesh[3].xy, normalize(mat3(world_T_mesh)[1].xy));
  v_paint_shape = i_shape_v;
}

void main() {
  if (u_kind == 4) {
    PaintMain();
    return;
  }
  vec3 p = a_position;
  if (u_kind == 1) {
    p = vec3(Grade(p.x, i_shape_u) - 0.5, Grade(p.y, i_shape_v) - 0.5, 0.0);
  } else if (u_kind == 2 && p.z > 0.5) {
    p = vec3(p.xy * i_shape_u.x, 0.0);
  }
  mat4 world_T_mesh = transpose(mat4(i_row0, i_row1, i_row2, vec4(0.0, 0.0, 0.0, 1.0)));
  vec4 world = world_T_mesh * vec4(p, 1.0);
  v_world = world.xyz;
  v_normal = transpose(inverse(mat3(world_T_mesh))) * a_normal;
  v_rel = Warp((u_sensor_T_world * world).xyz) - u_eye_sensor;
  gl_Position = Project(v_rel);
  PassMaterial();
}
)";
}

std::string SceneFragmentShader(const std::string& defines) {
  return std::string("#version 450 core\n") + defines + R"(
in vec3 v_world;
in vec3 v_normal;
in vec3 v_rel;
flat in vec4 v_colour;
flat in vec4 v_material;
flat in uint v_id;
#ifdef PAINT
flat in vec4 v_paint;
flat in vec4 v_paint_shape;
uniform vec4 u_substrate[PAINT_SUBSTRATES];     // linear rgb, variation
uniform uint u_substrate_id[PAINT_SUBSTRATES];
uniform mat4 u_sensor_T_world;
uniform mat3 u_face_T_sensor;
uniform vec2 u_texel_step;
#endif
)" + kShading + R"(
#ifdef PAINT
// The fraction of a texel's footprint lateral of offset x: the distribution function of the sum
// of two uniform variables of widths p >= q (the parallelogram's two edges projected), a
// trapezoid's integral.
float FootprintBelow(float x, vec2 widths) {
  float p = max(widths.x, 1e-7), q = widths.y;
  float s = 0.5 * (p + q), t = 0.5 * (p - q);
  if (x <= -s) return 0.0;
  if (x >= s) return 1.0;
  if (q < 1e-4 * p) return clamp((x + 0.5 * p) / p, 0.0, 1.0);
  if (x < -t) return (x + s) * (x + s) / (2.0 * p * q);
  if (x > t) return 1.0 - (s - x) * (s - x) / (2.0 * p * q);
  return (x + 0.5 * p) / p;
}
#endif
void main() {
#ifdef PAINT
  // The texel's footprint on the floor, the parallelogram of the hit point's derivatives along
  // the face's two texel axes, projected on the stripe's lateral axis around the texel centre's
  // lateral offset d: the parts of it on the stripe [-h, h] and on either side weigh the
  // stripe's and the substrates' radiance (a box filter over the texel, in linear light; the
  // texels' footprints tile the floor, so a stripe's light is the same however it lies across
  // them). The derivatives are exact at the texel centre (dFdx's differences are one-sided,
  // and off by the growth of the footprint from texel to texel at grazing angles); in the
  // conical camera's warped frame, whose horizontal scale differs from the world's by r' / rho.
  float h = v_paint_shape.x, r = v_paint_shape.y;
  vec2 q = v_world.xy - v_paint.xy;
  float radius = length(q);
  vec2 n = r < 0.0 ? v_paint.zw : q / max(radius, 1e-9);
  float d = r < 0.0 ? dot(q, n) : radius - r;
  mat3 sensor_R_world = mat3(u_sensor_T_world);
  vec3 plane = sensor_R_world * normalize(v_normal);  // the stripe's plane, sensor frame
  vec3 across = sensor_R_world * vec3(n, 0.0);
  vec3 q_face = u_face_T_sensor * v_rel;
  vec3 ray = v_rel / q_face.z;                        // the ray at face tangents (a, b, 1)
  mat3 sensor_T_face = transpose(u_face_T_sensor);
  float ray_in = dot(plane, ray);
  vec3 da = q_face.z * (sensor_T_face[0] - ray * (dot(plane, sensor_T_face[0]) / ray_in));
  vec3 db = q_face.z * (sensor_T_face[1] - ray * (dot(plane, sensor_T_face[1]) / ray_in));
  float pa = abs(dot(da, across)) * u_texel_step.x, pb = abs(dot(db, across)) * u_texel_step.y;
  vec2 widths = vec2(max(pa, pb), min(pa, pb));
  float below = FootprintBelow(-h - d, widths);
  float on = FootprintBelow(h - d, widths) - below;
  if (on <= 0.0) discard;  // the surface below shows
  float above = 1.0 - below - on;
  int a = int(v_paint_shape.z), b = int(v_paint_shape.w);
  Lighting light = LightAt(v_world, v_normal);
  vec3 radiance = on * Radiance(light, v_colour, v_material);
  if (below > 0.0) {
    radiance += below * Radiance(light, vec4(u_substrate[a].rgb, 0.0), vec4(u_substrate[a].a, 0.0, 0.0, 0.0));
  }
  if (above > 0.0) {
    radiance += above * Radiance(light, vec4(u_substrate[b].rgb, 0.0), vec4(u_substrate[b].a, 0.0, 0.0, 0.0));
  }
  Emit(radiance);
  // Where two stripes cross, the one that covers the texel more is in front.
  gl_FragDepth = gl_FragCoord.z * (1.0 + 1e-5 * on);
#ifdef GROUND_TRUTH
  o_id = abs(d) <= h ? v_id : u_substrate_id[d < 0.0 ? a : b];
  o_distance = length(v_rel);
#endif
#else
  Shade(v_world, v_normal, v_colour, v_material);
#ifdef GROUND_TRUTH
  o_id = v_id;
  o_distance = length(v_rel);
#endif
#endif
}
)";
}

std::string SphereVertexShader() {
  return std::string(kSceneVertexCommon) + R"(
flat out vec3 v_centre_rel;   // (warped) centre relative to the viewpoint, sensor frame
flat out vec3 v_warp;         // the warp's push of the centre, sensor frame
flat out float v_radius;
flat out vec3 v_true_centre;  // the unwarped centre relative to the viewpoint, sensor frame

void main() {
  vec3 c_world = vec3(i_row0.w, i_row1.w, i_row2.w);
  float r = length(vec3(i_row0.x, i_row1.x, i_row2.x));
  vec3 c = (u_sensor_T_world * vec4(c_world, 1.0)).xyz;
  vec3 warped = Warp(c);
  vec3 rel = warped - u_eye_sensor;
  float d = length(rel);
  v_centre_rel = rel;
  v_warp = warped - c;
  v_radius = r;
  v_true_centre = c - u_eye_sensor;
  PassMaterial();
  v_world = c_world;
  v_normal = vec3(0.0, 0.0, 1.0);
  if (d <= r * 1.0001) {  // the viewpoint inside the sphere: draw nothing
    v_rel = vec3(0.0);
    gl_Position = vec4(0.0, 0.0, -1.0, 1.0);
    return;
  }
  // A square around the silhouette cone, on a plane in front of the sphere.
  vec3 w = rel / d;
  vec3 up = abs(w.z) < 0.9 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
  vec3 e1 = normalize(cross(up, w));
  vec3 e2 = cross(w, e1);
  // The warp pushes each point of the sphere by r' along its own azimuth, up to 2 r' off the
  // centre's push: the warped shape lies within r + 2 r' of the warped centre.
  float bound = min(r + 2.0 * u_warp_radius, 0.9999 * d);
  float plane = max(d - bound, 2.0 * u_near);
  float half_size = plane * bound / sqrt(d * d - bound * bound) * 1.02 + 1e-6;
  v_rel = w * plane + (e1 * a_position.x + e2 * a_position.y) * half_size;
  gl_Position = Project(v_rel);
}
)";
}

std::string SphereFragmentShader(const std::string& defines) {
  return std::string("#version 450 core\n") + defines + R"(
in vec3 v_world;
in vec3 v_normal;
in vec3 v_rel;
flat in vec4 v_colour;
flat in vec4 v_material;
flat in uint v_id;
flat in vec3 v_centre_rel;
flat in vec3 v_warp;
flat in float v_radius;
flat in vec3 v_true_centre;
uniform mat4 u_world_T_sensor;
uniform float u_warp_radius;
uniform vec3 u_eye_sensor;
uniform mat3 u_face_T_sensor;
uniform float u_near;
)" + kShading + R"(
void main() {
  vec3 dir = normalize(v_rel);
  float t;
  vec3 n_sensor, world;
  if (u_warp_radius > 0.0) {
    // The conical camera: the ray from the viewpoint along dir in the warped world is, in the
    // true world, the ray along dir from the viewpoint of its azimuth, r' behind the axis
    // (docs/rendering.md); it sees a point only once past the axis (its azimuth is then dir's).
    // The true sphere is cast along it, exactly, at any distance from the axis.
    float across = length(dir.xy);
    vec3 origin = across > 1e-9 ? vec3(-u_warp_radius * dir.xy / across, 0.0) : vec3(0.0);
    vec3 oc = v_true_centre - origin;
    float b = dot(dir, oc);
    float disc = b * b - (dot(oc, oc) - v_radius * v_radius);
    if (disc < 0.0) discard;
    float root = sqrt(disc);
    float past = across > 1e-9 ? u_warp_radius / across : 0.0;  // where the ray crosses the axis
    t = b - root;
    if (t < past) t = b + root;
    if (t < past) discard;
    vec3 point = origin + dir * t;  // the true hit, relative to the viewpoint
    n_sensor = (point - v_true_centre) / v_radius;
    world = (u_world_T_sensor * vec4(point + u_eye_sensor, 1.0)).xyz;
  } else {
    float b = dot(dir, v_centre_rel);
    float disc = b * b - (dot(v_centre_rel, v_centre_rel) - v_radius * v_radius);
    if (disc < 0.0) discard;
    t = b - sqrt(disc);
    n_sensor = (dir * t - v_centre_rel) / v_radius;
    world = (u_world_T_sensor * vec4(dir * t + u_eye_sensor - v_warp, 1.0)).xyz;
  }
  vec3 hit = dir * t;  // in the warped world: |hit| is the distance from the mirror's image
  vec3 normal = mat3(u_world_T_sensor) * n_sensor;
  gl_FragDepth = u_near / (u_face_T_sensor * hit).z;
  Shade(world, normal, v_colour, v_material);
#ifdef GROUND_TRUTH
  o_id = v_id;
  o_distance = t;
#endif
}
)";
}

std::string FullScreenVertexShader() {
  return R"(#version 450 core
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";
}

namespace {

// The sensor's last steps: sRGB encoding, additive Gaussian noise in 8-bit levels (seeded,
// per pixel), quantisation by the RGBA8 target. SrgbCurve is the sRGB curve
// 1.055 c^(1/2.4) - 0.055 on [0.0031308, 1] as a degree-5 polynomial in x = (c^(1/8) - m) / h,
// which maps that interval onto [-1, 1] (three square roots and five multiply-adds instead of
// llvmpipe's pow, a third of the mapping pass): fitted at Chebyshev nodes, it stays within
// 1e-4 of an 8-bit level of the exact curve (tests/render/sensor_test.cpp checks it).
const char* kEncode = R"(
uniform float u_noise_sigma;   // 8-bit grey levels
uniform uvec2 u_seed;

vec3 SrgbCurve(vec3 c) {
  vec3 x = (sqrt(sqrt(sqrt(c))) - 0.743179477) * 3.89376981;
  return 0.337251802 + x * (0.451834648 + x * (0.182161859 + x * (0.0279783816 +
         x * (0.000811175432 + x * -3.79756109e-05))));
}

uint Mix(uint h) {
  h ^= h >> 16; h *= 0x7feb352du; h ^= h >> 15; h *= 0x846ca68bu; h ^= h >> 16;
  return h;
}
float Uniform01(uint h) { return (float(h >> 8) + 0.5) * (1.0 / 16777216.0); }

vec3 Encode(vec3 linear, ivec2 pixel) {
  vec3 c = clamp(linear, 0.0, 1.0);
  vec3 srgb = mix(c * 12.92, SrgbCurve(c), step(0.0031308, c));
  vec3 levels = srgb * 255.0;
#ifdef NOISE
  {
    uint h = Mix(uint(pixel.x) * 0x9e3779b9u ^ Mix(uint(pixel.y) ^ u_seed.x) ^ u_seed.y);
    for (int k = 0; k < 3; k += 2) {
      uint h1 = Mix(h + uint(k) * 0x632be5abu);
      uint h2 = Mix(h1 ^ 0x85ebca6bu);
      float radius = sqrt(-2.0 * log(Uniform01(h1))) * u_noise_sigma;
      float angle = 6.28318530718 * Uniform01(h2);
      if (k == 0) { levels.r += radius * cos(angle); levels.g += radius * sin(angle); }
      else { levels.b += radius * cos(angle); }
    }
  }
#endif
  // The RGBA8 target rounds to the nearest level.
  return clamp(levels, 0.0, 255.0) / 255.0;
}
)";

}  // namespace

std::string MapFragmentShader(const std::string& defines) {
  return std::string("#version 450 core\n") + defines + R"(
// Compile-time: SAMPLES (rays per pixel and axis), FACES (the environment's), BILINEAR, CLAMP_TO_FACE (some sub-pixel ray
// would leave its face, camera_rays.h), GROUND_TRUTH, LINEAR_OUT (a blur or a shutter's sum
// follows), VIGNETTING, NOISE, SHUTTER (K: the rays look into the K time slices' atlases of
// u_shutter instead, render/shutter.h), FIELD (only the rows of parity u_field: one interlaced
// field).
uniform sampler2D u_atlas_colour;     // sqrt(radiance), see kShading
uniform usampler2D u_atlas_id;
uniform sampler2D u_atlas_distance;
uniform sampler2D u_centre_rays;      // atlas x, y, distance offset, flags (camera_rays.h)
uniform sampler2D u_jacobians;        // d atlas / du, d atlas / dv
uniform vec2 u_atlas_size;
uniform vec4 u_face_rect[FACES];      // each face's atlas texels, x0, y0, x1, y1
uniform float u_vignetting;
uniform vec2 u_image_centre;
uniform float u_corner_radius;
#ifdef SHUTTER
uniform sampler2DArray u_shutter;     // the time slices' atlases, one layer each
#endif
#ifdef FIELD
uniform int u_field;
#endif

layout(location = 0) out vec4 o_colour;
#ifdef GROUND_TRUTH
layout(location = 1) out uint o_id;
layout(location = 2) out float o_distance;
#endif
)" + kEncode + R"(
#ifdef SHUTTER
// The radiance a ray sees at atlas texel position `a` in time slice `k` (and, in alpha, its
// light above saturation in 1/15ths).
vec4 SliceRadiance(vec2 a, int k) {
#ifdef BILINEAR
  vec4 c = textureLod(u_shutter, vec3(a / u_atlas_size, float(k)), 0.0);
#else
  vec4 c = texelFetch(u_shutter, ivec3(ivec2(a), k), 0);
#endif
  return vec4(c.rgb * c.rgb, c.a);
}
#endif
void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);  // x = column, y = image row (row 0 = top)
#ifdef FIELD
  if ((pixel.y & 1) != u_field) discard;
#endif
  vec4 centre = texelFetch(u_centre_rays, pixel, 0);
  if (centre.w == 0.0) {
    o_colour = vec4(0.0, 0.0, 0.0, 1.0);
#ifdef GROUND_TRUTH
    o_id = 0u;
    o_distance = 0.0;
#endif
    return;
  }
  uint flags = uint(centre.w);
  uint mask = (flags >> 1) & 0xffffu;

  vec4 j = texelFetch(u_jacobians, pixel, 0);
  mat2 jacobian = mat2(j.xy, j.zw);
#ifdef CLAMP_TO_FACE
  // Sub-pixel rays stay inside the centre ray's face (its guard band included).
  vec4 rect = u_face_rect[flags >> 17];
  vec2 cell_lo = rect.xy + 0.5;
  vec2 cell_hi = rect.zw - 0.5;
#endif
  vec4 sum = vec4(0.0);  // radiance; alpha: the light above saturation, in 1/15ths
  for (int sj = 0; sj < SAMPLES; ++sj) {
    for (int si = 0; si < SAMPLES; ++si) {
      if ((mask & (1u << uint(sj * SAMPLES + si))) == 0u) continue;  // no ray: black
      vec2 offset = (vec2(si, sj) + 0.5) / float(SAMPLES) - 0.5;
#ifdef CLAMP_TO_FACE
      vec2 a = clamp(centre.xy + jacobian * offset, cell_lo, cell_hi);
#else
      vec2 a = centre.xy + jacobian * offset;
#endif
#ifdef SHUTTER
#if SHUTTER <= SAMPLES * SAMPLES
      // Ray i looks into time slice i mod K (render/shutter.h).
      sum += SliceRadiance(a, (sj * SAMPLES + si) % SHUTTER);
#else
      vec4 slices = vec4(0.0);
      for (int k = 0; k < SHUTTER; ++k) slices += SliceRadiance(a, k);
      sum += slices * (1.0 / float(SHUTTER));
#endif
#else
#ifdef BILINEAR
      vec4 c = textureLod(u_atlas_colour, a / u_atlas_size, 0.0);
#else
      vec4 c = texelFetch(u_atlas_colour, ivec2(a), 0);
#endif
      sum += vec4(c.rgb * c.rgb, c.a);
#endif
    }
  }
  vec4 mean = sum * (1.0 / float(SAMPLES * SAMPLES));
  vec3 linear = mean.rgb;
  float excess = 15.0 * mean.a;
#ifdef VIGNETTING
  float r = length(vec2(pixel) - u_image_centre) / u_corner_radius;
  linear *= 1.0 - u_vignetting * r * r;
  excess *= 1.0 - u_vignetting * r * r;
#endif
#ifdef GROUND_TRUTH
  ivec2 c = ivec2(centre.xy);
  o_id = texelFetch(u_atlas_id, c, 0).r;
  o_distance = texelFetch(u_atlas_distance, c, 0).r - centre.z;
#endif
#ifdef LINEAR_OUT
  o_colour = vec4(linear, excess);  // the blur and the bloom follow
#else
  o_colour = vec4(Encode(linear, pixel), 1.0);
#endif
}
)";
}

std::string BlurFragmentShader(const std::string& defines) {
  return std::string("#version 450 core\n") + defines + R"(
uniform sampler2D u_source;      // linear colour
uniform sampler2D u_centre_rays; // ENCODE: pixels without a centre ray stay black
// EXCESS: blur only the light above saturation (alpha, times the pixel's colour: a bloom's
// first pass); ADD_BASE: the result
// is u_base + u_strength x the blur (its second).
uniform sampler2D u_base;
uniform float u_strength;
uniform ivec2 u_direction;       // (1, 0) or (0, 1)
uniform int u_radius;
uniform float u_weights[33];     // normalised Gaussian, u_weights[0] at the centre
layout(location = 0) out vec4 o_colour;
)" + kEncode + R"(
vec3 Source(ivec2 p) {
#ifdef EXCESS
  vec4 c = texelFetch(u_source, p, 0);  // the light above saturation, in the pixel's colour
  return c.a * c.rgb;
#else
  return texelFetch(u_source, p, 0).rgb;
#endif
}
void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  ivec2 size = textureSize(u_source, 0);
  vec3 sum = Source(pixel) * u_weights[0];
  for (int k = 1; k <= u_radius; ++k) {
    ivec2 a = clamp(pixel + k * u_direction, ivec2(0), size - 1);
    ivec2 b = clamp(pixel - k * u_direction, ivec2(0), size - 1);
    sum += (Source(a) + Source(b)) * u_weights[k];
  }
#ifdef ADD_BASE
  sum = texelFetch(u_base, pixel, 0).rgb + u_strength * sum;
#endif
#ifdef ENCODE
  o_colour = texelFetch(u_centre_rays, pixel, 0).w == 0.0 ? vec4(0.0, 0.0, 0.0, 1.0)
                                                          : vec4(Encode(sum, pixel), 1.0);
#else
  o_colour = vec4(sum, 1.0);
#endif
}
)";
}

std::vector<std::uint8_t> ShadeNoiseTexture(int size) {
  std::vector<std::uint8_t> texels(static_cast<std::size_t>(size) * size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double u = (x + 0.5) / size, v = (y + 0.5) / size;
      const double n = 0.6 * TiledValueNoise(u, v, 6, 0) + 0.4 * TiledValueNoise(u, v, 24, 977);
      texels[static_cast<std::size_t>(y) * size + x] =
          static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(n, 0.0, 1.0)));
    }
  }
  return texels;
}

}  // namespace omnisim::render::detail
