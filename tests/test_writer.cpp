// Tests of CsvSkeletonWriter: exact output, round trips through
// CsvSkeletonReader in both joint layouts, and rejected inputs.

#include <hammer/skeleton/readers.hpp>
#include <hammer/skeleton/writer.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace HAMMER {
namespace skeleton {
namespace {

// Deterministic pseudo-random numbers (synthetic positions, not sensor data).
class Lcg {
 public:
  double uniform(double lo, double hi) {
    state_ = state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(state_ >> 11) / 9007199254740992.0;
  }

 private:
  std::uint64_t state_ = 42;
};

std::vector<Skeleton> syntheticFrames(std::size_t n, const std::vector<Joint>& joints) {
  Lcg rng;
  std::vector<Skeleton> frames;
  double t = 100.0;
  for (std::size_t i = 0; i < n; ++i) {
    Skeleton s;
    t += rng.uniform(0.02, 0.05);
    s.time = t;
    for (const Joint j : joints) {
      // Every seventh joint sample untracked, to exercise empty cells.
      if ((i * 3 + jointIndex(j)) % 7 == 0) continue;
      s.set(j, Vector3(rng.uniform(-1.5, 1.5), rng.uniform(-1.2, 1.2), rng.uniform(0.5, 4.5)));
    }
    frames.push_back(s);
  }
  return frames;
}

void expectSameWithinPrintedPrecision(const std::vector<Skeleton>& written, const std::vector<Skeleton>& read,
                                      const std::vector<Joint>& joints) {
  ASSERT_EQ(read.size(), written.size());
  const double tol = 0.5e-6 + 1e-12;  // %.6f rounds to the nearest µs / µm
  for (std::size_t i = 0; i < written.size(); ++i) {
    EXPECT_NEAR(read[i].time, written[i].time, tol);
    for (const Joint j : allJoints()) {
      const bool inLayout = std::find(joints.begin(), joints.end(), j) != joints.end();
      ASSERT_EQ(read[i].has(j), inLayout && written[i].has(j)) << "frame " << i << " " << jointName(j);
      if (!read[i].has(j)) continue;
      EXPECT_NEAR(read[i][j].position.x, written[i][j].position.x, tol);
      EXPECT_NEAR(read[i][j].position.y, written[i][j].position.y, tol);
      EXPECT_NEAR(read[i][j].position.z, written[i][j].position.z, tol);
    }
  }
}

TEST(CsvSkeletonWriter, WritesTheDocumentedLayout) {
  std::ostringstream out;
  CsvSkeletonWriter w(out, {Joint::Head, Joint::ShoulderCenter}, {"left_pose", "right_pose"},
                      {"synthetic", ""});
  Skeleton s;
  s.time = 1.5;
  s.set(Joint::Head, Vector3(0.1, -0.25, 2.0000004));
  w.write(s, {"rest", "wave"});
  s.time = 1.5000004;  // prints as 1.500000 again: not backwards
  s.set(Joint::ShoulderCenter, Vector3(-0.0000004, 1e-7, 3));
  w.write(s, {"", "x y"});
  EXPECT_EQ(w.rows(), 2u);
  EXPECT_EQ(out.str(),
            "# synthetic\n"
            "# \n"
            "time,head_x,head_y,head_z,shoulder_center_x,shoulder_center_y,shoulder_center_z,"
            "left_pose,right_pose\n"
            "1.500000,0.100000,-0.250000,2.000000,,,,rest,wave\n"
            "1.500000,0.100000,-0.250000,2.000000,-0.000000,0.000000,3.000000,,x y\n");
}

TEST(CsvSkeletonWriter, RoundTripKinectSdkLayout) {
  const std::vector<Joint>& joints = allJoints();
  const std::vector<Skeleton> frames = syntheticFrames(500, joints);
  std::stringstream buffer;
  {
    CsvSkeletonWriter w(buffer, joints, {"label"}, {"synthetic round-trip data"});
    for (std::size_t i = 0; i < frames.size(); ++i) w.write(frames[i], {std::to_string(i % 3)});
  }
  CsvSkeletonReader r(buffer, "roundtrip.csv");
  EXPECT_EQ(r.joints(), joints);
  EXPECT_EQ(r.comments(), std::vector<std::string>{"synthetic round-trip data"});
  EXPECT_EQ(r.extraColumns(), std::vector<std::string>{"label"});
  std::vector<Skeleton> read;
  Skeleton f;
  while (r.next(f)) {
    EXPECT_EQ(r.extraValues()[0], std::to_string(read.size() % 3));
    read.push_back(f);
  }
  expectSameWithinPrintedPrecision(frames, read, joints);
}

TEST(CsvSkeletonWriter, RoundTripNiteLayoutDropsOtherJoints) {
  const std::vector<Joint>& nite = niteJoints();
  // Frames carry all 20 joints; only the 15 NITE ones are written.
  const std::vector<Skeleton> frames = syntheticFrames(200, allJoints());
  std::stringstream buffer;
  {
    CsvSkeletonWriter w(buffer, nite);
    for (const Skeleton& s : frames) w.write(s);
  }
  CsvSkeletonReader r(buffer, "nite.csv");
  EXPECT_EQ(r.joints(), nite);
  std::vector<Skeleton> read;
  Skeleton f;
  while (r.next(f)) read.push_back(f);
  EXPECT_EQ(r.skippedFrames(), 0u);
  expectSameWithinPrintedPrecision(frames, read, nite);
}

TEST(CsvSkeletonWriter, HeaderOnlyAndUntrackedFramesReadBackAsSkips) {
  std::stringstream buffer;
  {
    CsvSkeletonWriter w(buffer, {Joint::LeftHand});
    Skeleton nobody;
    nobody.time = 2;
    w.write(nobody);
  }
  EXPECT_EQ(buffer.str(), "time,left_hand_x,left_hand_y,left_hand_z\n2.000000,,,\n");
  CsvSkeletonReader r(buffer, "skips.csv");
  Skeleton f;
  EXPECT_FALSE(r.next(f));
  EXPECT_EQ(r.skippedFrames(), 1u);
}

TEST(CsvSkeletonWriter, WritesAFileThatOpenRecordingRecognises) {
  const std::string path = ::testing::TempDir() + "hammer_writer_test.csv";
  const std::vector<Skeleton> frames = syntheticFrames(10, allJoints());
  {
    CsvSkeletonWriter w(path, allJoints(), {}, {"synthetic"});
    for (const Skeleton& s : frames) w.write(s);
    w.flush();
  }
  std::unique_ptr<SkeletonReader> r = openRecording(path);
  ASSERT_NE(dynamic_cast<CsvSkeletonReader*>(r.get()), nullptr);
  std::vector<Skeleton> read;
  Skeleton f;
  while (r->next(f)) read.push_back(f);
  expectSameWithinPrintedPrecision(frames, read, allJoints());
  std::remove(path.c_str());
  EXPECT_THROW(CsvSkeletonWriter("/nonexistent-dir/x.csv", allJoints()), Error);
}

TEST(CsvSkeletonWriter, RejectsBadConfiguration) {
  std::ostringstream out;
  EXPECT_THROW(CsvSkeletonWriter(out, {}), UsageError);
  EXPECT_THROW(CsvSkeletonWriter(out, {Joint::Head, Joint::Head}), UsageError);
  for (const char* bad : {"", "a,b", "time", "head_x", "neck_y", "torso_z", "#label", "tab\there"}) {
    EXPECT_THROW(CsvSkeletonWriter(out, {Joint::Head}, {bad}), UsageError) << bad;
  }
  EXPECT_THROW(CsvSkeletonWriter(out, {Joint::Head}, {"a", "a"}), UsageError);
  EXPECT_THROW(CsvSkeletonWriter(out, {Joint::Head}, {}, {"two\nlines"}), UsageError);
  // A name that merely ends in _x but is no joint is a valid extra column.
  EXPECT_NO_THROW(CsvSkeletonWriter(out, {Joint::Head}, {"box_x"}));
}

TEST(CsvSkeletonWriter, RejectsBadRows) {
  std::ostringstream out;
  CsvSkeletonWriter w(out, {Joint::Head}, {"label"});
  Skeleton s;
  s.time = 1;
  s.set(Joint::Head, Vector3(0, 0, 2));
  EXPECT_THROW(w.write(s), UsageError);              // missing extra value
  EXPECT_THROW(w.write(s, {"a", "b"}), UsageError);  // one too many
  EXPECT_THROW(w.write(s, {"a,b"}), UsageError);     // separator in a value
  EXPECT_THROW(w.write(s, {"a\nb"}), UsageError);    // line break in a value
  Skeleton bad = s;
  bad.time = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(w.write(bad, {"x"}), UsageError);
  bad = s;
  bad.set(Joint::Head, Vector3(0, std::numeric_limits<double>::infinity(), 2));
  EXPECT_THROW(w.write(bad, {"x"}), UsageError);
  bad.set(Joint::Head, Vector3(0, 2e6, 2));
  EXPECT_THROW(w.write(bad, {"x"}), UsageError);
  EXPECT_EQ(w.rows(), 0u);
  w.write(s, {"ok"});
  s.time = 0.5;
  EXPECT_THROW(w.write(s, {"ok"}), UsageError);  // backwards in time
  // An untracked joint may hold any garbage: it is not written.
  s.time = 2;
  s[Joint::Head].tracked = false;
  s[Joint::Head].position = Vector3(std::nan(""), 0, 0);
  EXPECT_NO_THROW(w.write(s, {"ok"}));
  EXPECT_EQ(w.rows(), 2u);
}

TEST(CsvSkeletonWriter, BodyColumnRoundTripsAndAllowsInterleavedTimes) {
  std::stringstream out;
  {
    CsvSkeletonWriter writer(out, {Joint::Head}, {"note"}, {"synthetic"}, true);
    Skeleton a;
    a.time = 1.0;
    a.body = 12;
    a.set(Joint::Head, Vector3(0, 1, 2));
    writer.write(a, {"x"});
    Skeleton b = a;
    b.time = 0.5;  // another body, earlier
    b.body = 3;
    writer.write(b, {"y"});
  }
  EXPECT_EQ(out.str(),
            "# synthetic\ntime,body,head_x,head_y,head_z,note\n"
            "1.000000,12,0.000000,1.000000,2.000000,x\n"
            "0.500000,3,0.000000,1.000000,2.000000,y\n");
  CsvSkeletonReader reader(out, "round trip");
  Skeleton f;
  ASSERT_TRUE(reader.next(f));
  EXPECT_EQ(f.body, 12);
  ASSERT_TRUE(reader.next(f));
  EXPECT_EQ(f.body, 3);
  std::stringstream sink;
  EXPECT_THROW(CsvSkeletonWriter(sink, {Joint::Head}, {"body"}), UsageError);
}

}  // namespace
}  // namespace skeleton
}  // namespace HAMMER
