#include <hammer/macarena/human_model.hpp>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <random>
#include <sstream>

#include <hammer/errors.hpp>
#include <hammer/skeleton/writer.hpp>

#include "util/format.hpp"

namespace HAMMER {
namespace macarena {

using skeleton::Joint;
using skeleton::Vector3;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Rotations about the body frame's axes (x forward, y left, z up).
Vector3 rotX(const Vector3& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {v.x, c * v.y - s * v.z, s * v.y + c * v.z};
}

Vector3 rotZ(const Vector3& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x - s * v.y, s * v.x + c * v.y, v.z};
}

Vector3 mirror(const Vector3& v) { return {v.x, -v.y, v.z}; }

double clampUnit(double x) { return std::max(-1.0, std::min(1.0, x)); }

// Smallest signed difference b - a of two angles.
double angleDelta(double a, double b) {
  double d = std::fmod(b - a, 2 * kPi);
  if (d > kPi) d -= 2 * kPi;
  if (d < -kPi) d += 2 * kPi;
  return d;
}

HumanArmAngles interpolate(const HumanArmAngles& a, const HumanArmAngles& b, double s) {
  HumanArmAngles r;
  r.elevationPlane = a.elevationPlane + s * angleDelta(a.elevationPlane, b.elevationPlane);
  r.elevation = a.elevation + s * (b.elevation - a.elevation);
  r.axialRotation = a.axialRotation + s * angleDelta(a.axialRotation, b.axialRotation);
  r.elbowFlexion = a.elbowFlexion + s * (b.elbowFlexion - a.elbowFlexion);
  return r;
}

// Ease-in/ease-out profile on [0, 1] (zero velocity at both ends).
double smoothstep(double s) {
  s = std::max(0.0, std::min(1.0, s));
  return s * s * (3 - 2 * s);
}

// Elbow of a two-link arm reaching @p hand from the shoulder (origin), bent
// towards @p hint; the geometry of a hand placement.
ArmGeometry reach(const Vector3& hand, const Vector3& hint, double upper, double fore) {
  const double d = hand.norm();
  const Vector3 axis = hand.normalized();
  if (d >= upper + fore) return {axis, axis};
  const double a = (d * d + upper * upper - fore * fore) / (2 * d);
  const double b = std::sqrt(std::max(0.0, upper * upper - a * a));
  const Vector3 side = (hint - axis * hint.dot(axis)).normalized();
  const Vector3 elbow = axis * a + side * b;
  return {elbow.normalized(), (hand - elbow).normalized()};
}

// ------------------------------------------------------------ random numbers
// Written out so that a seed gives the same recording with every standard
// library (the <random> distributions are implementation-defined).
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  /** Uniform in [0, 1). */
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /** Standard normal (Box-Muller, one value per call). */
  double gaussian() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * kPi * u2);
  }
  /** Normal with standard deviation @p sigma, clamped to 2.5 sigma. */
  double clampedGaussian(double sigma) { return sigma * std::max(-2.5, std::min(2.5, gaussian())); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace

// ------------------------------------------------------------ arm kinematics

ArmGeometry armGeometry(const HumanArmAngles& angles, Arm arm) {
  // The hanging arm: upper arm down, forearm bending forward (x) by the elbow flexion.
  const Vector3 down(0, 0, -1);
  const Vector3 fore(std::sin(angles.elbowFlexion), 0, -std::cos(angles.elbowFlexion));
  auto rotate = [&](const Vector3& v) {
    return rotZ(rotX(rotZ(v, angles.axialRotation), angles.elevation), -angles.elevationPlane);
  };
  ArmGeometry g{rotate(down), rotate(fore)};
  if (arm == Arm::Right) g = {mirror(g.upperArm), mirror(g.forearm)};
  return g;
}

HumanArmAngles armAnglesOf(const ArmGeometry& geometry, Arm arm) {
  Vector3 u = geometry.upperArm.normalized();
  Vector3 w = geometry.forearm.normalized();
  if (arm == Arm::Right) {
    u = mirror(u);
    w = mirror(w);
  }
  HumanArmAngles a;
  a.elevation = std::acos(clampUnit(-u.z));
  a.elevationPlane = std::sin(a.elevation) > 1e-9 ? std::atan2(u.x, u.y) : 0.0;
  // The forearm in the frame of the hanging arm: undo the plane and the elevation.
  const Vector3 v = rotX(rotZ(w, a.elevationPlane), -a.elevation);
  a.elbowFlexion = std::acos(clampUnit(-v.z));
  a.axialRotation = std::sin(a.elbowFlexion) > 1e-9 ? std::atan2(v.y, v.x) : 0.0;
  return a;
}

HumanArmAngles humanArmAngles(Pose pose) { return armAnglesOf(poseGeometry(Arm::Left, pose), Arm::Left); }

HumanArmAngles backHipAngles() {
  // Pose::ToHip's hand placement moved back and out onto the buttock, the
  // elbow further back: relative to the left shoulder of the reference body.
  const BodyDimensions body;
  const ArmGeometry g =
      reach(Vector3(-0.06, 0.02, -0.40), Vector3(-0.6, 1, 0), body.upperArmLength, body.forearmLength);
  return armAnglesOf(g, Arm::Left);
}

// -------------------------------------------------------------- whole body

HumanModel::HumanModel(const BodyDimensions& body, const LegDimensions& legs, double distance,
                       double sensorHeight)
    : body_(body), legs_(legs), distance_(distance), sensorHeight_(sensorHeight) {}

skeleton::Skeleton HumanModel::bodyFrameSkeleton(const BodyPosture& posture) const {
  const BodyDimensions& b = body_;
  skeleton::Skeleton s;
  const double hipHeight = b.shoulderHeight - b.trunkLength;
  const Vector3 sway(posture.swayForward, posture.swayLeft, 0);
  const Vector3 hipCentre = Vector3(0, posture.hipShift, hipHeight) + sway;
  const Vector3 neck = Vector3(0, 0, b.shoulderHeight) + sway;

  // The upper body turns about the vertical axis through the neck.
  auto upper = [&](const Vector3& offset) { return neck + rotZ(offset, posture.yaw); };
  s.set(Joint::ShoulderCenter, neck);
  s.set(Joint::Head, upper(Vector3(0, 0, b.neckLength)));
  s.set(Joint::Spine, neck + (hipCentre - neck) * 0.6);

  const struct {
    Arm arm;
    Joint shoulder, elbow, hand, hip, knee, foot;
    double side;
    const HumanArmAngles* angles;
  } sides[] = {{Arm::Left, Joint::LeftShoulder, Joint::LeftElbow, Joint::LeftHand, Joint::LeftHip,
                Joint::LeftKnee, Joint::LeftFoot, 1, &posture.left},
               {Arm::Right, Joint::RightShoulder, Joint::RightElbow, Joint::RightHand, Joint::RightHip,
                Joint::RightKnee, Joint::RightFoot, -1, &posture.right}};
  for (const auto& side : sides) {
    const ArmGeometry g = armGeometry(*side.angles, side.arm);
    const Vector3 shoulder = upper(Vector3(0, side.side * b.shoulderHalfWidth, 0));
    const Vector3 elbow = shoulder + rotZ(g.upperArm, posture.yaw) * b.upperArmLength;
    const Vector3 hand = elbow + rotZ(g.forearm, posture.yaw) * b.forearmLength;
    s.set(side.shoulder, shoulder);
    s.set(side.elbow, elbow);
    s.set(side.hand, hand);

    // Legs: the feet stay on the floor; the knees follow the pelvis halfway.
    const Vector3 hip = hipCentre + Vector3(0, side.side * b.hipHalfWidth, 0);
    const double footHeight = hipHeight - legs_.hipToKnee - legs_.kneeToFoot;
    const Vector3 foot(legs_.footForward, side.side * b.hipHalfWidth, footHeight);
    const Vector3 kneeBase(0.02, side.side * b.hipHalfWidth, footHeight + legs_.kneeToFoot);
    const Vector3 knee = kneeBase + (hip - Vector3(0, side.side * b.hipHalfWidth, hipHeight)) * 0.5;
    s.set(side.hip, hip);
    s.set(side.knee, knee);
    s.set(side.foot, foot);
  }
  return s;
}

skeleton::Skeleton HumanModel::skeleton(const BodyPosture& posture, double time) const {
  const skeleton::Skeleton body = bodyFrameSkeleton(posture);
  skeleton::Skeleton s;
  s.time = time;
  for (Joint j : skeleton::niteJoints()) {
    const Vector3& p = body[j].position;
    // Body frame (x forward, y left, z up) to sensor frame (x = the
    // subject's right, y up, z from the sensor to the subject), the subject
    // facing the sensor.
    s.set(j, Vector3(-p.y, p.z - sensorHeight_, distance_ - p.x));
  }
  return s;
}

// -------------------------------------------------------------- the dance

namespace {

// One movement of one arm: from wherever it is, to @p target.
struct Move {
  double start = 0;
  double duration = 0.3;
  HumanArmAngles target;
  Pose label = Pose::Resting;
};

// A step of a dance script: which arm moves to which pose, in beats.
enum class Side { Left, Right, Both };
struct ScriptStep {
  double beat;  // onset, in beats from the start of the figure sequence
  Side side;
  Pose pose;
  bool backHip;  // the second hip touch (further back); only for ToHip
};

// The Macarena as danced here (one move per beat, the right arm first):
//   1 right arm out, palm down      2 left arm out
//   3 right palm up                 4 left palm up      (no visible change)
//   5 right hand to left shoulder   6 left hand to right shoulder
//   7 right hand behind the head    8 left hand behind the head
//   9 right hand to its own hip    10 left hand to its own hip
//  11 right hand further back      12 left hand further back
// (the song's first hip touch is on the opposite hip; see backHipAngles()),
//  13-14 hip wiggle, hands on the hips
//  15 both arms back to resting (instead of the jump and quarter turn).
std::vector<ScriptStep> macarenaScript() {
  return {{0, Side::Right, Pose::Extended, false}, {1, Side::Left, Pose::Extended, false},
          {4, Side::Right, Pose::Crossed, false},  {5, Side::Left, Pose::Crossed, false},
          {6, Side::Right, Pose::ToHead, false},   {7, Side::Left, Pose::ToHead, false},
          {8, Side::Right, Pose::ToHip, false},    {9, Side::Left, Pose::ToHip, false},
          {10, Side::Right, Pose::ToHip, true},    {11, Side::Left, Pose::ToHip, true},
          {14, Side::Both, Pose::Resting, false}};
}
constexpr double kMacarenaWiggleStart = 12;
constexpr double kMacarenaBeats = 14;  // onset of the return to resting

// Poses one after the other, right arm then left arm on consecutive beats,
// then both arms back to resting.
std::vector<ScriptStep> alternating(const std::vector<std::pair<Pose, bool>>& poses, bool leftFirst = false) {
  std::vector<ScriptStep> steps;
  double beat = 0;
  for (const auto& p : poses) {
    steps.push_back({beat, leftFirst ? Side::Left : Side::Right, p.first, p.second});
    steps.push_back({beat + 1, leftFirst ? Side::Right : Side::Left, p.first, p.second});
    beat += 2;
  }
  steps.push_back({beat, Side::Both, Pose::Resting, false});
  return steps;
}

// The fragments of the not-Macarena recording: the same poses, never the
// choreography.
std::vector<std::vector<ScriptStep>> notMacarenaScripts() {
  const auto ext = std::make_pair(Pose::Extended, false);
  const auto crossed = std::make_pair(Pose::Crossed, false);
  const auto head = std::make_pair(Pose::ToHead, false);
  const auto hip = std::make_pair(Pose::ToHip, false);
  const auto hipBack = std::make_pair(Pose::ToHip, true);
  return {
      alternating({ext, crossed, head}),                // stops before the hips
      alternating({ext, head, crossed, hip, hipBack}),  // head and shoulder swapped
      alternating({hip, head, crossed, ext}),           // backwards
      alternating({ext, crossed, head, hip}, true),     // the left arm leads
      alternating({ext, crossed, hip, hipBack}),        // skips the head
  };
}

const char* const kFragmentNames[] = {
    "partial dance (extended, crossed, to_head, then resting)",
    "to_head before crossed",
    "the figures backwards (to_hip, to_head, crossed, extended)",
    "the dance led by the left arm",
    "to_head skipped",
};

void checkOptions(const RecordingOptions& o) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  auto nonNegative = [](double v) { return std::isfinite(v) && v >= 0; };
  if (o.performances < 0 || o.performances > 1000) {
    throw UsageError("generator: performances must be in [0, 1000]");
  }
  if (!positive(o.rate) || o.rate > 1000) throw UsageError("generator: rate must be in (0, 1000]");
  if (!positive(o.beat) || o.beat > 10) throw UsageError("generator: beat must be in (0, 10] s");
  if (!nonNegative(o.tempoJitter) || o.tempoJitter > 1) {
    throw UsageError("generator: tempo jitter must be in [0, 1]");
  }
  if (!nonNegative(o.onsetJitter) || !positive(o.transitionMin) || !positive(o.transitionMax) ||
      o.transitionMin > o.transitionMax) {
    throw UsageError("generator: jitter must be >= 0 and 0 < transition min <= max");
  }
  // A move must end before the same arm's next move can start.
  if (o.transitionMax + 2 * 2.5 * o.onsetJitter >= o.beat) {
    throw UsageError("generator: transitions plus onset jitter must be shorter than a beat");
  }
  if (!nonNegative(o.noise) || o.noise > 1 || !nonNegative(o.sway) || o.sway > 1 || !nonNegative(o.rest) ||
      o.rest > 60) {
    throw UsageError("generator: noise, sway and rest must be small non-negative numbers");
  }
}

// Angles of one arm at time t, and its label, from its moves (sorted by start).
struct ArmTrack {
  std::vector<Move> moves;

  void angles(double t, HumanArmAngles& out, Pose& label) const {
    HumanArmAngles current = humanArmAngles(Pose::Resting);
    label = Pose::Resting;
    for (const Move& m : moves) {
      if (t < m.start) break;
      label = m.label;
      const double s = (t - m.start) / m.duration;
      if (s >= 1) {
        current = m.target;
      } else {
        current = interpolate(current, m.target, smoothstep(s));
        break;
      }
    }
    out = current;
  }
};

}  // namespace

std::string generatorCommandLine(const RecordingOptions& o) {
  std::ostringstream c;
  c << "hammer_generate_recording --kind "
    << (o.kind == RecordingKind::Macarena ? "macarena" : "not-macarena") << " --performances "
    << o.performances << " --seed " << o.seed << " --rate " << format::shortest(o.rate) << " --beat "
    << format::shortest(o.beat) << " --tempo-jitter " << format::shortest(o.tempoJitter) << " --onset-jitter "
    << format::shortest(o.onsetJitter) << " --transition " << format::shortest(o.transitionMin) << ":"
    << format::shortest(o.transitionMax) << " --noise " << format::shortest(o.noise) << " --sway "
    << format::shortest(o.sway) << " --rest " << format::shortest(o.rest);
  return c.str();
}

GeneratedRecording generateFrames(const RecordingOptions& o) {
  checkOptions(o);
  Random rng(o.seed);
  GeneratedRecording rec;
  ArmTrack left, right;
  struct Wiggle {
    double start, end, period;
  };
  std::vector<Wiggle> wiggles;

  std::vector<std::vector<ScriptStep>> scripts;
  std::vector<std::string> contents;
  if (o.kind == RecordingKind::Macarena) {
    for (int i = 0; i < o.performances; ++i) scripts.push_back(macarenaScript());
    rec.performances = o.performances;
  } else {
    const auto fragments = notMacarenaScripts();
    for (int i = 0; i < o.performances; ++i) {
      const std::size_t k = static_cast<std::size_t>(i) % fragments.size();
      scripts.push_back(fragments[k]);
      contents.push_back(kFragmentNames[k]);
    }
    rec.performances = 0;
  }

  double t0 = o.rest;
  for (std::size_t i = 0; i < scripts.size(); ++i) {
    const double beat = o.beat * (1 + o.tempoJitter * rng.uniform());
    double lastEnd = t0;
    for (const ScriptStep& step : scripts[i]) {
      const double onset = t0 + step.beat * beat + rng.clampedGaussian(o.onsetJitter);
      const double duration = rng.uniform(o.transitionMin, o.transitionMax);
      Move m;
      m.start = onset;
      m.duration = duration;
      m.label = step.pose;
      m.target = step.pose == Pose::ToHip && step.backHip ? backHipAngles() : humanArmAngles(step.pose);
      if (step.side != Side::Right) left.moves.push_back(m);
      if (step.side != Side::Left) right.moves.push_back(m);
      lastEnd = std::max(lastEnd, onset + duration);
    }
    if (o.kind == RecordingKind::Macarena) {
      wiggles.push_back({t0 + kMacarenaWiggleStart * beat, t0 + kMacarenaBeats * beat, beat});
    }
    t0 = lastEnd + o.rest;
  }
  const double total = t0;

  // Sway: two slow sinusoids of random phase, sideways and forward, and a
  // small turn of the upper body.
  const double swayPeriod = 2 * o.beat * rng.uniform(0.9, 1.1);
  const double phaseLeft = rng.uniform(0, 2 * kPi);
  const double phaseForward = rng.uniform(0, 2 * kPi);
  const double phaseYaw = rng.uniform(0, 2 * kPi);

  const HumanModel model;
  const std::size_t frames = static_cast<std::size_t>(std::floor(total * o.rate)) + 1;
  rec.frames.reserve(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / o.rate;
    BodyPosture posture;
    GeneratedFrame frame;
    left.angles(t, posture.left, frame.truth.left);
    right.angles(t, posture.right, frame.truth.right);
    posture.swayLeft = o.sway * std::sin(2 * kPi * t / swayPeriod + phaseLeft);
    posture.swayForward = 0.5 * o.sway * std::sin(2 * kPi * t / (1.7 * swayPeriod) + phaseForward);
    posture.yaw = 0.05 * std::sin(2 * kPi * t / (2.3 * swayPeriod) + phaseYaw);
    for (const Wiggle& w : wiggles) {
      if (t >= w.start && t < w.end) {
        const double s = (t - w.start) / (w.end - w.start);
        posture.hipShift = 0.05 * std::sin(kPi * s) * std::sin(2 * kPi * (t - w.start) / w.period);
      }
    }
    frame.skeleton = model.skeleton(posture, t);
    for (skeleton::JointSample& j : frame.skeleton.joints) {
      if (!j.tracked) continue;
      j.position.x += o.noise * rng.gaussian();
      j.position.y += o.noise * rng.gaussian();
      j.position.z += o.noise * rng.gaussian();
    }
    rec.frames.push_back(frame);
  }

  // The file says what it is.
  std::vector<std::string>& c = rec.comments;
  c.push_back("SYNTHETIC recording: a kinematic human model, not a person or a sensor.");
  c.push_back("generated by: " + generatorCommandLine(o));
  c.push_back("seed: " + std::to_string(o.seed) +
              "; deterministic: the same command writes "
              "the same bytes");
  c.push_back("macarena_performances: " + std::to_string(rec.performances));
  if (o.kind == RecordingKind::Macarena) {
    c.push_back("content: " + std::to_string(o.performances) +
                " complete Macarena performances (right arm first, one move per beat; "
                "the jump and quarter turn replaced by a return to resting), resting before, "
                "between and after");
  } else {
    c.push_back(
        "content: the Macarena poses in wrong orders and partial dances, "
        "never the whole choreography:");
    for (std::size_t i = 0; i < contents.size(); ++i) {
      c.push_back("  fragment " + std::to_string(i + 1) + ": " + contents[i]);
    }
  }
  c.push_back("tempo: beat " + format::shortest(o.beat) + " s nominal, stretched by U[0, " +
              format::shortest(o.tempoJitter) +
              "] per performance (the song is ~103 beats/min = 0.58 s: slowed so that every "
              "figure spans two 15-frame decision intervals)");
  c.push_back(
      "labels: left_pose,right_pose = the pose each arm holds or, during a "
      "transition, moves into");
  c.push_back("sensor noise: Gaussian, sigma " + format::shortest(o.noise) +
              " m on every coordinate of every joint; " + format::shortest(o.rate) +
              " frames/s; NITE 15 joints; metres, sensor frame (docs/recording_format.md)");
  c.push_back("see docs/recordings.md");
  return rec;
}

void writeRecording(const GeneratedRecording& recording, std::ostream& out) {
  skeleton::CsvSkeletonWriter writer(out, skeleton::niteJoints(), {"left_pose", "right_pose"},
                                     recording.comments);
  std::vector<std::string> labels(2);
  for (const GeneratedFrame& f : recording.frames) {
    labels[0] = poseName(f.truth.left);
    labels[1] = poseName(f.truth.right);
    writer.write(f.skeleton, labels);
  }
  writer.flush();
}

GeneratedRecording generateRecording(const RecordingOptions& options, std::ostream& out) {
  GeneratedRecording rec = generateFrames(options);
  writeRecording(rec, out);
  return rec;
}

}  // namespace macarena
}  // namespace HAMMER
