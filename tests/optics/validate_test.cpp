// Validate: parameter sets that describe no real camera are refused with a ParamError whose
// key names the offending camera-file value; the constructors throw std::invalid_argument.
// (The fisheye lens rules are in fisheye_test.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "camera_params.h"
#include "omnisim/core/math.h"
#include "omnisim/optics/camera.h"

namespace omnisim::optics::testing {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

template <class Model>
struct RuleCase {
  const char* what;
  void (*mutate)(typename Model::Params&);
  const char* key;  // expected ParamError::key, or nullptr when the set must be accepted
};

template <class Model, size_t N>
void ExpectRules(const typename Model::Params& valid, const RuleCase<Model> (&cases)[N]) {
  ASSERT_FALSE(Model::Validate(valid).has_value());
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    typename Model::Params p = valid;
    c.mutate(p);
    const auto error = Model::Validate(p);
    if (c.key == nullptr) {
      EXPECT_FALSE(error.has_value()) << error->key << ": " << error->rule;
      EXPECT_NO_THROW(Model{p});
      continue;
    }
    ASSERT_TRUE(error.has_value());
    EXPECT_EQ(error->key, c.key) << error->rule;
    EXPECT_FALSE(error->rule.empty());
    try {
      Model camera(p);
      ADD_FAILURE() << "constructor accepted invalid parameters";
    } catch (const std::invalid_argument& e) {
      // The message starts with the key, so a camera file error can point at the value.
      EXPECT_EQ(std::string(e.what()).rfind(c.key, 0), 0u) << e.what();
    }
  }
}

TEST(PerspectiveCamera, ValidateRules) {
  const RuleCase<PerspectiveCamera> cases[] = {
      {"fx = 0", [](auto& p) { p.pinhole.fx = 0.0; }, "pinhole.fx"},
      {"fx < 0", [](auto& p) { p.pinhole.fx = -525.0; }, "pinhole.fx"},
      {"fx NaN", [](auto& p) { p.pinhole.fx = kNaN; }, "pinhole.fx"},
      {"fy = 0", [](auto& p) { p.pinhole.fy = 0.0; }, "pinhole.fy"},
      {"fy infinite", [](auto& p) { p.pinhole.fy = kInf; }, "pinhole.fy"},
      {"cx NaN", [](auto& p) { p.pinhole.cx = kNaN; }, "pinhole.cx"},
      {"cy infinite", [](auto& p) { p.pinhole.cy = -kInf; }, "pinhole.cy"},
      {"width 0", [](auto& p) { p.image.width = 0; }, "image.width"},
      {"width < 0", [](auto& p) { p.image.width = -640; }, "image.width"},
      {"width 8193", [](auto& p) { p.image.width = 8193; }, "image.width"},
      {"8192 x 4096 image: over the pixel limit", [](auto& p) { p.image = {8192, 4096}; }, "image"},
      {"height 0", [](auto& p) { p.image.height = 0; }, "image.height"},
      // A perspective camera may have its principal point off the image (a shifted lens).
      {"principal point outside", [](auto& p) { p.pinhole.cx = -1000.0; }, nullptr},
      {"1 x 1 image", [](auto& p) { p.image = {1, 1}; }, nullptr},
      {"4096 x 4096 image", [](auto& p) { p.image = {4096, 4096}; }, nullptr},
      {"8192 x 2048 image", [](auto& p) { p.image = {8192, 2048}; }, nullptr},
  };
  ExpectRules<PerspectiveCamera>(PerspectiveSetA(), cases);
}

TEST(HyperbolicCamera, ValidateRules) {
  const RuleCase<HyperbolicCamera> cases[] = {
      {"a = 0", [](auto& p) { p.a = 0.0; }, "mirror.a"},
      {"a < 0", [](auto& p) { p.a = -0.0281; }, "mirror.a"},
      {"a NaN", [](auto& p) { p.a = kNaN; }, "mirror.a"},
      {"b = 0", [](auto& p) { p.b = 0.0; }, "mirror.b"},
      {"b < 0", [](auto& p) { p.b = -0.0234; }, "mirror.b"},
      {"b infinite", [](auto& p) { p.b = kInf; }, "mirror.b"},
      {"rim_radius = 0", [](auto& p) { p.rim_radius = 0.0; }, "mirror.rim_radius"},
      {"rim_radius < 0", [](auto& p) { p.rim_radius = -0.03; }, "mirror.rim_radius"},
      {"blind_radius = rim_radius", [](auto& p) { p.blind_radius = p.rim_radius; },
       "mirror.blind_radius"},
      {"blind_radius > rim_radius", [](auto& p) { p.blind_radius = 0.04; }, "mirror.blind_radius"},
      {"blind_radius < 0", [](auto& p) { p.blind_radius = -0.001; }, "mirror.blind_radius"},
      {"blind_radius NaN", [](auto& p) { p.blind_radius = kNaN; }, "mirror.blind_radius"},
      {"pinhole fx = 0", [](auto& p) { p.pinhole.fx = 0.0; }, "pinhole.fx"},
      {"pinhole fy < 0", [](auto& p) { p.pinhole.fy = -600.0; }, "pinhole.fy"},
      {"pinhole cx NaN", [](auto& p) { p.pinhole.cx = kNaN; }, "pinhole.cx"},
      {"image width 0", [](auto& p) { p.image.width = 0; }, "image.width"},
      {"image height 0", [](auto& p) { p.image.height = 0; }, "image.height"},
      // The rim (ellipse of semi-axes 219 px about (cx, cy)) imaged entirely outside the image.
      {"rim left of the image", [](auto& p) { p.pinhole.cx = -5000.0; }, "mirror.rim_radius"},
      {"rim below the image", [](auto& p) { p.pinhole.cy = 1e5; }, "mirror.rim_radius"},
      // Accepted: part of the rim is seen, however small or off-centre the mirror's image.
      {"rim partly inside", [](auto& p) { p.pinhole.cx = -100.0; }, nullptr},
      {"rim sub-pixel", [](auto& p) { p.pinhole.fx = p.pinhole.fy = 1e-3; }, nullptr},
      {"no blind zone", [](auto& p) { p.blind_radius = 0.0; }, nullptr},
      {"blind zone just below the rim", [](auto& p) { p.blind_radius = 0.0299; }, nullptr},
  };
  ExpectRules<HyperbolicCamera>(HyperbolicSetA(), cases);
}

TEST(ConicalCamera, ValidateRules) {
  const RuleCase<ConicalCamera> cases[] = {
      {"tau = 0", [](auto& p) { p.half_angle = 0.0; }, "mirror.half_angle_deg"},
      {"tau = 90 deg", [](auto& p) { p.half_angle = core::kPi / 2.0; }, "mirror.half_angle_deg"},
      {"tau < 0", [](auto& p) { p.half_angle = -0.5; }, "mirror.half_angle_deg"},
      {"tau > 90 deg", [](auto& p) { p.half_angle = 100.0 * core::kDegToRad; }, "mirror.half_angle_deg"},
      {"tau NaN", [](auto& p) { p.half_angle = kNaN; }, "mirror.half_angle_deg"},
      {"base_radius = 0", [](auto& p) { p.base_radius = 0.0; }, "mirror.base_radius"},
      {"base_radius < 0", [](auto& p) { p.base_radius = -0.04; }, "mirror.base_radius"},
      {"base_radius infinite", [](auto& p) { p.base_radius = kInf; }, "mirror.base_radius"},
      {"pinhole_distance = 0", [](auto& p) { p.pinhole_distance = 0.0; },
       "mirror.pinhole_distance"},
      {"pinhole_distance < 0", [](auto& p) { p.pinhole_distance = -0.1; },
       "mirror.pinhole_distance"},
      {"blind_radius = base_radius", [](auto& p) { p.blind_radius = p.base_radius; },
       "mirror.blind_radius"},
      {"blind_radius < 0", [](auto& p) { p.blind_radius = -1e-3; }, "mirror.blind_radius"},
      {"pinhole fx = 0", [](auto& p) { p.pinhole.fx = 0.0; }, "pinhole.fx"},
      {"pinhole fy NaN", [](auto& p) { p.pinhole.fy = kNaN; }, "pinhole.fy"},
      {"pinhole cy infinite", [](auto& p) { p.pinhole.cy = kInf; }, "pinhole.cy"},
      {"image width 0", [](auto& p) { p.image.width = 0; }, "image.width"},
      {"image height too large", [](auto& p) { p.image.height = 20000; }, "image.height"},
      // Rim ellipse (162 px about (cx, cy)) entirely right of / above the image.
      {"rim right of the image", [](auto& p) { p.pinhole.cx = 2000.0; }, "mirror.base_radius"},
      {"rim above the image", [](auto& p) { p.pinhole.cy = -400.0; }, "mirror.base_radius"},
      {"rim partly inside", [](auto& p) { p.pinhole.cy = -100.0; }, nullptr},
      {"tau = 1 deg (tall needle)", [](auto& p) { p.half_angle = 1.0 * core::kDegToRad; }, nullptr},
      {"tau = 89.9 deg (flat)", [](auto& p) { p.half_angle = 89.9 * core::kDegToRad; }, nullptr},
      {"tau = 45 deg", [](auto& p) { p.half_angle = 45.0 * core::kDegToRad; }, nullptr},
  };
  ExpectRules<ConicalCamera>(ConicalSetA(), cases);
}

TEST(FisheyeCamera, ValidateRulesShared) {
  const RuleCase<FisheyeCamera> cases[] = {
      {"image width 0", [](auto& p) { p.image.width = 0; }, "image.width"},
      {"image height < 0", [](auto& p) { p.image.height = -1; }, "image.height"},
      {"beta = 0", [](auto& p) { p.beta = 0.0; }, "lens.beta"},
      {"b = 0", [](auto& p) { p.b = 0.0; }, "lens.b"},
  };
  ExpectRules<FisheyeCamera>(FisheyeSetB(), cases);
}

// Every parameter set the other tests use is valid.
TEST(Camera, ParameterSetsAreValid) {
  for (const auto& p : {PerspectiveSetA(), PerspectiveSetB(), PerspectiveSetC()}) {
    EXPECT_FALSE(PerspectiveCamera::Validate(p).has_value());
  }
  for (const auto& p : {HyperbolicSetA(), HyperbolicSetB(), HyperbolicSetC()}) {
    EXPECT_FALSE(HyperbolicCamera::Validate(p).has_value());
  }
  for (const auto& p : {ConicalSetA(), ConicalSetB(), ConicalSetC()}) {
    EXPECT_FALSE(ConicalCamera::Validate(p).has_value());
  }
  for (const auto& p : {FisheyeSetA(), FisheyeSetB(), FisheyeSetC()}) {
    EXPECT_FALSE(FisheyeCamera::Validate(p).has_value());
  }
}

}  // namespace
}  // namespace omnisim::optics::testing
