// The ball's share of an edge pixel's colour, shared by vision's ball measurements (not part
// of the interface).
#pragma once

#include <Eigen/Core>

namespace omnisim::vision::internal {

// The ball's share a of a colour c on the edge between the local ball colour `inside` and the
// local background `outside` (linear light): c = alpha inside + (1 - a) outside, with alpha >= 0
// the ball's own brightness there (a shaded sphere darkens towards its limb), solved in least
// squares over the three channels. Against a background whose colour is (nearly) parallel to
// the ball's (within 18 degrees), or dark (under a quarter of the ball's brightness: a robot,
// where the split would amplify the noise), brightness and share cannot be told apart: a is
// then the projection onto the segment outside -> inside.
class BallShare {
 public:
  BallShare(const Eigen::Vector3d& inside, const Eigen::Vector3d& outside) : inside_(inside), outside_(outside) {
    bb_ = inside.squaredNorm();
    gg_ = outside.squaredNorm();
    bg_ = inside.dot(outside);
    det_ = bb_ * gg_ - bg_ * bg_;
    decompose_ = det_ > 0.1 * bb_ * gg_ && det_ > 0.0 && gg_ > 0.0625 * bb_;
    span_ = inside - outside;
    span2_ = span_.squaredNorm();
  }
  // Not clamped: a caller that needs [0, 1] clamps.
  double operator()(const Eigen::Vector3d& c) const {
    if (decompose_) return 1.0 - (bb_ * outside_.dot(c) - bg_ * inside_.dot(c)) / det_;
    return span2_ > 0.0 ? (c - outside_).dot(span_) / span2_ : 0.0;
  }
  // Whether c is split into the ball's light and the background's (false: against a background
  // parallel to the ball's colour or dark, the projection, which is coverage times brightness).
  bool decomposes() const { return decompose_; }
  // The ball's own light alpha in c where the split is made (1: the whole pixel `inside`).
  double Brightness(const Eigen::Vector3d& c) const {
    return decompose_ ? (gg_ * inside_.dot(c) - bg_ * outside_.dot(c)) / det_ : 0.0;
  }

 private:
  Eigen::Vector3d inside_, outside_, span_;
  double bb_ = 0.0, gg_ = 0.0, bg_ = 0.0, det_ = 0.0, span2_ = 0.0;
  bool decompose_ = false;
};

}  // namespace omnisim::vision::internal
