// Checks a-e of camera_invariants.h on every model, three parameter sets each (see
// camera_params.h). The boundary kinds listed are those that the radial walks of check d must
// cross for that parameter set, so that the boundary check cannot pass vacuously.
#include <gtest/gtest.h>

#include "camera_invariants.h"
#include "camera_params.h"

namespace omnisim::optics::testing {
namespace {

TEST(PerspectiveCamera, InvariantsVga) {
  ExpectCameraInvariants(PerspectiveCamera(PerspectiveSetA()),
                         MakeOptions("perspective A", {"image border"}));
}
TEST(PerspectiveCamera, InvariantsNonSquareOffCentre) {
  ExpectCameraInvariants(PerspectiveCamera(PerspectiveSetB()),
                         MakeOptions("perspective B", {"image border"}));
}
TEST(PerspectiveCamera, InvariantsTinyImage) {
  ExpectCameraInvariants(PerspectiveCamera(PerspectiveSetC()),
                         MakeOptions("perspective C", {"image border"}));
}

TEST(HyperbolicCamera, InvariantsSmallMirror) {
  ExpectCameraInvariants(HyperbolicCamera(HyperbolicSetA()), MakeOptions("hyperbolic A", {"rim"}));
}
TEST(HyperbolicCamera, InvariantsBlindZoneOffCentre) {
  ExpectCameraInvariants(HyperbolicCamera(HyperbolicSetB()),
                         MakeOptions("hyperbolic B", {"rim", "blind"}));
}
TEST(HyperbolicCamera, InvariantsRimCutByImage) {
  ExpectCameraInvariants(HyperbolicCamera(HyperbolicSetC()),
                         MakeOptions("hyperbolic C", {"rim", "blind", "image border"}));
}

TEST(ConicalCamera, InvariantsTau60) {
  ExpectCameraInvariants(ConicalCamera(ConicalSetA()), MakeOptions("conical A", {"rim", "axis"}));
}
TEST(ConicalCamera, InvariantsTau65BlindZoneOffCentre) {
  ExpectCameraInvariants(ConicalCamera(ConicalSetB()), MakeOptions("conical B", {"rim", "blind"}));
}
TEST(ConicalCamera, InvariantsTau70RimCutByImage) {
  ExpectCameraInvariants(ConicalCamera(ConicalSetC()),
                         MakeOptions("conical C", {"rim", "blind", "image border"}));
}

TEST(FisheyeCamera, InvariantsGamallo185) {
  ExpectCameraInvariants(FisheyeCamera(FisheyeSetA()),
                         MakeOptions("fisheye A", {"max_theta", "image border"}));
}
TEST(FisheyeCamera, InvariantsSineTermAspect) {
  ExpectCameraInvariants(FisheyeCamera(FisheyeSetB()),
                         MakeOptions("fisheye B", {"max_theta", "image border"}));
}
TEST(FisheyeCamera, InvariantsNegativeSineTerm) {
  ExpectCameraInvariants(FisheyeCamera(FisheyeSetC()), MakeOptions("fisheye C", {"max_theta"}));
}

TEST(UnifiedCamera, InvariantsCatadioptricRing) {
  ExpectCameraInvariants(UnifiedCamera(UnifiedSetA()), MakeOptions("unified A", {"max_theta", "min_theta"}));
}
TEST(UnifiedCamera, InvariantsXiAboveOneMirrorImageSkew) {
  ExpectCameraInvariants(UnifiedCamera(UnifiedSetB()), MakeOptions("unified B", {"max_theta", "image border"}));
}
TEST(UnifiedCamera, InvariantsPinholeWithBarrelDistortion) {
  ExpectCameraInvariants(UnifiedCamera(UnifiedSetC()), MakeOptions("unified C", {"max_theta"}));
}

TEST(KannalaBrandtCamera, InvariantsFisheye100) {
  ExpectCameraInvariants(KannalaBrandtCamera(KannalaBrandtSetA()), MakeOptions("kannala_brandt A", {"max_theta"}));
}
TEST(KannalaBrandtCamera, InvariantsBlindConeOffCentre) {
  ExpectCameraInvariants(KannalaBrandtCamera(KannalaBrandtSetB()),
                         MakeOptions("kannala_brandt B", {"min_theta", "image border"}));
}
TEST(KannalaBrandtCamera, InvariantsBeyondNinetyDegrees) {
  ExpectCameraInvariants(KannalaBrandtCamera(KannalaBrandtSetC()),
                         MakeOptions("kannala_brandt C", {"max_theta", "image border"}));
}

TEST(DoubleSphereCamera, InvariantsUsenkoFisheye) {
  ExpectCameraInvariants(DoubleSphereCamera(DoubleSphereSetA()), MakeOptions("double_sphere A", {"max_theta"}));
}
TEST(DoubleSphereCamera, InvariantsRingOffCentre) {
  ExpectCameraInvariants(DoubleSphereCamera(DoubleSphereSetB()),
                         MakeOptions("double_sphere B", {"max_theta", "min_theta"}));
}
TEST(DoubleSphereCamera, InvariantsPinhole) {
  ExpectCameraInvariants(DoubleSphereCamera(DoubleSphereSetC()), MakeOptions("double_sphere C", {"image border"}));
}

TEST(ScaramuzzaCamera, InvariantsOcamCalibExample) {
  ExpectCameraInvariants(ScaramuzzaCamera(ScaramuzzaSetA()), MakeOptions("scaramuzza A", {"max_theta", "min_theta"}));
}
TEST(ScaramuzzaCamera, InvariantsAffineCutByImage) {
  ExpectCameraInvariants(ScaramuzzaCamera(ScaramuzzaSetB()),
                         MakeOptions("scaramuzza B", {"max_theta", "image border"}));
}
TEST(ScaramuzzaCamera, InvariantsCubicOddImage) {
  ExpectCameraInvariants(ScaramuzzaCamera(ScaramuzzaSetC()),
                         MakeOptions("scaramuzza C", {"max_theta", "image border"}));
}

// The same checks through the Camera value type.
TEST(Camera, InvariantsThroughVariant) {
  ExpectCameraInvariants(Camera(HyperbolicCamera(HyperbolicSetB())),
                         MakeOptions("Camera(hyperbolic B)", {"rim", "blind"}));
  ExpectCameraInvariants(Camera(ConicalCamera(ConicalSetB())),
                         MakeOptions("Camera(conical B)", {"rim", "blind"}));
  ExpectCameraInvariants(Camera(UnifiedCamera(UnifiedSetB())),
                         MakeOptions("Camera(unified B)", {"max_theta", "image border"}));
  ExpectCameraInvariants(Camera(ScaramuzzaCamera(ScaramuzzaSetA())),
                         MakeOptions("Camera(scaramuzza A)", {"max_theta", "min_theta"}));
}

}  // namespace
}  // namespace omnisim::optics::testing
