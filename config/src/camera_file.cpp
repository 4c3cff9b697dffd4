#include "omnisim/config/camera_file.h"

#include <cmath>

#include "omnisim/core/math.h"

namespace omnisim::config {
namespace {


optics::ImageSize ReadImage(MapReader& root) {
  MapReader image = root.Map("image");
  optics::ImageSize size{image.Integer("width"), image.Integer("height")};
  image.Finish();
  return size;
}

optics::Pinhole ReadPinhole(MapReader& root) {
  MapReader pinhole = root.Map("pinhole");
  optics::Pinhole p{pinhole.Number("fx"), pinhole.Number("fy"), pinhole.Number("cx"),
                    pinhole.Number("cy")};
  pinhole.Finish();
  return p;
}

}  // namespace

void ReadSensorKeys(MapReader& s, optics::SensorModel* sensor) {
  sensor->noise_sigma = s.OptionalNumber("noise_sigma").value_or(sensor->noise_sigma);
  sensor->blur_sigma = s.OptionalNumber("blur_sigma").value_or(sensor->blur_sigma);
  sensor->exposure_ev = s.OptionalNumber("exposure_ev").value_or(sensor->exposure_ev);
  sensor->vignetting = s.OptionalNumber("vignetting").value_or(sensor->vignetting);
  sensor->ir_filter = s.OptionalBool("ir_filter").value_or(sensor->ir_filter);
  if (const std::optional<std::string> bayer = s.OptionalString("bayer")) {
    const std::optional<optics::BayerPattern> pattern = optics::BayerPatternFromName(*bayer);
    if (!pattern) throw s.Error("bayer", "must be none, rggb, bggr, grbg or gbrg, but it is '" + *bayer + "'");
    sensor->bayer = *pattern;
  }
  if (s.Has("jpeg_quality")) sensor->jpeg_quality = s.Integer("jpeg_quality");
  sensor->exposure_s = s.OptionalNumber("exposure_s").value_or(sensor->exposure_s);
  if (const std::optional<std::string> shutter = s.OptionalString("shutter")) {
    const std::optional<optics::Shutter> kind = optics::ShutterFromName(*shutter);
    if (!kind) throw s.Error("shutter", "must be global, rolling or interlaced, but it is '" + *shutter + "'");
    sensor->shutter = *kind;
  }
  sensor->readout_s = s.OptionalNumber("readout_s").value_or(sensor->readout_s);
  sensor->bloom = s.OptionalNumber("bloom").value_or(sensor->bloom);
  sensor->bloom_sigma_px = s.OptionalNumber("bloom_sigma_px").value_or(sensor->bloom_sigma_px);
  sensor->glare = s.OptionalNumber("glare").value_or(sensor->glare);
  sensor->glare_sigma_px = s.OptionalNumber("glare_sigma_px").value_or(sensor->glare_sigma_px);
  sensor->auto_exposure = s.OptionalBool("auto_exposure").value_or(sensor->auto_exposure);
  sensor->ae_target_level = s.OptionalNumber("ae_target_level").value_or(sensor->ae_target_level);
  sensor->ae_speed = s.OptionalNumber("ae_speed").value_or(sensor->ae_speed);
  sensor->ae_max_ev = s.OptionalNumber("ae_max_ev").value_or(sensor->ae_max_ev);
  s.Finish();
}

namespace {

// The optional `sensor:` section; absent means an ideal sensor.
optics::SensorModel ReadSensor(MapReader& root) {
  optics::SensorModel sensor;
  std::optional<MapReader> section = root.OptionalMap("sensor");
  if (!section) return sensor;
  ReadSensorKeys(*section, &sensor);
  if (auto error = optics::SensorModel::Validate(sensor)) {
    throw root.ErrorAtPath(error->key, error->rule);
  }
  return sensor;
}

// Builds the model after its parameter rules pass; a broken rule points at its key's line.
template <class Model>
optics::Camera Build(const MapReader& root, const typename Model::Params& params) {
  if (auto error = Model::Validate(params)) throw root.ErrorAtPath(error->key, error->rule);
  return optics::Camera(Model(params));
}

optics::Camera ReadHyperbolic(MapReader& root) {
  optics::HyperbolicCamera::Params p;
  p.image = ReadImage(root);
  p.pinhole = ReadPinhole(root);
  MapReader mirror = root.Map("mirror");
  p.a = mirror.Number("a");
  p.b = mirror.Number("b");
  p.rim_radius = mirror.Number("rim_radius");
  p.blind_radius = mirror.OptionalNumber("blind_radius").value_or(0.0);
  mirror.Finish();
  root.Finish();
  return Build<optics::HyperbolicCamera>(root, p);
}

optics::Camera ReadConical(MapReader& root) {
  optics::ConicalCamera::Params p;
  p.image = ReadImage(root);
  p.pinhole = ReadPinhole(root);
  MapReader mirror = root.Map("mirror");
  p.half_angle = mirror.Number("half_angle_deg") * core::kDegToRad;
  p.base_radius = mirror.Number("base_radius");
  p.pinhole_distance = mirror.Number("pinhole_distance");
  p.blind_radius = mirror.OptionalNumber("blind_radius").value_or(0.0);
  mirror.Finish();
  root.Finish();
  return Build<optics::ConicalCamera>(root, p);
}

optics::Camera ReadFisheye(MapReader& root) {
  optics::FisheyeCamera::Params p;
  p.image = ReadImage(root);
  MapReader lens = root.Map("lens");
  p.a = lens.Number("a");
  p.b = lens.Number("b");
  p.c = lens.Number("c");
  p.d = lens.Number("d");
  p.u0 = lens.Number("u0");
  p.v0 = lens.Number("v0");
  p.beta = lens.Number("beta");
  p.max_theta = lens.Number("max_theta_deg") * core::kDegToRad;
  lens.Finish();
  root.Finish();
  return Build<optics::FisheyeCamera>(root, p);
}

optics::Camera ReadPerspective(MapReader& root) {
  optics::PerspectiveCamera::Params p;
  p.image = ReadImage(root);
  p.pinhole = ReadPinhole(root);
  root.Finish();
  return Build<optics::PerspectiveCamera>(root, p);
}

// The field of a toolbox model: min_theta_deg (optional, 0) and max_theta_deg (required).
void ReadField(MapReader& section, double* min_theta, double* max_theta) {
  *min_theta = section.OptionalNumber("min_theta_deg").value_or(0.0) * core::kDegToRad;
  *max_theta = section.Number("max_theta_deg") * core::kDegToRad;
}

optics::Camera ReadUnified(MapReader& root) {
  optics::UnifiedCamera::Params p;
  p.image = ReadImage(root);
  p.pinhole = ReadPinhole(root);
  MapReader m = root.Map("unified");
  p.xi = m.Number("xi");
  p.skew = m.OptionalNumber("s").value_or(0.0);
  p.k1 = m.OptionalNumber("k1").value_or(0.0);
  p.k2 = m.OptionalNumber("k2").value_or(0.0);
  p.p1 = m.OptionalNumber("p1").value_or(0.0);
  p.p2 = m.OptionalNumber("p2").value_or(0.0);
  ReadField(m, &p.min_theta, &p.max_theta);
  m.Finish();
  root.Finish();
  return Build<optics::UnifiedCamera>(root, p);
}

optics::Camera ReadKannalaBrandt(MapReader& root) {
  optics::KannalaBrandtCamera::Params p;
  p.image = ReadImage(root);
  p.pinhole = ReadPinhole(root);
  MapReader m = root.Map("kannala_brandt");
  p.k1 = m.OptionalNumber("k1").value_or(0.0);
  p.k2 = m.OptionalNumber("k2").value_or(0.0);
  p.k3 = m.OptionalNumber("k3").value_or(0.0);
  p.k4 = m.OptionalNumber("k4").value_or(0.0);
  ReadField(m, &p.min_theta, &p.max_theta);
  m.Finish();
  root.Finish();
  return Build<optics::KannalaBrandtCamera>(root, p);
}

optics::Camera ReadDoubleSphere(MapReader& root) {
  optics::DoubleSphereCamera::Params p;
  p.image = ReadImage(root);
  p.pinhole = ReadPinhole(root);
  MapReader m = root.Map("double_sphere");
  p.xi = m.Number("xi");
  p.alpha = m.Number("alpha");
  ReadField(m, &p.min_theta, &p.max_theta);
  m.Finish();
  root.Finish();
  return Build<optics::DoubleSphereCamera>(root, p);
}

optics::Camera ReadScaramuzza(MapReader& root) {
  optics::ScaramuzzaCamera::Params p;
  p.image = ReadImage(root);
  MapReader m = root.Map("scaramuzza");
  p.pol = m.NumberList("pol", 1, 21);
  if (m.Has("invpol")) p.invpol = m.NumberList("invpol", 1, 40);
  p.xc = m.Number("xc");
  p.yc = m.Number("yc");
  p.c = m.OptionalNumber("c").value_or(1.0);
  p.d = m.OptionalNumber("d").value_or(0.0);
  p.e = m.OptionalNumber("e").value_or(0.0);
  ReadField(m, &p.min_theta, &p.max_theta);
  m.Finish();
  root.Finish();
  return Build<optics::ScaramuzzaCamera>(root, p);
}

}  // namespace

CameraFile ReadCamera(MapReader& reader) {
  const std::string model = reader.String("model");
  const optics::SensorModel sensor = ReadSensor(reader);
  if (model == "hyperbolic") return {ReadHyperbolic(reader), sensor};
  if (model == "conical") return {ReadConical(reader), sensor};
  if (model == "fisheye") return {ReadFisheye(reader), sensor};
  if (model == "perspective") return {ReadPerspective(reader), sensor};
  if (model == "unified") return {ReadUnified(reader), sensor};
  if (model == "kannala_brandt") return {ReadKannalaBrandt(reader), sensor};
  if (model == "double_sphere") return {ReadDoubleSphere(reader), sensor};
  if (model == "scaramuzza") return {ReadScaramuzza(reader), sensor};
  throw reader.Error("model",
                     "must be one of hyperbolic, conical, fisheye, perspective, unified, kannala_brandt, "
                     "double_sphere, scaramuzza, but it is '" + model + "'");
}

CameraFile ReadCameraFile(const std::string& path) {
  MapReader reader = MapReader::FromFile(path);
  return ReadCamera(reader);
}

optics::Camera LoadCameraFile(const std::string& path) { return ReadCameraFile(path).camera; }

}  // namespace omnisim::config
