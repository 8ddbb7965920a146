#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "intentguide/core/error.hpp"
#include "intentguide/core/file_io.hpp"
#include "intentguide/core/trial.hpp"

using namespace intentguide;
using ::testing::HasSubstr;

namespace {

const char* kHeader = "t,ee_x,ee_y,ee_z,ee_qx,ee_qy,ee_qz,ee_qw,goal,obj0_x,obj0_y,obj0_z,obj1_x,obj1_y,obj1_z\n";

std::string goodCsv() {
  return std::string("# scene: unit\n") + kHeader +
         "0.00,0.1,0.2,0.3,0,0,0,1,0,0.5,0.0,0.05,0.5,0.3,0.05\n"
         "0.01,0.2,0.2,0.3,0,0,0,1,0,0.5,0.0,0.05,0.5,0.3,0.05\n"
         "0.02,0.3,0.2,0.3,0,0,0,1,1,0.5,0.0,0.05,0.5,0.3,0.05\n";
}

// Expects parse failure; returns the message.
std::string parseError(const std::string& text) {
  try {
    (void)parseTrialCsv(text, "bad.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError for:\n" << text;
  return {};
}

}  // namespace

TEST(TrialCsv, ParsesContractColumnsAndMetadata) {
  const Trial t = parseTrialCsv(goodCsv(), "good.csv");
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_EQ(t.num_objects, 2);
  EXPECT_TRUE(t.has_orientation);
  EXPECT_EQ(t.meta("scene").value_or(""), "unit");
  EXPECT_DOUBLE_EQ(t.ee_position[2].x(), 0.3);
  EXPECT_EQ(t.goal[2], 1);
  EXPECT_DOUBLE_EQ(t.object(1, 1).y(), 0.3);
}

TEST(TrialCsv, AcceptsAUtf8ByteOrderMarkBeforeTheFirstLine) {
  // Spreadsheet exports start with EF BB BF; before the fix the first column read "\xEF\xBB\xBFt".
  const Trial with_bom = parseTrialCsv("\xEF\xBB\xBF" + goodCsv(), "bom.csv");
  const Trial plain = parseTrialCsv(goodCsv(), "plain.csv");
  ASSERT_EQ(with_bom.rows(), 3u);
  EXPECT_EQ(with_bom.meta("scene").value_or(""), "unit");
  EXPECT_EQ(with_bom.ee_position, plain.ee_position);
  // Header first (no metadata line), as a spreadsheet writes it.
  const Trial header_first =
      parseTrialCsv(std::string("\xEF\xBB\xBF") + kHeader + "0,0.1,0.2,0.3,0,0,0,1,0,0.5,0,0.05,0.5,0.3,0.05\n", "bom2.csv");
  EXPECT_EQ(header_first.rows(), 1u);
  // Only at the very start: a BOM inside the header is still an unknown column.
  EXPECT_THAT(parseError(std::string("t,ee_x,\xEF\xBB\xBF"
                                     "ee_y,ee_z,goal,obj0_x,obj0_y,obj0_z\n0,0,0,0,0,1,1,1\n")),
              HasSubstr("column 'ee_y': missing required column in header"));
}

TEST(TrialCsv, IgnoresExtraColumnsInAnyOrderAndSpaces) {
  const std::string text =
      "goal, force_x, obj0_z, obj0_y, obj0_x, ee_z, ee_y, ee_x, t, note\n"
      "0, 1.5, 0.05, 0.1, 0.6, 0.3, 0.2, 0.1, 0.0, hello\n"
      "-1, 2.5, 0.05, 0.1, 0.6, 0.3, 0.2, 0.1, 0.5, world\n";
  const Trial t = parseTrialCsv(text, "reordered.csv");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_FALSE(t.has_orientation);
  EXPECT_EQ(t.num_objects, 1);
  EXPECT_DOUBLE_EQ(t.object(0, 0).x(), 0.6);
  EXPECT_DOUBLE_EQ(t.ee_position[1].x(), 0.1);
  EXPECT_EQ(t.goal[1], -1);
}

TEST(TrialCsv, MissingColumnNamesTheColumnAndHeaderLine) {
  const std::string msg = parseError("# a: b\nt,ee_x,ee_z,goal,obj0_x,obj0_y,obj0_z\n0,0,0,0,0,0,0\n");
  EXPECT_THAT(msg, HasSubstr("bad.csv:2"));
  EXPECT_THAT(msg, HasSubstr("'ee_y'"));
  EXPECT_THAT(msg, HasSubstr("missing"));
}

TEST(TrialCsv, WrongColumnCountNamesTheLine) {
  const std::string msg = parseError(std::string(kHeader) + "0,0.1,0.2,0.3,0,0,0,1,0,0.5,0,0.05,0.5,0.3,0.05\n0.1,0.1,0.2\n");
  EXPECT_THAT(msg, HasSubstr("bad.csv:3"));
  EXPECT_THAT(msg, HasSubstr("expected 15 fields"));
  EXPECT_THAT(msg, HasSubstr("found 3"));
}

TEST(TrialCsv, NanAndInfAndGarbageAreRejectedWithColumn) {
  EXPECT_THAT(parseError(std::string(kHeader) + "0,nan,0.2,0.3,0,0,0,1,0,0.5,0,0.05,0.5,0.3,0.05\n"),
              AllOf(HasSubstr("bad.csv:2"), HasSubstr("'ee_x'"), HasSubstr("finite")));
  EXPECT_THAT(parseError(std::string(kHeader) + "0,0.1,0.2,0.3,0,0,0,1,0,0.5,inf,0.05,0.5,0.3,0.05\n"),
              AllOf(HasSubstr("'obj0_y'"), HasSubstr("finite")));
  EXPECT_THAT(parseError(std::string(kHeader) + "0,0.1,0.2,0.3x,0,0,0,1,0,0.5,0,0.05,0.5,0.3,0.05\n"),
              AllOf(HasSubstr("'ee_z'"), HasSubstr("not a number"), HasSubstr("0.3x")));
  EXPECT_THAT(parseError(std::string(kHeader) + "0,0.1,,0.3,0,0,0,1,0,0.5,0,0.05,0.5,0.3,0.05\n"),
              AllOf(HasSubstr("'ee_y'"), HasSubstr("not a number")));
}

TEST(TrialCsv, NonMonotonicTimeIsRejected) {
  const std::string row1 = "0.2,0.1,0.2,0.3,0,0,0,1,0,0.5,0,0.05,0.5,0.3,0.05\n";
  const std::string row2 = "0.1,0.1,0.2,0.3,0,0,0,1,0,0.5,0,0.05,0.5,0.3,0.05\n";
  EXPECT_THAT(parseError(std::string(kHeader) + row1 + row2),
              AllOf(HasSubstr("bad.csv:3"), HasSubstr("'t'"), HasSubstr("increase")));
  EXPECT_THAT(parseError(std::string(kHeader) + row1 + row1), HasSubstr("increase"));
}

TEST(TrialCsv, QuaternionZeroRejectedNearUnitNormalisedFarRejected) {
  EXPECT_THAT(parseError(std::string(kHeader) + "0,0.1,0.2,0.3,0,0,0,0,0,0.5,0,0.05,0.5,0.3,0.05\n"),
              HasSubstr("zero quaternion"));
  EXPECT_THAT(parseError(std::string(kHeader) + "0,0.1,0.2,0.3,0,0,0,2,0,0.5,0,0.05,0.5,0.3,0.05\n"),
              HasSubstr("not a unit quaternion"));
  const Trial t = parseTrialCsv(std::string(kHeader) + "0,0.1,0.2,0.3,0,0,0.02,1.01,0,0.5,0,0.05,0.5,0.3,0.05\n", "near.csv");
  EXPECT_NEAR(t.ee_orientation[0].norm(), 1.0, 1e-12);
  EXPECT_NEAR(t.ee_orientation[0].z(), 0.02 / std::hypot(0.02, 1.01), 1e-12);
}

TEST(TrialCsv, PartialQuaternionColumnsAreAnError) {
  EXPECT_THAT(parseError("t,ee_x,ee_y,ee_z,ee_qx,ee_qy,ee_qz,goal,obj0_x,obj0_y,obj0_z\n0,0,0,0,0,0,0,0,0,0,0\n"),
              AllOf(HasSubstr("'ee_qw'"), HasSubstr("all four")));
}

TEST(TrialCsv, NoObjectsAndObjectGapsAreErrors) {
  EXPECT_THAT(parseError("t,ee_x,ee_y,ee_z,goal\n0,0,0,0,0\n"), AllOf(HasSubstr("no objects"), HasSubstr("'obj0_x'")));
  EXPECT_THAT(parseError("t,ee_x,ee_y,ee_z,goal,obj0_x,obj0_y,obj0_z,obj2_x,obj2_y,obj2_z\n0,0,0,0,0,0,0,0,0,0,0\n"),
              AllOf(HasSubstr("'obj2_"), HasSubstr("gaps")));
  EXPECT_THAT(parseError("t,ee_x,ee_y,ee_z,goal,obj0_x,obj0_z\n0,0,0,0,0,0,0\n"), HasSubstr("'obj0_y'"));
}

TEST(TrialCsv, GoalMustBeAnObjectIndex) {
  EXPECT_THAT(parseError(std::string(kHeader) + "0,0.1,0.2,0.3,0,0,0,1,2,0.5,0,0.05,0.5,0.3,0.05\n"),
              AllOf(HasSubstr("'goal'"), HasSubstr("[-1, 1]")));
  EXPECT_THAT(parseError(std::string(kHeader) + "0,0.1,0.2,0.3,0,0,0,1,0.5,0.5,0,0.05,0.5,0.3,0.05\n"), HasSubstr("'goal'"));
}

TEST(TrialCsv, EmptyFileHeaderOnlyAndDuplicates) {
  EXPECT_THAT(parseError(""), HasSubstr("empty file"));
  EXPECT_THAT(parseError("# only: metadata\n\n"), HasSubstr("empty file"));
  EXPECT_THAT(parseError(kHeader), HasSubstr("no data rows"));
  EXPECT_THAT(parseError("t,t,ee_x,ee_y,ee_z,goal,obj0_x,obj0_y,obj0_z\n"), AllOf(HasSubstr("duplicate"), HasSubstr("'t'")));
}

TEST(TrialCsv, UnreadableFileIsNamed) {
  try {
    (void)readTrialCsv("/nonexistent/dir/trial.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/dir/trial.csv"));
    EXPECT_EQ(e.line(), 0u);
  }
}

// A path that is not a regular file would be read forever (/dev/zero, a pipe nobody writes)
// and one too large would be read whole: both are refused before a byte is read.
TEST(FileIo, DevicesPipesAndOversizedFilesAreRefusedByName) {
  auto message = [](const std::string& path, std::size_t max_bytes) {
    try {
      (void)readWholeFile(path, max_bytes);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("read");
  };
  EXPECT_THAT(message("/dev/zero", kMaxFileBytes), AllOf(HasSubstr("/dev/zero"), HasSubstr("not a regular file")));
  const auto dir = std::filesystem::temp_directory_path() / ("intentguide_file_io_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string fifo = (dir / "pipe").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(message(fifo, kMaxFileBytes), HasSubstr("not a regular file"));
  EXPECT_THAT(message(dir.string(), kMaxFileBytes), HasSubstr("is a directory"));
  const std::string big = (dir / "big.csv").string();
  std::ofstream(big) << std::string(2048, 'x');
  EXPECT_THAT(message(big, 1024), AllOf(HasSubstr(big), HasSubstr("more than")));
  EXPECT_EQ(readWholeFile(big, 2048), std::string(2048, 'x'));
  EXPECT_THAT(message((dir / "none.csv").string(), kMaxFileBytes), HasSubstr("no such file"));
  std::filesystem::remove_all(dir);
}

// Writes that cannot happen say why, naming the path: a folder, a missing folder, an existing
// file without overwrite (kept as it was).
TEST(FileIo, AtomicWritesRefuseFoldersAndMissingFoldersByName) {
  auto message = [](const std::string& path, bool overwrite) {
    try {
      writeFileAtomically(path, "new\n", overwrite);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("written");
  };
  const auto dir = std::filesystem::temp_directory_path() / ("intentguide_atomic_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  EXPECT_THAT(message(dir.string(), true), AllOf(HasSubstr(dir.string()), HasSubstr("is a directory")));
  EXPECT_THAT(message((dir / "no" / "x.csv").string(), false), HasSubstr("cannot create file: no directory"));
  const std::string kept = (dir / "kept.csv").string();
  std::ofstream(kept) << "mine\n";
  EXPECT_THAT(message(kept, false), HasSubstr("file exists"));
  EXPECT_EQ(readWholeFile(kept), "mine\n");
  EXPECT_EQ(message(kept, true), "written");
  EXPECT_EQ(readWholeFile(kept), "new\n");
  EXPECT_FALSE(std::filesystem::exists(kept + ".tmp"));
  std::filesystem::remove_all(dir);
}

TEST(TrialCsv, RoundTripIsExactAtWrittenPrecisionAndByteStable) {
  Trial t = parseTrialCsv(goodCsv(), "good.csv");
  t.extra_names = {"force_x"};
  t.extra = {1.0, 2.0, 3.0};
  const std::string once = formatTrialCsv(t);
  const Trial back = parseTrialCsv(once, "once.csv");
  EXPECT_EQ(back.rows(), t.rows());
  EXPECT_EQ(back.goal, t.goal);
  for (std::size_t r = 0; r < t.rows(); ++r) EXPECT_TRUE(back.ee_position[r].isApprox(t.ee_position[r], 1e-9));
  Trial back_with_extra = back;
  back_with_extra.extra_names = t.extra_names;
  back_with_extra.extra = t.extra;
  EXPECT_EQ(formatTrialCsv(back_with_extra), once);
}

TEST(TrialCsv, WriterRefusesToOverwriteAndLeavesNoTemporary) {
  const auto dir = std::filesystem::temp_directory_path() / "intentguide_trial_writer_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "a.csv").string();
  { std::ofstream(path) << "precious user data\n"; }
  const Trial t = parseTrialCsv(goodCsv(), "good.csv");
  EXPECT_THROW(writeTrialCsv(path, t), InputError);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "precious user data");
  writeTrialCsv(path, t, true);
  EXPECT_EQ(readTrialCsv(path).rows(), 3u);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  std::filesystem::remove_all(dir);
}

TEST(Resample, LinearMotionWithIrregularStampsIsExact) {
  Trial t;
  t.num_objects = 1;
  t.has_orientation = true;
  const double stamps[] = {0.0, 0.013, 0.021, 0.05, 0.0507, 0.09, 0.123};
  for (double s : stamps) {
    t.t.push_back(s);
    t.ee_position.emplace_back(2.0 * s, -s, 0.5);
    t.ee_orientation.emplace_back(Eigen::AngleAxisd(3.0 * s, Eigen::Vector3d::UnitZ()));
    t.goal.push_back(s < 0.05 ? 0 : -1);
    t.object_position.emplace_back(0.5 + s, 0.0, 0.05);
  }
  const Trial r = resampleTrial(t, 100.0);
  ASSERT_EQ(r.rows(), 13u);  // 0.00 .. 0.12
  for (std::size_t i = 0; i < r.rows(); ++i) {
    const double s = 0.01 * static_cast<double>(i);
    EXPECT_NEAR(r.t[i], s, 1e-12);
    EXPECT_NEAR(r.ee_position[i].x(), 2.0 * s, 1e-12);
    EXPECT_NEAR(r.object(i, 0).x(), 0.5 + s, 1e-12);
    // Constant-rate rotation about z: slerp between samples is exact.
    EXPECT_NEAR(Eigen::AngleAxisd(r.ee_orientation[i]).angle(), 3.0 * s, 1e-9);
    EXPECT_EQ(r.goal[i], s < 0.05 - 1e-12 ? 0 : -1) << "zero-order hold at " << s;
  }
  EXPECT_EQ(r.meta("resampled_hz").value_or(""), "100");
  EXPECT_THROW((void)resampleTrial(t, 0.0), std::invalid_argument);
}

// The hold puts each grid point on the last row at or before it: nothing is read from a later
// row (the linear grid point at 0.01 s is 0.01/0.013 of the way to the row at 0.013 s).
TEST(Resample, HoldTakesTheLastRowAtOrBeforeEachPoint) {
  Trial t;
  t.num_objects = 1;
  t.has_orientation = true;
  const std::vector<double> stamps{0.0, 0.013, 0.021, 0.05, 0.0507, 0.09, 0.123};
  for (double s : stamps) {
    t.t.push_back(s);
    t.ee_position.emplace_back(2.0 * s, -s, 0.5);
    t.ee_orientation.emplace_back(Eigen::AngleAxisd(3.0 * s, Eigen::Vector3d::UnitZ()));
    t.goal.push_back(s < 0.05 ? 0 : 1);
    t.object_position.emplace_back(0.5 + s, 0.0, 0.05);
  }
  const Trial h = resampleTrial(t, 100.0, Resample::Hold);
  ASSERT_EQ(h.rows(), 13u);
  for (std::size_t i = 0; i < h.rows(); ++i) {
    const double at = 0.01 * static_cast<double>(i);
    const auto row = static_cast<std::size_t>(std::upper_bound(stamps.begin(), stamps.end(), at + 1e-12) - stamps.begin()) - 1;
    const double s = stamps[row];
    EXPECT_NEAR(h.t[i], at, 1e-12);
    EXPECT_NEAR(h.ee_position[i].x(), 2.0 * s, 1e-12) << "at " << at;
    EXPECT_NEAR(h.object(i, 0).x(), 0.5 + s, 1e-12);
    EXPECT_NEAR(Eigen::AngleAxisd(h.ee_orientation[i]).angle(), 3.0 * s, 1e-9);
    EXPECT_EQ(h.goal[i], s < 0.05 ? 0 : 1);
  }
  EXPECT_NEAR(resampleTrial(t, 100.0).ee_position[1].x(), 2.0 * 0.01, 1e-12);  // linear: read ahead
  EXPECT_NEAR(h.ee_position[1].x(), 0.0, 1e-12);
}

// Found by fuzz_trial_csv: stamps 6.7e23 s apart made resampling reserve an impossible vector.
TEST(Resample, AbsurdTimeSpanIsAClearErrorNotACrash) {
  const std::string text =
      "t,ee_x,ee_y,ee_z,goal,obj0_x,obj0_y,obj0_z\n0,0,0,0,0,1,10,0\n+666666666666666666666662,0,0,0,-1,0,1,0\n";
  const Trial t = parseTrialCsv(text, "fuzz-crash-4247183.csv");
  try {
    (void)resampleTrial(t, 100.0);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("fuzz-crash-4247183.csv"), HasSubstr("'t'"), HasSubstr("samples")));
  }
}

// A motion-capture export in millimetres is read as a scene hundreds of metres wide: told by
// the EE's median distance to its nearest object, and undone by --position-scale.
TEST(PositionUnits, AFileInMillimetresIsToldAndRescaledToMetres) {
  Trial t = parseTrialCsv(std::string("t,ee_x,ee_y,ee_z,goal,obj0_x,obj0_y,obj0_z,obj1_x,obj1_y,obj1_z\n"
                                      "0,0,0,0.3,0,0.5,0,0,0,0.4,0\n"
                                      "0.1,0.1,0,0.3,0,0.5,0,0,0,0.4,0\n"
                                      "0.2,0.2,0,0.2,0,0.5,0,0,0,0.4,0\n"),
                          "metres.csv");
  // Nearest-object distances 0.5 (both objects 0.5 away), |(0.4, 0, −0.3)| = 0.5, |(0.3, 0, −0.2)| = 0.3606.
  EXPECT_NEAR(medianNearestObjectDistance(t), 0.5, 1e-12);
  EXPECT_EQ(positionUnitsWarning(t), "");
  Trial mm = t;
  mm.source = "vicon.csv";
  scalePositions(mm, 1000.0, "test");
  EXPECT_NEAR(medianNearestObjectDistance(mm), 500.0, 1e-9);
  EXPECT_TRUE(mm.object(2, 1).isApprox(Eigen::Vector3d(0.0, 400.0, 0.0)));
  EXPECT_THAT(positionUnitsWarning(mm), AllOf(HasSubstr("vicon.csv"), HasSubstr("median 500"), HasSubstr("millimetres"),
                                              HasSubstr("--position-scale 0.001")));
  scalePositions(mm, 0.001, "--position-scale");
  EXPECT_EQ(positionUnitsWarning(mm), "");
  for (std::size_t i = 0; i < t.rows(); ++i) EXPECT_TRUE(mm.ee_position[i].isApprox(t.ee_position[i], 1e-12));
  EXPECT_THROW(scalePositions(mm, 0.0, "--position-scale"), InputError);
  EXPECT_THROW(scalePositions(mm, std::nan(""), "--position-scale"), InputError);
  // A hand 5 m from everything is still read as metres (a mobile base); 5.1 m is not.
  Trial far = parseTrialCsv(std::string("t,ee_x,ee_y,ee_z,goal,obj0_x,obj0_y,obj0_z\n0,0,0,0,0,5,0,0\n"), "far.csv");
  EXPECT_EQ(positionUnitsWarning(far), "");
  scalePositions(far, 1.02, "test");
  EXPECT_THAT(positionUnitsWarning(far), HasSubstr("far.csv"));
}

TEST(ToolOffset, MovesTheEePointAlongEachRowsToolAxisAndNamesTheFileWithoutOrientation) {
  Trial t = parseTrialCsv(goodCsv(), "flange.csv");
  // Row 1 turned 180° about x (tool z points down), row 2 90° about y (tool z along +x).
  t.ee_orientation[1] = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  t.ee_orientation[2] = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  offsetAlongToolAxis(t, 0.15, "--tcp-offset");
  EXPECT_TRUE(t.ee_position[0].isApprox(Eigen::Vector3d(0.1, 0.2, 0.45), 1e-12));
  EXPECT_TRUE(t.ee_position[1].isApprox(Eigen::Vector3d(0.2, 0.2, 0.15), 1e-12));
  EXPECT_TRUE(t.ee_position[2].isApprox(Eigen::Vector3d(0.45, 0.2, 0.3), 1e-12));
  EXPECT_TRUE(t.object(2, 1).isApprox(Eigen::Vector3d(0.5, 0.3, 0.05)));  // objects stay
  offsetAlongToolAxis(t, -0.15, "--tcp-offset");                          // and back
  EXPECT_TRUE(t.ee_position[2].isApprox(Eigen::Vector3d(0.3, 0.2, 0.3), 1e-12));
  // Any point of the EE frame (tcp_m): tool x of row 2 (90° about y) is world −z.
  offsetInToolFrame(t, Eigen::Vector3d(0.1, 0.0, 0.15), "tcp_m");
  EXPECT_TRUE(t.ee_position[2].isApprox(Eigen::Vector3d(0.45, 0.2, 0.2), 1e-12));
  EXPECT_TRUE(t.ee_position[0].isApprox(Eigen::Vector3d(0.2, 0.2, 0.45), 1e-12));
  EXPECT_THROW(offsetInToolFrame(t, Eigen::Vector3d(0.0, std::nan(""), 0.0), "tcp_m"), InputError);

  Trial p = parseTrialCsv(std::string("t,ee_x,ee_y,ee_z,goal,obj0_x,obj0_y,obj0_z\n0,0,0,0.3,0,0.5,0,0\n"), "kinect.csv");
  offsetAlongToolAxis(p, 0.0, "--tcp-offset");  // 0: nothing to do, no orientation needed
  try {
    offsetAlongToolAxis(p, 0.1, "--tcp-offset");
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("kinect.csv"));
    EXPECT_THAT(e.what(), HasSubstr("--tcp-offset"));
    EXPECT_THAT(e.what(), HasSubstr("orientation"));
  }
  EXPECT_THROW(offsetAlongToolAxis(t, std::nan(""), "--tcp-offset"), InputError);
}
