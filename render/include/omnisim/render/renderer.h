// The off-screen renderer: what a scene's cameras see, with per-pixel ground truth.
//
// One OpenGL 4.5 core context (OSMesa; llvmpipe on a CPU) per Renderer. Per camera and frame
// the scene is rasterised from the camera's viewpoint into a cube map (colour, object id and
// distance; the perspective camera: its own frustum), then a full-screen pass on the GL side
// maps every pixel's rays, precomputed once per camera from optics::Camera::Unproject, into it:
// s x s rays per pixel averaged for the colour, the pixel-centre ray for id and distance. The
// conical mirror has no single viewpoint, but one per azimuth: the renderer warps the world so
// that they coincide and renders it like a central camera (docs/rendering.md). Then the camera
// file's sensor model: exposure,
// vignetting, blur, noise, 8-bit quantisation. docs/rendering.md describes the pipeline.
//
// Conventions of the outputs (docs/rendering.md):
//   colour   CV_8UC3, BGR, gamma-encoded (sRGB curve) 8-bit, width x height of the camera;
//   ids      CV_16UC1, the legend's id of the object seen through the pixel centre; 0 = none;
//   distance CV_32FC1, metres along the pixel-centre ray from its origin (Unproject's origin:
//            the viewpoint, or the mirror point of the conical camera) to the surface;
//            0 where the camera has no ray (masked pixels), +inf where the ray hits nothing.
// Masked pixels (Unproject gives nullopt at the pixel centre) are black, id 0, distance 0.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "omnisim/core/param_error.h"
#include "omnisim/render/id_legend.h"
#include "omnisim/scene/scene.h"

namespace omnisim::render {

struct RenderOptions {
  int supersampling = 2;          // s: colour = mean of s x s rays per pixel, in [1, 4]
  double texels_per_pixel = 1.0;  // cube resolution: texels per pixel pitch, along each axis of
                                  // each face, where the face's finest 5 % of pixels look
  int face_size = 0;              // square cube faces of this many texels instead; 0 = from the
                                  // above
  int face_bands = 3;             // at most this many bands of rows per cube face, each with the
                                  // texel density its own pixels need, in [1, 8]; 1 = whole
                                  // faces; central cameras only (docs/rendering.md)
  bool bilinear = true;           // colour rays interpolate between cube texels
  // Conical mirror: render with the exact per-azimuth viewpoints (true) or look every ray up
  // from the apex as if the camera were central (false; wrong for near objects, for tests).
  bool conical_correction = true;
  // Paint on the world's floors (lines, rings): filtered over each cube texel's footprint
  // against the surfaces beside it (true), or rasterised as thin boxes and discs that break
  // into dashes far away (false; for tests and comparisons). docs/rendering.md, "Thin lines".
  bool paint_filter = true;
  // Shadows of the moving bodies (robots, the ball, people) on the floor from the world's
  // directional lights, with a penumbra from each light's angular_radius_deg (docs/rendering.md,
  // "Shadows"). Off: the floor is lit as if nothing stood on it.
  bool shadows = false;
  // Time slices per exposure for a camera whose sensor has an exposure time (motion blur,
  // render/shutter.h), in [1, 16]; 1: each row seen at one instant, its exposure's middle.
  int motion_samples = 4;
  // Bands of rows that share one read-out time under a rolling shutter, in [2, 64].
  int rolling_bands = 8;
  std::uint64_t noise_seed = 1;   // with the frame number, fixes the sensor noise
  bool profile = false;           // wait for the GL after each stage to time it (slower)

  // The first option out of range (its key and the rule), or nothing.
  std::optional<core::ParamError> Validate() const;
};

struct RenderOutputs {
  cv::Mat colour;    // CV_8UC3 BGR
  cv::Mat ids;       // CV_16UC1
  cv::Mat distance;  // CV_32FC1, metres
};

// Which outputs to read back (each costs a copy from the GL).
struct OutputSelection {
  bool colour = true;
  bool ids = true;
  bool distance = true;
};

// Wall-clock milliseconds of the stages of the last Render() (with RenderOptions::profile; else
// only `total` is meaningful, the GL working asynchronously).
struct RenderTimings {
  double prepare = 0.0;    // CPU: poses, culling, level of detail, instance upload
  double rasterise = 0.0;  // GL: the cube faces (or the perspective frustum)
  double map = 0.0;        // GL: rays into the cube, sensor model, 8-bit
  double readback = 0.0;   // GL -> cv::Mat
  double total = 0.0;
  std::size_t triangles = 0;  // submitted to the rasteriser, all faces together
  std::size_t draws = 0;      // instanced draw calls
};

// One camera's frame in a batch (Renderer::RenderBatch).
struct BatchItem {
  std::size_t camera = 0;            // index into Scene::cameras
  std::uint64_t frame = 0;           // numbers the frame for the sensor noise, as in Render
  RenderOutputs* outputs = nullptr;  // where its images go; one per item
};

class Renderer {
 public:
  // Copies the scene's world, bodies and cameras; builds the meshes and, per camera, its ray
  // table (the per-camera work happens here, once). Throws std::invalid_argument for invalid
  // options and std::runtime_error when no OpenGL 4.5 core context is available.
  explicit Renderer(const scene::Scene& scene, const RenderOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders scene camera `camera` (index into Scene::cameras) with the bodies at
  // `world_T_bodies` (one pose per Scene::bodies entry, in order; empty: the scene's poses).
  // `frame` numbers the frame for the sensor noise: the same scene, seed and frame give the
  // same bytes. Throws std::invalid_argument for a bad index or pose count.
  void Render(std::size_t camera, const std::vector<Eigen::Isometry3d>& world_T_bodies,
              RenderOutputs* outputs, const OutputSelection& selection = {},
              std::uint64_t frame = 0);
  // Where the bodies were `age_s` seconds before the frame's stamp: fills one pose per
  // Scene::bodies entry. Called with ages in [0, the camera's SensorModel::history_s()].
  using BodyPosesAt = std::function<void(double age_s, std::vector<Eigen::Isometry3d>* world_T_bodies)>;
  // Renders a frame stamped now through the camera's shutter (optics::Shutter, exposure_s):
  // the sub-frames of render/shutter.h, each with the bodies where `poses_at` says they were,
  // summed before the noise and the 8-bit encoding; the ids and distance of each row group are
  // those at the end of its exposure. A sensor without temporal effects renders exactly as
  // Render(camera, poses_at(0), ...) does.
  void RenderExposure(std::size_t camera, const BodyPosesAt& poses_at, RenderOutputs* outputs,
                      const OutputSelection& selection = {}, std::uint64_t frame = 0);

  // Renders the frames of several cameras at one instant (a tick of the closed loop): each item
  // exactly as RenderExposure(item.camera, poses_at, item.outputs, selection, item.frame) would,
  // the same bytes in any order, with what the cameras share done once: the bodies' poses
  // (poses_at(0)), every part's world pose and the shadow casters. Cameras of both parities in
  // one batch make a second lane (once): a GL context of its own on a thread of its own, which
  // from then on renders the odd-numbered cameras (in every call, so that each camera's
  // auto-exposure stays in one place), while the calling thread renders the even ones: both
  // cores work while one lane's llvmpipe threads wait for its CPU side. Cameras with a shutter
  // (SensorModel::temporal) are rendered after the others, one by one. Throws
  // std::invalid_argument for a bad index, a missing or shared outputs pointer or a bad pose
  // count.
  void RenderBatch(const std::vector<BatchItem>& items, const BodyPosesAt& poses_at,
                   const OutputSelection& selection = {});

  // Moves scene camera `camera` on its mount: from now on it is rendered at `parent_T_sensor`
  // (body_T_sensor for a mounted camera, world_T_sensor for a static one) instead of the
  // scene's. The ray tables are in the sensor frame and stay as they are, so this costs
  // nothing: a knocked camera mount, a camera on a pan-tilt unit. Throws std::invalid_argument
  // for a bad index.
  void SetCameraMount(std::size_t camera, const Eigen::Isometry3d& parent_T_sensor);

  // The auto-exposure's correction (stops, added to exposure_ev) that the camera's next frame
  // gets: 0 before its first frame and for a camera without auto_exposure.
  double auto_exposure_ev(std::size_t camera) const;
  const IdLegend& legend() const;
  const RenderOptions& options() const;
  const RenderTimings& last_timings() const;
  // The most texels across any cube face the renderer chose for a camera (each face is sized
  // along each of its axes for the pixels that look into it); 0 for the perspective camera.
  int face_size(std::size_t camera) const;
  // Texels across and up each face, guard band included: six cube faces (+x, -x, +y, -y, +z,
  // -z; 0 x 0 where the camera never looks), the bands of the cube faces that are split
  // (RenderOptions::face_bands), or the perspective camera's one frustum.
  std::vector<std::pair<int, int>> face_sizes(std::size_t camera) const;
  // The faces' names, in the order of face_sizes: "+x" .. "-z", "+x/1" .. for the bands of a
  // split cube face from the bottom up, or "frustum".
  std::vector<std::string> face_names(std::size_t camera) const;
  std::string gl_renderer() const;  // GL_RENDERER: "llvmpipe (LLVM ...)" on a CPU
  std::string gl_version() const;   // GL_VERSION

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omnisim::render
