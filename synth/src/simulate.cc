// Box2D world set-up, motor control and recording of poses and joint anchors.
#include "armature/synth/simulate.h"

#include "armature/synth/random.h"

#include <box2d/box2d.h>

#include <cmath>
#include <memory>

namespace armature::synth {
namespace {

constexpr uint32_t kMotionStream = 202;

b2Vec2 to_box2d(const Eigen::Vector2d& p_px) {
  return b2Vec2(static_cast<float>(p_px.x() / kPixelsPerMeter),
                static_cast<float>(p_px.y() / kPixelsPerMeter));
}

Eigen::Vector2d to_pixels(const b2Vec2& p) {
  return Eigen::Vector2d(p.x, p.y) * kPixelsPerMeter;
}

// A smooth periodic profile in [−1, 1] of normalised time.
struct Profile {
  double c1, phi1, a, c2, phi2;
  static Profile draw(Random& r, double lo1, double hi1) {
    Profile p;
    p.c1 = r.uniform(lo1, hi1);
    p.phi1 = r.uniform(0, 2 * M_PI);
    p.a = r.uniform(0, 0.5);
    p.c2 = r.uniform(2, 4);
    p.phi2 = r.uniform(0, 2 * M_PI);
    return p;
  }
  double operator()(double s) const {
    return (std::sin(2 * M_PI * c1 * s + phi1) + a * std::sin(2 * M_PI * c2 * s + phi2)) / (1 + a);
  }
};

struct RootPath {
  Eigen::Vector2d rest;
  double rest_angle, amplitude, turn;
  double d[3], psi[3];
  Eigen::Vector2d position(double s) const {
    return rest + amplitude * Eigen::Vector2d(std::sin(2 * M_PI * d[0] * s + psi[0]) - std::sin(psi[0]),
                                              std::sin(2 * M_PI * d[1] * s + psi[1]) - std::sin(psi[1]));
  }
  double angle(double s) const { return rest_angle + turn * std::sin(2 * M_PI * d[2] * s + psi[2]); }
};

struct LinkState {
  b2Body* body = nullptr;
  b2RevoluteJoint* joint = nullptr;  // to the parent; null for a root
  Profile profile;
  double mid = 0, half = 0, rest = 0;
  double target(double s) const { return rest + mid + 0.9 * half * profile(s); }
};

// The Box2D bodies and joints of a scene, with what drives them.
struct Rig {
  std::vector<LinkState> links;
  std::vector<RootPath> paths;
  std::vector<int> root_of_link, parent_of_link;  // global ids
};

// Link `spec` of a body whose links start at global id `first`: its Box2D body at its pose at
// frame 0 (the root on its path, every other link at its motor's first target) and its hinge.
LinkState add_link(b2World& world, Random& random, const Rig& rig, const LinkSpec& spec, int first,
                   const RootPath& path, double amplitude) {
  LinkState state;
  state.rest = spec.rest_angle;
  state.mid = 0.5 * (spec.lower + spec.upper);
  state.half = 0.5 * (spec.upper - spec.lower) * amplitude;
  state.profile = Profile::draw(random, 1, 2);
  const int parent = spec.parent < 0 ? -1 : first + spec.parent;
  Eigen::Vector2d hinge;
  double angle;
  if (parent < 0) {
    hinge = path.position(0);
    angle = path.angle(0);
  } else {
    const b2Body* p = rig.links[parent].body;
    const double pa = p->GetAngle();
    hinge = to_pixels(p->GetPosition()) +
            Eigen::Vector2d(std::cos(pa) * spec.hinge_in_parent.x() - std::sin(pa) * spec.hinge_in_parent.y(),
                            std::sin(pa) * spec.hinge_in_parent.x() + std::cos(pa) * spec.hinge_in_parent.y());
    angle = pa + state.target(0);
  }
  b2BodyDef def;
  def.type = parent < 0 ? b2_kinematicBody : b2_dynamicBody;
  def.position = to_box2d(hinge);
  def.angle = static_cast<float>(angle);
  state.body = world.CreateBody(&def);
  b2PolygonShape box;
  box.SetAsBox(static_cast<float>(0.5 * spec.length / kPixelsPerMeter),
               static_cast<float>(0.5 * spec.width / kPixelsPerMeter),
               b2Vec2(static_cast<float>(0.5 * spec.length / kPixelsPerMeter), 0), 0);
  b2FixtureDef fixture;
  fixture.shape = &box;
  fixture.density = 1;
  fixture.filter.groupIndex = -1;  // never collide
  state.body->CreateFixture(&fixture);
  if (parent >= 0) {
    b2RevoluteJointDef jd;
    jd.Initialize(rig.links[parent].body, state.body, to_box2d(hinge));
    jd.enableMotor = true;
    jd.maxMotorTorque = 1e12f;
    jd.enableLimit = true;
    // Box2D's joint angle is relative to the pose at creation, q*(0).
    jd.lowerAngle = static_cast<float>(spec.rest_angle + state.mid - state.half - state.target(0));
    jd.upperAngle = static_cast<float>(spec.rest_angle + state.mid + state.half - state.target(0));
    state.joint = static_cast<b2RevoluteJoint*>(world.CreateJoint(&jd));
  }
  return state;
}

Rig build_rig(b2World& world, Random& random, const SceneSpec& scene, double amplitude) {
  Rig rig;
  for (const BodySpec& body : scene.bodies) {
    const int first = static_cast<int>(rig.links.size());
    RootPath path;
    path.rest = body.root_position;
    path.rest_angle = body.links.at(0).rest_angle;
    path.amplitude = body.path_amplitude;
    path.turn = body.turn_amplitude;
    for (int k = 0; k < 3; ++k) {
      path.d[k] = random.uniform(0.5, 1.5);
      path.psi[k] = random.uniform(0, 2 * M_PI);
    }
    rig.paths.push_back(path);
    for (const LinkSpec& spec : body.links) {
      LinkState state = add_link(world, random, rig, spec, first, path, amplitude);
      rig.root_of_link.push_back(static_cast<int>(rig.paths.size()) - 1);
      rig.parent_of_link.push_back(spec.parent < 0 ? -1 : first + spec.parent);
      rig.links.push_back(state);
    }
  }
  return rig;
}

// The poses of every link and the anchors of every joint at this step.
void record(const Rig& rig, Simulation& sim) {
  std::vector<LinkPose> frame;
  for (const LinkState& s : rig.links) {
    frame.push_back({to_pixels(s.body->GetPosition()), static_cast<double>(s.body->GetAngle())});
  }
  for (JointTrack& jt : sim.joints) {
    const b2RevoluteJoint* j = rig.links[jt.child].joint;
    const Eigen::Vector2d a = to_pixels(j->GetAnchorA()), b = to_pixels(j->GetAnchorB());
    jt.track.push_back(0.5 * (a + b));
    jt.relative_angle.push_back(frame[jt.child].angle - frame[jt.parent].angle);
    jt.constraint_error = std::max(jt.constraint_error, (a - b).norm());
  }
  sim.poses.push_back(std::move(frame));
}

// Velocities for the next step of length h that reach normalised time s: each root towards its
// path, each motor towards its target.
void drive(Rig& rig, double s, double h) {
  for (size_t l = 0; l < rig.links.size(); ++l) {
    LinkState& state = rig.links[l];
    if (rig.parent_of_link[l] < 0) {
      const RootPath& path = rig.paths[rig.root_of_link[l]];
      const Eigen::Vector2d now = to_pixels(state.body->GetPosition());
      const Eigen::Vector2d v = (path.position(s) - now) / (h * kPixelsPerMeter);
      state.body->SetLinearVelocity(b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y())));
      state.body->SetAngularVelocity(static_cast<float>((path.angle(s) - state.body->GetAngle()) / h));
    } else {
      const double goal = state.target(s) - state.target(0);
      state.joint->SetMotorSpeed(static_cast<float>((goal - state.joint->GetJointAngle()) / h));
    }
  }
}

}  // namespace

Simulation simulate(const SceneSpec& scene, const SimulationOptions& options) {
  Random random(options.seed, kMotionStream);
  b2World world(b2Vec2(0, 0));
  world.SetAllowSleeping(false);
  Rig rig = build_rig(world, random, scene, options.amplitude);

  Simulation sim;
  for (size_t l = 0; l < rig.links.size(); ++l) {
    if (rig.parent_of_link[l] < 0) continue;
    JointTrack jt;
    jt.parent = rig.parent_of_link[l];
    jt.child = static_cast<int>(l);
    sim.joints.push_back(jt);
  }
  record(rig, sim);
  const double h = 1.0 / (kFramesPerSecond * options.substeps);
  const double frames = options.frames - 1.0;
  for (int t = 1; t < options.frames; ++t) {
    for (int k = 1; k <= options.substeps; ++k) {
      drive(rig, (t - 1 + static_cast<double>(k) / options.substeps) / frames, h);
      world.Step(static_cast<float>(h), options.velocity_iterations, options.position_iterations);
    }
    record(rig, sim);
  }
  for (const JointTrack& jt : sim.joints) {
    sim.max_constraint_error = std::max(sim.max_constraint_error, jt.constraint_error);
  }
  return sim;
}

}  // namespace armature::synth
