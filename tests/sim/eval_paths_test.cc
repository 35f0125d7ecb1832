#include "thicket/sim/eval_paths.h"

#include <gtest/gtest.h>

#include <cmath>

#include "thicket/core/errors.h"
#include "thicket/sim/attitude.h"

namespace thicket::sim {
namespace {

using core::Vec3;

TEST(EvalPath, MovesAtTheGivenSpeedAndTheFigure8TurnsAtMostAsConfigured) {
  EvalPathOptions o;
  o.wobble_deg = 0;
  for (const auto kind : {EvalPathKind::kFigure8, EvalPathKind::kWalk, EvalPathKind::kLine}) {
    const EvalPath path(kind, 2.0, o);
    double max_yaw_rate = 0;
    for (double t = 0; t < 40; t += 0.05) {
      const VehicleState s = path.state(t);
      const double horizontal = s.v_world_m_s.head<2>().norm();
      // The walk's sway adds to the speed along the oval.
      EXPECT_NEAR(horizontal, 2.0, kind == EvalPathKind::kWalk ? 0.3 : 1e-4) << t;
      max_yaw_rate = std::max(max_yaw_rate, std::abs(s.omega_body_rad_s.z()));
      // The body rate integrates to the attitude a little later.
      const core::Mat3 R1 = path.state(t + 0.001).T_world_body.linear();
      const core::Mat3 R_pred =
          s.T_world_body.linear() *
          Eigen::AngleAxisd(0.001 * s.omega_body_rad_s.norm(), s.omega_body_rad_s.norm() > 0
                                                                   ? s.omega_body_rad_s.normalized()
                                                                   : Vec3::UnitZ())
              .toRotationMatrix();
      EXPECT_LT((R1 - R_pred).norm(), 1e-5) << t;
    }
    if (kind == EvalPathKind::kFigure8) {
      // Tilted for the turns' acceleration, the yaw rate peaks a hair above the heading's.
      EXPECT_NEAR(core::rad_to_deg(max_yaw_rate), 17.0, 0.5);
      // The 8 crosses itself at the start point again and again.
      double nearest = 1e9;
      for (double t = 5; t < 150; t += 0.001) {
        nearest = std::min(nearest, path.state(t).T_world_body.translation().head<2>().norm());
      }
      EXPECT_LT(nearest, 0.002);
    }
    if (kind == EvalPathKind::kLine) {
      EXPECT_NEAR(max_yaw_rate, 0, 1e-9);
    }
  }
}

TEST(EvalPath, FlownPathsTiltWithTheAcceleration) {
  EvalPathOptions o;
  o.wobble_deg = 0;
  const EvalPath path(EvalPathKind::kFigure8, 2.0, o);
  for (double t = 0; t < 20; t += 0.37) {
    const VehicleState s = path.state(t);
    const Vec3 thrust = s.a_world_m_s2 + Vec3(0, 0, 9.81);
    EXPECT_NEAR(s.T_world_body.linear().col(2).dot(thrust.normalized()), 1.0, 1e-6) << t;
    EXPECT_NEAR(s.T_world_body.translation().z(), o.height_m, 1e-12);
  }
}

TEST(EvalPath, RejectsBadNamesAndSpeeds) {
  EXPECT_EQ(parse_eval_path_kind("walk"), EvalPathKind::kWalk);
  EXPECT_THROW(parse_eval_path_kind("circle"), core::InputError);
  EXPECT_THROW(EvalPath(EvalPathKind::kLine, 0.0), core::InputError);
  EXPECT_THROW(EvalPath(EvalPathKind::kLine, -1.0), core::InputError);
}

}  // namespace
}  // namespace thicket::sim
