#pragma once
// The simulated arm's motion at 1 kHz: a camera twist becomes joint velocities through the damped
// pseudo-inverse of the Jacobian, limited, and integrated.
//
// Per tick, with J = J(q) (flange twist in the base frame) and R = R_base_flange:
//   xi_flange = Ad(eMc) xi_camera,  xi_base = diag(R, R) xi_flange                        (se3.hpp)
//   q_dot = sum_i sigma_i / (sigma_i^2 + lambda^2) v_i u_i^T xi_base                     (J = U S V^T)
//     lambda = 0 while the condition number kappa = sigma_max / sigma_min is below singularity_slow,
//     rising to `damping` at singularity_stop (damped least squares keeps q_dot bounded there).
//   Singularity: moving towards it (kappa grows along q_dot), q_dot is scaled by
//     (stop - kappa) / (stop - slow) from singularity_slow, to zero at singularity_stop (moveit_servo's
//     thresholds, 17 and 30). Motion away from it is not slowed, so the arm can always leave.
//   Velocity limits: one common factor min_i(limit_i / |q_dot_i|), so the direction is kept.
//   Position limits: a joint moving towards a limit at distance d may go at most
//     min(limit_i * d / margin, sqrt(2 a_i d)) (slower inside the margin, and never faster than it can
//     brake); again one common factor for all joints. At the limit (d = 0) the arm stops.
//   Acceleration limits: the change of q_dot is scaled by one factor to a_i dt per joint.
//   q <- q + q_dot dt, clamped to the limits.
// step() allocates nothing (KDL's solvers are made once in ArmKinematics).

#include "esm/arm_kinematics.hpp"
#include "esm/motion_condition.hpp"
#include "esm/robot_model.hpp"

namespace esm {

struct ArmTick {
  MotionCondition condition = MotionCondition::none;
  int limiting_joint = -1;      // for the joint conditions
  double condition_number = 1.0;
  double speed_scale = 1.0;     // the common factor applied to the resolved joint velocities
};

class ArmMotion {
 public:
  ArmMotion(const RobotModel& robot, const JointVector& start);  // validates; start within the limits

  // Moves the arm over dt seconds towards the camera twist xi_camera (camera frame).
  const ArmTick& step(const Twist& xi_camera, double dt);

  const JointVector& position() const { return q_; }
  const JointVector& velocity() const { return q_dot_; }
  const Eigen::Isometry3d& T_base_flange() const { return T_base_flange_; }
  Eigen::Isometry3d T_world_camera() const { return robot_.T_world_base * T_base_flange_ * robot_.eMc; }
  // The camera twist the joints produce (camera frame), from the last step.
  const Twist& camera_twist() const { return camera_twist_; }
  const ArmTick& last_tick() const { return tick_; }
  const RobotModel& robot() const { return robot_; }
  const ArmKinematics& kinematics() const { return kinematics_; }

 private:
  JointVector resolve(const Twist& xi_camera);
  double singularity_scale(const JointVector& q_dot);
  double position_limit_scale(const JointVector& q_dot, int& joint, bool& at_limit) const;

  RobotModel robot_;
  ArmKinematics kinematics_;
  Matrix6d eMc_adjoint_;
  Matrix6d cMe_adjoint_;
  JointVector q_;
  JointVector q_dot_ = JointVector::Zero();
  Eigen::Isometry3d T_base_flange_;
  Matrix6d jacobian_;
  Twist camera_twist_ = Twist::Zero();
  ArmTick tick_;
};

// Joint angles that put the camera at T_world_camera, searched once from robot.start_joints; throws
// std::invalid_argument when the pose is out of reach or outside the joint limits.
JointVector joints_for_camera_pose(const RobotModel& robot, const Eigen::Isometry3d& T_world_camera);

}  // namespace esm
