#include "omnisim/sim/simulation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <btBulletDynamicsCommon.h>

#include "omnisim/core/math.h"
#include "omnisim/sim/odometry.h"
#include "omnisim/sim/random.h"

namespace omnisim::sim {

namespace {

// Collision groups: the ground touches only the ball; robots never touch the ground (their
// traction model stands in for the wheels).
constexpr int kGroupGround = 1 << 1;
constexpr int kGroupObstacle = 1 << 2;
constexpr int kGroupRobot = 1 << 3;
constexpr int kGroupBall = 1 << 4;

// User indices on Bullet bodies, to tell robots apart in contact manifolds.
constexpr int kKindStatic = 0;
constexpr int kKindBall = 1;
constexpr int kKindRobot = 2;

// A contact closer than this counts as touching (m); Bullet keeps speculative points a few
// millimetres apart.
constexpr double kTouchDistance = 0.002;
// Contact manifolds and collision algorithms Bullet keeps in its pools before it goes to the
// heap (Impl::Impl).
constexpr int kContactPoolSize = 128;

btVector3 ToBt(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 FromBt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

btTransform ToBt(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d r = t.linear();
  btMatrix3x3 basis(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1),
                    r(2, 2));
  return btTransform(basis, ToBt(t.translation()));
}

std::unique_ptr<btCollisionShape> MakeShape(const Shape& shape) {
  if (const auto* box = std::get_if<BoxShape>(&shape))
    return std::make_unique<btBoxShape>(ToBt(0.5 * box->size));
  if (const auto* cylinder = std::get_if<CylinderShape>(&shape))
    return std::make_unique<btCylinderShapeZ>(
        btVector3(cylinder->radius, cylinder->radius, 0.5 * cylinder->height));
  if (const auto* sphere = std::get_if<SphereShape>(&shape))
    return std::make_unique<btSphereShape>(sphere->radius);
  return std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0);
}

double YawOf(const btTransform& t) {
  const btMatrix3x3& r = t.getBasis();
  return std::atan2(r[1][0], r[0][0]);
}

bool Finite(const btVector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

Vec2 Rotate(double yaw, const Vec2& v) {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

Vec2 ClampNorm(const Vec2& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Vec2(v * (max_norm / n)) : v;
}

double ClampAbs(double v, double max_abs) { return std::clamp(v, -max_abs, max_abs); }

struct RobotRuntime {
  std::unique_ptr<btCollisionShape> shape;
  std::unique_ptr<btRigidBody> body;
  Eigen::MatrixXd wheel_jacobian;  // rad/s per body twist
  double base_radius = 0.0;        // m, lever arm of the traction torque
  double inertia_z = 0.0;          // kg m^2
  double half_height = 0.0;        // m, height of the centre of mass
  Odometry odometry;
  Rng swing_rng;
  Vec2 target_world_v = Vec2::Zero();  // m/s, wheels' surface velocity in the world this step
};

// Bullet's sequential-impulse solver resists rolling with two torsional constraints per contact,
// about the fixed tangent axes btPlaneSpace1(normal) (world x and y on the floor), each clamped
// to the rolling-friction limit on its own. That limit is a box, not a disc: a ball rolling at
// 45 degrees to the x axis was braked sqrt(2) times harder than one rolling along it, and one at
// 30 degrees felt more torque across its heading than along it and curved towards the nearer
// axis (a 6 m/s kick at 30 degrees turned to 0 degrees within 2.5 s). The row across the rolling
// direction also held the spin's direction fixed against the sliding friction, so a kicked ball
// left at the angle of its first step's torque. This solver re-aims each contact's two rolling
// rows after Bullet has built them: the first about the pair's rolling axis (or, before the
// ball turns, the axis about which the friction against its slip will turn it), with Bullet's
// limit, and the second, across, with none. Rolling resistance is then a torque of Bullet's
// magnitude against the rolling, the same in every direction. A contact that neither rolls nor
// slips keeps Bullet's two rows, which hold it in every direction.
class IsotropicRollingSolver : public btSequentialImpulseConstraintSolver {
 protected:
  void convertContacts(btPersistentManifold** manifolds, int count,
                       const btContactSolverInfo& info) override {
    btSequentialImpulseConstraintSolver::convertContacts(manifolds, count, info);
    btConstraintArray& rows = m_tmpSolverContactRollingFrictionConstraintPool;
    // Each contact adds its rows together: the spin row about the normal, then the two rolling
    // rows (convertContact); all three carry the contact's index in m_frictionIndex.
    for (int first = 0; first < rows.size();) {
      int end = first + 1;
      while (end < rows.size() && rows[end].m_frictionIndex == rows[first].m_frictionIndex) ++end;
      AimRollingRows(first, end);
      first = end;
    }
  }

 private:
  static constexpr btScalar kRollingRate = 1e-6;  // rad/s: slower counts as not rolling
  static constexpr btScalar kSlipSpeed = 1e-6;    // m/s: slower counts as not slipping

  void AimRollingRows(int first, int end) {
    btConstraintArray& rows = m_tmpSolverContactRollingFrictionConstraintPool;
    const btSolverConstraint& contact =
        m_tmpSolverContactConstraintPool[rows[first].m_frictionIndex];
    auto* point = static_cast<btManifoldPoint*>(contact.m_originalContactPoint);
    if (point == nullptr) return;
    const btVector3 normal = point->m_normalWorldOnB;
    int rolling[2] = {-1, -1};
    int found = 0;
    for (int i = first; i < end; ++i) {
      // setupTorsionalFrictionConstraint stores the row's axis in m_relpos2CrossNormal.
      if (std::abs(rows[i].m_relpos2CrossNormal.dot(normal)) > 1e-6) continue;
      if (found == 2) return;  // not the layout convertContact builds: leave Bullet's rows
      rolling[found++] = i;
    }
    if (found != 2) return;
    const int a = rows[first].m_solverBodyIdA;
    const int b = rows[first].m_solverBodyIdB;
    btSolverBody& body_a = m_tmpSolverBodyPool[a];
    btSolverBody& body_b = m_tmpSolverBodyPool[b];
    const btVector3 omega = (body_a.m_angularVelocity + body_a.m_externalTorqueImpulse) -
                            (body_b.m_angularVelocity + body_b.m_externalTorqueImpulse);
    btVector3 axis = omega - omega.dot(normal) * normal;
    if (axis.length() < kRollingRate) {
      btVector3 v_a, v_b;
      body_a.getVelocityInLocalPointNoDelta(
          point->getPositionWorldOnA() - body_a.getWorldTransform().getOrigin(), v_a);
      body_b.getVelocityInLocalPointNoDelta(
          point->getPositionWorldOnB() - body_b.getWorldTransform().getOrigin(), v_b);
      btVector3 slip = v_a - v_b;
      slip -= slip.dot(normal) * normal;
      if (slip.length() < kSlipSpeed) return;  // at rest on this contact: Bullet's rows hold it
      axis = normal.cross(slip);  // friction against the slip turns the pair about this axis
    }
    axis.normalize();
    const btVector3 zero(0, 0, 0);
    const btVector3 axes[2] = {axis, normal.cross(axis)};
    for (int k = 0; k < 2; ++k) {
      btSolverConstraint& row = rows[rolling[k]];
      const int index = row.m_frictionIndex;
      const btScalar limit = k == 0 ? row.m_friction : btScalar(0);
      setupTorsionalFrictionConstraint(row, axes[k], a, b, *point, limit, zero, zero, nullptr,
                                       nullptr, 1.0);
      row.m_frictionIndex = index;
    }
  }
};

}  // namespace

struct Simulation::Impl {
  SimModel model;
  std::uint64_t seed = 0;
  SimState state;

  std::unique_ptr<btDefaultCollisionConfiguration> collision_configuration;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<IsotropicRollingSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;

  std::vector<std::unique_ptr<btCollisionShape>> static_shapes;
  std::vector<std::unique_ptr<btRigidBody>> static_bodies;
  std::unique_ptr<btCollisionShape> ball_shape;
  std::unique_ptr<btRigidBody> ball;
  std::vector<RobotRuntime> robots;

  std::vector<Kick> kicks;  // sorted by time; equal times keep their scheduling order
  std::size_t next_kick = 0;

  Impl(SimModel m, std::uint64_t s);
  ~Impl();

  void BuildStatics();
  void BuildBall();
  void BuildRobots();
  void PlaceBall(const Vec3& world_p, const Vec3& world_v, const Vec3& world_omega);
  void ResetRobot(std::size_t i) { PlaceRobot(i, model.robots[i].initial_world_T_robot); }
  void PlaceRobot(std::size_t i, const Pose2& pose);
  void ApplyKick(const Kick& kick);
  void ApplyWheels(std::size_t i, double dt, double g);
  void ApplyAirForces();
  int ImpactSubsteps(const btVector3& v, double dt) const;
  void AfterStep(double dt);
  void UpdateContacts();
  void ReadBall();
};

Simulation::Impl::Impl(SimModel m, std::uint64_t s) : model(std::move(m)), seed(s) {
  // Bullet's default pools hold 4096 contact manifolds and 4096 collision algorithms, which
  // its constructor writes through (about 7 MB in this float64 build): page faults and a memset
  // that were 40 % of a short sweep job's CPU time (docs/benchmarks.md, "Sweeps"). A world here
  // has a few dozen bodies; past the pools Bullet allocates from the heap (the dispatcher's
  // default), so a bigger scene costs speed, never a contact, and the simulated bytes do not
  // depend on where a manifold lives (test RobotCollision.MorePairsThanBulletsPoolsAllStall).
  btDefaultCollisionConstructionInfo pools;
  pools.m_defaultMaxPersistentManifoldPoolSize = kContactPoolSize;
  pools.m_defaultMaxCollisionAlgorithmPoolSize = kContactPoolSize;
  collision_configuration = std::make_unique<btDefaultCollisionConfiguration>(pools);
  dispatcher = std::make_unique<btCollisionDispatcher>(collision_configuration.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  solver = std::make_unique<IsotropicRollingSolver>();
  world = std::make_unique<btDiscreteDynamicsWorld>(dispatcher.get(), broadphase.get(),
                                                    solver.get(), collision_configuration.get());
  world->setGravity(ToBt(model.world.gravity));
  btContactSolverInfo& info = world->getSolverInfo();
  info.m_numIterations = model.solver_iterations;
  // Two friction directions per contact, so that a rolling or spinning ball is held in both.
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  // Always correct penetration by split impulses (a separate position push). Bullet's default
  // folds shallow penetrations (< 4 cm) into the velocity (Baumgarte, erp 0.2), which adds
  // erp * depth / dt to every bounce: +1.2 m/s for a ball dropped from 2 m at dt = 1 ms.
  info.m_splitImpulse = 1;
  info.m_splitImpulsePenetrationThreshold = BT_LARGE_FLOAT;
  BuildStatics();
  BuildBall();
  BuildRobots();
  ReadBall();
}

Simulation::Impl::~Impl() {
  for (auto& r : robots) world->removeRigidBody(r.body.get());
  if (ball) world->removeRigidBody(ball.get());
  for (auto& b : static_bodies) world->removeRigidBody(b.get());
}

void Simulation::Impl::BuildStatics() {
  for (const StaticCollider& collider : model.world.colliders) {
    auto shape = MakeShape(collider.shape);
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape.get(), btVector3(0, 0, 0));
    info.m_startWorldTransform = ToBt(collider.world_T_body);
    info.m_restitution = collider.material.restitution;
    info.m_friction = collider.material.friction;
    // Bullet's rolling friction is a lever arm (m): the torque limit is rolling * N.
    info.m_rollingFriction = collider.material.rolling_resistance * model.ball.radius;
    info.m_spinningFriction = collider.material.rolling_resistance * model.ball.radius;
    auto body = std::make_unique<btRigidBody>(info);
    body->setUserIndex(kKindStatic);
    if (collider.role == ColliderRole::kGround) {
      world->addRigidBody(body.get(), kGroupGround, kGroupBall);
    } else {
      world->addRigidBody(body.get(), kGroupObstacle, kGroupRobot | kGroupBall);
    }
    static_shapes.push_back(std::move(shape));
    static_bodies.push_back(std::move(body));
  }
}

void Simulation::Impl::BuildBall() {
  const BallSpec& spec = model.ball;
  ball_shape = std::make_unique<btSphereShape>(spec.radius);
  const double inertia = spec.inertia_factor * spec.mass * spec.radius * spec.radius;
  btRigidBody::btRigidBodyConstructionInfo info(spec.mass, nullptr, ball_shape.get(),
                                                btVector3(inertia, inertia, inertia));
  info.m_startWorldTransform = btTransform(btQuaternion::getIdentity(),
                                           ToBt(model.ball_initial_position));
  // The surfaces carry the pair coefficients (world.h): Bullet multiplies by these.
  info.m_restitution = 1.0;
  info.m_friction = 1.0;
  info.m_rollingFriction = 0.0;
  info.m_spinningFriction = 0.0;
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  ball = std::make_unique<btRigidBody>(info);
  ball->setUserIndex(kKindBall);
  ball->setActivationState(DISABLE_DEACTIVATION);
  // Only penetrating contacts act on the ball. Bullet's speculative contacts (points still a few
  // millimetres apart) otherwise stop the ball at the gap and lose most of the restitution.
  ball->setContactProcessingThreshold(0.0);
  world->addRigidBody(ball.get(), kGroupBall,
                      kGroupGround | kGroupObstacle | kGroupRobot);
}

void Simulation::Impl::BuildRobots() {
  state.robots.resize(model.robots.size());
  for (std::size_t i = 0; i < model.robots.size(); ++i) {
    const RobotSpec& spec = model.robots[i];
    RobotRuntime runtime{
        nullptr, nullptr, WheelJacobian(spec.wheels), WheelBaseRadius(spec.wheels), 0.0,
        0.5 * spec.height,
        Odometry(spec.wheels, spec.odometry, DeriveSeed(seed, Stream::kOdometry, i)),
        Rng(DeriveSeed(seed, Stream::kMountSwing, i))};
    if (const auto* circle = std::get_if<CircleFootprint>(&spec.footprint)) {
      runtime.shape = std::make_unique<btCylinderShapeZ>(
          btVector3(circle->radius, circle->radius, 0.5 * spec.height));
    } else {
      const auto& rectangle = std::get<RectangleFootprint>(spec.footprint);
      runtime.shape = std::make_unique<btBoxShape>(
          btVector3(0.5 * rectangle.length, 0.5 * rectangle.width, 0.5 * spec.height));
    }
    btVector3 inertia(0, 0, 0);
    runtime.shape->calculateLocalInertia(spec.mass, inertia);
    runtime.inertia_z = inertia.z();
    btRigidBody::btRigidBodyConstructionInfo info(spec.mass, nullptr, runtime.shape.get(),
                                                  inertia);
    info.m_restitution = spec.material.restitution;
    info.m_friction = spec.material.friction;
    info.m_rollingFriction = 0.0;
    info.m_spinningFriction = 0.0;
    info.m_linearDamping = 0.0;
    info.m_angularDamping = 0.0;
    runtime.body = std::make_unique<btRigidBody>(info);
    runtime.body->setUserIndex(kKindRobot);
    runtime.body->setUserIndex2(static_cast<int>(i));
    runtime.body->setActivationState(DISABLE_DEACTIVATION);
    // Upright and on the floor: x, y and yaw only.
    runtime.body->setFlags(runtime.body->getFlags() | BT_DISABLE_WORLD_GRAVITY);
    runtime.body->setLinearFactor(btVector3(1, 1, 0));
    runtime.body->setAngularFactor(btVector3(0, 0, 1));
    world->addRigidBody(runtime.body.get(), kGroupRobot,
                        kGroupObstacle | kGroupRobot | kGroupBall);
    runtime.body->setGravity(btVector3(0, 0, 0));
    robots.push_back(std::move(runtime));

    RobotState& rs = state.robots[i];
    rs.wheel_angles = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(spec.wheels.size()));
    // The tilt starts in its stationary distribution.
    rs.mount_roll = spec.mount_swing.roll_stddev * robots[i].swing_rng.Normal();
    rs.mount_pitch = spec.mount_swing.pitch_stddev * robots[i].swing_rng.Normal();
    ResetRobot(i);
  }
}

void Simulation::Impl::PlaceRobot(std::size_t i, const Pose2& pose) {
  RobotRuntime& r = robots[i];
  const btTransform t(btQuaternion(btVector3(0, 0, 1), pose.yaw),
                      btVector3(pose.x, pose.y, r.half_height));
  r.body->setWorldTransform(t);
  r.body->setInterpolationWorldTransform(t);
  r.body->setLinearVelocity(btVector3(0, 0, 0));
  r.body->setAngularVelocity(btVector3(0, 0, 0));
  r.body->setInterpolationLinearVelocity(btVector3(0, 0, 0));
  r.body->setInterpolationAngularVelocity(btVector3(0, 0, 0));
  r.body->clearForces();
  if (r.body->getBroadphaseHandle() != nullptr) {
    world->getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(
        r.body->getBroadphaseHandle(), dispatcher.get());
    world->updateSingleAabb(r.body.get());
  }
  RobotState& rs = state.robots[i];
  rs.world_T_robot = Pose2{pose.x, pose.y, WrapAngle(pose.yaw)};
  rs.world_v_robot = Twist2{};
  rs.wheel_twist_robot = Twist2{};
}

void Simulation::Impl::PlaceBall(const Vec3& world_p, const Vec3& world_v,
                                 const Vec3& world_omega) {
  btTransform t = ball->getWorldTransform();
  t.setOrigin(ToBt(world_p));
  ball->setWorldTransform(t);
  ball->setInterpolationWorldTransform(t);
  ball->setLinearVelocity(ToBt(world_v));
  ball->setAngularVelocity(ToBt(world_omega));
  ball->setInterpolationLinearVelocity(ToBt(world_v));
  ball->setInterpolationAngularVelocity(ToBt(world_omega));
  ball->clearForces();
  // Drop the ball's cached contacts (and their warm-start impulses) from where it was.
  if (ball->getBroadphaseHandle() != nullptr) {
    world->getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(
        ball->getBroadphaseHandle(), dispatcher.get());
    world->updateSingleAabb(ball.get());
  }
  ReadBall();
}

void Simulation::Impl::ApplyKick(const Kick& kick) {
  Kick k = kick;
  Vec3 world_p = FromBt(ball->getWorldTransform().getOrigin());
  Vec3 world_v_kicker = Vec3::Zero();
  if (!kick.robot.empty()) {
    std::size_t index = 0;
    while (model.robots[index].name != kick.robot) ++index;  // validated when scheduled
    const RobotRuntime& r = robots[index];
    const btTransform& t = r.body->getWorldTransform();
    const double yaw = YawOf(t);
    const Pose2 world_T_robot{t.getOrigin().x(), t.getOrigin().y(), yaw};
    const Vec2 world_p_kicker = world_T_robot * model.robots[index].robot_p_kicker;
    world_p = Vec3(world_p_kicker.x(), world_p_kicker.y(), model.ball.radius);
    const Vec3 v = FromBt(r.body->getLinearVelocity());
    const Vec3 omega = FromBt(r.body->getAngularVelocity());
    const Vec3 lever(world_p.x() - world_T_robot.x, world_p.y() - world_T_robot.y, 0.0);
    world_v_kicker = Vec3(v.x(), v.y(), 0.0) + omega.cross(lever);
    k.azimuth = yaw + kick.azimuth;
  } else if (kick.world_p_ball) {
    world_p = *kick.world_p_ball;
  }
  const Eigen::Matrix3d world_R_kick =
      Eigen::AngleAxisd(k.azimuth, Vec3::UnitZ()).toRotationMatrix();
  PlaceBall(world_p, world_v_kicker + KickVelocity(k), world_R_kick * kick.kick_omega_ball);
}

void Simulation::Impl::ApplyWheels(std::size_t i, double dt, double g) {
  const RobotSpec& spec = model.robots[i];
  const RobotLimits& limits = spec.limits;
  RobotRuntime& r = robots[i];
  RobotState& rs = state.robots[i];

  // 1. Limits: speed, then acceleration relative to what the wheels do now.
  Twist2 target = rs.command_robot;
  if (spec.drive == DriveKind::kDifferential) target.vy = 0.0;
  const Vec2 target_v = ClampNorm(Vec2(target.vx, target.vy), limits.max_speed);
  const double target_omega = ClampAbs(target.omega, limits.max_omega);
  const Vec2 wheel_v(rs.wheel_twist_robot.vx, rs.wheel_twist_robot.vy);
  const Vec2 new_v = wheel_v + ClampNorm(target_v - wheel_v, limits.max_acceleration * dt);
  const double new_omega =
      rs.wheel_twist_robot.omega +
      ClampAbs(target_omega - rs.wheel_twist_robot.omega, limits.max_angular_acceleration * dt);
  rs.wheel_twist_robot = Twist2{new_v.x(), new_v.y(), new_omega};

  // 2. Traction: push the body towards the wheels' motion, within the carpet's grip.
  btRigidBody& body = *r.body;
  const double yaw = YawOf(body.getWorldTransform());
  r.target_world_v = Rotate(yaw, new_v);
  const btVector3 v = body.getLinearVelocity();
  const double max_impulse = spec.traction_coefficient * spec.mass * g * dt;
  const Vec2 impulse = ClampNorm(spec.mass * (r.target_world_v - Vec2(v.x(), v.y())),
                                 max_impulse);
  const double angular_impulse =
      ClampAbs(r.inertia_z * (new_omega - body.getAngularVelocity().z()),
               max_impulse * r.base_radius);
  body.applyCentralImpulse(btVector3(impulse.x(), impulse.y(), 0.0));
  body.applyTorqueImpulse(btVector3(0.0, 0.0, angular_impulse));
}

void Simulation::Impl::ApplyAirForces() {
  const BallSpec& spec = model.ball;
  const double rho = model.world.air_density;
  if (rho <= 0.0) return;
  const Vec3 v = FromBt(ball->getLinearVelocity());
  const double speed = v.norm();
  if (speed <= 0.0) return;
  const double area = core::kPi * spec.radius * spec.radius;
  Vec3 force = -0.5 * rho * spec.drag_coefficient * area * speed * v;
  if (spec.magnus_lift_slope > 0.0) {
    const Vec3 omega = FromBt(ball->getAngularVelocity());
    const Vec3 side = omega.cross(v);
    const double side_norm = side.norm();
    if (side_norm > 0.0) {
      const double spin_ratio = spec.radius * omega.norm() / speed;
      const double lift = std::min(spec.magnus_lift_slope * spin_ratio, spec.magnus_max_lift);
      force += 0.5 * rho * area * lift * speed * speed * (side / side_norm);
    }
  }
  ball->applyCentralForce(ToBt(force));
}

// Sweeps the ball and keeps, over every surface it would reach this step (its first touch of
// each object), the fastest approach along that surface's normal: a ball rolling on the floor
// does not approach the floor, while it can approach a post in the same step.
struct BallSweep : btCollisionWorld::ConvexResultCallback {
  BallSweep(const btVector3& velocity, const btCollisionObject* ball) : v(velocity), self(ball) {
    m_collisionFilterGroup = kGroupBall;
    m_collisionFilterMask = kGroupGround | kGroupObstacle | kGroupRobot;
  }
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    return proxy->m_clientObject != self && ConvexResultCallback::needsCollision(proxy);
  }
  btScalar addSingleResult(btCollisionWorld::LocalConvexResult& hit, bool normal_in_world) override {
    const btVector3 normal = normal_in_world ? hit.m_hitNormalLocal
                                             : hit.m_hitCollisionObject->getWorldTransform().getBasis() *
                                                   hit.m_hitNormalLocal;
    approach = std::max(approach, -v.dot(normal));
    return m_closestHitFraction;  // unchanged: every object's first touch is reported
  }
  btVector3 v;
  const btCollisionObject* self;
  double approach = 0.0;  // m/s, the fastest approach to a surface reached in this step
};

// How many equal sub-steps this step needs so that the ball goes at most max_impact_depth into
// what it would hit: the ball is swept along `v`, its velocity after this step's forces
// (Bullet's semi-implicit Euler moves it by v dt), and the fastest normal approach to a surface
// it reaches counts. 1 when it approaches nothing that fast, or moves less than max_impact_depth.
int Simulation::Impl::ImpactSubsteps(const btVector3& v, double dt) const {
  constexpr int kMaxSubsteps = 256;  // 0.5 mm at 128 m/s
  const double depth = model.max_impact_depth;
  if (!(v.length() * dt > depth)) return 1;
  const btTransform from = ball->getWorldTransform();
  btTransform to = from;
  to.setOrigin(from.getOrigin() + v * dt);
  BallSweep sweep(v, ball.get());
  world->convexSweepTest(static_cast<const btConvexShape*>(ball_shape.get()), from, to, sweep);
  if (!(sweep.approach * dt > depth)) return 1;
  return static_cast<int>(std::min<double>(kMaxSubsteps, std::ceil(sweep.approach * dt / depth)));
}

void Simulation::Impl::UpdateContacts() {
  for (RobotState& rs : state.robots) rs.in_contact = false;
  const int manifolds = dispatcher->getNumManifolds();
  for (int m = 0; m < manifolds; ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    bool touching = false;
    for (int p = 0; p < manifold->getNumContacts(); ++p)
      touching = touching || manifold->getContactPoint(p).getDistance() < kTouchDistance;
    if (!touching) continue;
    for (const btCollisionObject* object : {manifold->getBody0(), manifold->getBody1()}) {
      if (object->getUserIndex() == kKindRobot)
        state.robots[static_cast<std::size_t>(object->getUserIndex2())].in_contact = true;
    }
  }
}

void Simulation::Impl::ReadBall() {
  state.ball.world_p_ball = FromBt(ball->getWorldTransform().getOrigin());
  state.ball.world_v_ball = FromBt(ball->getLinearVelocity());
  state.ball.world_omega_ball = FromBt(ball->getAngularVelocity());
}

void Simulation::Impl::AfterStep(double dt) {
  // Numerical trouble: reset and count, never throw mid-run.
  if (!Finite(ball->getWorldTransform().getOrigin()) || !Finite(ball->getLinearVelocity()) ||
      !Finite(ball->getAngularVelocity())) {
    ++state.warnings.non_finite_resets;
    PlaceBall(model.ball_initial_position, Vec3::Zero(), Vec3::Zero());
  }
  ReadBall();
  UpdateContacts();

  for (std::size_t i = 0; i < robots.size(); ++i) {
    RobotRuntime& r = robots[i];
    RobotState& rs = state.robots[i];
    const RobotSpec& spec = model.robots[i];
    btRigidBody& body = *r.body;
    if (!Finite(body.getWorldTransform().getOrigin()) || !Finite(body.getLinearVelocity()) ||
        !Finite(body.getAngularVelocity())) {
      ++state.warnings.non_finite_resets;
      ResetRobot(i);
    }
    const btTransform& t = body.getWorldTransform();
    const Pose2 before = rs.world_T_robot;
    rs.world_T_robot = Pose2{t.getOrigin().x(), t.getOrigin().y(), YawOf(t)};
    const btVector3 v = body.getLinearVelocity();
    rs.world_v_robot = Twist2{v.x(), v.y(), body.getAngularVelocity().z()};
    rs.slip_distance += (r.target_world_v - Vec2(v.x(), v.y())).norm() * dt;

    // Encoders turn with the wheels; the odometry reads nothing else.
    const Eigen::Vector3d twist(rs.wheel_twist_robot.vx, rs.wheel_twist_robot.vy,
                                rs.wheel_twist_robot.omega);
    rs.wheel_angles += r.wheel_jacobian * twist * dt;
    r.odometry.Update(rs.wheel_angles);
    rs.odom_T_robot = r.odometry.odom_T_robot();

    const MountSwingSpec& swing = spec.mount_swing;
    if (swing.roll_stddev > 0.0 || swing.pitch_stddev > 0.0) {
      const double ds = (rs.world_T_robot.translation() - before.translation()).norm();
      const double a = std::exp(-ds / swing.correlation_length);
      const double b = std::sqrt(std::max(0.0, 1.0 - a * a));
      rs.mount_roll = a * rs.mount_roll + swing.roll_stddev * b * r.swing_rng.Normal();
      rs.mount_pitch = a * rs.mount_pitch + swing.pitch_stddev * b * r.swing_rng.Normal();
    }
  }
}

Simulation::Simulation(SimModel model, std::uint64_t seed) {
  if (const auto error = model.Validate()) throw std::invalid_argument("sim model: " + error->Message());
  impl_ = std::make_unique<Impl>(std::move(model), seed);
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

const SimModel& Simulation::model() const { return impl_->model; }
const SimState& Simulation::state() const { return impl_->state; }
std::uint64_t Simulation::seed() const { return impl_->seed; }

void Simulation::Step() {
  Impl& s = *impl_;
  const double dt = s.model.time_step;
  const double start = s.state.time;
  while (s.next_kick < s.kicks.size() && s.kicks[s.next_kick].time < start + 0.5 * dt) {
    s.ApplyKick(s.kicks[s.next_kick]);
    ++s.next_kick;
  }
  const double g = s.model.world.gravity.norm();
  for (std::size_t i = 0; i < s.robots.size(); ++i) s.ApplyWheels(i, dt, g);
  s.ApplyAirForces();
  // maxSubSteps = 0: exactly one internal step per call, no interpolation or accumulation; at
  // an impact the step is split into equal sub-steps (max_impact_depth). Bullet clears the
  // forces after each call, so the air forces are applied again before each sub-step; the
  // wheels' impulses and the kicks act once, before the first.
  const btVector3 v_before = s.ball->getLinearVelocity();
  const btVector3 free_dv = (s.world->getGravity() + s.ball->getTotalForce() * s.ball->getInvMass()) * dt;
  const int substeps = s.ImpactSubsteps(v_before + free_dv, dt);
  for (int k = 0; k < substeps; ++k) {
    if (k > 0) s.ApplyAirForces();
    s.world->stepSimulation(dt / substeps, 0, dt / substeps);
  }
  // In free flight (its velocity changed by gravity and the air alone: nothing touched it),
  // the ball moves by the trapezoid rule, (v + v') dt / 2, instead of Bullet's semi-implicit
  // Euler v' dt, which puts it (v' - v) dt / 2 ahead: 3 mm low after a 2 m fall, and each bounce
  // lower than e^2 times the last by that much on the way down and up (the penetration that
  // the split impulse pushed out used to hide it).
  const btVector3 dv = s.ball->getLinearVelocity() - v_before;
  if (substeps == 1 && (dv - free_dv).length() <= 1e-9 * (1.0 + free_dv.length())) {
    btTransform& t = s.ball->getWorldTransform();
    t.setOrigin(t.getOrigin() - 0.5 * dt * dv);
  }
  ++s.state.step;
  s.state.time = static_cast<double>(s.state.step) * dt;
  s.AfterStep(dt);
}

void Simulation::Advance(double seconds) {
  const auto steps = static_cast<std::int64_t>(std::llround(seconds / impl_->model.time_step));
  for (std::int64_t i = 0; i < steps; ++i) Step();
}

std::optional<std::size_t> Simulation::FindRobot(std::string_view name) const {
  for (std::size_t i = 0; i < impl_->model.robots.size(); ++i)
    if (impl_->model.robots[i].name == name) return i;
  return std::nullopt;
}

void Simulation::SetCommand(std::size_t robot, const Twist2& command_robot) {
  if (robot >= impl_->robots.size()) throw std::out_of_range("Simulation::SetCommand: robot");
  impl_->state.robots[robot].command_robot = command_robot;
}

bool Simulation::ScheduleKick(const Kick& kick, std::string* error) {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  const double dt = impl_->model.time_step;
  if (!std::isfinite(kick.time) || kick.time < impl_->state.time - 0.5 * dt)
    return fail("kick.time must not be in the past");
  if (!std::isfinite(kick.speed) || kick.speed < 0.0) return fail("kick.speed must be >= 0");
  if (!std::isfinite(kick.azimuth)) return fail("kick.azimuth must be finite");
  if (!std::isfinite(kick.elevation) || std::abs(kick.elevation) > 0.5 * core::kPi)
    return fail("kick.elevation must be in [-pi/2, pi/2]");
  if (!kick.kick_omega_ball.allFinite()) return fail("kick.kick_omega_ball must be finite");
  if (kick.world_p_ball && !kick.world_p_ball->allFinite())
    return fail("kick.world_p_ball must be finite");
  if (!kick.robot.empty() && !FindRobot(kick.robot))
    return fail("kick.robot '" + kick.robot + "' is not in the model");
  auto& kicks = impl_->kicks;
  // Insert after every pending kick at the same or an earlier time: ties keep their order.
  auto position = std::upper_bound(
      kicks.begin() + static_cast<std::ptrdiff_t>(impl_->next_kick), kicks.end(), kick.time,
      [](double t, const Kick& k) { return t < k.time; });
  kicks.insert(position, kick);
  return true;
}

void Simulation::PlaceRobot(std::size_t robot, const Pose2& world_T_robot) {
  if (robot >= impl_->robots.size()) throw std::out_of_range("PlaceRobot: no such robot");
  impl_->PlaceRobot(robot, world_T_robot);
}

void Simulation::SetBallState(const BallState& ball) {
  impl_->PlaceBall(ball.world_p_ball, ball.world_v_ball, ball.world_omega_ball);
}

std::optional<core::ParamError> SimModel::Validate() const {
  using core::ParamError;
  // A part's rule, its key under `prefix` and `suffix` (which robot) after its words.
  const auto under = [](const std::string& prefix, ParamError error, const std::string& suffix) {
    return ParamError{prefix + error.key, error.rule + suffix};
  };
  if (std::optional<ParamError> problem = world.Validate()) return under("world.", *problem, "");
  if (std::optional<ParamError> problem = ball.Validate()) return under("ball.", *problem, "");
  if (!ball_initial_position.allFinite()) return ParamError{"ball_initial_position", "must be finite"};
  if (!std::isfinite(time_step) || time_step <= 0.0) return ParamError{"time_step", "must be > 0"};
  if (solver_iterations < 1) return ParamError{"solver_iterations", "must be >= 1"};
  if (!(max_impact_depth > 0.0 && max_impact_depth <= 1.0)) {
    return ParamError{"max_impact_depth", "must be in (0, 1] m"};
  }
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string where = "robots[" + std::to_string(i) + "].";
    const std::string which = " (robot '" + robots[i].name + "')";
    if (std::optional<ParamError> problem = robots[i].Validate()) return under(where, *problem, which);
    for (std::size_t j = 0; j < i; ++j) {
      if (robots[j].name == robots[i].name) return ParamError{where + "name", "must be unique" + which};
    }
  }
  return std::nullopt;
}

}  // namespace omnisim::sim
