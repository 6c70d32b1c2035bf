#pragma once
// Frame-to-frame odometry (METHOD.md section 3): sharp edges and flat points of the current
// scan against the less-sharp and less-flat features of the previous one, same label group
// only, solved with Ceres; the motion starts from the previous one (constant velocity).

#include <array>
#include <cstdint>

#include <ceres/loss_function.h>
#include <ceres/problem.h>

#include "core/odometry/degeneracy.hpp"
#include "core/parallel/helper_thread.hpp"
#include "core/odometry/feature_index.hpp"
#include "core/odometry/odometry_output.hpp"
#include "core/residuals/cost_function_pool.hpp"
#include "core/residuals/pose_parameters.hpp"

namespace saloam::odometry {

/// How the current sweep is deskewed while it is registered.
enum class DeskewModel : std::uint8_t {
  /// Re-project the current features to the sweep end with the constant-velocity prediction,
  /// then solve rigidly. The reference was re-projected with the same velocity, so both
  /// clouds carry the same residual distortion and it cancels: stable from the first scan on.
  kPredicted,
  /// A-LOAM's residuals: the solved motion itself deskews (slerp(I, q, s), s t) inside every
  /// residual. The estimate then also absorbs the reference's deskew error, which it passes
  /// on to the next reference: it oscillates (A-LOAM ships with it disabled, DISTORTION 0).
  kJointAloam,
};

struct OdometryConfig {
  /// Deskew with the per-point firing times. Off for scans that are already motion-compensated
  /// (KITTI .bin): every point is then taken as fired at the scan end.
  bool deskew = true;
  DeskewModel deskew_model = DeskewModel::kPredicted;
  float max_squared_distance_m2 = 25.0F;  ///< correspondence gate (A-LOAM), m^2
  int nearby_rings = 2;                   ///< second / third points within +-rings (A-LOAM 2.5)
  double huber_m = 0.1;                   ///< Huber loss scale (A-LOAM), m
  /// Association + solve rounds (A-LOAM: 2), at most: a solve with a velocity stops after a
  /// round that moved the estimate by less than reassociate_step_m, when that is set [ours].
  std::uint32_t rounds = 2;
  std::uint32_t iterations_per_round = 4; ///< Ceres iterations per round (A-LOAM)
  /// The first solve, when no velocity is known yet, starts from the identity: started at
  /// speed (a restart on the highway), that is metres off. It runs at least this many rounds
  /// [ours]...
  std::uint32_t rounds_without_velocity = 4;
  /// ... and goes on, up to this many, while a round still moves the estimate by more than
  /// converged_step_m [ours]. Along a weakly constrained direction (x on a highway in geometric
  /// mode) each round gains only a few centimetres; stopping after 4 left the estimate 2.3 m
  /// behind a 2.5 m motion, and the velocity learnt from it kept every later scan behind too.
  std::uint32_t max_rounds_without_velocity = 100;
  /// A round moved the estimate by less than this (translation plus the rotation's arc at
  /// 10 m): the first solve has converged, m.
  double converged_step_m = 0.01;
  /// A later solve (from the constant-velocity prediction) may stop after a round that moved
  /// the estimate by less than this (as converged_step_m), m [ours]: another round would search
  /// from almost the same pose. 0 (the default) keeps A-LOAM's fixed `rounds`. 0.03 takes about 2 ms
  /// off the pose's latency in saloamd (one round on 26-35 % of the urban drive's scans, 87-92 %
  /// of the default drive's) at the same accuracy there, but moves the highway drive's semantic t_err
  /// by +5 %, where the motion along the road is weakly constrained and the result depends on
  /// the starting guess (BENCHMARK.md ## Mapping).
  double reassociate_step_m = 0.0;
  std::uint32_t warn_below_correspondences = 10;  ///< status flag below this many (A-LOAM)
  /// A scan with fewer sharp + flat points, or fewer less-sharp + less-flat ones, is not used:
  /// the pose holds.
  std::uint32_t min_features = 10;
  DegeneracyConfig degeneracy;
};

class FrameToFrame {
 public:
  /// With a `helper` (which must outlive this), the correspondences are searched in two halves,
  /// one on the helper: the same correspondences, in the same order, as on one thread.
  explicit FrameToFrame(OdometryConfig config = {}, parallel::HelperThread* helper = nullptr);
  const OdometryConfig& config() const { return config_; }

  /// Registers `current` (points in the LiDAR frame at their firing times) against the previous
  /// used scan, then makes it the reference: register_scan() and update_reference(). Fills every
  /// field of `out` except scan_sequence, filter and the filter and feature timings; reuses its
  /// memory. Groups follow current.mode: one per label group in semantic mode, one for
  /// everything in geometric mode.
  void process(const features::FeatureSet& current, std::int64_t scan_end_stamp_ns, OdometryOutput& out);

  /// The pose half of process(): fills `out` but for out.features. Returns false when the scan
  /// is held (too few features), and then there is no update_reference() to make.
  bool register_scan(const features::FeatureSet& current, std::int64_t scan_end_stamp_ns, OdometryOutput& out);
  /// The other half, which the pose does not wait for: `current` (the set just registered)
  /// re-projected to its scan end with the estimated sweep motion into out.features, and
  /// indexed as the next scan's reference.
  void update_reference(const features::FeatureSet& current, OdometryOutput& out);

  /// Holds the pose for an unusable scan (`reason` is an OdometryStatus bit): the reference is
  /// dropped, the next usable scan starts from the constant-velocity prediction.
  void hold(std::uint32_t reason, std::int64_t scan_end_stamp_ns, OdometryOutput& out);

  /// Forgets the reference and the velocity; the pose stays.
  void reset();
  /// As constructed, but for the buffers' capacity: the next scan starts the odometry frame.
  void restart();

 private:
  static constexpr std::size_t kGroups = semantic::kLabelGroupCount;
  static std::size_t group_of(const features::FeaturePoint& p, features::FeatureMode mode);

  /// `query`'s sharp edges and flat points against the reference; with `per_point_time` their
  /// sweep fractions go into the residuals (A-LOAM), else they are rigid in the sweep-end frame.
  void associate_and_solve(const features::FeatureSet& query, bool per_point_time, OdometryOutput& out);
  /// The reference points of query point k (sharp edges first, then flat points) under the
  /// current estimate, into matches_[k].
  void search(const features::FeatureSet& query, bool per_point_time, std::size_t begin, std::size_t end);
  void build_reference(const features::FeatureSet& deskewed);
  Eigen::Isometry3d motion() const;

  OdometryConfig config_;
  parallel::HelperThread* helper_;
  ceres::HuberLoss huber_;
  // The estimate of the current sweep's end in the previous sweep's end frame (A-LOAM para_q,
  // para_t), in Ceres' parameter blocks.
  residuals::PoseParameters motion_;

  bool started_ = false;  // a scan defined the odometry frame
  bool has_reference_ = false;
  bool has_velocity_ = false;
  std::uint32_t held_since_used_ = 0;  // scans held since the last used one
  Eigen::Isometry3d velocity_ = Eigen::Isometry3d::Identity();  // motion per scan
  Eigen::Isometry3d sweep_ = Eigen::Isometry3d::Identity();  // motion within the registered sweep
  Eigen::Isometry3d T_odom_lidar_ = Eigen::Isometry3d::Identity();
  std::array<FeatureIndex, kGroups> edge_reference_;
  std::array<FeatureIndex, kGroups> plane_reference_;
  std::array<std::vector<features::FeaturePoint>, kGroups> split_;  // scratch
  features::FeatureSet predicted_;  // scratch: the query deskewed with the prediction
  struct Match {
    bool found = false;
    Eigen::Vector3d a, b, c;  // a line (a, b) for an edge, a plane (a, b, c) for a flat point
  };
  std::vector<Match> matches_;  // scratch, per query point of a round
  residuals::CostFunctionPool residuals_;  // the residuals of a round's problem
};

}  // namespace saloam::odometry
