#include "omnisim/localization/vstereo_pose.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>

#include "omnisim/core/math.h"

namespace omnisim::localization {
namespace {

using core::ParamError;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Counter-clockwise angle from bearing `from` to bearing `to`, in [0, 2 pi).
double Ccw(double from, double to) {
  const double d = std::fmod(to - from, core::kTwoPi);
  const double out = d < 0.0 ? d + core::kTwoPi : d;
  return out >= core::kTwoPi ? 0.0 : out;
}

bool AllFinite(const FourPostBearings& b) {
  return std::isfinite(b.a) && std::isfinite(b.b) && std::isfinite(b.c) && std::isfinite(b.d);
}

// sqrt(2) times the largest singular value of a 2x2 matrix.
double ScaledSpectralNorm(const Eigen::Matrix2d& J) {
  const double f = J.squaredNorm();
  const double det = J.determinant();
  const double largest = 0.5 * (f + std::sqrt(std::max(f * f - 4.0 * det * det, 0.0)));
  return std::sqrt(2.0 * largest);
}

// Covariance from an information matrix, eigenvalues floored; sets the fix's summaries.
void SetCovariance(const Mat3& information, double min_information, BearingPoseFix* fix) {
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(0.5 * (information + information.transpose()));
  Vec3 values = eigen.eigenvalues();
  fix->observable = values.minCoeff() >= min_information;
  values = values.cwiseMax(min_information);
  fix->covariance =
      eigen.eigenvectors() * values.cwiseInverse().asDiagonal() * eigen.eigenvectors().transpose();
  fix->conditioning = std::sqrt(values.maxCoeff() / values.minCoeff());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> position(
      fix->covariance.topLeftCorner<2, 2>());
  fix->position_sigma_max = std::sqrt(std::max(position.eigenvalues().maxCoeff(), 0.0));
}

// The algebraic start: with q = R(yaw)^T p + t the post in the robot frame and u its bearing's
// unit vector, q x u = 0 is linear in (cos yaw, sin yaw, t):
//   cos (p_x u_y - p_y u_x) + sin (p_x u_x + p_y u_y) + t_x u_y - t_y u_x = 0.
// `column` 3 is the least-squares null vector; 2, the next, is the other start where the
// null space is two-dimensional (on the danger circle).
std::optional<Pose2> AlgebraicPose(const std::vector<PostBearing>& bearings, int column) {
  Eigen::MatrixXd A(static_cast<Eigen::Index>(bearings.size()), 4);
  for (std::size_t i = 0; i < bearings.size(); ++i) {
    const Vec2& p = bearings[i].world_p_post;
    const double ux = std::cos(bearings[i].bearing), uy = std::sin(bearings[i].bearing);
    A.row(static_cast<Eigen::Index>(i)) << p.x() * uy - p.y() * ux, p.x() * ux + p.y() * uy, uy,
        -ux;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  Eigen::Vector4d v = svd.matrixV().col(column);
  const double scale = std::hypot(v[0], v[1]);
  if (!(scale > 1e-12)) return std::nullopt;
  v /= scale;
  // The null vector's sign: the posts must lie ahead along their bearings (q . u > 0).
  double ahead = 0.0;
  for (const PostBearing& b : bearings) {
    const Vec2& p = b.world_p_post;
    const Vec2 q(v[0] * p.x() + v[1] * p.y() + v[2], -v[1] * p.x() + v[0] * p.y() + v[3]);
    ahead += q.dot(Vec2(std::cos(b.bearing), std::sin(b.bearing)));
  }
  if (ahead < 0.0) v = -v;
  const double c = v[0], s = v[1];
  Pose2 out;
  out.yaw = std::atan2(s, c);
  out.x = -(c * v[2] - s * v[3]);
  out.y = -(s * v[2] + c * v[3]);
  if (!out.vector().allFinite()) return std::nullopt;
  return out;
}

// Residuals (measured minus predicted, wrapped; over sigma) and their Jacobian by (x, y, yaw).
void BearingResiduals(const std::vector<PostBearing>& bearings, const Pose2& pose, double sigma,
                      Eigen::VectorXd* r, Eigen::MatrixXd* J) {
  const auto n = static_cast<Eigen::Index>(bearings.size());
  r->resize(n);
  J->resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec2 d = bearings[static_cast<std::size_t>(i)].world_p_post - pose.translation();
    const double d2 = std::max(d.squaredNorm(), 1e-12);
    const PostBearing& b = bearings[static_cast<std::size_t>(i)];
    (*r)[i] = WrapAngle(b.bearing - BearingTo(pose, b.world_p_post)) / sigma;
    // r = measured - (atan2(d) - yaw): dr/dx = -d_y / d2, dr/dy = d_x / d2, dr/dyaw = 1.
    J->row(i) << -d.y() / d2 / sigma, d.x() / d2 / sigma, 1.0 / sigma;
  }
}

// Levenberg-Marquardt from `start`; the final cost (squared whitened residuals) in final_cost.
BearingPoseFix Refine(const std::vector<PostBearing>& bearings, const BearingPoseOptions& options,
                      const std::optional<PosePrior>& prior, const Mat3& prior_sqrt_information,
                      const Pose2& start, double* final_cost) {
  const auto cost_of = [&](const Pose2& pose, Eigen::VectorXd* r, Eigen::MatrixXd* J) {
    BearingResiduals(bearings, pose, options.bearing_sigma, r, J);
    if (prior) {
      Vec3 delta = pose.vector() - prior->world_T_robot.vector();
      delta[2] = WrapAngle(delta[2]);
      const auto n = r->size();
      r->conservativeResize(n + 3);
      J->conservativeResize(n + 3, 3);
      // As for the bearings, measured (the prior's mean) minus predicted, and its derivative.
      r->tail<3>() = -prior_sqrt_information * delta;
      J->bottomRows<3>() = -prior_sqrt_information;
    }
    return r->squaredNorm();
  };

  BearingPoseFix fix;
  Pose2 pose = start;
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  double cost = cost_of(pose, &r, &J);
  double lambda = 1e-3;
  for (fix.iterations = 0; fix.iterations < options.max_iterations; ++fix.iterations) {
    // J = dr/dx, so the damped Gauss-Newton step solves (J^T J + lambda diag) step = -J^T r.
    const Mat3 H = J.transpose() * J;
    const Vec3 g = J.transpose() * r;
    bool improved = false;
    for (int attempt = 0; attempt < 20 && !improved; ++attempt) {
      Mat3 damped = H;
      damped.diagonal() += lambda * (H.diagonal().array() + 1e-9).matrix();
      const Vec3 step = damped.ldlt().solve(-g);
      if (!step.allFinite()) break;
      const Pose2 trial = Pose2::FromVector(pose.vector() + step);
      Eigen::VectorXd r_trial;
      Eigen::MatrixXd J_trial;
      const double trial_cost = cost_of(trial, &r_trial, &J_trial);
      if (trial_cost <= cost) {
        improved = true;
        pose = trial;
        r = r_trial;
        J = J_trial;
        cost = trial_cost;
        lambda = std::max(lambda * 0.3, 1e-12);
        if (step.norm() < options.step_tolerance) fix.converged = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) {
      fix.converged = true;  // no step lowers the cost: a minimum to the arithmetic's precision
      break;
    }
    if (fix.converged) break;
  }
  fix.world_T_robot = pose;
  const auto n = static_cast<double>(bearings.size());
  fix.rms_residual =
      options.bearing_sigma * std::sqrt(r.head(static_cast<Eigen::Index>(n)).squaredNorm() / n);
  SetCovariance(J.transpose() * J, options.min_information, &fix);
  *final_cost = cost;
  return fix;
}

}  // namespace

std::optional<ParamError> PostRectangle::Validate() const {
  if (!std::isfinite(half_length) || !(half_length > 0.0)) {
    return ParamError{"half_length", "must be finite and > 0 (m)"};
  }
  if (!std::isfinite(half_width) || !(half_width > 0.0)) {
    return ParamError{"half_width", "must be finite and > 0 (m)"};
  }
  return std::nullopt;
}

std::array<Vec2, 4> PostRectangle::Posts() const {
  return {Vec2(-half_length, -half_width), Vec2(-half_length, half_width),
          Vec2(half_length, half_width), Vec2(half_length, -half_width)};
}

PostAngles PostAnglesOf(const FourPostBearings& b) {
  return {Ccw(b.b, b.a), Ccw(b.a, b.d), Ccw(b.d, b.c), Ccw(b.c, b.b)};
}

std::optional<ParamError> PaperEq2Options::Validate() const {
  if (!std::isfinite(max_conditioning) || !(max_conditioning > 0.0)) {
    return ParamError{"max_conditioning", "must be finite and > 0 (m/rad)"};
  }
  if (!std::isfinite(bearing_sigma) || !(bearing_sigma > 0.0)) {
    return ParamError{"bearing_sigma", "must be finite and > 0 (rad)"};
  }
  return std::nullopt;
}

PaperFix SolvePaperEq2(const PostRectangle& field, const FourPostBearings& bearings,
                       const PaperEq2Options& options) {
  if (auto e = field.Validate()) throw std::invalid_argument("PostRectangle: " + e->Message());
  if (auto e = options.Validate()) throw std::invalid_argument("PaperEq2Options: " + e->Message());
  PaperFix fix;
  fix.conditioning = kInfinity;
  fix.position_sigma = kInfinity;
  if (!AllFinite(bearings)) return fix;
  fix.angles = PostAnglesOf(bearings);
  const double s1 = std::sin(fix.angles.theta1), s3 = std::sin(fix.angles.theta3);
  // On the line of a short side the circle through its posts is that line: no centre.
  if (std::abs(s1) < 1e-12 || std::abs(s3) < 1e-12) return fix;
  const double L = field.half_length, W = field.half_width;
  const double u = std::cos(fix.angles.theta1) / s1;  // cot theta1
  const double v = std::cos(fix.angles.theta3) / s3;  // cot theta3
  fix.a1 = -L + W * u;
  fix.r1 = W / std::abs(s1);
  fix.a3 = L - W * v;
  fix.r3 = W / std::abs(s3);
  const double D = fix.a3 - fix.a1;
  if (!(std::abs(D) > 1e-12 * L)) return fix;  // the singular circle itself
  // Eq. (2), as printed.
  const double r1s = fix.r1 * fix.r1, r3s = fix.r3 * fix.r3;
  const double X = 0.5 * ((fix.a3 + fix.a1) - (r3s - r1s) / D);
  fix.y_squared = -0.25 * D * D + 0.5 * (r3s + r1s) - 0.25 * (r3s - r1s) * (r3s - r1s) / (D * D);
  const double abs_y = std::sqrt(std::max(fix.y_squared, 0.0));
  // Conditioning: X = L W (u - v) / D, so dX/du = 2 L W a3 / D^2, dX/dv = 2 L W a1 / D^2;
  // Y^2 = r1^2 - (X - a1)^2; du/dtheta1 = -(1 + u^2), dv/dtheta3 = -(1 + v^2).
  const double Xu = 2.0 * L * W * fix.a3 / (D * D);
  const double Xv = 2.0 * L * W * fix.a1 / (D * D);
  const double Y2u = 2.0 * W * W * u - 2.0 * (X - fix.a1) * (Xu - W);
  const double Y2v = -2.0 * (X - fix.a1) * Xv;
  const double du = -(1.0 + u * u), dv = -(1.0 + v * v);
  Eigen::Matrix2d J;
  J << Xu * du, Xv * dv, Y2u * du / (2.0 * W), Y2v * dv / (2.0 * W);
  const double conditioning = ScaledSpectralNorm(J);
  fix.conditioning = std::isfinite(conditioning) ? conditioning : kInfinity;
  // The position's spread at options.bearing_sigma: X to first order; |Y| through the square
  // root of Y^2 moved by its first-order spread (finite where the circles touch, Y = 0).
  const double sigma_x = std::sqrt(2.0) * std::hypot(J(0, 0), J(0, 1)) * options.bearing_sigma;
  const double delta_y2 =
      std::sqrt(2.0) * 2.0 * W * std::hypot(J(1, 0), J(1, 1)) * options.bearing_sigma;
  const double y2 = std::max(fix.y_squared, 0.0);
  const double sigma_y =
      std::max(std::sqrt(y2 + delta_y2) - abs_y, abs_y - std::sqrt(std::max(y2 - delta_y2, 0.0)));
  fix.position_sigma = std::hypot(sigma_x, sigma_y);
  if (!std::isfinite(fix.position_sigma)) fix.position_sigma = kInfinity;
  if (!std::isfinite(X) || !(fix.conditioning <= options.max_conditioning)) return fix;

  bool upper = fix.angles.theta4 >= fix.angles.theta2;  // the paper's rule
  if (options.sign_rule == SignRule::kPredicted) {
    // The candidate whose own four angles are nearest the measured ones (wrapped differences).
    const auto posts = field.Posts();
    const auto misfit = [&](double y) {
      const Pose2 candidate{X, y, 0.0};
      const PostAngles p =
          PostAnglesOf({BearingTo(candidate, posts[0]), BearingTo(candidate, posts[1]),
                        BearingTo(candidate, posts[2]), BearingTo(candidate, posts[3])});
      const PostAngles& m = fix.angles;
      return std::pow(WrapAngle(p.theta1 - m.theta1), 2) +
             std::pow(WrapAngle(p.theta2 - m.theta2), 2) +
             std::pow(WrapAngle(p.theta3 - m.theta3), 2) +
             std::pow(WrapAngle(p.theta4 - m.theta4), 2);
    };
    upper = misfit(abs_y) <= misfit(-abs_y);
  }
  const Vec2 position(X, upper ? abs_y : -abs_y);
  const auto yaw = HeadingFromBearings(position, ToPostBearings(field, bearings));
  if (!yaw) return fix;
  fix.world_T_robot = Pose2{position.x(), position.y(), *yaw};
  fix.singular = false;
  return fix;
}

std::vector<PostBearing> ToPostBearings(const PostRectangle& field,
                                        const FourPostBearings& bearings) {
  const auto posts = field.Posts();
  return {{posts[0], bearings.a},
          {posts[1], bearings.b},
          {posts[2], bearings.c},
          {posts[3], bearings.d}};
}

double BearingTo(const Pose2& world_T_robot, const Vec2& world_p) {
  const Vec2 d = world_p - world_T_robot.translation();
  if (d.x() == 0.0 && d.y() == 0.0) return 0.0;
  return WrapAngle(std::atan2(d.y(), d.x()) - world_T_robot.yaw);
}

std::optional<double> HeadingFromBearings(const Vec2& world_p_robot,
                                          const std::vector<PostBearing>& bearings) {
  if (bearings.empty() || !world_p_robot.allFinite()) return std::nullopt;
  std::vector<double> yaws, weights;
  for (const PostBearing& b : bearings) {
    const Vec2 d = b.world_p_post - world_p_robot;
    if (!std::isfinite(b.bearing) || !d.allFinite() || d.squaredNorm() == 0.0) {
      return std::nullopt;
    }
    yaws.push_back(WrapAngle(std::atan2(d.y(), d.x()) - b.bearing));
    weights.push_back(1.0);
  }
  return CircularMean(yaws.data(), weights.data(), static_cast<int>(yaws.size()));
}

std::optional<ParamError> BearingPoseOptions::Validate() const {
  if (!std::isfinite(bearing_sigma) || !(bearing_sigma > 0.0)) {
    return ParamError{"bearing_sigma", "must be finite and > 0 (rad)"};
  }
  if (max_iterations < 1) return ParamError{"max_iterations", "must be >= 1"};
  if (!std::isfinite(step_tolerance) || !(step_tolerance > 0.0)) {
    return ParamError{"step_tolerance", "must be finite and > 0"};
  }
  if (!std::isfinite(min_information) || !(min_information > 0.0)) {
    return ParamError{"min_information", "must be finite and > 0"};
  }
  return std::nullopt;
}

std::optional<BearingPoseFix> SolveBearingPose(const std::vector<PostBearing>& bearings,
                                               const BearingPoseOptions& options,
                                               const std::optional<PosePrior>& prior,
                                               const std::optional<Pose2>& initial) {
  if (auto e = options.Validate()) {
    throw std::invalid_argument("BearingPoseOptions: " + e->Message());
  }
  if (bearings.size() < (prior ? 1u : 3u)) return std::nullopt;
  for (const PostBearing& b : bearings) {
    if (!std::isfinite(b.bearing) || !b.world_p_post.allFinite()) return std::nullopt;
  }
  // The prior as whitened residuals: L^T (x - mean), L L^T = covariance^-1.
  Mat3 prior_sqrt_information = Mat3::Zero();
  if (prior) {
    const Eigen::LLT<Mat3> llt(prior->covariance.inverse());
    if (!prior->world_T_robot.vector().allFinite() || !prior->covariance.allFinite() ||
        llt.info() != Eigen::Success) {
      return std::nullopt;
    }
    prior_sqrt_information = Mat3(llt.matrixU());
  }
  std::vector<Pose2> starts;
  if (initial) {
    starts.push_back(*initial);
  } else if (prior) {
    starts.push_back(prior->world_T_robot);
  } else {
    for (const int column : {3, 2}) {
      if (const auto start = AlgebraicPose(bearings, column)) starts.push_back(*start);
    }
  }
  std::optional<BearingPoseFix> best;
  double best_cost = kInfinity;
  for (const Pose2& start : starts) {
    if (!start.vector().allFinite()) continue;
    double cost = kInfinity;
    BearingPoseFix fix = Refine(bearings, options, prior, prior_sqrt_information, start, &cost);
    if (cost < best_cost) {
      best_cost = cost;
      best = fix;
    }
  }
  return best;
}

std::optional<ParamError> BearingFilterOptions::Validate() const {
  const std::pair<const char*, double> variances[] = {
      {"translation_variance_per_metre", translation_variance_per_metre},
      {"rotation_variance_per_radian", rotation_variance_per_radian},
      {"rotation_variance_per_metre", rotation_variance_per_metre}};
  for (const auto& [key, value] : variances) {
    if (!std::isfinite(value) || value < 0.0) return ParamError{key, "must be finite and >= 0"};
  }
  if (!std::isfinite(bearing_sigma) || !(bearing_sigma > 0.0)) {
    return ParamError{"bearing_sigma", "must be finite and > 0 (rad)"};
  }
  if (!std::isfinite(gate_sigma) || !(gate_sigma > 0.0)) {
    return ParamError{"gate_sigma", "must be finite and > 0"};
  }
  if (!std::isfinite(pose_gate_chi2) || !(pose_gate_chi2 > 0.0)) {
    return ParamError{"pose_gate_chi2", "must be finite and > 0"};
  }
  return std::nullopt;
}

BearingPoseFilter::BearingPoseFilter(BearingFilterOptions options) : options_(options) {
  if (auto e = options_.Validate()) {
    throw std::invalid_argument("BearingFilterOptions: " + e->Message());
  }
}

void BearingPoseFilter::Initialise(const Pose2& world_T_robot, const Mat3& covariance) {
  world_T_robot_ = Pose2::FromVector(world_T_robot.vector());
  covariance_ = 0.5 * (covariance + covariance.transpose());
  initialised_ = true;
}

void BearingPoseFilter::RequireInitialised() const {
  if (!initialised_) throw std::logic_error("BearingPoseFilter: used before Initialise");
}

void BearingPoseFilter::Predict(const Pose2& robot_increment) {
  RequireInitialised();
  if (!robot_increment.vector().allFinite()) return;
  PredictByOdometry(robot_increment,
                    {options_.translation_variance_per_metre, options_.rotation_variance_per_radian,
                     options_.rotation_variance_per_metre},
                    &world_T_robot_, &covariance_);
}

FilterUpdateCount BearingPoseFilter::UpdateBearings(const std::vector<PostBearing>& bearings) {
  RequireInitialised();
  FilterUpdateCount count;
  const double variance = options_.bearing_sigma * options_.bearing_sigma;
  for (const PostBearing& b : bearings) {
    const Vec2 d = b.world_p_post - world_T_robot_.translation();
    const double d2 = d.squaredNorm();
    if (!std::isfinite(b.bearing) || !b.world_p_post.allFinite() || !(d2 > 1e-12)) {
      ++count.rejected;
      continue;
    }
    // h = atan2(d) - yaw: dh/dx = d_y / d2, dh/dy = -d_x / d2, dh/dyaw = -1.
    const Eigen::RowVector3d H(d.y() / d2, -d.x() / d2, -1.0);
    const double innovation = WrapAngle(b.bearing - BearingTo(world_T_robot_, b.world_p_post));
    const double S = (H * covariance_ * H.transpose())(0, 0) + variance;
    if (innovation * innovation > options_.gate_sigma * options_.gate_sigma * S) {
      ++count.rejected;
      continue;
    }
    const Vec3 K = covariance_ * H.transpose() / S;
    world_T_robot_ = Pose2::FromVector(world_T_robot_.vector() + K * innovation);
    const Mat3 I_KH = Mat3::Identity() - K * H;  // Joseph form: stays symmetric and positive
    covariance_ = I_KH * covariance_ * I_KH.transpose() + variance * K * K.transpose();
    ++count.accepted;
  }
  return count;
}

bool BearingPoseFilter::UpdatePose(const Pose2& world_T_robot, const Mat3& covariance) {
  RequireInitialised();
  if (!world_T_robot.vector().allFinite() || !covariance.allFinite()) return false;
  Vec3 innovation = world_T_robot.vector() - world_T_robot_.vector();
  innovation[2] = WrapAngle(innovation[2]);
  const Mat3 S = covariance_ + 0.5 * (covariance + covariance.transpose());
  const Eigen::LDLT<Mat3> ldlt(S);
  if (ldlt.info() != Eigen::Success) return false;
  const double mahalanobis2 = innovation.dot(ldlt.solve(innovation));
  if (!(mahalanobis2 <= options_.pose_gate_chi2)) return false;
  const Mat3 K = covariance_ * ldlt.solve(Mat3::Identity());
  world_T_robot_ = Pose2::FromVector(world_T_robot_.vector() + K * innovation);
  const Mat3 I_K = Mat3::Identity() - K;
  covariance_ = I_K * covariance_ * I_K.transpose() + K * covariance * K.transpose();
  return true;
}

}  // namespace omnisim::localization
