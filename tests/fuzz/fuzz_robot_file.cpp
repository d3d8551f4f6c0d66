// A robot file: it loads into a valid robot or is refused with std::invalid_argument; a robot that
// loads moves from its start without a non-finite joint or a joint beyond its limits.
#include <cstdlib>
#include <stdexcept>

#include "esm/arm_motion.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = esm::fuzz::as_file(data, size, ".yaml");
  esm::RobotModel robot;
  try {
    robot = esm::load_robot(path);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  esm::ArmMotion arm(robot, robot.start_joints);
  const esm::Twist xi = (esm::Twist() << 0.1, -0.05, 0.02, 0.2, 0.1, -0.3).finished();
  for (int i = 0; i < 50; ++i) arm.step(xi, 1e-3);
  for (int j = 0; j < esm::kArmJoints; ++j) {
    const double q = arm.position()(j);
    if (!std::isfinite(q) || q < robot.joint_min(j) || q > robot.joint_max(j)) std::abort();
  }
  return 0;
}
