#include "omnisim/render/renderer.h"
#include "omnisim/render/shutter.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <limits>
#include <map>
#include <optional>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "camera_rays.h"
#include "gl_context.h"
#include "glare.h"
#include "meshes.h"
#include "omnisim/core/math.h"
#include "omnisim/core/random.h"
#include "pieces.h"
#include "sensor_post.h"
#include "shaders.h"

namespace omnisim::render {

using detail::CameraRays;
using detail::DrawKind;
using detail::Piece;

std::optional<core::ParamError> RenderOptions::Validate() const {
  using core::ParamError;
  if (supersampling < 1 || supersampling > 4) return ParamError{"supersampling", "must lie in [1, 4]"};
  if (!(texels_per_pixel >= 0.25 && texels_per_pixel <= 8.0)) {
    return ParamError{"texels_per_pixel", "must lie in [0.25, 8]"};
  }
  if (face_bands < 1 || face_bands > 8) return ParamError{"face_bands", "must lie in [1, 8]"};
  if (face_size != 0 && (face_size < 16 || face_size > 4096)) {
    return ParamError{"face_size", "must be 0 (automatic) or lie in [16, 4096]"};
  }
  if (motion_samples < 1 || motion_samples > 16) {
    return ParamError{"motion_samples", "must lie in [1, 16]"};
  }
  if (rolling_bands < 2 || rolling_bands > 64) return ParamError{"rolling_bands", "must lie in [2, 64]"};
  return std::nullopt;
}

namespace {

constexpr double kNear = 0.005;  // metres: nothing nearer the viewpoint is drawn
constexpr int kMaxLights = 4;
constexpr int kMaxBlurRadius = 32;
constexpr int kVariation = 1;  // material variants: shade variation, highlight
constexpr int kSpecular = 2;

int Variant(const Piece& p) {
  if (p.kind == DrawKind::kPaint) return 0;  // one paint program (with variation, for the substrates)
  return (p.instance.material[0] > 0.0f ? kVariation : 0) |
         (p.instance.material[1] > 0.0f ? kSpecular : 0);
}

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

void UniformMatrix4(GLuint program, const char* name, const Eigen::Matrix4d& m) {
  const Eigen::Matrix4f f = m.cast<float>();  // column-major, as GL wants
  glProgramUniformMatrix4fv(program, glGetUniformLocation(program, name), 1, GL_FALSE, f.data());
}
void UniformMatrix3(GLuint program, const char* name, const Eigen::Matrix3d& m) {
  const Eigen::Matrix3f f = m.cast<float>();
  glProgramUniformMatrix3fv(program, glGetUniformLocation(program, name), 1, GL_FALSE, f.data());
}
void Uniform3(GLuint program, const char* name, const Eigen::Vector3d& v) {
  glProgramUniform3f(program, glGetUniformLocation(program, name), float(v.x()), float(v.y()),
                     float(v.z()));
}
void Uniform1f(GLuint program, const char* name, double v) {
  glProgramUniform1f(program, glGetUniformLocation(program, name), static_cast<float>(v));
}
void Uniform1i(GLuint program, const char* name, int v) {
  glProgramUniform1i(program, glGetUniformLocation(program, name), v);
}

// The sensor noise of a pass: its sigma and the frame's seed (as two 32-bit halves).
void SetNoiseUniforms(GLuint program, double noise_sigma, std::uint64_t frame_seed) {
  Uniform1f(program, "u_noise_sigma", noise_sigma);
  glProgramUniform2ui(program, glGetUniformLocation(program, "u_seed"),
                      static_cast<GLuint>(frame_seed), static_cast<GLuint>(frame_seed >> 32));
}

// The blur's normalised Gaussian weights for offsets 0 .. kMaxBlurRadius (0 beyond *radius,
// the 3 sigma it reaches, at most kMaxBlurRadius pixels).
std::vector<float> BlurWeights(double sigma, int* radius) {
  std::vector<float> weights(kMaxBlurRadius + 1, 0.0f);
  if (sigma <= 0.0) {  // no blur: the pass only copies (and encodes)
    *radius = 0;
    weights[0] = 1.0f;
    return weights;
  }
  *radius = std::min(kMaxBlurRadius, static_cast<int>(std::ceil(3.0 * sigma)));
  double total = 0.0;
  for (int k = 0; k <= *radius; ++k) {
    const double wk = std::exp(-0.5 * k * k / (sigma * sigma));
    weights[static_cast<std::size_t>(k)] = static_cast<float>(wk);
    total += k == 0 ? wk : 2.0 * wk;
  }
  for (float& wk : weights) wk = static_cast<float>(wk / total);
  return weights;
}

// The GL side of one camera: its ray tables and, shared by cameras of the same sizes, the
// atlas and the image targets.
struct CameraState {
  CameraRays rays;  // the big tables are released once uploaded
  gl::Texture centre_rays;
  gl::Texture jacobians;
  double texel_angle = 0.0;
  cv::Mat has_ray;      // CV_8UC1: 255 where the pixel centre has a ray (the metered pixels)
  double ae_ev = 0.0;   // the auto-exposure's correction, stops (optics::SensorModel)
};

struct Atlas {
  gl::Texture colour, id, distance;
  gl::Renderbuffer depth;
  gl::Framebuffer colour_only;   // colour + depth: what a camera image needs
  gl::Framebuffer ground_truth;  // colour, id, distance + depth
  // A shutter's time slices (render/shutter.h): one colour layer each, made when first needed.
  gl::Texture slices;
  std::vector<gl::Framebuffer> slice_targets;  // colour layer k + depth
};

// One instanced draw: `count` instances from `first` of one mesh into one face.
struct Draw {
  std::size_t face;
  detail::MeshKey mesh;
  DrawKind kind;
  bool cull_back;
  int variant;  // kVariation | kSpecular
  std::uint32_t first;
  std::uint32_t count;
};

// [row: 0 meshes, 1 spheres, 2 paint][variant], 0 = unused
using ScenePrograms = std::array<std::array<GLuint, 4>, 3>;

int ProgramRow(DrawKind kind) { return kind == DrawKind::kSphere ? 1 : kind == DrawKind::kPaint ? 2 : 0; }

constexpr int kMaxSubstrates = 8;  // the paint's substrates (surfaces under paint), per renderer

// Shadows (RenderOptions::shadows): at most this many body parts cast them, the nearest to the
// viewpoint first; floor fragments below kShadowReceiverZ (the carpet and its paint) receive.
constexpr int kMaxOccluders = 64;
constexpr double kShadowReceiverZ = 0.02;  // m

// One shadow-casting part as the scene shaders read it (three vec4, shaders.cpp "SHADOWS").
struct Occluder {
  std::array<float, 12> data{};
  int body = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // world
  double distance = 0.0;  // from the viewpoint, for the choice of the nearest
};

// The shadow casters of a frame, grouped by body: each body's bounding sphere (centre, radius)
// and the range of its parts, so that a floor point skips the bodies its ray passes far from.
struct Occluders {
  std::vector<float> parts;   // 12 floats a part, a body's parts together
  std::vector<float> bodies;  // 4 floats a body
  std::vector<int> ranges;    // first part, count, per body
};

// What every camera of one instant shares (Renderer::RenderBatch: computed once a tick): each
// drawable's world pose and, with shadows, every shadow caster.
struct Tick {
  std::vector<Eigen::Isometry3d> world_T;  // per Renderer::Impl::drawables entry
  std::vector<Occluder> casters;           // RenderOptions::shadows only
};

// The moving bodies' solid parts at their poses of this instant, every one of them (the same for
// every camera of a tick; SelectOccluders picks each camera's).
std::vector<Occluder> ShadowCasters(const std::vector<detail::Drawable>& drawables,
                                    const std::vector<Eigen::Isometry3d>& world_T) {
  std::vector<Occluder> out;
  for (std::size_t i = 0; i < drawables.size(); ++i) {
    const detail::Drawable& d = drawables[i];
    if (d.body < 0) continue;
    float shape = 0.0f;
    Eigen::Vector3d half = 0.5 * d.size;
    double bound = 0.0;
    switch (d.shape) {
      case scene::Shape::kSphere:
        half = Eigen::Vector3d::Constant(d.size.x());
        bound = d.size.x();
        break;
      case scene::Shape::kBox:
        shape = 1.0f;
        bound = half.norm();
        break;
      case scene::Shape::kCylinder:
        shape = 2.0f;
        half = Eigen::Vector3d(d.size.x(), d.size.x(), 0.5 * d.size.z());
        bound = std::hypot(d.size.x(), 0.5 * d.size.z());
        break;
      default:
        continue;  // flat parts (discs, rings) cast no shadow worth drawing
    }
    const Eigen::Vector3d c = world_T[i].translation();
    const Eigen::Quaterniond q(world_T[i].rotation());
    Occluder o;
    o.data = {static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z()),
              static_cast<float>(bound), static_cast<float>(q.x()), static_cast<float>(q.y()),
              static_cast<float>(q.z()), static_cast<float>(q.w()), static_cast<float>(half.x()),
              static_cast<float>(half.y()), static_cast<float>(half.z()), shape};
    o.body = d.body;
    o.centre = c;
    out.push_back(o);
  }
  return out;
}

// A camera's shadow casters among a tick's: the kMaxOccluders nearest to its viewpoint, grouped
// by body.
Occluders SelectOccluders(std::vector<Occluder> out, const Eigen::Vector3d& eye_world) {
  for (Occluder& o : out) o.distance = (o.centre - eye_world).norm();
  std::stable_sort(out.begin(), out.end(),
                   [](const Occluder& a, const Occluder& b) { return a.distance < b.distance; });
  if (out.size() > static_cast<std::size_t>(kMaxOccluders)) out.resize(kMaxOccluders);
  std::stable_sort(out.begin(), out.end(), [](const Occluder& a, const Occluder& b) { return a.body < b.body; });
  Occluders grouped;
  for (std::size_t first = 0; first < out.size();) {
    std::size_t end = first;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    while (end < out.size() && out[end].body == out[first].body) {
      centre += Eigen::Vector3d(out[end].data[0], out[end].data[1], out[end].data[2]);
      ++end;
    }
    centre /= static_cast<double>(end - first);
    double radius = 0.0;
    for (std::size_t k = first; k < end; ++k) {
      const Occluder& o = out[k];
      radius = std::max(radius, (Eigen::Vector3d(o.data[0], o.data[1], o.data[2]) - centre).norm() + o.data[3]);
      grouped.parts.insert(grouped.parts.end(), o.data.begin(), o.data.end());
    }
    grouped.bodies.insert(grouped.bodies.end(), {static_cast<float>(centre.x()), static_cast<float>(centre.y()),
                                                 static_cast<float>(centre.z()), static_cast<float>(radius) + 1e-4f});
    grouped.ranges.insert(grouped.ranges.end(), {static_cast<int>(first), static_cast<int>(end - first)});
    first = end;
  }
  return grouped;
}

struct ImageTargets {
  gl::Texture colour8, linear, id, distance, blur;
  // [ground truth][linear (a blur follows)]
  gl::Framebuffer map[2][2];
  gl::Framebuffer blur_h, blur_v;
  gl::Texture bloom_h, bloomed;  // the bloom's halfway and finished linear images
  gl::Framebuffer bloom_h_fb, bloomed_fb;
};

// A surface under paint, as the paint's fragment shader shades it beside the stripe: its colour
// and shade variation (no emission or highlight), and its id.
struct Substrate {
  Eigen::Vector3f colour;
  float variation = 0.0f;
  std::uint16_t id = 0;
};

// The world box whose top lies at most 12 mm below `z` (and not above it) under the point
// (x, y), the highest of them: the surface a stripe of paint at height z lies on there; -1 if
// none. Only boxes standing upright count.
int SurfaceUnder(const std::vector<scene::Primitive>& primitives, const Eigen::Vector2d& xy, double z) {
  int best = -1;
  double best_top = -1e300;
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    const scene::Primitive& p = primitives[i];
    if (p.paint || p.shape != scene::Shape::kBox) continue;
    const Eigen::Matrix3d r = p.world_T_body.linear();
    if (std::abs(r(2, 2)) < 0.9999) continue;
    const Eigen::Vector3d centre = p.world_T_body.translation();
    const Eigen::Vector3d local = r.transpose() * (Eigen::Vector3d(xy.x(), xy.y(), centre.z()) - centre);
    if (std::abs(local.x()) > 0.5 * p.size.x() || std::abs(local.y()) > 0.5 * p.size.y()) continue;
    const double top = centre.z() + 0.5 * p.size.z();
    if (top > z + 1e-4 || top < z - 0.012 || top <= best_top) continue;
    best = static_cast<int>(i);
    best_top = top;
  }
  return best;
}

// Whether the map pass writes a linear image that more passes finish (the blur, the bloom).
bool LinearImage(const optics::SensorModel& sensor) {
  return sensor.blur_sigma > 0.0 || sensor.bloom > 0.0 || sensor.glare > 0.0;
}

// The rows a map pass draws, and from where: all of them from the atlas (the default), or one
// shutter row group's from its time slices.
struct MapRows {
  int row_begin = 0;
  int row_end = std::numeric_limits<int>::max();
  int field = -1;   // -1 every row; 0 / 1 the even / odd rows
  int slices = 0;   // 0: the atlas; K: the K layers of Atlas::slices (render/shutter.h)
};

}  // namespace

struct Renderer::Impl {
  gl::Context context;
  RenderOptions options;
  IdLegend legend;
  scene::Illumination illumination;
  std::vector<detail::Drawable> drawables;
  std::vector<Substrate> substrates;  // the surfaces under the world's paint (kMaxSubstrates)
  std::vector<Eigen::Isometry3d> body_poses;  // the scene's own
  std::vector<std::string> body_names;
  std::vector<scene::SceneCamera> cameras;
  std::vector<int> camera_body;  // mounted body index, or -1
  std::vector<std::unique_ptr<CameraState>> camera_states;
  std::map<std::pair<int, int>, Atlas> atlases;
  std::map<std::pair<int, int>, ImageTargets> targets;
  RenderTimings timings;
  double frame_ae_ev = 0.0;  // the auto-exposure's correction for the frame being rendered

  detail::MeshLibrary meshes;
  gl::Buffer vertex_buffer, index_buffer, instance_buffer;
  std::size_t instance_capacity = 0;
  gl::VertexArray scene_vao, empty_vao;
  std::map<std::string, gl::Program> scene_programs, sphere_programs;  // by their defines
  std::map<std::string, gl::Program> map_programs, blur_programs;
  gl::Texture shade_noise;

  std::vector<Piece> pieces;              // scratch, reused every frame
  Occluders occluders;                    // this frame's shadow casters (options.shadows)
  std::vector<detail::Instance> instances;
  cv::Mat bgra;                           // the read-back image (RGBA), before dropping alpha

  // RenderBatch's second lane (Lane, below): a context of its own on a thread of its own,
  // which renders the odd-numbered cameras once it exists; made at the first batch that has
  // cameras of both parities.
  struct Lane;
  scene::Scene source_scene;  // the second lane builds from it
  std::unique_ptr<Lane> second;

  explicit Impl(const scene::Scene& scene, const RenderOptions& opts);
  ~Impl();
  CameraState& State(std::size_t camera);
  // The poses and shadow casters every camera of this instant shares.
  Tick MakeTick(const std::vector<Eigen::Isometry3d>& poses) const;
  // One frame of a camera without a shutter (Renderer::Render after its checks), with the
  // instant's shared part.
  void RenderFrame(std::size_t camera, const Tick& tick, const std::vector<Eigen::Isometry3d>& poses,
                   RenderOutputs* outputs, const OutputSelection& selection, std::uint64_t frame);
  // Renderer::RenderExposure after its checks.
  void RenderExposureFrame(std::size_t camera, const Renderer::BodyPosesAt& poses_at, RenderOutputs* outputs,
                           const OutputSelection& selection, std::uint64_t frame);
  // Runs `job` on the Impl that owns camera `camera` (this one, or the second lane's for an
  // odd camera once the lane exists), on that Impl's thread, and waits for it.
  void OnOwner(std::size_t camera, const std::function<void(Impl&)>& job);
  // Makes the second lane (once): the auto-exposure state of the odd cameras moves to it.
  void MakeSecondLane();
  Atlas& AtlasFor(const CameraRays& rays);
  ImageTargets& TargetsFor(int width, int height);
  GLuint MapProgram(const std::string& defines);
  GLuint SceneProgram(bool sphere, const std::string& defines);
  GLuint BlurProgram(const std::string& defines);
  void SetUpGeometry();
  // Rasterises the scene into the atlas, or into `target` (a framebuffer of the atlas's size
  // with its depth: a shutter's time slice) when not 0.
  void DrawScene(const CameraState& state, const scene::SceneCamera& camera,
                 const Eigen::Isometry3d& world_T_sensor, const Tick& tick, int mounted_body,
                 bool ground_truth, GLuint target = 0);
  ScenePrograms PreparePrograms(const std::vector<Draw>& draws, const scene::SceneCamera& camera,
                                const Eigen::Isometry3d& world_T_sensor, const CameraRays& rays,
                                bool ground_truth);
  void Submit(const std::vector<Draw>& draws, const ScenePrograms& programs,
              const CameraRays& rays, bool ground_truth, GLuint target);
  // The atlas's time-slice layers, at least `count` of them.
  void SliceTargets(Atlas& atlas, const CameraRays& rays, int count);
  // The phases of Renderer::Render after DrawScene: the map pass (rays into the atlas, sensor
  // model; the 8-bit image, or a linear one when a blur follows), the blur (two separable
  // passes, then the noise and the 8-bit encoding), and the read-back into cv::Mats.
  void MapPass(const CameraState& state, const optics::SensorModel& sensor,
               const ImageTargets& image, bool ground_truth, std::uint64_t frame_seed);
  // The image's targets for a map pass cleared: black, id 0, distance 0.
  void ClearImage(const ImageTargets& image, bool ground_truth, bool linear);
  // The map pass's drawing into the bound framebuffer, without its clears: the 8-bit image or
  // (linear_out) the linear one, over `rows` only.
  void MapDraw(const CameraState& state, const optics::SensorModel& sensor, bool ground_truth,
               bool linear_out, const MapRows& rows, std::uint64_t frame_seed);
  // The blur from `source` (linear colour) into the 8-bit image; without a blur only its
  // second pass, which copies, adds the noise and encodes.
  void BlurPass(const optics::SensorModel& sensor, const ImageTargets& image,
                const gl::Texture& source, std::uint64_t frame_seed);
  // The sensor noise of this frame: noise_sigma, amplified by the auto-exposure's gain.
  double FrameNoiseSigma(const optics::SensorModel& sensor) const {
    return sensor.noise_sigma * std::exp2(std::max(0.0, frame_ae_ev));
  }
  // The auto-exposure meters the delivered frame and sets the camera's next correction.
  void MeterExposure(CameraState& state, const optics::SensorModel& sensor, const cv::Mat& colour);
  // The passes after a linear map pass: the bloom (when on), then BlurPass.
  void FinishLinear(const optics::SensorModel& sensor, const ImageTargets& image, std::uint64_t frame_seed);
  // A shutter's frame (Renderer::RenderExposure) up to the read-back.
  void RenderShutter(std::size_t camera_index, const Renderer::BodyPosesAt& poses_at,
                     bool ground_truth, std::uint64_t frame_seed);
  void ReadBack(const ImageTargets& image, int width, int height, bool blurred,
                bool ground_truth, const OutputSelection& selection, RenderOutputs* outputs);
};

// The second lane: a Renderer::Impl of its own (its own GL context and llvmpipe threads), built,
// used and destroyed on a thread of its own, which runs one job at a time.
struct Renderer::Impl::Lane {
  std::mutex mutex;
  std::condition_variable wake;
  std::function<void(Impl&)> job;
  bool has_job = false;
  bool done = false;
  bool stop = false;
  std::exception_ptr error;
  std::unique_ptr<Impl> impl;
  std::thread thread;

  Lane(const scene::Scene& scene, const RenderOptions& options) {
    thread = std::thread([this, &scene, options] { Loop(scene, options); });
    try {
      Wait();  // the construction (the scene is read only until then)
    } catch (...) {
      Stop();
      throw;
    }
  }
  ~Lane() { Stop(); }
  Lane(const Lane&) = delete;
  Lane& operator=(const Lane&) = delete;

  void Loop(const scene::Scene& scene, const RenderOptions& options) {
    try {
      impl = std::make_unique<Impl>(scene, options);
    } catch (...) {
      error = std::current_exception();
    }
    Finish(error);
    for (;;) {
      std::function<void(Impl&)> run;
      {
        std::unique_lock<std::mutex> lock(mutex);
        wake.wait(lock, [this] { return has_job || stop; });
        if (stop) break;
        run = std::move(job);
        has_job = false;
      }
      std::exception_ptr failure;
      try {
        if (impl) run(*impl);
      } catch (...) {
        failure = std::current_exception();
      }
      Finish(failure);
    }
    impl.reset();  // its GL objects go with its context, current on this thread
  }
  void Finish(std::exception_ptr failure) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      error = std::move(failure);
      done = true;
    }
    wake.notify_all();
  }
  void Start(std::function<void(Impl&)> run) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      job = std::move(run);
      has_job = true;
      done = false;
    }
    wake.notify_all();
  }
  void Wait() {
    std::unique_lock<std::mutex> lock(mutex);
    wake.wait(lock, [this] { return done; });
    if (error) std::rethrow_exception(std::exchange(error, nullptr));
  }
  void Stop() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      stop = true;
    }
    wake.notify_all();
    if (thread.joinable()) thread.join();
  }
};

Renderer::Impl::~Impl() = default;

Renderer::Impl::Impl(const scene::Scene& scene, const RenderOptions& opts)
    : options(opts), source_scene(scene) {
  if (const auto error = options.Validate()) {
    throw std::invalid_argument("render options: " + error->Message());
  }
  illumination = scene.world.illumination;

  const auto add = [this](const scene::Primitive& p, int body, const std::string& fallback) {
    detail::Drawable d;
    d.shape = p.shape;
    d.body = body;
    d.parent_T_primitive = p.world_T_body;
    d.size = p.size;
    d.material = p.material;
    d.id = legend.Add(p.name.empty() ? fallback : p.name);
    d.self_view = p.self_view;
    drawables.push_back(d);
  };
  for (const scene::Primitive& p : scene.world.primitives) add(p, -1, "unnamed");
  // The world's paint: the surfaces on both sides of each stripe, probed 1 cm beyond its edges.
  const std::vector<scene::Primitive>& world = scene.world.primitives;
  const auto substrate = [&](int primitive) {
    if (primitive < 0) return -1;
    const scene::Material& m = world[static_cast<std::size_t>(primitive)].material;
    const std::uint16_t id = drawables[static_cast<std::size_t>(primitive)].id;
    for (std::size_t k = 0; k < substrates.size(); ++k) {
      if (substrates[k].colour == m.colour && substrates[k].variation == m.variation && substrates[k].id == id) {
        return static_cast<int>(k);
      }
    }
    if (substrates.size() >= static_cast<std::size_t>(kMaxSubstrates)) return -1;
    substrates.push_back({m.colour, m.variation, id});
    return static_cast<int>(substrates.size()) - 1;
  };
  for (std::size_t i = 0; i < world.size(); ++i) {
    const scene::Primitive& p = world[i];
    if (!options.paint_filter) break;
    if (!p.paint || std::abs(p.world_T_body.linear()(2, 2)) < 0.9999) continue;
    const Eigen::Vector3d c = p.world_T_body.translation();
    Eigen::Vector2d inside, outside;
    double z = c.z();
    if (p.shape == scene::Shape::kBox) {
      const Eigen::Vector2d lateral = p.world_T_body.linear().col(1).head<2>().normalized();
      inside = c.head<2>() - (0.5 * p.size.y() + 0.01) * lateral;
      outside = c.head<2>() + (0.5 * p.size.y() + 0.01) * lateral;
      z -= 0.5 * p.size.z();
    } else if (p.shape == scene::Shape::kAnnulus) {
      inside = c.head<2>() + Eigen::Vector2d(std::max(p.size.y() - 0.01, 0.0), 0.0);
      outside = c.head<2>() + Eigen::Vector2d(p.size.x() + 0.01, 0.0);
    } else {
      continue;
    }
    const int a = substrate(SurfaceUnder(world, inside, z));
    const int b = substrate(SurfaceUnder(world, outside, z));
    if (a >= 0 && b >= 0) {
      drawables[i].substrate_a = a;
      drawables[i].substrate_b = b;
    }
  }
  std::vector<scene::Body> bodies = scene.world.bodies;
  bodies.insert(bodies.end(), scene.bodies.begin(), scene.bodies.end());
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    for (const scene::Primitive& p : bodies[b].parts) add(p, static_cast<int>(b), bodies[b].name);
    body_poses.push_back(bodies[b].world_T_body);
    body_names.push_back(bodies[b].name);
  }
  for (const scene::SceneCamera& camera : scene.cameras) {
    int body = -1;
    if (!camera.mounted_on.empty()) {
      for (std::size_t b = 0; b < body_names.size(); ++b) {
        if (body_names[b] == camera.mounted_on) body = static_cast<int>(b);
      }
      if (body < 0) {
        throw std::invalid_argument("camera " + camera.name + " is mounted on " +
                                    camera.mounted_on + ", which the scene does not have");
      }
    }
    cameras.push_back(camera);
    camera_body.push_back(body);
  }
  camera_states.resize(cameras.size());
  context.MakeCurrent();
  SetUpGeometry();
}

void Renderer::Impl::SetUpGeometry() {
  meshes = detail::BuildMeshLibrary();
  GLuint vao = 0;
  glGenVertexArrays(1, &vao);
  scene_vao = gl::VertexArray(vao);
  glBindVertexArray(vao);
  GLuint ids[3];
  glGenBuffers(3, ids);
  vertex_buffer = gl::Buffer(ids[0]);
  index_buffer = gl::Buffer(ids[1]);
  instance_buffer = gl::Buffer(ids[2]);
  glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer.get());
  glBufferData(GL_ARRAY_BUFFER, meshes.vertices.size() * sizeof(detail::Vertex),
               meshes.vertices.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, index_buffer.get());  // recorded in the VAO
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, meshes.indices.size() * sizeof(std::uint32_t),
               meshes.indices.data(), GL_STATIC_DRAW);
  for (GLuint a = 0; a < 2; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribFormat(a, 3, GL_FLOAT, GL_FALSE, a * 3 * sizeof(float));
    glVertexAttribBinding(a, 0);
  }
  glBindVertexBuffer(0, vertex_buffer.get(), 0, sizeof(detail::Vertex));
  for (GLuint a = 2; a <= 8; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribFormat(a, 4, GL_FLOAT, GL_FALSE, (a - 2) * 4 * sizeof(float));
    glVertexAttribBinding(a, 1);
  }
  glEnableVertexAttribArray(9);
  glVertexAttribIFormat(9, 1, GL_UNSIGNED_INT, offsetof(detail::Instance, id));
  glVertexAttribBinding(9, 1);
  glVertexBindingDivisor(1, 1);
  glBindVertexArray(0);
  glGenVertexArrays(1, &vao);
  empty_vao = gl::VertexArray(vao);

  constexpr int kNoiseSize = 256;
  // RGBA8 with the noise in every channel: llvmpipe filters four 8-bit channels on its fast
  // packed path and one (R8) on its general one, at about twice the cost; the filtered value is
  // the same bytes either way (docs/rendering.md).
  const std::vector<std::uint8_t> noise = detail::ShadeNoiseTexture(kNoiseSize);
  std::vector<std::uint8_t> rgba(4 * noise.size());
  for (std::size_t i = 0; i < noise.size(); ++i) std::fill_n(rgba.begin() + 4 * i, 4, noise[i]);
  shade_noise = gl::MakeTexture2D(GL_RGBA8, kNoiseSize, kNoiseSize);
  gl::Upload(shade_noise, kNoiseSize, kNoiseSize, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  glBindTexture(GL_TEXTURE_2D, shade_noise.get());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  glBindTexture(GL_TEXTURE_2D, 0);

  gl::ClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);  // reversed, infinite depth: near / z
  glDepthFunc(GL_GREATER);
  glFrontFace(GL_CCW);
  glCullFace(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl::CheckErrors("renderer set-up");
}

CameraState& Renderer::Impl::State(std::size_t camera) {
  if (camera_states[camera]) return *camera_states[camera];
  auto state = std::make_unique<CameraState>();
  state->rays = detail::BuildCameraRays(cameras[camera].camera, options);
  const CameraRays& rays = state->rays;
  const detail::Environment& env = rays.environment;
  // The finest texel of any face, in tangent units (radians at a face's centre).
  state->texel_angle = 1e9;
  for (const auto& face : env.faces) {
    if (face.width == 0) continue;
    const Eigen::Vector2d per = face.TexelsPerTangent();
    state->texel_angle = std::min(state->texel_angle, 1.0 / per.maxCoeff());
  }
  state->centre_rays = gl::MakeTexture2D(GL_RGBA32F, rays.width, rays.height);
  gl::Upload(state->centre_rays, rays.width, rays.height, GL_RGBA, GL_FLOAT, rays.centre.data());
  state->jacobians = gl::MakeTexture2D(GL_RGBA32F, rays.width, rays.height);
  gl::Upload(state->jacobians, rays.width, rays.height, GL_RGBA, GL_FLOAT, rays.jacobian.data());
  state->has_ray = cv::Mat(rays.height, rays.width, CV_8UC1);
  for (int v = 0; v < rays.height; ++v) {
    for (int u = 0; u < rays.width; ++u) {
      state->has_ray.at<std::uint8_t>(v, u) =
          rays.centre[4 * (static_cast<std::size_t>(v) * rays.width + u) + 3] != 0.0f ? 255 : 0;
    }
  }
  state->rays.centre = {};
  state->rays.jacobian = {};
  gl::CheckErrors("camera ray tables");
  camera_states[camera] = std::move(state);
  return *camera_states[camera];
}

Atlas& Renderer::Impl::AtlasFor(const CameraRays& rays) {
  const int w = rays.environment.atlas_width;
  const int h = rays.environment.atlas_height;
  auto it = atlases.find({w, h});
  if (it != atlases.end()) return it->second;
  Atlas atlas;
  atlas.colour = gl::MakeTexture2D(GL_RGBA8, w, h);  // sqrt(radiance)
  if (options.bilinear) gl::SetFilter(atlas.colour, GL_LINEAR);
  atlas.id = gl::MakeTexture2D(GL_R16UI, w, h);
  atlas.distance = gl::MakeTexture2D(GL_R32F, w, h);
  GLuint rb = 0;
  glGenRenderbuffers(1, &rb);
  atlas.depth = gl::Renderbuffer(rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  atlas.colour_only = gl::MakeFramebuffer({atlas.colour.get()}, rb);
  atlas.ground_truth =
      gl::MakeFramebuffer({atlas.colour.get(), atlas.id.get(), atlas.distance.get()}, rb);
  gl::CheckErrors("environment atlas");
  return atlases.emplace(std::make_pair(w, h), std::move(atlas)).first->second;
}

void Renderer::Impl::SliceTargets(Atlas& atlas, const CameraRays& rays, int count) {
  if (static_cast<int>(atlas.slice_targets.size()) >= count) return;
  const int w = rays.environment.atlas_width;
  const int h = rays.environment.atlas_height;
  atlas.slice_targets.clear();
  atlas.slices = gl::MakeTexture2DArray(GL_RGBA8, w, h, count);  // sqrt(radiance), as the atlas
  if (options.bilinear) gl::SetArrayFilter(atlas.slices, GL_LINEAR);
  for (int k = 0; k < count; ++k) {
    atlas.slice_targets.push_back(gl::MakeLayerFramebuffer(atlas.slices, k, atlas.depth.get()));
  }
  gl::CheckErrors("shutter slices");
}

ImageTargets& Renderer::Impl::TargetsFor(int w, int h) {
  auto it = targets.find({w, h});
  if (it != targets.end()) return it->second;
  ImageTargets t;
  t.colour8 = gl::MakeTexture2D(GL_RGBA8, w, h);
  t.linear = gl::MakeTexture2D(GL_RGBA16F, w, h);
  t.blur = gl::MakeTexture2D(GL_RGBA16F, w, h);
  t.id = gl::MakeTexture2D(GL_R16UI, w, h);
  t.distance = gl::MakeTexture2D(GL_R32F, w, h);
  t.map[0][0] = gl::MakeFramebuffer({t.colour8.get()});
  t.map[0][1] = gl::MakeFramebuffer({t.linear.get()});
  t.map[1][0] = gl::MakeFramebuffer({t.colour8.get(), t.id.get(), t.distance.get()});
  t.map[1][1] = gl::MakeFramebuffer({t.linear.get(), t.id.get(), t.distance.get()});
  t.blur_h = gl::MakeFramebuffer({t.blur.get()});
  t.blur_v = gl::MakeFramebuffer({t.colour8.get()});
  t.bloom_h = gl::MakeTexture2D(GL_RGBA16F, w, h);
  t.bloomed = gl::MakeTexture2D(GL_RGBA16F, w, h);
  t.bloom_h_fb = gl::MakeFramebuffer({t.bloom_h.get()});
  t.bloomed_fb = gl::MakeFramebuffer({t.bloomed.get()});
  gl::CheckErrors("image targets");
  return targets.emplace(std::make_pair(w, h), std::move(t)).first->second;
}

GLuint Renderer::Impl::MapProgram(const std::string& defines) {
  auto it = map_programs.find(defines);
  if (it == map_programs.end()) {
    it = map_programs
             .emplace(defines, gl::MakeProgram(detail::FullScreenVertexShader(),
                                               detail::MapFragmentShader(defines)))
             .first;
  }
  return it->second.get();
}

GLuint Renderer::Impl::SceneProgram(bool sphere, const std::string& defines) {
  auto& cache = sphere ? sphere_programs : scene_programs;
  auto it = cache.find(defines);
  if (it == cache.end()) {
    gl::Program program =
        sphere ? gl::MakeProgram(detail::SphereVertexShader(),
                                 detail::SphereFragmentShader(defines))
               : gl::MakeProgram(detail::SceneVertexShader(), detail::SceneFragmentShader(defines));
    it = cache.emplace(defines, std::move(program)).first;
  }
  return it->second.get();
}

GLuint Renderer::Impl::BlurProgram(const std::string& defines) {
  auto it = blur_programs.find(defines);
  if (it == blur_programs.end()) {
    it = blur_programs
             .emplace(defines, gl::MakeProgram(detail::FullScreenVertexShader(),
                                               detail::BlurFragmentShader(defines)))
             .first;
  }
  return it->second.get();
}

Tick Renderer::Impl::MakeTick(const std::vector<Eigen::Isometry3d>& poses) const {
  Tick tick;
  tick.world_T.reserve(drawables.size());
  for (const detail::Drawable& d : drawables) {
    tick.world_T.push_back(d.body < 0 ? d.parent_T_primitive
                                      : poses[static_cast<std::size_t>(d.body)] * d.parent_T_primitive);
  }
  if (options.shadows) tick.casters = ShadowCasters(drawables, tick.world_T);
  return tick;
}

void Renderer::Impl::DrawScene(const CameraState& state, const scene::SceneCamera& camera,
                               const Eigen::Isometry3d& world_T_sensor, const Tick& tick,
                               int mounted_body, bool ground_truth, GLuint target) {
  const CameraRays& rays = state.rays;
  detail::PieceContext ctx;
  ctx.sensor_T_world = world_T_sensor.inverse();
  ctx.rays = &rays;
  ctx.texel_angle = state.texel_angle;
  ctx.mounted_body = mounted_body;

  if (options.shadows) occluders = SelectOccluders(tick.casters, world_T_sensor.translation());
  pieces.clear();
  for (std::size_t i = 0; i < drawables.size(); ++i) {
    detail::AppendPieces(drawables[i], tick.world_T[i], ctx, &pieces);
  }

  // Front to back, so that the depth test rejects hidden surfaces before they are shaded.
  std::sort(pieces.begin(), pieces.end(), [&rays](const Piece& a, const Piece& b) {
    return (a.centre_sensor - rays.eye_sensor).squaredNorm() <
           (b.centre_sensor - rays.eye_sensor).squaredNorm();
  });

  // Per face, per (mesh, kind, culling, material variant): one instanced draw over a
  // contiguous range of instances, the groups in the order of their nearest piece.
  std::vector<Draw> draws;
  instances.clear();
  const std::size_t face_count = rays.environment.faces.size();
  std::map<std::tuple<detail::MeshKey, int, bool, int>, std::vector<std::size_t>> groups;
  for (std::size_t f = 0; f < face_count; ++f) {
    if (rays.face_use[f].empty()) continue;
    for (auto& [key, list] : groups) list.clear();
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      if (!detail::PieceTouchesFace(pieces[i], rays, f, kNear)) continue;
      const Piece& p = pieces[i];
      groups[{p.mesh, static_cast<int>(p.kind), p.cull_back, Variant(p)}].push_back(i);
    }
    std::vector<const decltype(groups)::value_type*> order;
    for (const auto& entry : groups) {
      if (!entry.second.empty()) order.push_back(&entry);
    }
    std::sort(order.begin(), order.end(),
              [](const auto* a, const auto* b) { return a->second.front() < b->second.front(); });
    for (const auto* entry : order) {
      const auto& key = entry->first;
      const auto& list = entry->second;
      Draw draw{f, std::get<0>(key), static_cast<DrawKind>(std::get<1>(key)), std::get<2>(key),
                std::get<3>(key), static_cast<std::uint32_t>(instances.size()),
                static_cast<std::uint32_t>(list.size())};
      for (const std::size_t i : list) instances.push_back(pieces[i].instance);
      draws.push_back(draw);
    }
  }
  if (instances.size() > instance_capacity) {
    instance_capacity = std::max<std::size_t>(instances.size() * 2, 256);
    glBindBuffer(GL_ARRAY_BUFFER, instance_buffer.get());
    glBufferData(GL_ARRAY_BUFFER, instance_capacity * sizeof(detail::Instance), nullptr,
                 GL_DYNAMIC_DRAW);
    glBindVertexArray(scene_vao.get());
    glBindVertexBuffer(1, instance_buffer.get(), 0, sizeof(detail::Instance));
    glBindVertexArray(0);
  }
  if (!instances.empty()) {
    glBindBuffer(GL_ARRAY_BUFFER, instance_buffer.get());
    glBufferSubData(GL_ARRAY_BUFFER, 0, instances.size() * sizeof(detail::Instance),
                    instances.data());
  }
  const ScenePrograms programs = PreparePrograms(draws, camera, world_T_sensor, rays, ground_truth);
  Submit(draws, programs, rays, ground_truth, target);
}

ScenePrograms Renderer::Impl::PreparePrograms(const std::vector<Draw>& draws,
                                              const scene::SceneCamera& camera,
                                              const Eigen::Isometry3d& world_T_sensor,
                                              const CameraRays& rays, bool ground_truth) {
  // The programs this frame uses: per material variant, for this camera's sensor and scene.
  const int lights = std::min<int>(kMaxLights, static_cast<int>(illumination.directional.size()));
  std::string common = "#define LIGHTS " + std::to_string(lights) + "\n#define NOISE_SCALE " +
                       std::to_string(1.0 / detail::kNoiseTileMetres) + "\n";
  if (ground_truth) common += "#define GROUND_TRUTH 1\n";
  if (camera.sensor.ir_filter) common += "#define IR_FILTER 1\n";
  if (options.shadows) {
    common += "#define SHADOWS 1\n#define MAX_OCCLUDERS " + std::to_string(kMaxOccluders) +
              "\n#define SHADOW_RECEIVER_Z " + std::to_string(kShadowReceiverZ) + "\n";
  }
  ScenePrograms programs{};
  for (int row = 0; row < 3; ++row) {
    for (int variant = 0; variant < 4; ++variant) {
      std::string defines = common;
      if (variant & kVariation) defines += "#define VARIATION 1\n";
      if (variant & kSpecular) defines += "#define SPECULAR 1\n";
      if (row == 2) {
        defines += "#define PAINT 1\n#define PAINT_SUBSTRATES " + std::to_string(kMaxSubstrates) + "\n";
        if (!(variant & kVariation)) defines += "#define VARIATION 1\n";  // the substrates'
      }
      programs[row][variant] = 0;
      bool used = false;
      for (const Draw& d : draws) used = used || (ProgramRow(d.kind) == row && d.variant == variant);
      if (used) programs[row][variant] = SceneProgram(row == 1, defines);
    }
  }
  const Eigen::Vector3d eye_world = world_T_sensor.translation();
  const Eigen::Isometry3d sensor_T_world = world_T_sensor.inverse();
  const optics::SensorModel& sensor = camera.sensor;
  for (int row = 0; row < 3; ++row) {
    for (int variant = 0; variant < 4; ++variant) {
      const GLuint program = programs[row][variant];
      if (program == 0) continue;
      const bool sphere = row == 1;
      UniformMatrix4(program, "u_sensor_T_world", sensor_T_world.matrix());
      Uniform3(program, "u_eye_sensor", rays.eye_sensor);
      Uniform1f(program, "u_warp_radius", rays.warp_radius);
      Uniform1f(program, "u_near", kNear);
      Uniform3(program, "u_eye_world", eye_world);
      Uniform1f(program, "u_ambient", illumination.ambient);
      for (int i = 0; i < lights; ++i) {
        const auto& light = illumination.directional[static_cast<std::size_t>(i)];
        const Eigen::Vector3f towards = -light.direction_world.normalized();
        const std::string name = "u_lights[" + std::to_string(i) + "]";
        glProgramUniform4f(program, glGetUniformLocation(program, name.c_str()), towards.x(),
                           towards.y(), towards.z(), light.intensity);
        if (options.shadows) {
          const std::string spread = "u_light_spread[" + std::to_string(i) + "]";
          Uniform1f(program, spread.c_str(),
                    std::tan(light.angular_radius_deg * core::kDegToRad));
        }
      }
      if (options.shadows) {
        const auto bodies = static_cast<GLsizei>(occluders.bodies.size() / 4);
        Uniform1i(program, "u_body_count", bodies);
        if (bodies > 0) {
          glProgramUniform4fv(program, glGetUniformLocation(program, "u_bodies"), bodies, occluders.bodies.data());
          glProgramUniform2iv(program, glGetUniformLocation(program, "u_body_parts"), bodies, occluders.ranges.data());
          glProgramUniform4fv(program, glGetUniformLocation(program, "u_occluders"),
                              static_cast<GLsizei>(occluders.parts.size() / 4), occluders.parts.data());
        }
      }
      Uniform1f(program, "u_gain", std::exp2(sensor.exposure_ev + frame_ae_ev));
      Uniform1i(program, "u_shade_noise", 5);
      if (sphere) UniformMatrix4(program, "u_world_T_sensor", world_T_sensor.matrix());
      if (row == 2) {
        for (std::size_t k = 0; k < substrates.size(); ++k) {
          const std::string at = "[" + std::to_string(k) + "]";
          const Substrate& s = substrates[k];
          glProgramUniform4f(program, glGetUniformLocation(program, ("u_substrate" + at).c_str()),
                             s.colour.x(), s.colour.y(), s.colour.z(), s.variation);
          glProgramUniform1ui(program, glGetUniformLocation(program, ("u_substrate_id" + at).c_str()), s.id);
        }
      }
    }
  }
  return programs;
}

void Renderer::Impl::Submit(const std::vector<Draw>& draws, const ScenePrograms& programs,
                            const CameraRays& rays, bool ground_truth, GLuint target) {
  // The atlas first: creating it (the first frame) binds and unbinds textures on the active
  // unit, which took the shade noise off unit 5 when it was bound before (the first frame of
  // every renderer had no surface variation).
  Atlas& atlas = AtlasFor(rays);
  gl::BindTexture(5, shade_noise);
  glBindFramebuffer(GL_FRAMEBUFFER, target != 0      ? target
                                    : ground_truth ? atlas.ground_truth.get()
                                                   : atlas.colour_only.get());
  // Whole-framebuffer clears: llvmpipe clears whole tiles quickly, scissored clears slowly.
  glDisable(GL_SCISSOR_TEST);
  const GLfloat black[4] = {0.0f, 0.0f, 0.0f, 1.0f};
  const GLuint none[4] = {0, 0, 0, 0};
  const GLfloat far[4] = {std::numeric_limits<float>::infinity(), 0.0f, 0.0f, 0.0f};
  const GLfloat depth_far = 0.0f;
  glClearBufferfv(GL_COLOR, 0, black);
  if (ground_truth) {
    glClearBufferuiv(GL_COLOR, 1, none);
    glClearBufferfv(GL_COLOR, 2, far);
  }
  glClearBufferfv(GL_DEPTH, 0, &depth_far);
  glEnable(GL_SCISSOR_TEST);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glBindVertexArray(scene_vao.get());
  std::size_t next = 0;
  for (std::size_t f = 0; f < rays.environment.faces.size(); ++f) {
    const detail::TexelRect& use = rays.face_use[f];
    if (use.empty()) continue;
    const detail::Face& face = rays.environment.faces[f];
    glViewport(face.x0, face.y0, face.width, face.height);
    glScissor(use.x0, use.y0, use.x1 - use.x0, use.y1 - use.y0);
    for (const auto& row : programs) {
      for (const GLuint program : row) {
        if (program == 0) continue;
        UniformMatrix3(program, "u_face_T_sensor", face.face_T_sensor);
        glProgramUniform4f(program, glGetUniformLocation(program, "u_frustum"), float(face.left),
                           float(face.right), float(face.bottom), float(face.top));
        glProgramUniform2f(program, glGetUniformLocation(program, "u_texel_step"),
                           static_cast<float>((face.right - face.left) / face.width),
                           static_cast<float>((face.top - face.bottom) / face.height));
      }
    }
    for (; next < draws.size() && draws[next].face == f; ++next) {
      const Draw& draw = draws[next];
      const bool sphere = draw.kind == DrawKind::kSphere;
      const GLuint program = programs[ProgramRow(draw.kind)][draw.variant];
      glUseProgram(program);
      if (!sphere) Uniform1i(program, "u_kind", static_cast<int>(draw.kind));
      if (draw.cull_back) {
        glEnable(GL_CULL_FACE);
      } else {
        glDisable(GL_CULL_FACE);
      }
      const detail::MeshRange& range = meshes.Range(draw.mesh);
      timings.triangles += std::size_t(range.index_count / 3) * draw.count;
      ++timings.draws;
      glDrawElementsInstancedBaseVertexBaseInstance(
          GL_TRIANGLES, static_cast<GLsizei>(range.index_count), GL_UNSIGNED_INT,
          reinterpret_cast<const void*>(std::uintptr_t(range.first_index) * sizeof(std::uint32_t)),
          static_cast<GLsizei>(draw.count), range.base_vertex, draw.first);
    }
  }
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_DEPTH_TEST);
}

Renderer::Renderer(const scene::Scene& scene, const RenderOptions& options)
    : impl_(std::make_unique<Impl>(scene, options)) {}

Renderer::~Renderer() {
  if (impl_) impl_->context.MakeCurrent();
}

const IdLegend& Renderer::legend() const { return impl_->legend; }
const RenderOptions& Renderer::options() const { return impl_->options; }
const RenderTimings& Renderer::last_timings() const { return impl_->timings; }
std::string Renderer::gl_renderer() const { return impl_->context.renderer(); }
std::string Renderer::gl_version() const { return impl_->context.version(); }

int Renderer::face_size(std::size_t camera) const {
  if (camera >= impl_->cameras.size()) throw std::invalid_argument("no such camera");
  impl_->context.MakeCurrent();
  return impl_->State(camera).rays.environment.face_size;
}

double Renderer::auto_exposure_ev(std::size_t camera) const {
  if (camera >= impl_->cameras.size()) throw std::invalid_argument("no such camera");
  const Impl& owner = impl_->second && camera % 2 == 1 ? *impl_->second->impl : *impl_;
  const auto& state = owner.camera_states[camera];
  return state && owner.cameras[camera].sensor.auto_exposure ? state->ae_ev : 0.0;
}

std::vector<std::pair<int, int>> Renderer::face_sizes(std::size_t camera) const {
  if (camera >= impl_->cameras.size()) throw std::invalid_argument("no such camera");
  impl_->context.MakeCurrent();
  std::vector<std::pair<int, int>> sizes;
  for (const auto& face : impl_->State(camera).rays.environment.faces) {
    sizes.emplace_back(face.width, face.height);
  }
  return sizes;
}

std::vector<std::string> Renderer::face_names(std::size_t camera) const {
  if (camera >= impl_->cameras.size()) throw std::invalid_argument("no such camera");
  impl_->context.MakeCurrent();
  static const char* const kCube[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  const detail::Environment& env = impl_->State(camera).rays.environment;
  std::vector<std::string> names;
  std::map<int, int> bands, seen;
  for (const auto& face : env.faces) ++bands[face.cube_face];
  for (const auto& face : env.faces) {
    if (!env.cube || face.cube_face < 0) {
      names.emplace_back("frustum");
      continue;
    }
    std::string name = kCube[face.cube_face];
    if (bands[face.cube_face] > 1) name += "/" + std::to_string(++seen[face.cube_face]);
    names.push_back(name);
  }
  return names;
}

void Renderer::Impl::MapPass(const CameraState& state, const optics::SensorModel& sensor,
                             const ImageTargets& image, bool ground_truth,
                             std::uint64_t frame_seed) {
  const bool linear = LinearImage(sensor);
  ClearImage(image, ground_truth, linear);
  MapDraw(state, sensor, ground_truth, linear, MapRows{}, frame_seed);
}

void Renderer::Impl::ClearImage(const ImageTargets& image, bool ground_truth, bool linear) {
  // Pixels without a ray are black, id 0, distance 0: cleared (whole-framebuffer clears are
  // fast), and the map pass runs only over the box of pixels that have one.
  glBindFramebuffer(GL_FRAMEBUFFER, image.map[ground_truth][linear].get());
  glDisable(GL_SCISSOR_TEST);
  const GLfloat black[4] = {0.0f, 0.0f, 0.0f, 1.0f};
  const GLuint none[4] = {0, 0, 0, 0};
  const GLfloat zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  glClearBufferfv(GL_COLOR, 0, black);
  if (ground_truth) {
    glClearBufferuiv(GL_COLOR, 1, none);
    glClearBufferfv(GL_COLOR, 2, zero);
  }
}

void Renderer::Impl::MapDraw(const CameraState& state, const optics::SensorModel& sensor,
                             bool ground_truth, bool linear_out, const MapRows& rows,
                             std::uint64_t frame_seed) {
  const CameraRays& rays = state.rays;
  const int w = rays.width;
  const int h = rays.height;
  const bool noise = sensor.noise_sigma > 0.0;
  std::string defines = "#define SAMPLES " + std::to_string(rays.samples) + "\n#define FACES " +
                        std::to_string(rays.environment.faces.size()) + "\n";
  if (options.bilinear) defines += "#define BILINEAR 1\n";
  if (rays.clamp_to_face) defines += "#define CLAMP_TO_FACE 1\n";
  if (ground_truth) defines += "#define GROUND_TRUTH 1\n";
  if (linear_out) defines += "#define LINEAR_OUT 1\n";
  if (sensor.vignetting > 0.0) defines += "#define VIGNETTING 1\n";
  if (noise && !linear_out) defines += "#define NOISE 1\n";
  if (rows.slices > 0) defines += "#define SHUTTER " + std::to_string(rows.slices) + "\n";
  if (rows.field >= 0) defines += "#define FIELD 1\n";
  const GLuint map = MapProgram(defines);
  Atlas& atlas = AtlasFor(rays);
  glViewport(0, 0, w, h);
  // The pass runs only over the box of pixels that have a ray, and the rows asked for.
  const detail::TexelRect& valid = rays.image_use;
  const int y0 = std::max(valid.y0, rows.row_begin);
  const int y1 = std::min(valid.y1, rows.row_end);
  glEnable(GL_SCISSOR_TEST);
  glScissor(valid.x0, y0, std::max(0, valid.x1 - valid.x0), std::max(0, y1 - y0));
  glUseProgram(map);
  glBindVertexArray(empty_vao.get());
  gl::BindTexture(0, atlas.colour);
  gl::BindTexture(1, atlas.id);
  gl::BindTexture(2, atlas.distance);
  gl::BindTexture(3, state.centre_rays);
  gl::BindTexture(4, state.jacobians);
  Uniform1i(map, "u_atlas_colour", 0);
  Uniform1i(map, "u_atlas_id", 1);
  Uniform1i(map, "u_atlas_distance", 2);
  Uniform1i(map, "u_centre_rays", 3);
  Uniform1i(map, "u_jacobians", 4);
  const detail::Environment& env = rays.environment;
  glProgramUniform2f(map, glGetUniformLocation(map, "u_atlas_size"), float(env.atlas_width),
                     float(env.atlas_height));
  for (std::size_t f = 0; f < env.faces.size(); ++f) {
    const detail::Face& face = env.faces[f];
    const std::string name = "u_face_rect[" + std::to_string(f) + "]";
    glProgramUniform4f(map, glGetUniformLocation(map, name.c_str()), float(face.x0),
                       float(face.y0), float(face.x0 + face.width), float(face.y0 + face.height));
  }
  Uniform1f(map, "u_vignetting", sensor.vignetting);
  glProgramUniform2f(map, glGetUniformLocation(map, "u_image_centre"), 0.5f * float(w - 1),
                     0.5f * float(h - 1));
  Uniform1f(map, "u_corner_radius", 0.5 * std::hypot(w - 1.0, h - 1.0));
  if (rows.slices > 0) {
    gl::BindTextureArray(6, atlas.slices);
    Uniform1i(map, "u_shutter", 6);
  }
  if (rows.field >= 0) Uniform1i(map, "u_field", rows.field);
  SetNoiseUniforms(map, FrameNoiseSigma(sensor), frame_seed);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDisable(GL_SCISSOR_TEST);
}

void Renderer::Impl::BlurPass(const optics::SensorModel& sensor, const ImageTargets& image,
                              const gl::Texture& source, std::uint64_t frame_seed) {
  const bool noise = sensor.noise_sigma > 0.0;
  const bool blur = sensor.blur_sigma > 0.0;
  int radius = 0;
  const std::vector<float> weights = BlurWeights(sensor.blur_sigma, &radius);
  // Horizontally from the linear image, then vertically into the 8-bit image (without a blur
  // only the second pass, from the linear image); the centre-ray table is still bound to unit
  // 3 by MapDraw (its masked pixels stay black).
  for (int pass = blur ? 0 : 1; pass < 2; ++pass) {
    const GLuint program =
        BlurProgram(pass == 0 ? "" : (noise ? "#define ENCODE 1\n#define NOISE 1\n"
                                            : "#define ENCODE 1\n"));
    glUseProgram(program);
    Uniform1i(program, "u_source", 0);
    Uniform1i(program, "u_centre_rays", 3);
    Uniform1i(program, "u_radius", radius);
    glProgramUniform1fv(program, glGetUniformLocation(program, "u_weights"),
                        static_cast<GLsizei>(weights.size()), weights.data());
    glProgramUniform2i(program, glGetUniformLocation(program, "u_direction"), pass == 0,
                       pass == 1);
    SetNoiseUniforms(program, FrameNoiseSigma(sensor), frame_seed);
    glBindFramebuffer(GL_FRAMEBUFFER, pass == 0 ? image.blur_h.get() : image.blur_v.get());
    gl::BindTexture(0, pass == 0 || !blur ? source : image.blur);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
}

void Renderer::Impl::FinishLinear(const optics::SensorModel& sensor, const ImageTargets& image,
                                  std::uint64_t frame_seed) {
  if (sensor.glare > 0.0) detail::AddVeilingGlare(sensor, image.linear.get(), image.map[0][1].get());  // glare.cpp
  if (sensor.bloom > 0.0) {
    // The light above saturation, blurred horizontally, then vertically and added to the image.
    int radius = 0;
    const std::vector<float> weights = BlurWeights(sensor.bloom_sigma_px, &radius);
    for (int pass = 0; pass < 2; ++pass) {
      const GLuint program = BlurProgram(pass == 0 ? "#define EXCESS 1\n" : "#define ADD_BASE 1\n");
      glUseProgram(program);
      Uniform1i(program, "u_source", 0);
      Uniform1i(program, "u_base", 1);
      Uniform1f(program, "u_strength", sensor.bloom);
      Uniform1i(program, "u_radius", radius);
      glProgramUniform1fv(program, glGetUniformLocation(program, "u_weights"),
                          static_cast<GLsizei>(weights.size()), weights.data());
      glProgramUniform2i(program, glGetUniformLocation(program, "u_direction"), pass == 0, pass == 1);
      glBindFramebuffer(GL_FRAMEBUFFER, pass == 0 ? image.bloom_h_fb.get() : image.bloomed_fb.get());
      gl::BindTexture(0, pass == 0 ? image.linear : image.bloom_h);
      gl::BindTexture(1, image.linear);
      glDrawArrays(GL_TRIANGLES, 0, 3);
    }
  }
  BlurPass(sensor, image, sensor.bloom > 0.0 ? image.bloomed : image.linear, frame_seed);
}

void Renderer::Impl::ReadBack(const ImageTargets& image, int w, int h, bool blurred,
                              bool ground_truth, const OutputSelection& selection,
                              RenderOutputs* outputs) {
  // Rows come out in image order: the passes write image row v to framebuffer row v.
  if (selection.colour) {
    bgra.create(h, w, CV_8UC4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER,
                      blurred ? image.blur_v.get() : image.map[ground_truth][0].get());
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    // In the target's own layout (RGBA8): Mesa copies it as it is, where GL_BGRA took a
    // conversion pass on llvmpipe (a blit into a temporary texture); OpenCV swaps the channels.
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bgra.data);
    cv::cvtColor(bgra, outputs->colour, cv::COLOR_RGBA2BGR);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, image.map[1][0].get());
  if (selection.ids) {
    outputs->ids.create(h, w, CV_16UC1);
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_SHORT, outputs->ids.data);
  }
  if (selection.distance) {
    outputs->distance.create(h, w, CV_32FC1);
    glReadBuffer(GL_COLOR_ATTACHMENT2);
    glReadPixels(0, 0, w, h, GL_RED, GL_FLOAT, outputs->distance.data);
  }
  gl::CheckErrors("render");
}

namespace {

void CheckCameraIndex(std::size_t camera_index, std::size_t cameras) {
  if (camera_index >= cameras) {
    throw std::invalid_argument("camera index " + std::to_string(camera_index) +
                                " out of range (the scene has " + std::to_string(cameras) + ")");
  }
}

}  // namespace

void Renderer::SetCameraMount(std::size_t camera_index, const Eigen::Isometry3d& parent_T_sensor) {
  Impl& m = *impl_;
  CheckCameraIndex(camera_index, m.cameras.size());
  m.cameras[camera_index].parent_T_sensor = parent_T_sensor;
  if (m.second) m.second->impl->cameras[camera_index].parent_T_sensor = parent_T_sensor;
}

void Renderer::Impl::OnOwner(std::size_t camera, const std::function<void(Impl&)>& job) {
  if (!second || camera % 2 == 0) {
    job(*this);
    return;
  }
  second->Start(job);
  second->Wait();
  timings = second->impl->timings;
}

void Renderer::Impl::MakeSecondLane() {
  if (second) return;
  second = std::make_unique<Lane>(source_scene, options);
  // The odd cameras' auto-exposure continues on the lane, and so do their mounts.
  std::vector<std::pair<std::size_t, double>> exposure;
  for (std::size_t c = 1; c < cameras.size(); c += 2) {
    if (camera_states[c] && cameras[c].sensor.auto_exposure) exposure.emplace_back(c, camera_states[c]->ae_ev);
  }
  second->Start([this, &exposure](Impl& lane) {
    lane.cameras = cameras;
    for (const auto& [c, ev] : exposure) {
      lane.context.MakeCurrent();
      lane.State(c).ae_ev = ev;
    }
  });
  second->Wait();
}

void Renderer::Render(std::size_t camera_index, const std::vector<Eigen::Isometry3d>& world_T_bodies,
                      RenderOutputs* outputs, const OutputSelection& selection,
                      std::uint64_t frame) {
  Impl& m = *impl_;
  CheckCameraIndex(camera_index, m.cameras.size());
  if (!world_T_bodies.empty() && world_T_bodies.size() != m.body_poses.size()) {
    throw std::invalid_argument("expected " + std::to_string(m.body_poses.size()) +
                                " body poses, got " + std::to_string(world_T_bodies.size()));
  }
  const std::vector<Eigen::Isometry3d>& poses = world_T_bodies.empty() ? m.body_poses
                                                                       : world_T_bodies;
  m.OnOwner(camera_index, [&](Impl& owner) {
    owner.RenderFrame(camera_index, owner.MakeTick(poses), poses, outputs, selection, frame);
  });
}

void Renderer::Impl::RenderFrame(std::size_t camera_index, const Tick& tick,
                                 const std::vector<Eigen::Isometry3d>& poses, RenderOutputs* outputs,
                                 const OutputSelection& selection, std::uint64_t frame) {
  Impl& m = *this;
  const auto t0 = Clock::now();
  m.context.MakeCurrent();
  m.timings.triangles = 0;
  m.timings.draws = 0;
  const scene::SceneCamera& camera = m.cameras[camera_index];
  const int body = m.camera_body[camera_index];
  const Eigen::Isometry3d world_T_sensor =
      body < 0 ? camera.parent_T_sensor : poses[static_cast<std::size_t>(body)] *
                                              camera.parent_T_sensor;
  CameraState& state = m.State(camera_index);
  const CameraRays& rays = state.rays;
  ImageTargets& image = m.TargetsFor(rays.width, rays.height);
  m.frame_ae_ev = camera.sensor.auto_exposure ? state.ae_ev : 0.0;

  // The environment: the scene rasterised into the atlas.
  const bool ground_truth = selection.ids || selection.distance;
  m.DrawScene(state, camera, world_T_sensor, tick, body, ground_truth);
  const auto t1 = Clock::now();
  if (m.options.profile) glFinish();
  const auto t2 = Clock::now();

  // The camera image: rays into the atlas, sensor model.
  const std::uint64_t seed = core::SplitMix64(m.options.noise_seed ^ core::SplitMix64(camera_index));
  const std::uint64_t frame_seed = core::SplitMix64(seed ^ frame);
  m.MapPass(state, camera.sensor, image, ground_truth, frame_seed);
  const bool linear = LinearImage(camera.sensor);
  if (linear) m.FinishLinear(camera.sensor, image, frame_seed);
  if (m.options.profile) glFinish();
  const auto t4 = Clock::now();

  m.ReadBack(image, rays.width, rays.height, linear, ground_truth, selection, outputs);
  if (camera.sensor.auto_exposure && selection.colour) m.MeterExposure(state, camera.sensor, outputs->colour);
  // The colour-filter array and JPEG act on the 8-bit image (sensor_post.h).
  if (selection.colour && HasPostEffects(camera.sensor)) ApplyPostEffects(camera.sensor, &outputs->colour);
  const auto t5 = Clock::now();
  m.timings.prepare = Ms(t0, t1);
  m.timings.rasterise = Ms(t1, t2);
  m.timings.map = Ms(t2, t4);
  m.timings.readback = Ms(t4, t5);
  m.timings.total = Ms(t0, t5);
}

void Renderer::RenderBatch(const std::vector<BatchItem>& items, const BodyPosesAt& poses_at,
                           const OutputSelection& selection) {
  Impl& m = *impl_;
  for (std::size_t i = 0; i < items.size(); ++i) {
    CheckCameraIndex(items[i].camera, m.cameras.size());
    if (items[i].outputs == nullptr) throw std::invalid_argument("batch item " + std::to_string(i) + ": no outputs");
    for (std::size_t k = 0; k < i; ++k) {
      if (items[k].outputs == items[i].outputs) {
        throw std::invalid_argument("batch items " + std::to_string(k) + " and " + std::to_string(i) +
                                    " share their outputs");
      }
    }
  }
  const auto t0 = Clock::now();
  std::vector<Eigen::Isometry3d> poses = m.body_poses;
  poses_at(0.0, &poses);
  if (poses.size() != m.body_poses.size()) {
    throw std::invalid_argument("the batch's poses: expected " + std::to_string(m.body_poses.size()) +
                                " body poses, got " + std::to_string(poses.size()));
  }
  const auto sharp = [&m](const BatchItem& item) { return !m.cameras[item.camera].sensor.temporal(); };
  bool even = false, odd = false;
  for (const BatchItem& item : items) {
    if (!sharp(item)) continue;
    (item.camera % 2 == 0 ? even : odd) = true;
  }
  if (even && odd) m.MakeSecondLane();
  // The instant's poses and shadow casters once, for both lanes (each only reads them).
  const Tick tick = m.MakeTick(poses);
  std::size_t triangles = 0, draws = 0;
  const auto run = [&](Impl& lane, int parity, std::size_t* lane_triangles, std::size_t* lane_draws) {
    for (const BatchItem& item : items) {
      if (!sharp(item) || (parity >= 0 && static_cast<int>(item.camera % 2) != parity)) continue;
      lane.RenderFrame(item.camera, tick, poses, item.outputs, selection, item.frame);
      *lane_triangles += lane.timings.triangles;
      *lane_draws += lane.timings.draws;
    }
  };
  std::size_t odd_triangles = 0, odd_draws = 0;
  if (m.second && odd) {
    m.second->Start([&](Impl& lane) { run(lane, 1, &odd_triangles, &odd_draws); });
    std::exception_ptr failure;
    try {
      run(m, 0, &triangles, &draws);
    } catch (...) {
      failure = std::current_exception();
    }
    m.second->Wait();  // before anything the lane reads goes out of scope
    if (failure) std::rethrow_exception(failure);
  } else {
    run(m, -1, &triangles, &draws);
  }
  // Cameras with a shutter: their sub-frames' own poses, one camera after another.
  for (const BatchItem& item : items) {
    if (sharp(item)) continue;
    m.OnOwner(item.camera, [&](Impl& owner) {
      owner.RenderExposureFrame(item.camera, poses_at, item.outputs, selection, item.frame);
      triangles += owner.timings.triangles;
      draws += owner.timings.draws;
    });
  }
  m.timings = RenderTimings{};
  m.timings.total = Ms(t0, Clock::now());
  m.timings.triangles = triangles + odd_triangles;
  m.timings.draws = draws + odd_draws;
}

void Renderer::Impl::MeterExposure(CameraState& state, const optics::SensorModel& sensor,
                                   const cv::Mat& colour) {
  // Linear light of each 8-bit sRGB level, and the mean luminance (Rec. 709) over the pixels
  // that have a ray.
  static const std::array<double, 256> kLinear = [] {
    std::array<double, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const double c = i / 255.0;
      t[static_cast<std::size_t>(i)] = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
    }
    return t;
  }();
  double sum = 0.0;
  std::size_t n = 0;
  for (int v = 0; v < colour.rows; ++v) {
    const cv::Vec3b* row = colour.ptr<cv::Vec3b>(v);
    const std::uint8_t* mask = state.has_ray.ptr<std::uint8_t>(v);
    for (int u = 0; u < colour.cols; ++u) {
      if (mask[u] == 0) continue;
      sum += 0.0722 * kLinear[row[u][0]] + 0.7152 * kLinear[row[u][1]] + 0.2126 * kLinear[row[u][2]];
      ++n;
    }
  }
  const double level = sensor.ae_target_level / 255.0;
  const double target = level <= 0.04045 ? level / 12.92 : std::pow((level + 0.055) / 1.055, 2.4);
  const double mean = n > 0 ? sum / static_cast<double>(n) : 0.0;
  // A black image (nothing lit) asks for the most gain; the error is in stops.
  const double error = mean > 1e-6 ? std::log2(target / mean) : sensor.ae_max_ev;
  state.ae_ev = std::clamp(state.ae_ev + sensor.ae_speed * error, -sensor.ae_max_ev, sensor.ae_max_ev);
}

void Renderer::Impl::RenderShutter(std::size_t camera_index, const Renderer::BodyPosesAt& poses_at,
                                   bool ground_truth, std::uint64_t frame_seed) {
  const scene::SceneCamera& camera = cameras[camera_index];
  const int body = camera_body[camera_index];
  CameraState& state = State(camera_index);
  const CameraRays& rays = state.rays;
  ImageTargets& image = TargetsFor(rays.width, rays.height);
  const std::vector<ShutterRows> groups =
      MakeShutterSchedule(camera.sensor, rays.height, options.motion_samples, options.rolling_bands);
  Atlas& atlas = AtlasFor(rays);
  SliceTargets(atlas, rays, static_cast<int>(groups.front().ages_s.size()));
  std::vector<Eigen::Isometry3d> poses;
  const auto draw_at = [&](double age_s, bool truth, GLuint target) {
    poses = body_poses;
    poses_at(age_s, &poses);
    if (poses.size() != body_poses.size()) {
      throw std::invalid_argument("the shutter's poses: expected " + std::to_string(body_poses.size()) +
                                  " body poses, got " + std::to_string(poses.size()));
    }
    const Eigen::Isometry3d world_T_sensor =
        body < 0 ? camera.parent_T_sensor : poses[static_cast<std::size_t>(body)] * camera.parent_T_sensor;
    DrawScene(state, camera, world_T_sensor, MakeTick(poses), body, truth, target);
  };
  // The image's targets cleared once (pixels without a ray stay black, id 0, distance 0); then
  // each row group: its ids and distance at the end of its exposure (when asked), then its
  // colour from its time slices, over its rows only.
  const bool linear = LinearImage(camera.sensor);
  ClearImage(image, ground_truth, linear);
  for (const ShutterRows& g : groups) {
    if (ground_truth) {
      draw_at(g.end_age_s, true, 0);
      glBindFramebuffer(GL_FRAMEBUFFER, image.map[1][linear].get());
      MapDraw(state, camera.sensor, true, linear, MapRows{g.row_begin, g.row_end, g.field, 0}, frame_seed);
    }
    for (std::size_t k = 0; k < g.ages_s.size(); ++k) draw_at(g.ages_s[k], false, atlas.slice_targets[k].get());
    glBindFramebuffer(GL_FRAMEBUFFER, image.map[0][linear].get());
    MapDraw(state, camera.sensor, false, linear,
            MapRows{g.row_begin, g.row_end, g.field, static_cast<int>(g.ages_s.size())}, frame_seed);
  }
  if (linear) FinishLinear(camera.sensor, image, frame_seed);
}

void Renderer::RenderExposure(std::size_t camera_index, const BodyPosesAt& poses_at,
                              RenderOutputs* outputs, const OutputSelection& selection,
                              std::uint64_t frame) {
  Impl& m = *impl_;
  CheckCameraIndex(camera_index, m.cameras.size());
  m.OnOwner(camera_index, [&](Impl& owner) {
    owner.RenderExposureFrame(camera_index, poses_at, outputs, selection, frame);
  });
}

void Renderer::Impl::RenderExposureFrame(std::size_t camera_index, const BodyPosesAt& poses_at,
                                         RenderOutputs* outputs, const OutputSelection& selection,
                                         std::uint64_t frame) {
  Impl& m = *this;
  const scene::SceneCamera& camera = m.cameras[camera_index];
  if (!camera.sensor.temporal()) {
    std::vector<Eigen::Isometry3d> poses = m.body_poses;
    poses_at(0.0, &poses);
    if (poses.size() != m.body_poses.size()) {
      throw std::invalid_argument("expected " + std::to_string(m.body_poses.size()) +
                                  " body poses, got " + std::to_string(poses.size()));
    }
    m.RenderFrame(camera_index, m.MakeTick(poses), poses, outputs, selection, frame);
    return;
  }
  const auto t0 = Clock::now();
  m.context.MakeCurrent();
  m.timings.triangles = 0;
  m.timings.draws = 0;
  const std::uint64_t seed = core::SplitMix64(m.options.noise_seed ^ core::SplitMix64(camera_index));
  const std::uint64_t frame_seed = core::SplitMix64(seed ^ frame);
  const bool ground_truth = selection.ids || selection.distance;
  m.frame_ae_ev = camera.sensor.auto_exposure ? m.State(camera_index).ae_ev : 0.0;
  m.RenderShutter(camera_index, poses_at, ground_truth, frame_seed);
  if (m.options.profile) glFinish();
  const auto t1 = Clock::now();
  const CameraRays& rays = m.State(camera_index).rays;
  m.ReadBack(m.TargetsFor(rays.width, rays.height), rays.width, rays.height,
             LinearImage(camera.sensor), ground_truth, selection, outputs);
  if (camera.sensor.auto_exposure && selection.colour) {
    m.MeterExposure(m.State(camera_index), camera.sensor, outputs->colour);
  }
  if (selection.colour && HasPostEffects(camera.sensor)) ApplyPostEffects(camera.sensor, &outputs->colour);
  const auto t2 = Clock::now();
  // Preparation, rasterisation and mapping interleave over the sub-frames: one figure for them.
  m.timings.prepare = 0.0;
  m.timings.rasterise = 0.0;
  m.timings.map = Ms(t0, t1);
  m.timings.readback = Ms(t1, t2);
  m.timings.total = Ms(t0, t2);
}

}  // namespace omnisim::render
