// core/trajectory: KITTI / TUM / calib readers and writers, exact stamps, the frame change, and
// refusals of malformed files naming the file and line.

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "core/trajectory/kitti_io.hpp"
#include "core/trajectory/text_file.hpp"
#include "core/trajectory/tum_io.hpp"
#include "tests/support/test_data.hpp"

namespace saloam::trajectory {
namespace {

// A file in a per-test temporary folder.
class TrajectoryFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() / (std::string("saloam_traj_") + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::string& text) {
    const auto path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::filesystem::path dir_;
};

Eigen::Isometry3d example_pose(double yaw_rad, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.1 * yaw_rad, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = t;
  return T;
}

Trajectory example_trajectory() {
  Trajectory trajectory;
  trajectory.has_stamps = true;
  for (int i = 0; i < 20; ++i) {
    trajectory.poses.push_back({1'305'031'102'175'304'000 + i * 100'000'001LL,
                                example_pose(0.05 * i, Eigen::Vector3d(0.9 * i, 0.01 * i * i, -0.003 * i))});
  }
  return trajectory;
}

// Expects `call` to throw FileError whose message contains every one of `parts`.
template <typename Call>
void expect_file_error(Call call, std::initializer_list<std::string> parts) {
  try {
    call();
    ADD_FAILURE() << "no FileError";
  } catch (const FileError& error) {
    for (const auto& part : parts) EXPECT_NE(std::string(error.what()).find(part), std::string::npos) << error.what();
  }
}

TEST(StampText, ParsesDecimalsExactlyAndExponentsNearly) {
  EXPECT_EQ(detail::parse_stamp_ns("1305031102.175304"), 1'305'031'102'175'304'000LL);
  EXPECT_EQ(detail::parse_stamp_ns("1.037359e-01"), 103'735'900LL);
  EXPECT_EQ(detail::parse_stamp_ns("-0.5"), -500'000'000LL);
  EXPECT_EQ(detail::parse_stamp_ns("0.0000000005"), 1LL);
  EXPECT_EQ(detail::parse_stamp_ns("0.0000000004999"), 0LL);
  EXPECT_EQ(detail::parse_stamp_ns("42"), 42'000'000'000LL);
  EXPECT_FALSE(detail::parse_stamp_ns("."));
  EXPECT_FALSE(detail::parse_stamp_ns("1.2.3"));
  EXPECT_FALSE(detail::parse_stamp_ns("abc"));
  EXPECT_FALSE(detail::parse_stamp_ns("nan"));
  EXPECT_FALSE(detail::parse_stamp_ns("99999999999999999999"));
  EXPECT_EQ(detail::format_stamp(1'305'031'102'175'304'001LL), "1305031102.175304001");
  EXPECT_EQ(detail::format_stamp(-1), "-0.000000001");
  EXPECT_EQ(detail::format_stamp(0), "0.000000000");
}

TEST_F(TrajectoryFiles, KittiRoundTripIsBitExact) {
  const Trajectory original = example_trajectory();
  write_kitti_poses(original, dir_ / "poses.txt");
  write_kitti_times(original, dir_ / "times.txt");
  const Trajectory read = read_kitti_poses(dir_ / "poses.txt", dir_ / "times.txt");
  ASSERT_EQ(read.size(), original.size());
  EXPECT_EQ(read.frame, SensorFrame::kCamera);
  EXPECT_TRUE(read.has_stamps);
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read.poses[i].stamp_ns, original.poses[i].stamp_ns);
    EXPECT_TRUE(read.poses[i].T_world_sensor.matrix() == original.poses[i].T_world_sensor.matrix()) << i;
  }
}

TEST_F(TrajectoryFiles, KittiTimesAreStrictlyIncreasingStampsNamedByLine) {
  EXPECT_EQ(read_kitti_times(write("times.txt", "0.000000e+00\n1.037359e-01\n0.2\n")),
            (std::vector<std::int64_t>{0, 103'735'900, 200'000'000}));
  expect_file_error([&] { (void)read_kitti_times(write("back.txt", "0.0\n0.1\n0.05\n")); },
                    {"back.txt:3", "0.050000000 s is not after the previous stamp 0.100000000 s"});
  expect_file_error([&] { (void)read_kitti_times(write("same.txt", "0.1\n0.1\n")); }, {"same.txt:2", "not after"});
  expect_file_error([&] { (void)read_kitti_times(write("word.txt", "0.0\nabc\n")); },
                    {"word.txt:2", "'abc' is not a stamp in seconds"});
}

TEST_F(TrajectoryFiles, TumRoundTripKeepsStampsExactlyAndPoses) {
  const Trajectory original = example_trajectory();
  write_tum(original, dir_ / "traj.tum");
  const Trajectory read = read_tum(dir_ / "traj.tum");
  ASSERT_EQ(read.size(), original.size());
  EXPECT_EQ(read.frame, SensorFrame::kLidar);
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read.poses[i].stamp_ns, original.poses[i].stamp_ns);
    EXPECT_LT((read.poses[i].T_world_sensor.matrix() - original.poses[i].T_world_sensor.matrix()).cwiseAbs().maxCoeff(),
              1e-15);
  }
}

TEST_F(TrajectoryFiles, TumAcceptsCommentsBlankLinesAndCommas) {
  const auto path = write("t.txt",
                          "# timestamp tx ty tz qx qy qz qw\n\n"
                          "1.0 1 2 3 0 0 0 1\n"
                          "  # comment\n"
                          "1.1,1,2,3,0,0,0.7071068,0.7071068  # trailing\n");
  const Trajectory read = read_tum(path);
  ASSERT_EQ(read.size(), 2U);
  EXPECT_EQ(read.poses[1].stamp_ns, 1'100'000'000LL);
  EXPECT_NEAR(read.poses[1].T_world_sensor.linear()(1, 0), 1.0, 1e-12);
}

TEST_F(TrajectoryFiles, FrameChangeFollowsMethodAndRoundTrips) {
  Eigen::Isometry3d T_cam_lidar = Eigen::Isometry3d::Identity();
  T_cam_lidar.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;  // x_cam = -y_lidar, y_cam = -z_lidar, z_cam = x_lidar
  T_cam_lidar.translation() = Eigen::Vector3d(-0.01, -0.05, -0.29);
  Trajectory lidar = example_trajectory();
  const Trajectory camera = to_frame(lidar, SensorFrame::kCamera, T_cam_lidar);
  EXPECT_EQ(camera.frame, SensorFrame::kCamera);
  for (std::size_t i = 0; i < lidar.size(); ++i) {
    const Eigen::Matrix4d expected = (T_cam_lidar * lidar.poses[i].T_world_sensor * T_cam_lidar.inverse()).matrix();
    EXPECT_LT((camera.poses[i].T_world_sensor.matrix() - expected).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(camera.poses[i].stamp_ns, lidar.poses[i].stamp_ns);
  }
  // Driving forward along the LiDAR x axis is driving along the camera z axis.
  Trajectory straight;
  straight.poses.push_back({0, Eigen::Isometry3d::Identity()});
  Eigen::Isometry3d ahead = Eigen::Isometry3d::Identity();
  ahead.translation() = Eigen::Vector3d(1.0, 0.0, 0.0);
  straight.poses.push_back({0, ahead});
  const Eigen::Vector3d forward_cam =
      to_frame(straight, SensorFrame::kCamera, T_cam_lidar).poses[1].T_world_sensor.translation();
  EXPECT_NEAR(forward_cam.z(), 1.0, 1e-12);
  EXPECT_NEAR(forward_cam.head<2>().norm(), 0.0, 1e-12);

  const Trajectory back = to_frame(camera, SensorFrame::kLidar, T_cam_lidar);
  for (std::size_t i = 0; i < lidar.size(); ++i) {
    EXPECT_LT((back.poses[i].T_world_sensor.matrix() - lidar.poses[i].T_world_sensor.matrix()).cwiseAbs().maxCoeff(),
              1e-12);
  }
}

TEST_F(TrajectoryFiles, CalibFormsGiveTheSameTransform) {
  const std::string numbers =
      "4.276802385584e-04 -9.999672484946e-01 -8.084491683471e-03 -1.198459927713e-02 "
      "-7.210626507497e-03 8.081198471645e-03 -9.999413164504e-01 -5.403984729748e-02 "
      "9.999738645903e-01 4.859485810390e-04 -7.206933692422e-03 -2.921968648686e-01";
  const auto odometry = read_kitti_calib(write("calib.txt", "P0: 1 0 0 0 0 1 0 0 0 0 1 0\nTr: " + numbers + "\n"));
  const auto object = read_kitti_calib(write("object.txt", "Tr_velo_to_cam: " + numbers + "\n"));
  const auto raw = read_kitti_calib(write("raw.txt",
                                          "calib_time: 15-Mar-2012 11:37:16\n"
                                          "R: 4.276802385584e-04 -9.999672484946e-01 -8.084491683471e-03 "
                                          "-7.210626507497e-03 8.081198471645e-03 -9.999413164504e-01 "
                                          "9.999738645903e-01 4.859485810390e-04 -7.206933692422e-03\n"
                                          "T: -1.198459927713e-02 -5.403984729748e-02 -2.921968648686e-01\n"));
  EXPECT_TRUE(odometry.matrix() == object.matrix());
  EXPECT_TRUE(odometry.matrix() == raw.matrix());
  EXPECT_DOUBLE_EQ(odometry.translation().z(), -2.921968648686e-01);
}

TEST_F(TrajectoryFiles, RealKittiGroundTruthAndCalibration) {
  SALOAM_REQUIRE_DATA(poses, "kitti_odometry_seq00_trajectories/KITTI_00_gt.txt");
  SALOAM_REQUIRE_DATA(times, "kitti_odometry_seq00_trajectories/KITTI_00_gt_times.txt");
  SALOAM_REQUIRE_DATA(calib, "semantickitti_seq00/sequences/00/calib.txt");
  const Trajectory gt = read_kitti_poses(poses, times);
  ASSERT_EQ(gt.size(), 4541U);
  EXPECT_EQ(gt.poses[1].stamp_ns, 103'735'900LL);
  EXPECT_NEAR(gt.poses[1].T_world_sensor.translation().z(), 0.8586941, 1e-9);
  const double length_m = distances_travelled(gt).back();
  EXPECT_NEAR(length_m, 3724.0, 1.0);  // data README: 3724 m
  // In the LiDAR frame the car drives forward along +x at the start.
  const Trajectory lidar = to_frame(gt, SensorFrame::kLidar, read_kitti_calib(calib));
  const Eigen::Vector3d step = lidar.poses[1].T_world_sensor.translation();
  EXPECT_GT(step.x(), 0.8);
  EXPECT_LT(std::abs(step.y()) + std::abs(step.z()), 0.1);
  // KITTI's Tr is orthonormal only to ~1e-7; the round trip still closes at km distances.
  const Trajectory back = to_frame(lidar, SensorFrame::kCamera, read_kitti_calib(calib));
  double worst_m = 0.0;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    worst_m = std::max(worst_m,
                       (back.poses[i].T_world_sensor.translation() - gt.poses[i].T_world_sensor.translation()).norm());
  }
  EXPECT_LT(worst_m, 1e-9);
}

TEST_F(TrajectoryFiles, RefusesMalformedKittiFilesNamingTheLine) {
  const std::string good = "1 0 0 0 0 1 0 0 0 0 1 0\n";
  expect_file_error([&] { read_kitti_poses(write("a.txt", good + good + "1 0 0 0 0 1 0 0 0 0 1\n")); },
                    {"a.txt:3", "expected 12 numbers", "found 11"});
  expect_file_error([&] { read_kitti_poses(write("b.txt", good + "1 0 0 0 0 1 0 nan 0 0 1 0\n")); },
                    {"b.txt:2", "number 8", "'nan'"});
  expect_file_error([&] { read_kitti_poses(write("c.txt", good + "1 0 0 0 0 1 0 0 0 0 x 0\n")); },
                    {"c.txt:2", "number 11", "'x'"});
  expect_file_error([&] { read_kitti_poses(write("d.txt", "1 0 0 0 0 1.01 0 0 0 0 1 0\n")); },
                    {"d.txt:1", "not orthonormal"});
  expect_file_error([&] { read_kitti_poses(write("e.txt", "-1 0 0 0 0 1 0 0 0 0 1 0\n")); }, {"e.txt:1", "reflection"});
  expect_file_error([&] { read_kitti_poses(write("f.txt", good + "\n" + good)); }, {"f.txt:2", "blank line"});
  expect_file_error([&] { read_kitti_poses(write("g.txt", "")); }, {"g.txt", "no poses"});
  expect_file_error([&] { read_kitti_poses(dir_ / "missing.txt"); }, {"missing.txt", "cannot open"});
  EXPECT_EQ(read_kitti_poses(write("h.txt", good + good + "\n\n")).size(), 2U);  // trailing blank lines are fine

  const auto poses = write("p.txt", good + good + good);
  expect_file_error([&] { read_kitti_poses(poses, write("t1.txt", "0\n0.1\n")); }, {"t1.txt", "2 stamps", "3 poses"});
  expect_file_error([&] { read_kitti_poses(poses, write("t2.txt", "0\n0.2\n0.1\n")); },
                    {"t2.txt:3", "not after the previous"});
  expect_file_error([&] { read_kitti_poses(poses, write("t3.txt", "0\n0.1 0.2\n0.3\n")); }, {"t3.txt:2", "1 stamp"});
}

TEST_F(TrajectoryFiles, RefusesMalformedTumAndCalibFilesNamingTheLine) {
  expect_file_error([&] { read_tum(write("a.tum", "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n")); },
                    {"a.tum:2", "expected 8 numbers", "found 7"});
  expect_file_error([&] { read_tum(write("b.tum", "1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n")); },
                    {"b.tum:2", "not after the previous"});
  expect_file_error([&] { read_tum(write("c.tum", "1 0 0 0 0 0 0 2\n")); }, {"c.tum:1", "quaternion norm"});
  expect_file_error([&] { read_tum(write("d.tum", "1 0 inf 0 0 0 0 1\n")); }, {"d.tum:1", "ty"});
  expect_file_error([&] { read_tum(write("e.tum", "x 0 0 0 0 0 0 1\n")); }, {"e.tum:1", "stamp"});
  expect_file_error([&] { read_tum(write("f.tum", "# only a comment\n")); }, {"f.tum", "no poses"});

  expect_file_error([&] { read_kitti_calib(write("c1.txt", "P0: 1 0 0 0 0 1 0 0 0 0 1 0\n")); }, {"c1.txt", "'Tr:'"});
  expect_file_error([&] { read_kitti_calib(write("c2.txt", "P0: 1\nTr: 1 0 0 0 0 1 0 0 0 0 1\n")); },
                    {"c2.txt:2", "'Tr' needs 12 numbers", "found 11"});
  expect_file_error([&] { read_kitti_calib(write("c3.txt", "Tr: 1 0 0 0 0 2 0 0 0 0 1 0\n")); },
                    {"c3.txt:1", "not orthonormal"});

  Trajectory unstamped;
  unstamped.poses.push_back({});
  expect_file_error([&] { write_tum(unstamped, dir_ / "x.tum"); }, {"x.tum", "stamps"});
  expect_file_error([&] { write_kitti_poses(unstamped, dir_ / "no_such_dir" / "x.txt"); }, {"cannot open for writing"});
}

}  // namespace
}  // namespace saloam::trajectory
