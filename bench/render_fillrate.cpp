// build/omnisim-render-fillrate: llvmpipe's raw fill rate on this machine at the sizes one
// camera frame fills, and the renderer's distance from it (docs/benchmarks.md, "The fill rate").
//
// A frame of the renderer fills the camera's cube faces (the environment: Renderer::face_sizes,
// guard bands included, each face at its own size in one target, as the atlas is drawn) and then
// the camera's image (the map pass). This program fills exactly those sizes with a trivial
// full-screen shader (a constant colour: the rasteriser's and the tile store's cost alone) and
// with one bilinear lookup per pixel (a texture at the face's size), `--frames` times, then
// renders the same number of the benchmark's frames (bench_scene.h, the default quality), and
// prints the wall time of each per frame. Under callgrind (valgrind's header found at build
// time) each of the three phases is dumped on its own (`frames-trivial`, `frames-lookup`,
// `frames-render`), so that their instructions can be compared whatever the machine's load:
//
//   valgrind --tool=callgrind --callgrind-out-file=cg.out ./build/omnisim-render-fillrate --frames 20
//   grep ^summary cg.out.*     # parts 1, 2, 3: trivial, lookup, render
//
//   omnisim-render-fillrate [--camera hyperbolic|fisheye|conical|perspective] [--width 640]
//                           [--frames 100]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <exception>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define OMNISIM_CALLGRIND 1
#endif

#include "bench_scene.h"
#include "gl_context.h"
#include "omnisim/render/renderer.h"
#include "shaders.h"

namespace {

using namespace omnisim;
using Clock = std::chrono::steady_clock;

[[noreturn]] void Usage(const std::string& error) {
  std::fprintf(stderr,
               "omnisim-render-fillrate: %s\n"
               "usage: omnisim-render-fillrate [--camera hyperbolic|fisheye|conical|perspective] "
               "[--width W] [--frames N]\n",
               error.c_str());
  std::exit(2);
}

int IntValue(const std::string& flag, const std::string& text, int lo, int hi) {
  const std::optional<int> value = bench::IntInRange(text, lo, hi);
  if (!value) Usage(flag + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + text + "'");
  return *value;
}

constexpr const char* kTrivial = R"(#version 450 core
layout(location = 0) out vec4 o_colour;
void main() { o_colour = vec4(0.5, 0.25, 0.125, 1.0); }
)";
constexpr const char* kLookup = R"(#version 450 core
uniform sampler2D u_source;
uniform vec2 u_size;
layout(location = 0) out vec4 o_colour;
void main() { o_colour = textureLod(u_source, (gl_FragCoord.xy * 0.999 + 0.3) / u_size, 0.0); }
)";

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

}  // namespace

int main(int argc, char** argv) {
  bench::Model model = bench::kHyperbolic;
  int width = 640;
  int frames = 100;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) Usage(flag + " needs a value");
      return argv[++i];
    };
    if (flag == "--camera") {
      const std::optional<bench::Model> named = bench::ModelFromName(value());
      if (!named) Usage("--camera: unknown model");
      model = *named;
    } else if (flag == "--width") {
      width = IntValue(flag, value(), 16, 4096);
    } else if (flag == "--frames") {
      frames = IntValue(flag, value(), 1, 1000000);
    } else {
      Usage("unknown argument '" + flag + "'");
    }
  }
  try {
    const scene::Scene scene = bench::BenchScene(model, width);
    render::Renderer renderer(scene);
    render::RenderOutputs out;
    render::OutputSelection colour_only;
    colour_only.ids = colour_only.distance = false;
    renderer.Render(0, {}, &out, colour_only);  // the ray table, the face sizes
    std::vector<std::pair<int, int>> faces;
    long long face_texels = 0;
    int max_w = 1, max_h = 1;
    for (const auto& [w, h] : renderer.face_sizes(0)) {
      if (w == 0 || h == 0) continue;
      faces.emplace_back(w, h);
      face_texels += static_cast<long long>(w) * h;
      max_w = std::max(max_w, w);
      max_h = std::max(max_h, h);
    }
    const int image_w = out.colour.cols, image_h = out.colour.rows;
    const long long texels = face_texels + static_cast<long long>(image_w) * image_h;

    // The fills: a target as large as the largest face (each face drawn at its own viewport,
    // as the atlas is, with no flush between them), then the image's.
    render::gl::Context context;
    context.MakeCurrent();
    const render::gl::Texture atlas = render::gl::MakeTexture2D(GL_RGBA8, max_w, max_h);
    const render::gl::Framebuffer atlas_fb = render::gl::MakeFramebuffer({atlas.get()});
    const render::gl::Texture image = render::gl::MakeTexture2D(GL_RGBA8, image_w, image_h);
    const render::gl::Framebuffer image_fb = render::gl::MakeFramebuffer({image.get()});
    std::vector<std::uint8_t> pattern(static_cast<std::size_t>(4) * max_w * max_h);
    for (std::size_t k = 0; k < pattern.size(); ++k) pattern[k] = static_cast<std::uint8_t>((k * 2654435761u) >> 24);
    const render::gl::Texture source = render::gl::MakeTexture2D(GL_RGBA8, max_w, max_h);
    render::gl::Upload(source, max_w, max_h, GL_RGBA, GL_UNSIGNED_BYTE, pattern.data());
    render::gl::SetFilter(source, GL_LINEAR);
    const render::gl::Program trivial = render::gl::MakeProgram(render::detail::FullScreenVertexShader(), kTrivial);
    const render::gl::Program lookup = render::gl::MakeProgram(render::detail::FullScreenVertexShader(), kLookup);
    GLuint vao = 0;
    glGenVertexArrays(1, &vao);
    const render::gl::VertexArray empty(vao);
    glBindVertexArray(vao);
    render::gl::BindTexture(0, source);
    glProgramUniform1i(lookup.get(), glGetUniformLocation(lookup.get(), "u_source"), 0);
    glProgramUniform2f(lookup.get(), glGetUniformLocation(lookup.get(), "u_size"), float(max_w), float(max_h));
    std::vector<std::uint8_t> readback(static_cast<std::size_t>(4) * image_w * image_h);
    const auto fill_frame = [&](GLuint program) {
      context.MakeCurrent();  // the renderer has a context of its own
      glBindVertexArray(vao);
      render::gl::BindTexture(0, source);
      glUseProgram(program);
      glBindFramebuffer(GL_FRAMEBUFFER, atlas_fb.get());
      for (const auto& [w, h] : faces) {
        glViewport(0, 0, w, h);
        glDrawArrays(GL_TRIANGLES, 0, 3);
      }
      glBindFramebuffer(GL_FRAMEBUFFER, image_fb.get());
      glViewport(0, 0, image_w, image_h);
      glDrawArrays(GL_TRIANGLES, 0, 3);
      glReadPixels(0, 0, image_w, image_h, GL_BGRA, GL_UNSIGNED_BYTE, readback.data());  // waits
    };
    for (int k = 0; k < 5; ++k) fill_frame(trivial.get());  // warm-up: the shaders' variants
    for (int k = 0; k < 5; ++k) fill_frame(lookup.get());
    render::gl::CheckErrors("fill-rate set-up");

    const auto run = [&](const char* part, const auto& one_frame) {
#ifdef OMNISIM_CALLGRIND
      CALLGRIND_ZERO_STATS;
#endif
      const auto t0 = Clock::now();
      for (int k = 0; k < frames; ++k) one_frame(k);
      const double ms = Ms(t0, Clock::now()) / frames;
#ifdef OMNISIM_CALLGRIND
      CALLGRIND_DUMP_STATS_AT(part);
#endif
      (void)part;
      return ms;
    };
    const double trivial_ms = run("frames-trivial", [&](int) { fill_frame(trivial.get()); });
    const double lookup_ms = run("frames-lookup", [&](int) { fill_frame(lookup.get()); });
    for (int k = 0; k < 5; ++k) renderer.Render(0, bench::MovedBodies(scene, k), &out, colour_only);
    const double render_ms = run("frames-render", [&](int k) {
      renderer.Render(0, bench::MovedBodies(scene, k), &out, colour_only, static_cast<std::uint64_t>(k));
    });
    render::gl::CheckErrors("fill-rate");

    std::printf("%s\n", renderer.gl_renderer().c_str());
    std::printf("a frame fills %zu faces (%lld texels, guard bands included) and the %dx%d image: %lld texels\n",
                faces.size(), face_texels, image_w, image_h, texels);
    const auto line = [&](const char* what, double ms) {
      std::printf("%-34s %8.3f ms a frame  %8.1f Mtexel/s  %7.1f fps\n", what, ms,
                  static_cast<double>(texels) / (ms * 1e3), 1e3 / ms);
    };
    line("trivial shader (constant colour)", trivial_ms);
    line("one bilinear lookup a texel", lookup_ms);
    line("the renderer (default quality)", render_ms);
    std::printf("the renderer / trivial fill: %.2f, / one lookup: %.2f\n", render_ms / trivial_ms,
                render_ms / lookup_ms);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "omnisim-render-fillrate: %s\n", e.what());
    return 1;
  }
  return 0;
}
