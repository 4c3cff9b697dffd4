#include "omnisim/localization/cases.h"

#include <algorithm>
#include <cmath>

#include "omnisim/core/math.h"

namespace omnisim::localization {
namespace {

double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
Vec2 LeftNormal(const Vec2& u) { return {-u.y(), u.x()}; }
Vec2 Rotate(const Vec2& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}
double Heading(const Vec2& v) { return std::atan2(v.y(), v.x()); }
double Clamp1(double v) { return std::clamp(v, -1.0, 1.0); }

// The heading that best explains bearings to known points from a known position.
double HeadingFrom(const Vec2& position, const Vec2* points, const double* bearings, int n) {
  double headings[3], weights[3];
  for (int i = 0; i < n; ++i) {
    headings[i] = Heading(points[i] - position) - bearings[i];
    weights[i] = 1.0;
  }
  return CircularMean(headings, weights, n);
}

}  // namespace

const char* CaseName(LocalizationCase which) {
  switch (which) {
    case LocalizationCase::kI: return "I";
    case LocalizationCase::kII: return "II";
    case LocalizationCase::kIII: return "III";
    case LocalizationCase::kIV: return "IV";
    case LocalizationCase::kNone: break;
  }
  return "none";
}

double GoalObservation::subtended() const {
  const double d = WrapAngle(bearing_ccw - bearing_cw);
  return d < 0.0 ? d + 2.0 * core::kPi : d;
}

const GoalObservation* Observations::Goal(GoalColour colour) const {
  for (const GoalObservation& g : goals) {
    if (g.colour == colour) return &g;
  }
  return nullptr;
}

Vec2 InscribedCircleCentre(const Vec2& a, const Vec2& b, double angle) {
  const Vec2 ab = b - a;
  const double length = ab.norm();
  return 0.5 * (a + b) + LeftNormal(ab / length) * (length / (2.0 * std::tan(angle)));
}

// --- Case I ------------------------------------------------------------------------------------
// A, B: the goals' reference points (back centres), c = |AB|; a, b: the measured ranges.
// The angles of triangle OAB at A and B follow from the law of cosines; the robot is on the
// left of the line A -> B exactly when B is seen counter-clockwise of A (the paper's
// sgn(X_R)). Heading: from each goal, the world direction to it minus its bearing, averaged.
// Position: the distance from line AB is d = a b sin(AOB) / c (twice the triangle's area over
// its base, AOB being the measured bearing difference) and the position along AB the mean of
// what each goal's range and angle give (the paper's Y_R).
std::optional<Pose2> SolveCaseI(const GoalObservation& yellow, const GoalObservation& blue,
                                const FieldMap& map) {
  const FieldGoal* ga = map.Goal(GoalColour::kYellow);
  const FieldGoal* gb = map.Goal(GoalColour::kBlue);
  if (!ga || !gb || !yellow.range_centre || !blue.range_centre) return std::nullopt;
  const Vec2 A = ga->BackCentre(), B = gb->BackCentre();
  const double a = *yellow.range_centre, b = *blue.range_centre;
  const double c = (B - A).norm();
  if (!(a > 0.0) || !(b > 0.0) || !(c > 0.0)) return std::nullopt;
  const double delta = WrapAngle(blue.bearing_centroid - yellow.bearing_centroid);
  if (std::abs(std::sin(delta)) < 1e-9 && std::abs(delta) < 1.0) return std::nullopt;
  const double side = delta >= 0.0 ? 1.0 : -1.0;
  const double theta_a = std::acos(Clamp1((a * a + c * c - b * b) / (2.0 * a * c)));
  const double theta_b = std::acos(Clamp1((b * b + c * c - a * a) / (2.0 * b * c)));
  const Vec2 u = (B - A) / c;
  const double psi_ao = Heading(u) + side * theta_a;   // world direction A -> robot
  const double psi_bo = Heading(-u) - side * theta_b;  // world direction B -> robot
  const double headings[2] = {psi_ao + core::kPi - yellow.bearing_centroid,
                              psi_bo + core::kPi - blue.bearing_centroid};
  const double weights[2] = {1.0, 1.0};
  const double yaw = CircularMean(headings, weights, 2);
  const double d = a * b * std::abs(std::sin(delta)) / c;
  const double along = 0.5 * (a * std::cos(theta_a) + c - b * std::cos(theta_b));
  const Vec2 p = A + along * u + side * d * LeftNormal(u);
  return Pose2{p.x(), p.y(), yaw};
}

// --- Case II -----------------------------------------------------------------------------------
// L, R: the goal's left and right posts, seen gamma = bearing_ccw - bearing_cw apart. The
// robot is on the circle through R and L with inscribed angle gamma (centre C, radius
// rho = w / (2 sin gamma)), on the field side of the goal line. A chord of length r from a
// post E on that circle makes the angle phi = acos(r / (2 rho)) with E -> C, so the robot is
// E + r * rot(+-phi)(C - E) / rho; of the two, the one on the robot's arc that is nearer to E
// than to the other post.
CaseIICandidates SolveCaseIICandidates(const GoalObservation& goal, const FieldMap& map) {
  CaseIICandidates out;
  const FieldGoal* g = map.Goal(goal.colour);
  if (!g || !goal.range_min || !(*goal.range_min > 0.0)) return out;
  const double gamma = WrapAngle(goal.bearing_ccw - goal.bearing_cw);
  if (!(gamma > 1e-6) || !(gamma < core::kPi - 1e-6)) return out;
  const Vec2 L = g->LeftPost(), R = g->RightPost();
  const Vec2 C = InscribedCircleCentre(R, L, gamma);
  const double rho = (L - R).norm() / (2.0 * std::sin(gamma));
  const double r = *goal.range_min;
  const double phi = std::acos(Clamp1(r / (2.0 * rho)));
  auto candidate = [&](const Vec2& near, const Vec2& far) -> std::optional<Pose2> {
    const Vec2 towards_centre = (C - near) / rho;
    for (double sign : {1.0, -1.0}) {
      const Vec2 p = near + r * Rotate(towards_centre, sign * phi);
      const bool robots_arc = Cross(L - R, p - R) > 0.0;
      const bool field_side = (p - g->mouth_centre).dot(g->into) < 0.0;
      const bool nearer = (p - near).norm() <= (p - far).norm() + 1e-9;
      if (robots_arc && field_side && nearer) {
        const Vec2 points[2] = {L, R};
        const double bearings[2] = {goal.bearing_ccw, goal.bearing_cw};
        return Pose2{p.x(), p.y(), HeadingFrom(p, points, bearings, 2)};
      }
    }
    return std::nullopt;
  };
  out.type_i = candidate(L, R);
  out.type_ii = candidate(R, L);
  return out;
}

std::optional<Pose2> SolveCaseII(const GoalObservation& goal, const FieldMap& map) {
  const CaseIICandidates c = SolveCaseIICandidates(goal, map);
  if (goal.shape.centroid_lean > 0.0) return c.type_i ? c.type_i : c.type_ii;
  return c.type_ii ? c.type_ii : c.type_i;
}

std::optional<Pose2> SolveCaseIIByEdgeRanges(const GoalObservation& goal, const FieldMap& map) {
  if (!goal.range_cw || !goal.range_ccw) return SolveCaseII(goal, map);
  const double difference = *goal.range_cw - *goal.range_ccw;
  const double sigma = std::hypot(goal.range_cw_sigma, goal.range_ccw_sigma);
  if (std::abs(difference) <= sigma) return SolveCaseII(goal, map);
  const CaseIICandidates c = SolveCaseIICandidates(goal, map);
  // Type I: the counter-clockwise (left) post is the nearer one.
  if (difference > 0.0) return c.type_i ? c.type_i : c.type_ii;
  return c.type_ii ? c.type_ii : c.type_i;
}

// --- Resection and Case III ----------------------------------------------------------------------
// With the shared point S, the robot O and S lie on both inscribed-angle circles, so O is S
// mirrored across the line through the two centres.
std::optional<Pose2> ResectThreeBearings(const Vec2 points_world[3], const double bearings[3]) {
  std::optional<Vec2> best;
  double best_quality = 0.0;
  for (int shared = 0; shared < 3; ++shared) {
    const int i = (shared + 1) % 3, j = (shared + 2) % 3;
    const Vec2& S = points_world[shared];
    const double angle_i = WrapAngle(bearings[shared] - bearings[i]);  // S seen from point i
    const double angle_j = WrapAngle(bearings[j] - bearings[shared]);
    if (std::abs(std::sin(angle_i)) < 1e-6 || std::abs(std::sin(angle_j)) < 1e-6) continue;
    const Vec2 c1 = InscribedCircleCentre(points_world[i], S, angle_i);
    const Vec2 c2 = InscribedCircleCentre(S, points_world[j], angle_j);
    const Vec2 axis = c2 - c1;
    const double radius = std::max((S - c1).norm(), (S - c2).norm());
    const double quality = axis.norm() / radius;  // 0 on the danger circle
    if (!(quality > best_quality)) continue;
    const Vec2 unit = axis / axis.norm();
    const Vec2 foot = c1 + unit * (S - c1).dot(unit);
    best = 2.0 * foot - S;
    best_quality = quality;
  }
  if (!best || best_quality < 1e-3 || !best->allFinite()) return std::nullopt;
  return Pose2{best->x(), best->y(), HeadingFrom(*best, points_world, bearings, 3)};
}

std::optional<Pose2> SolveCaseIII(const GoalObservation& goal, const PostObservation& seen,
                                  const CornerPost& post, const FieldMap& map) {
  const FieldGoal* g = map.Goal(goal.colour);
  if (!g) return std::nullopt;
  const Vec2 points[3] = {g->LeftPost(), g->RightPost(), post.position};
  const double bearings[3] = {goal.bearing_ccw, goal.bearing_cw, seen.bearing};
  return ResectThreeBearings(points, bearings);
}

}  // namespace omnisim::localization
