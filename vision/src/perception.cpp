#include "omnisim/vision/perception.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace omnisim::vision {
namespace {

using localization::BlobShape;
using localization::GoalColour;
using localization::WrapAngle;

int Mod(int a, int n) { return ((a % n) + n) % n; }

// A robot's pixel: its black body, or a team marker with black body below it (a marker band
// sits on the body; a lone "cyan" pixel is more likely blue goal mixed with green carpet).
bool IsRobot(const cv::Mat& labels, int row, int column) {
  const std::uint8_t c = labels.at<std::uint8_t>(row, column);
  if (c == static_cast<std::uint8_t>(ColourClass::kRobot)) return true;
  if (c != static_cast<std::uint8_t>(ColourClass::kMarkerCyan) &&
      c != static_cast<std::uint8_t>(ColourClass::kMarkerMagenta)) {
    return false;
  }
  for (int i = row + 1; i < std::min(row + 10, labels.rows); ++i) {
    if (labels.at<std::uint8_t>(i, column) == static_cast<std::uint8_t>(ColourClass::kRobot)) {
      return true;
    }
  }
  return false;
}

bool InBlob(const Blob& b, int label) {
  return std::find(b.components.begin(), b.components.end(), label) != b.components.end();
}

// The last row of column `column` (unwrapped) that belongs to the blob; -1 if none.
int ColumnBottom(const cv::Mat& components, const Blob& b, int column) {
  const int c = Mod(column, components.cols);
  for (int i = static_cast<int>(b.bottom) - 1; i >= static_cast<int>(b.top); --i) {
    if (InBlob(b, components.at<int>(i, c))) return i;
  }
  return -1;
}

// The blob's last row in `column` when it is the landmark's floor contact: no robot pixel
// in the three rows below it, in this column or its neighbours (a robot in front hides the
// bottom, and the mixed pixels at its edge belong to no class); -1 otherwise.
int FloorContactRow(const cv::Mat& labels, const cv::Mat& components, const Blob& b, int column) {
  const int bottom = ColumnBottom(components, b, column);
  if (bottom < 0) return -1;
  for (int dc = -1; dc <= 1; ++dc) {
    const int c = Mod(column + dc, labels.cols);
    for (int i = bottom + 1; i <= std::min(bottom + 3, labels.rows - 1); ++i) {
      if (IsRobot(labels, i, c)) return -1;
    }
  }
  return bottom;
}

// Share of robot pixels (body or marker) in columns [from, to) (unwrapped), rows [top, bottom).
double RobotShare(const cv::Mat& labels, int from, int to, int top, int bottom) {
  int hits = 0, total = 0;
  for (int j = from; j < to; ++j) {
    const int col = Mod(j, labels.cols);
    for (int i = std::max(0, top); i < std::min(labels.rows, bottom); ++i) {
      hits += IsRobot(labels, i, col) ? 1 : 0;
      ++total;
    }
  }
  return total ? static_cast<double>(hits) / total : 0.0;
}

// Share of columns in [from, to) with at least one robot pixel in rows [top, bottom).
double ColumnsWithRobot(const cv::Mat& labels, int from, int to, int top, int bottom) {
  int hits = 0, total = 0;
  for (int j = from; j < to; ++j) {
    const int col = Mod(j, labels.cols);
    bool any = false;
    for (int i = std::max(0, top); i < std::min(labels.rows, bottom) && !any; ++i) {
      any = IsRobot(labels, i, col);
    }
    hits += any ? 1 : 0;
    ++total;
  }
  return total ? static_cast<double>(hits) / total : 0.0;
}

// `b` shifted by whole turns so that its centre is nearest to column `near`.
Blob ShiftedNear(Blob b, double near, int width) {
  const double centre = 0.5 * (b.left + b.right);
  const double turns = std::round((near - centre) / width);
  b.left += turns * width;
  b.right += turns * width;
  b.centroid_x += turns * width;
  return b;
}

Blob Join(const Blob& a, const Blob& b) {
  Blob j = a;
  j.left = std::min(a.left, b.left);
  j.right = std::max(a.right, b.right);
  j.top = std::min(a.top, b.top);
  j.bottom = std::max(a.bottom, b.bottom);
  j.area = a.area + b.area;
  j.centroid_x = (a.area * a.centroid_x + b.area * b.centroid_x) / j.area;
  j.centroid_y = (a.area * a.centroid_y + b.area * b.centroid_y) / j.area;
  j.split_at_seam = a.split_at_seam || b.split_at_seam;
  j.components.insert(j.components.end(), b.components.begin(), b.components.end());
  return j;
}

double OverlapColumns(const Blob& a, const Blob& b, int width) {
  const Blob s = ShiftedNear(b, 0.5 * (a.left + a.right), width);
  return std::min(a.right, s.right) - std::max(a.left, s.left);
}

// Bearings of panorama columns and ranges of floor contacts, as perception.h states them.
struct Measures {
  const CylindricalProjection& projection;
  const RangeCurve& floor_range;
  const RangeCurve& ball_range;
  const PerceptionOptions& options;

  double Bearing(double column) const {
    return WrapAngle(projection.ColumnAzimuth(column) + options.sensor_yaw);
  }
  // The range of the floor contact of a blob whose last pixel row is `row` (the contact lies
  // bottom_offset_rows below the row's bottom edge), with its sigma (set only with a range).
  std::optional<double> FloorContactRange(int row, double* sigma) const {
    const double radius = projection.RowRadius(row + 1.0 + options.bottom_offset_rows);
    const auto d = floor_range.Distance(radius);
    if (d) *sigma = std::abs(floor_range.Slope(radius)) * options.radius_sigma_px;
    return d;
  }
};

// A classified panorama with the component labels its blobs refer to.
struct LabelledPanorama {
  const cv::Mat& labels;      // CV_8UC1, ColourClass
  const cv::Mat& components;  // CV_32SC1
  int width() const { return labels.cols; }
  int FloorContact(const Blob& b, int column) const {
    return FloorContactRow(labels, components, b, column);
  }
};

// --- Step 3: the blobs of the classes of interest --------------------------------------------

struct ClassBlobs {
  std::vector<Blob> goal_coloured;  // both goal colours, by left edge
  std::vector<Blob> balls, robots;  // largest first
  cv::Mat components;
};

// Every class of interest in one sweep, each blob kept if it has its class's minimum area.
ClassBlobs ExtractClassBlobs(const cv::Mat& labels, const PerceptionOptions& options) {
  ClassBlobs out;
  BlobOptions blob_options = options.blobs;
  blob_options.min_area = 1;
  for (Blob& b : ExtractPanoramaBlobs(labels,
                                      {ColourClass::kGoalYellow, ColourClass::kGoalBlue,
                                       ColourClass::kBall, ColourClass::kRobot},
                                      blob_options, &out.components)) {
    const int min_area = b.colour == ColourClass::kBall    ? options.min_ball_area
                         : b.colour == ColourClass::kRobot ? options.min_robot_area
                                                           : options.min_post_band_area;
    if (b.area < min_area) continue;
    (b.colour == ColourClass::kBall ? out.balls : b.colour == ColourClass::kRobot ? out.robots : out.goal_coloured)
        .push_back(std::move(b));
  }
  std::sort(out.goal_coloured.begin(), out.goal_coloured.end(),
            [](const Blob& a, const Blob& b) { return a.left < b.left; });
  return out;
}

// --- Step 4: corner posts, bands of alternating colours stacked at one azimuth ---------------

// Blob i and the unused blobs stacked with it: overlapping its columns by at least half the
// narrower width, the wider at most twice the narrower plus a pixel.
std::vector<std::size_t> StackedWith(const std::vector<Blob>& blobs, std::size_t i,
                                     const std::vector<bool>& used, int width) {
  std::vector<std::size_t> members = {i};
  for (std::size_t j = 0; j < blobs.size(); ++j) {
    if (j == i || used[j]) continue;
    const double narrow = std::min(blobs[i].width(), blobs[j].width());
    const double wide = std::max(blobs[i].width(), blobs[j].width());
    if (OverlapColumns(blobs[i], blobs[j], width) >= 0.5 * narrow && wide <= 2.0 * narrow + 1.0) {
      members.push_back(j);
    }
  }
  return members;
}

// The members' bands next to the first member, bottom band first, when each touches the one
// below it (at most 3 rows apart) in the other colour; none otherwise.
std::optional<std::vector<Blob>> BandStack(const std::vector<Blob>& blobs,
                                           const std::vector<std::size_t>& members, int width) {
  std::vector<Blob> stack;
  const Blob& first = blobs[members.front()];
  for (std::size_t k : members) {
    stack.push_back(ShiftedNear(blobs[k], 0.5 * (first.left + first.right), width));
  }
  std::sort(stack.begin(), stack.end(),
            [](const Blob& a, const Blob& b) { return a.bottom > b.bottom; });  // bottom first
  bool alternating = true;
  for (std::size_t k = 1; k < stack.size(); ++k) {
    alternating &= stack[k].colour != stack[k - 1].colour &&
                   std::abs(stack[k - 1].top - stack[k].bottom) <= 3.0;
  }
  if (!alternating) return std::nullopt;
  return stack;
}

localization::PostObservation MeasurePost(const LabelledPanorama& panorama,
                                          const std::vector<Blob>& stack, const Measures& m) {
  const Blob& base = stack.front();
  localization::PostObservation p;
  p.side = base.colour == ColourClass::kGoalYellow ? GoalColour::kYellow : GoalColour::kBlue;
  const int bottom = panorama.FloorContact(base, static_cast<int>(std::floor(base.centroid_x)));
  // Three bands: bottom and top name the side. Two: the lower one is the bottom band only
  // if its floor contact shows (a robot in front may hide the real bottom band).
  p.side_known = stack.size() >= 3 || bottom >= 0;
  double sx = 0.0;
  int area = 0;
  for (const Blob& b : stack) {
    sx += b.area * b.centroid_x;
    area += b.area;
  }
  p.bearing = m.Bearing(sx / area);
  if (bottom >= 0) p.range = m.FloorContactRange(bottom, &p.range_sigma);
  p.shape.area_px = area;
  p.shape.k = base.k();
  p.shape.e = EigenArea(base, m.projection);
  return p;
}

// Found first, among all goal-coloured blobs: a near post's top band stands high in the
// panorama, so its own E can reach a far goal's. Marks the blobs taken as bands in *used and
// appends the bands to *bands (when given).
std::vector<localization::PostObservation> FindCornerPosts(const LabelledPanorama& panorama,
                                                           const std::vector<Blob>& blobs,
                                                           const Measures& m, std::vector<bool>* used,
                                                           std::vector<Blob>* bands) {
  std::vector<localization::PostObservation> posts;
  for (std::size_t i = 0; i < blobs.size(); ++i) {
    if ((*used)[i]) continue;
    const std::vector<std::size_t> members = StackedWith(blobs, i, *used, panorama.width());
    if (members.size() < 2) continue;
    const std::optional<std::vector<Blob>> stack = BandStack(blobs, members, panorama.width());
    if (!stack) continue;
    for (std::size_t k : members) (*used)[k] = true;
    posts.push_back(MeasurePost(panorama, *stack, m));
    if (bands) bands->insert(bands->end(), stack->begin(), stack->end());
  }
  return posts;
}

// --- Step 5: goals ----------------------------------------------------------------------------

// The largest of the unused blobs of `colour` with a goal's area and eigen-area, joined with
// the fragments that a robot in front split off (at most max_goal_gap_deg away, the gap mostly
// robot columns); none without a candidate.
std::optional<Blob> FindGoal(const LabelledPanorama& panorama, const std::vector<Blob>& blobs,
                             const std::vector<bool>& used, ColourClass colour, const Measures& m) {
  const int W = panorama.width();
  std::vector<Blob> goals;
  for (std::size_t i = 0; i < blobs.size(); ++i) {
    const Blob& b = blobs[i];
    if (!used[i] && b.colour == colour && b.area >= m.options.min_goal_area &&
        EigenArea(b, m.projection) >= m.options.min_goal_e) {
      goals.push_back(b);
    }
  }
  if (goals.empty()) return std::nullopt;
  std::sort(goals.begin(), goals.end(), [](const Blob& a, const Blob& b) { return a.area > b.area; });
  Blob goal = goals.front();
  const double max_gap = m.options.max_goal_gap_deg * W / 360.0;
  for (std::size_t k = 1; k < goals.size(); ++k) {
    const Blob f = ShiftedNear(goals[k], 0.5 * (goal.left + goal.right), W);
    const double gap_from = f.left > goal.left ? goal.right : f.right;
    const double gap_to = f.left > goal.left ? f.left : goal.left;
    if (gap_to - gap_from > max_gap) continue;
    const int top = static_cast<int>(std::min(goal.top, f.top));
    const int bottom = static_cast<int>(std::max(goal.bottom, f.bottom));
    if (gap_to <= gap_from ||
        ColumnsWithRobot(panorama.labels, static_cast<int>(gap_from), static_cast<int>(gap_to), top,
                         bottom) >= 0.5) {
      goal = Join(goal, f);
    }
  }
  return goal;
}

// The range at the centroid's column, or the nearest column whose bottom is the floor
// contact (a robot in front may hide it): range_centre, its sigma and range_bearing.
void MeasureGoalCentreRange(const LabelledPanorama& panorama, const Blob& goal, const Measures& m,
                            localization::GoalObservation* o) {
  const int centre = static_cast<int>(std::floor(goal.centroid_x));
  const int half_width = static_cast<int>(std::ceil(0.5 * goal.width()));
  for (int step = 0; step <= half_width; ++step) {
    bool found = false;
    for (int column : {centre - step, centre + step}) {
      if (column < goal.left || column >= goal.right) continue;
      const int row = panorama.FloorContact(goal, column);
      if (row < 0) continue;
      o->range_centre = m.FloorContactRange(row, &o->range_centre_sigma);
      o->range_bearing = m.Bearing(column + 0.5);
      found = o->range_centre.has_value();
      if (found) break;
    }
    if (found) break;
  }
}

// The floor contact next to an edge: the lowest of the three columns from `first` inwards
// (`step` +1 or -1), with its sigma and bearing; none when no column shows the contact.
std::optional<double> GoalEdgeRange(const LabelledPanorama& panorama, const Blob& goal, int first,
                                    int step, const Measures& m, double* sigma, double* bearing) {
  int lowest = -1, at = first;
  for (int k = 0; k < 3; ++k) {
    const int column = first + k * step;
    if (column < goal.left || column >= goal.right) break;
    const int row = panorama.FloorContact(goal, column);
    if (row > lowest) {
      lowest = row;
      at = column;
    }
  }
  if (lowest < 0) return std::nullopt;
  *bearing = m.Bearing(at + 0.5);
  return m.FloorContactRange(lowest, sigma);
}

// The goal's edges (occluded where robot pixels lie right beside them), ranges and shape.
localization::GoalObservation MeasureGoal(const LabelledPanorama& panorama, const Blob& goal,
                                          GoalColour colour, const Measures& m) {
  localization::GoalObservation o;
  o.colour = colour;
  o.bearing_cw = m.Bearing(goal.left);
  o.bearing_ccw = m.Bearing(goal.right);
  const int top = static_cast<int>(goal.top), bottom = static_cast<int>(goal.bottom);
  const double occluder_share = m.options.occluder_share;
  o.cw_edge_occluded = RobotShare(panorama.labels, static_cast<int>(goal.left) - 2,
                                  static_cast<int>(goal.left), top, bottom) >= occluder_share;
  o.ccw_edge_occluded = RobotShare(panorama.labels, static_cast<int>(goal.right),
                                   static_cast<int>(goal.right) + 2, top, bottom) >= occluder_share;
  o.bearing_centroid = m.Bearing(goal.centroid_x);
  MeasureGoalCentreRange(panorama, goal, m, &o);
  // The nearest floor contact over all columns.
  int nearest = -1;
  for (int column = static_cast<int>(goal.left); column < static_cast<int>(goal.right); ++column) {
    nearest = std::max(nearest, panorama.FloorContact(goal, column));
  }
  if (nearest >= 0) o.range_min = m.FloorContactRange(nearest, &o.range_min_sigma);
  o.range_cw = GoalEdgeRange(panorama, goal, static_cast<int>(goal.left), 1, m, &o.range_cw_sigma,
                             &o.range_cw_bearing);
  o.range_ccw = GoalEdgeRange(panorama, goal, static_cast<int>(goal.right) - 1, -1, m,
                              &o.range_ccw_sigma, &o.range_ccw_bearing);
  o.shape.area_px = goal.area;
  o.shape.k = goal.k();
  o.shape.e = EigenArea(goal, m.projection);
  o.shape.centroid_lean = (goal.centroid_x - 0.5 * (goal.left + goal.right)) / (0.5 * goal.width());
  return o;
}

// --- Step 6: the ball -------------------------------------------------------------------------

// The largest ball-coloured blob that fills its box like a ball and has a range.
std::optional<localization::BallObservation> FindBall(const std::vector<Blob>& balls, const Measures& m) {
  for (const Blob& b : balls) {
    if (b.k() < m.options.ball_min_k) continue;
    const double radius = m.projection.RowRadius(b.centroid_y);
    const auto range = m.ball_range.Distance(radius);
    if (!range) continue;
    localization::BallObservation ball;
    ball.bearing = m.Bearing(b.centroid_x);
    ball.range = *range;
    ball.range_sigma = std::abs(m.ball_range.Slope(radius)) * m.options.radius_sigma_px;
    ball.shape.area_px = b.area;
    ball.shape.k = b.k();
    ball.shape.e = EigenArea(b, m.projection);
    ball.split_at_seam = b.split_at_seam;
    return ball;
  }
  return std::nullopt;
}

// --- Step 7: robots ---------------------------------------------------------------------------

// Every robot blob but the robot's own body is an obstacle; the blobs kept go to *kept (when
// given).
std::vector<localization::ObstacleObservation> FindObstacles(const LabelledPanorama& panorama,
                                                             const std::vector<Blob>& robots,
                                                             const Measures& m, std::vector<Blob>* kept) {
  std::vector<localization::ObstacleObservation> obstacles;
  for (const Blob& b : robots) {
    if (b.width() > m.options.own_body_columns * panorama.width()) continue;  // the robot's own body
    localization::ObstacleObservation o;
    o.bearing_cw = m.Bearing(b.left);
    o.bearing_ccw = m.Bearing(b.right);
    const int bottom = ColumnBottom(panorama.components, b, static_cast<int>(std::floor(b.centroid_x)));
    double sigma = 0.0;
    if (bottom >= 0) o.range = m.FloorContactRange(bottom, &sigma);
    obstacles.push_back(o);
    if (kept) kept->push_back(b);
  }
  return obstacles;
}

}  // namespace

std::optional<core::ParamError> PerceptionOptions::Validate() const {
  using core::ParamError;
  for (const auto& [key, area] : {std::pair<const char*, int>{"blobs.min_area", blobs.min_area},
                                  {"min_goal_area", min_goal_area},
                                  {"min_post_band_area", min_post_band_area},
                                  {"min_ball_area", min_ball_area},
                                  {"min_robot_area", min_robot_area}}) {
    if (area < 1) return ParamError{key, "must be >= 1 pixel"};
  }
  if (!(min_goal_e >= 0.0)) return ParamError{"min_goal_e", "must be >= 0"};
  if (!(ball_min_k >= 0.0 && ball_min_k <= 1.0)) return ParamError{"ball_min_k", "must lie in [0, 1]"};
  if (!(own_body_columns > 0.0 && own_body_columns <= 1.0)) {
    return ParamError{"own_body_columns", "must lie in (0, 1]"};
  }
  if (!(max_goal_gap_deg >= 0.0 && max_goal_gap_deg < 180.0)) {
    return ParamError{"max_goal_gap_deg", "must lie in [0, 180)"};
  }
  if (!(occluder_share > 0.0 && occluder_share <= 1.0)) return ParamError{"occluder_share", "must lie in (0, 1]"};
  if (!(radius_sigma_px > 0.0)) return ParamError{"radius_sigma_px", "must be > 0"};
  if (!(std::abs(bottom_offset_rows) <= 2.0)) return ParamError{"bottom_offset_rows", "must lie in [-2, 2]"};
  if (!std::isfinite(sensor_yaw)) return ParamError{"sensor_yaw", "must be finite"};
  return std::nullopt;
}

Sun2004Perception::Sun2004Perception(CylindricalProjection projection, ColourLut colours,
                                     RangeCurve floor_range, RangeCurve ball_range,
                                     PerceptionOptions options)
    : projection_(std::move(projection)),
      colours_(std::move(colours)),
      floor_range_(std::move(floor_range)),
      ball_range_(std::move(ball_range)),
      options_(options) {
  if (const auto error = options_.Validate()) {
    throw std::invalid_argument("PerceptionOptions: " + error->Message());
  }
}

localization::Observations Sun2004Perception::Process(const cv::Mat& image, double time,
                                                      PerceptionDebug* debug) const {
  if (image.type() != CV_8UC3 || image.size() != projection_.source_size()) {
    throw std::invalid_argument("Sun2004Perception: the image must be CV_8UC3 of the camera's size");
  }
  cv::Mat panorama, labels;
  projection_.Apply(image, &panorama);
  colours_.Classify(panorama, &labels);
  if (debug) debug->panorama = panorama;
  return FromLabels(labels, time, debug);
}

localization::Observations Sun2004Perception::FromLabels(const cv::Mat& labels, double time,
                                                         PerceptionDebug* debug) const {
  localization::Observations obs;
  obs.time = time;
  if (debug) debug->labels = labels;
  const Measures m{projection_, floor_range_, ball_range_, options_};
  const ClassBlobs blobs = ExtractClassBlobs(labels, options_);
  const LabelledPanorama panorama{labels, blobs.components};
  std::vector<bool> used(blobs.goal_coloured.size(), false);
  obs.posts = FindCornerPosts(panorama, blobs.goal_coloured, m, &used, debug ? &debug->post_bands : nullptr);
  const ColourClass goal_classes[2] = {ColourClass::kGoalYellow, ColourClass::kGoalBlue};
  const GoalColour goal_colours[2] = {GoalColour::kYellow, GoalColour::kBlue};
  for (int g = 0; g < 2; ++g) {
    const std::optional<Blob> goal = FindGoal(panorama, blobs.goal_coloured, used, goal_classes[g], m);
    if (!goal) continue;
    obs.goals.push_back(MeasureGoal(panorama, *goal, goal_colours[g], m));
    if (debug) debug->goal_blobs.push_back(*goal);
  }
  if (debug) debug->ball_blobs = blobs.balls;
  obs.ball = FindBall(blobs.balls, m);
  obs.obstacles = FindObstacles(panorama, blobs.robots, m, debug ? &debug->robot_blobs : nullptr);
  return obs;
}

KComparison CompareK(const Sun2004Perception& perception, const cv::Mat& image,
                     const localization::Observations& observations, const PerceptionDebug& debug) {
  const ColourClass classes[3] = {ColourClass::kGoalYellow, ColourClass::kGoalBlue, ColourClass::kBall};
  KComparison k;
  for (int c = 0; c < 2; ++c) {
    for (const Blob& b : debug.goal_blobs) {
      if (b.colour == classes[c]) k.panorama[c] = b.k();
    }
  }
  const bool ball = observations.ball.has_value() && !debug.ball_blobs.empty();
  if (ball) k.panorama[2] = debug.ball_blobs.front().k();
  cv::Mat labels;
  perception.colours().Classify(image, &labels);
  for (int c = 0; c < 3; ++c) {
    if (c == 2 && !ball) continue;
    const std::vector<CircularBlob> blobs =
        ExtractCircularBlobs(labels, classes[c], perception.projection().circle());
    if (!blobs.empty()) k.original[c] = blobs.front().box.k();
  }
  return k;
}

Sun2004Perception MakeSun2004Perception(const optics::Camera& camera, double sensor_height,
                                        double ball_radius, const ColourThresholds& colours,
                                        PerceptionOptions options) {
  const ImageCircle ring = CylindricalProjection::RingOf(camera);
  const cv::Size size(camera.image().width, camera.image().height);
  return Sun2004Perception(CylindricalProjection::FromCircle(ring, size, PaperPanoramaSize(size)),
                           ColourLut(colours),
                           RangeCurve::CameraModelAt(camera, sensor_height, 0.0),
                           RangeCurve::CameraModelAt(camera, sensor_height, ball_radius),
                           options);
}

}  // namespace omnisim::vision
