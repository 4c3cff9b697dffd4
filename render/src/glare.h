// The lens's veiling glare (docs/rendering.md, "Veiling glare"): light above saturation,
// scattered by the lens's surfaces and barrel into a wide, low halo over the whole image.
#pragma once

#include <vector>

#include "gl.h"
#include "omnisim/optics/sensor.h"

namespace omnisim::render::detail {

// The glare a linear image gets: for each pixel, in linear RGB,
//   glare x sum over pixels q of excess(q) colour(q) g(p - q),
// g the normalised 2D Gaussian of glare_sigma_px (a density per pixel), excess(q) the light
// above saturation (the linear image's alpha) and colour(q) its clipped colour. `rgba` is the
// linear image, w x h RGBA floats, row-major; returns w x h x 3 floats. The sum runs over 8 x 8
// blocks of pixels (the light of a block at its centre; the kernel is wide, glare_sigma_px >=
// 20) and is interpolated bilinearly between block centres. Deterministic: plain doubles in a
// fixed order.
std::vector<float> VeilingGlare(const std::vector<float>& rgba, int w, int h, double glare,
                                double glare_sigma_px);

// Adds VeilingGlare (sensor.glare, sensor.glare_sigma_px) to the linear image texture (RGBA16F)
// in place, read through `linear_framebuffer` (its colour attachment 0); its alpha (the excess,
// for the bloom that follows) is kept.
void AddVeilingGlare(const optics::SensorModel& sensor, GLuint linear_texture, GLuint linear_framebuffer);

}  // namespace omnisim::render::detail
