#include "glare.h"

#include <algorithm>
#include <cmath>

#include "omnisim/core/math.h"

namespace omnisim::render::detail {

namespace {

constexpr int kBlock = 8;  // pixels per block side of the glare's coarse grid

// g1(k * kBlock) for k = 0..radius: the 1D normalised Gaussian (per pixel) at whole blocks.
std::vector<double> BlockKernel(double sigma_px, int* radius) {
  *radius = static_cast<int>(std::ceil(4.0 * sigma_px / kBlock));
  std::vector<double> g(static_cast<std::size_t>(*radius) + 1);
  const double norm = 1.0 / (std::sqrt(2.0 * core::kPi) * sigma_px);
  for (int k = 0; k <= *radius; ++k) {
    const double d = static_cast<double>(k) * kBlock;
    g[static_cast<std::size_t>(k)] = norm * std::exp(-0.5 * d * d / (sigma_px * sigma_px));
  }
  return g;
}

}  // namespace

std::vector<float> VeilingGlare(const std::vector<float>& rgba, int w, int h, double glare,
                                double glare_sigma_px) {
  const int cw = (w + kBlock - 1) / kBlock, ch = (h + kBlock - 1) / kBlock;
  // The light above saturation of each block, summed (an energy, not a mean).
  std::vector<double> source(static_cast<std::size_t>(cw) * ch * 3, 0.0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const float* p = &rgba[(static_cast<std::size_t>(v) * w + u) * 4];
      if (!(p[3] > 0.0f)) continue;
      double* s = &source[(static_cast<std::size_t>(v / kBlock) * cw + u / kBlock) * 3];
      for (int c = 0; c < 3; ++c) s[c] += static_cast<double>(p[3]) * p[c];
    }
  }
  // Block-centre to block-centre: rows, then columns (separable).
  int radius = 0;
  const std::vector<double> g = BlockKernel(glare_sigma_px, &radius);
  // One pass along an axis of `count` blocks; `at(j, i)` is the index of block i of line j.
  auto pass = [&](const std::vector<double>& in, int lines, int count, auto at) {
    std::vector<double> result(in.size(), 0.0);
    for (int j = 0; j < lines; ++j) {
      for (int i = 0; i < count; ++i) {
        for (int k = std::max(0, i - radius); k <= std::min(count - 1, i + radius); ++k) {
          const double wk = g[static_cast<std::size_t>(std::abs(k - i))];
          for (int c = 0; c < 3; ++c) result[at(j, i) * 3 + c] += wk * in[at(j, k) * 3 + c];
        }
      }
    }
    return result;
  };
  const std::vector<double> rows = pass(source, ch, cw, [cw](int j, int i) {
    return static_cast<std::size_t>(j) * cw + i;
  });
  const std::vector<double> blocks = pass(rows, cw, ch, [cw](int i, int j) {
    return static_cast<std::size_t>(j) * cw + i;
  });
  // Bilinear between block centres ((i + 0.5) kBlock - 0.5 in pixels), clamped at the edges.
  std::vector<float> out(static_cast<std::size_t>(w) * h * 3);
  auto at = [&](int i, int j, int c) {
    i = std::clamp(i, 0, cw - 1);
    j = std::clamp(j, 0, ch - 1);
    return blocks[(static_cast<std::size_t>(j) * cw + i) * 3 + c];
  };
  for (int v = 0; v < h; ++v) {
    const double y = (v + 0.5) / kBlock - 0.5;
    const int j0 = static_cast<int>(std::floor(y));
    const double fy = y - j0;
    for (int u = 0; u < w; ++u) {
      const double x = (u + 0.5) / kBlock - 0.5;
      const int i0 = static_cast<int>(std::floor(x));
      const double fx = x - i0;
      for (int c = 0; c < 3; ++c) {
        const double value = (1.0 - fy) * ((1.0 - fx) * at(i0, j0, c) + fx * at(i0 + 1, j0, c)) +
                             fy * ((1.0 - fx) * at(i0, j0 + 1, c) + fx * at(i0 + 1, j0 + 1, c));
        out[(static_cast<std::size_t>(v) * w + u) * 3 + c] = static_cast<float>(glare * value);
      }
    }
  }
  return out;
}

void AddVeilingGlare(const optics::SensorModel& sensor, GLuint linear_texture, GLuint linear_framebuffer) {
  // On a texture unit of its own (7), so that the passes' bindings stay as they were.
  GLint active = 0;
  glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
  glActiveTexture(GL_TEXTURE7);
  glBindTexture(GL_TEXTURE_2D, linear_texture);
  GLint w = 0, h = 0;
  glGetTexLevelParameteriv(GL_TEXTURE_2D, 0, GL_TEXTURE_WIDTH, &w);
  glGetTexLevelParameteriv(GL_TEXTURE_2D, 0, GL_TEXTURE_HEIGHT, &h);
  std::vector<float> rgba(static_cast<std::size_t>(w) * h * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, linear_framebuffer);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, rgba.data());
  const std::vector<float> veil = VeilingGlare(rgba, w, h, sensor.glare, sensor.glare_sigma_px);
  for (std::size_t i = 0; i < veil.size() / 3; ++i) {
    for (int c = 0; c < 3; ++c) rgba[i * 4 + c] += veil[i * 3 + c];
  }
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_FLOAT, rgba.data());
  glBindTexture(GL_TEXTURE_2D, 0);
  glActiveTexture(static_cast<GLenum>(active));
}

}  // namespace omnisim::render::detail
