#include <pybind11/operators.h>
#include <pybind11/stl.h>

#include <hammer/skeleton/angles.hpp>
#include <hammer/skeleton/readers.hpp>
#include <hammer/skeleton/skeleton.hpp>

#include "bindings.hpp"
#include "util/format.hpp"

namespace HAMMER {
namespace python {

namespace {

using namespace skeleton;

// Iteration over a reader: each frame a new Skeleton.
py::object nextFrame(SkeletonReader& reader) {
  Skeleton frame;
  bool more = false;
  {
    py::gil_scoped_release release;
    more = reader.next(frame);
  }
  if (!more) throw py::stop_iteration();
  return py::cast(frame);
}

}  // namespace

void defineSkeleton(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "skeleton",
      "Kinect skeleton frames, recording readers and the six arm angles of the paper (section IV-A).");
  m.attr("__name__") = "hammer.skeleton";

  py::class_<Vector3>(m, "Vector3", "A point or a direction in metres.")
      .def(py::init<>())
      .def(py::init<double, double, double>(), "x"_a, "y"_a, "z"_a)
      .def_readwrite("x", &Vector3::x)
      .def_readwrite("y", &Vector3::y)
      .def_readwrite("z", &Vector3::z)
      .def(py::self + py::self)
      .def(py::self - py::self)
      .def(-py::self)
      .def(py::self * double())
      .def(double() * py::self)
      .def(py::self / double())
      .def(py::self == py::self)
      .def(py::self != py::self)
      .def("dot", &Vector3::dot, "other"_a)
      .def("cross", &Vector3::cross, "other"_a)
      .def("norm", &Vector3::norm)
      .def("normalized", &Vector3::normalized, "This vector scaled to length 1 (the zero vector stays zero).")
      .def("__repr__", [](const Vector3& v) {
        return "Vector3(" + format::shortest(v.x) + ", " + format::shortest(v.y) + ", " +
               format::shortest(v.z) + ")";
      });
  m.def("angleBetween", &angleBetween, "a"_a, "b"_a, "Angle between two directions in radians, in [0, pi].");

  py::enum_<Joint> joint(m, "Joint", "The body joints (the union of NITE's 15 and the Kinect SDK's 20).");
  for (Joint j : allJoints()) {
    // Enum values named as in C++ (Head, LeftShoulder, ...): from the snake_case name.
    std::string name;
    bool upper = true;
    for (const char* c = jointName(j); *c != '\0'; ++c) {
      if (*c == '_') {
        upper = true;
        continue;
      }
      name += upper ? static_cast<char>(*c - 'a' + 'A') : *c;
      upper = false;
    }
    joint.value(name.c_str(), j);
  }
  registerJointType(joint);
  m.attr("kJointCount") = kJointCount;
  m.def("jointName", &jointName, "joint"_a, "snake_case name of a joint, e.g. 'left_shoulder'.");
  m.def(
      "jointFromName",
      [](const std::string& name) -> py::object {
        Joint j;
        if (!jointFromName(name, j)) return py::none();
        return py::cast(j);
      },
      "name"_a, "The joint named name (jointName() spelling, or 'neck'/'torso'); None if unknown.");
  m.def("allJoints", &allJoints, "Every joint, in enumeration order.");
  m.def("niteJoints", &niteJoints, "The 15 joints of the OpenNI/NITE skeleton.");

  py::class_<JointSample>(m, "JointSample", "One joint of one frame.")
      .def(py::init<>())
      .def_readwrite("position", &JointSample::position)
      .def_readwrite("tracked", &JointSample::tracked);

  py::class_<Skeleton>(m, "Skeleton", "The tracked body at one time step.")
      .def(py::init<>())
      .def_readwrite("time", &Skeleton::time, "Seconds.")
      .def_readwrite("label", &Skeleton::label, "Per-frame label when the format has one, else -1.")
      .def_readwrite("body", &Skeleton::body,
                     "Tracking id of the body (the CSV 'body' column; 0 without it).")
      .def(
          "__getitem__", [](const Skeleton& s, Joint j) { return s[j]; }, "joint"_a)
      .def(
          "__setitem__", [](Skeleton& s, Joint j, const JointSample& sample) { s[j] = sample; }, "joint"_a,
          "sample"_a)
      .def("has", &Skeleton::has, "joint"_a, "True if joint is tracked in this frame.")
      .def("set", &Skeleton::set, "joint"_a, "position"_a, "Marks joint tracked at position.")
      .def("position", &Skeleton::position, "joint"_a,
           "Position of joint. Raises MissingJointError if it is not tracked.")
      .def("trackedCount", &Skeleton::trackedCount)
      .def("clear", &Skeleton::clear);

  py::class_<SkeletonReader>(m, "SkeletonReader",
                             "Base of the frame-by-frame readers. Iterate over it for the frames; malformed "
                             "input raises ParseError with file, line and column.")
      .def("next", &SkeletonReader::next, "frame"_a, py::call_guard<py::gil_scoped_release>(),
           "Reads the next frame into frame; False at the end of the recording.")
      .def("path", &SkeletonReader::path)
      .def("line", &SkeletonReader::line, "1-based number of the last line read.")
      .def("skippedFrames", &SkeletonReader::skippedFrames, "Frames skipped because no joint was tracked.")
      .def("framesRead", &SkeletonReader::framesRead)
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", &nextFrame);

  py::class_<CsvSkeletonReader, SkeletonReader>(m, "CsvSkeletonReader", "The project's own CSV format.")
      .def(py::init<const std::string&>(), "path"_a)
      .def("joints", &CsvSkeletonReader::joints)
      .def("extraColumns", &CsvSkeletonReader::extraColumns)
      .def("extraValues", &CsvSkeletonReader::extraValues,
           "Values of the extra columns in the last frame read.")
      .def("comments", &CsvSkeletonReader::comments);
  py::class_<Msrc12Reader, SkeletonReader>(m, "Msrc12Reader", "MSRC-12 skeleton files.")
      .def(py::init<const std::string&>(), "path"_a)
      .def("lastTimeUs", &Msrc12Reader::lastTimeUs);
  py::class_<PrecogReader, SkeletonReader>(m, "PrecogReader", "PRECOG 2016 files.")
      .def(py::init<const std::string&, double>(), "path"_a,
           "framePeriod"_a = PrecogReader::kDefaultFramePeriod)
      .def("framePeriod", &PrecogReader::framePeriod);
  m.def("openRecording", static_cast<std::unique_ptr<SkeletonReader> (*)(const std::string&)>(&openRecording),
        "path"_a,
        "Opens path ('-' is stdin) with the reader its content calls for (own CSV, PRECOG or MSRC-12).");

  py::class_<Tag>(m, "Tag", "One MSRC-12 action point.")
      .def_readonly("tick", &Tag::tick)
      .def_readonly("timeUs", &Tag::timeUs)
      .def_readonly("gesture", &Tag::gesture)
      .def_readonly("name", &Tag::name);
  m.def(
      "readTagstream", [](const std::string& path) { return readTagstream(path); }, "path"_a,
      "Reads an MSRC-12 .tagstream file.");
  m.def(
      "msrc12GestureName",
      [](int gesture) -> py::object {
        const char* name = msrc12GestureName(gesture);
        return name == nullptr ? py::object(py::none()) : py::object(py::str(name));
      },
      "gesture"_a);

  py::class_<ArmAngles>(m, "ArmAngles", "The six arm angles, radians in [0, pi].")
      .def(py::init<>())
      .def_readwrite("leftArmShoulder", &ArmAngles::leftArmShoulder)
      .def_readwrite("leftArmHip", &ArmAngles::leftArmHip)
      .def_readwrite("leftElbow", &ArmAngles::leftElbow)
      .def_readwrite("rightArmShoulder", &ArmAngles::rightArmShoulder)
      .def_readwrite("rightArmHip", &ArmAngles::rightArmHip)
      .def_readwrite("rightElbow", &ArmAngles::rightElbow);
  m.def("computeArmAngles", &computeArmAngles, "frame"_a,
        "The arm angles of frame. Raises MissingJointError naming the joint an angle lacks.");
  m.attr("kLeftArmShoulder") = kLeftArmShoulder;
  m.attr("kLeftArmHip") = kLeftArmHip;
  m.attr("kLeftElbow") = kLeftElbow;
  m.attr("kRightArmShoulder") = kRightArmShoulder;
  m.attr("kRightArmHip") = kRightArmHip;
  m.attr("kRightElbow") = kRightElbow;
  m.def("armAngleAspects", &armAngleAspects, "The six aspect names of the arm-angle State.");
  m.def("putArmAngles", &putArmAngles, "state"_a, "angles"_a, "Stores the six angles in state as floats.");
  m.def("getArmAngles", &getArmAngles, "state"_a, "Reads the six angles back from state.");
  m.def("armAngleState", &armAngleState, "frame"_a, "A new State holding the six angles of frame.");
}

}  // namespace python
}  // namespace HAMMER
