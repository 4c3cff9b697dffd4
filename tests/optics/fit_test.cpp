// The least-squares fits of optics/fit.h: a model fitted to itself is recovered; the
// Pajdla-Bakstein lens fits Kannala-Brandt and Scaramuzza to a fraction of a pixel; the
// conical mirror's best central (unified) approximation is reported with its residual.
#include <gtest/gtest.h>

#include <cstdio>

#include "camera_params.h"
#include "omnisim/optics/conversion.h"
#include "omnisim/optics/fit.h"

namespace omnisim::optics::testing {
namespace {

FitReport Fit(const char* name, const Camera& source, const std::string& model) {
  const FitResult r = FitToolboxModel(source, model);
  std::printf("[ measure ] %s -> %s: %d samples, RMS %.4g px, max %.4g px (%s)\n", name, model.c_str(),
              r.report.samples, r.report.rms_px, r.report.max_px, r.report.method.c_str());
  EXPECT_EQ(r.camera.model_name(), model);
  EXPECT_GT(r.report.samples, 1000);
  return r.report;
}

// Gamallo et al.'s lens, cameras/gamallo_fisheye.yaml.
FisheyeCamera::Params Gamallo() {
  FisheyeCamera::Params p;
  p.image = {640, 480};
  p.a = 230.2;
  p.b = 3.0;
  p.c = 136.4;
  p.d = 2.0;
  p.u0 = 319.5;
  p.v0 = 239.5;
  p.beta = 1.0;
  p.max_theta = 92.5 * core::kDegToRad;
  return p;
}

TEST(FitToolboxModel, AModelFittedToItselfIsRecovered) {
  EXPECT_LT(Fit("kannala_brandt A", Camera(KannalaBrandtCamera(KannalaBrandtSetA())), "kannala_brandt").rms_px, 1e-6);
  EXPECT_LT(Fit("unified A", Camera(UnifiedCamera(UnifiedSetA())), "unified").rms_px, 1e-6);
  // The exact unified form of a hyperbolic mirror, found again by the fit.
  EXPECT_LT(Fit("hyperbolic B", Camera(HyperbolicCamera(HyperbolicSetB())), "unified").rms_px, 1e-6);
}

TEST(FitToolboxModel, ThePajdlaBaksteinLensFitsKannalaBrandtAndScaramuzza) {
  const Camera lens{FisheyeCamera(Gamallo())};
  EXPECT_LT(Fit("gamallo fisheye", lens, "kannala_brandt").max_px, 0.05);
  EXPECT_LT(Fit("gamallo fisheye", lens, "scaramuzza").max_px, 0.5);
  EXPECT_LT(Fit("fisheye B (beta 1.25)", Camera(FisheyeCamera(FisheyeSetB())), "scaramuzza").rms_px, 1.0);
}

TEST(FitToolboxModel, TheConicalMirrorsBestCentralModelSaysHowWrongItIs) {
  const FitReport r = Fit("conical B", Camera(ConicalCamera(ConicalSetB())), "unified");
  EXPECT_GT(r.rms_px, 0.01);  // not central: no central model is exact
  EXPECT_LT(r.rms_px, 50.0);
}

TEST(MeasureFit, TheExactConversionHasNoResidual) {
  const auto conversion = UnifiedFromHyperbolic(HyperbolicSetA());
  const FitReport r = MeasureFit(Camera(HyperbolicCamera(HyperbolicSetA())), Camera(UnifiedCamera(conversion.params)),
                                 conversion.unified_R_hyperbolic);
  EXPECT_LT(r.max_px, 1e-9);
  EXPECT_GT(r.samples, 1000);
}

}  // namespace
}  // namespace omnisim::optics::testing
