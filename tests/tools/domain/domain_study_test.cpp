#include "esm/domain_study.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "esm/domain_command.hpp"

namespace esm {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int run_command(std::vector<std::string> args) {
  args.insert(args.begin(), "domain");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  return run_domain_command(static_cast<int>(argv.size()), argv.data());
}

TEST(DomainStudy, TheSameSeedGivesTheSameCsvWhateverTheThreads) {
  const std::string a = ::testing::TempDir() + "domain_a.csv", b = ::testing::TempDir() + "domain_b.csv",
                    c = ::testing::TempDir() + "domain_c.csv";
  const std::vector<std::string> common{"--sweep", "combined", "--laws", "pmj,jp-current,bfgs", "--samples", "12",
                                        "--noise-px", "0.5", "--focal-error", "0.05"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = common;
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  ASSERT_EQ(run_command(with({"--seed", "7", "--threads", "1", "--csv", a})), 0);
  ASSERT_EQ(run_command(with({"--seed", "7", "--threads", "2", "--csv", b})), 0);
  ASSERT_EQ(run_command(with({"--seed", "8", "--threads", "2", "--csv", c})), 0);
  const std::string first = slurp(a);
  EXPECT_GT(std::count(first.begin(), first.end(), '\n'), 36);
  EXPECT_EQ(first, slurp(b));
  EXPECT_NE(first, slurp(c));
}

int run_merge(std::vector<std::string> args) {
  args.insert(args.begin(), "domain-merge");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  return run_domain_merge_command(static_cast<int>(argv.size()), argv.data());
}

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(DomainStudy, ShardsMergeIntoTheUnshardedStudyByteForByte) {
  const std::string dir = ::testing::TempDir();
  const std::vector<std::string> study{"--sweep", "combined", "--laws", "pmj,jp-current,bfgs", "--samples", "14",
                                       "--seed", "3", "--noise-px", "0.3"};
  testing::internal::CaptureStdout();
  ASSERT_EQ(run_command(concat(study, {"--csv", dir + "whole.csv", "--summary", dir + "whole_summary.csv"})), 0);
  const std::string whole_table = testing::internal::GetCapturedStdout();
  std::vector<std::string> parts;
  for (int k = 1; k <= 3; ++k) {
    parts.push_back(dir + "part-" + std::to_string(k) + ".csv");
    ASSERT_EQ(run_command(concat(study, {"--shard", std::to_string(k) + "/3", "--csv", parts.back()})), 0);
  }
  EXPECT_NE(slurp(parts[0]), slurp(dir + "whole.csv")) << "a shard holds only its part";
  testing::internal::CaptureStdout();
  ASSERT_EQ(run_merge(concat(study, {parts[2], parts[0], parts[1], "--csv", dir + "merged.csv", "--summary",
                                     dir + "merged_summary.csv"})),
            0);
  EXPECT_EQ(testing::internal::GetCapturedStdout(), whole_table);
  EXPECT_EQ(slurp(dir + "merged.csv"), slurp(dir + "whole.csv"));
  EXPECT_EQ(slurp(dir + "merged_summary.csv"), slurp(dir + "whole_summary.csv"));

  testing::internal::CaptureStderr();
  EXPECT_EQ(run_merge(concat(study, {parts[0], parts[2]})), 1);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("is in no part"), std::string::npos);
  testing::internal::CaptureStderr();
  EXPECT_EQ(run_merge(concat(study, {parts[0], parts[1], parts[1], parts[2]})), 1);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("is in two parts"), std::string::npos);
  testing::internal::CaptureStderr();
  EXPECT_EQ(run_merge(concat({"--sweep", "rz", "--laws", "pmj,jp-current,bfgs", "--samples", "14"}, parts)), 1);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("but the study is --sweep rz"), std::string::npos);
  EXPECT_EQ(run_command(concat(study, {"--shard", "4/3"})), 2);
  EXPECT_EQ(run_command(concat(study, {"--shard", "three"})), 2);
}

TEST(DomainStudy, BadFlagsAreRejectedWithAnExitCode) {
  EXPECT_EQ(run_command({"--sweep", "sideways"}), 2);
  EXPECT_EQ(run_command({"--laws", "pmj,nope"}), 2);
  EXPECT_EQ(run_command({"--samples", "0"}), 2);
  EXPECT_EQ(run_command({"--depth", "guess"}), 2);
}

TEST(DomainStudy, StartsFollowTheirSweepsAndSeeTheWholeTarget) {
  const Eigen::Vector3d centre = default_target().rowwise().mean();
  for (Sweep sweep : {Sweep::rz, Sweep::rotation, Sweep::translation, Sweep::combined}) {
    DomainOptions options;
    options.sweep = sweep;
    double largest_angle = 0.0, largest_offset = 0.0;
    for (long i = 0; i < 300; ++i) {
      const DomainStart start = draw_start(options, i);
      ASSERT_LT(start.redraws, 10000) << sweep_name(sweep);
      largest_angle = std::max(largest_angle, start.angle);
      largest_offset = std::max(largest_offset, start.translation);
      const Eigen::Matrix3Xd seen = start.pose.inverse() * default_target();
      for (Eigen::Index p = 0; p < seen.cols(); ++p) {
        EXPECT_EQ(visibility(domain_camera(), seen.col(p)), Visibility::visible) << sweep_name(sweep) << " sample " << i;
      }
      EXPECT_NEAR(Eigen::AngleAxisd(start.pose.linear()).angle(), start.angle, 1e-9);
      if (sweep == Sweep::rz) {
        EXPECT_EQ(start.translation, 0.0);
        EXPECT_NEAR(std::abs(start.pose.linear()(2, 2)), 1.0, 1e-12);  // about the optical axis only
      }
      if (sweep == Sweep::translation) {
        EXPECT_EQ(start.angle, 0.0);
      }
    }
    const double max_angle = sweep == Sweep::rz ? std::numbers::pi : 120 * kDeg;
    if (sweep != Sweep::translation) {
      EXPECT_LE(largest_angle, max_angle);
      EXPECT_GT(largest_angle, 0.8 * max_angle) << "the draws should reach the sweep's far end";
    }
    if (sweep == Sweep::translation) {
      EXPECT_LE(largest_offset, 0.5 * centre.norm());
    }
  }
}

// The paper's claim, in the running numbers: PMJ undoes any rotation about the optical axis by a pure
// rotation (Fig. 5), so its path is the geodesic.
TEST(DomainStudy, PmjConvergesFromEveryRzBelow170DegreesAlongTheGeodesic) {
  DomainOptions options;
  options.sweep = Sweep::rz;
  options.laws = {find_law<6>("pmj")};
  const std::vector<DomainRecord> records = run_domain_study(options);
  ASSERT_EQ(records.size(), 1000u);
  int checked = 0;
  for (const DomainRecord& r : records) {
    if (r.angle >= 170 * kDeg) continue;
    ++checked;
    EXPECT_TRUE(r.converged) << "angle " << r.angle / kDeg << " deg: " << failure_name(r.failure);
    EXPECT_NEAR(r.path_ratio, 1.0, 1e-6) << "angle " << r.angle / kDeg << " deg";
    EXPECT_LT(r.max_abs_tz, 1e-9);
  }
  EXPECT_GT(checked, 900);
}

// The advance problem (Fig. 2): with the Jacobian at the desired pose the camera moves towards the
// target while it turns, and from 5pi/6 a real camera loses the target on the way.
TEST(DomainStudy, JpDesiredLosesTheTargetFromFivePiOverSix) {
  IbvsScenario scenario;
  scenario.target = default_target();
  scenario.start << 0, 0, 0, 0, 0, 5 * std::numbers::pi / 6;
  scenario.camera = domain_camera();
  IbvsRunOptions run;
  run.servo.law = find_law<6>("jp-desired");
  const IbvsResult result = run_ibvs(scenario, run);
  EXPECT_FALSE(result.converged);
  EXPECT_TRUE(result.failure == RunFailure::behind_camera || result.failure == RunFailure::left_fov)
      << failure_name(result.failure);
}

// Image-based servoing converges to the taught image even with wrong intrinsics: the desired features
// were measured through the same wrong camera.
TEST(DomainStudy, WrongIntrinsicsStillReachTheTaughtImage) {
  DomainOptions options;
  options.sweep = Sweep::combined;
  options.samples = 40;
  options.max_angle = 20 * kDeg;
  options.max_offset_ratio = 0.1;
  options.laws = {find_law<6>("pmj"), find_law<6>("jp-current")};
  options.perturbation.focal_error = 0.05;
  options.perturbation.principal_error_px = 10.0;
  // Measured median path ratios: PMJ 1.0011, jp-current 1.0028; the bounds allow about 3x the excess.
  const std::vector<LawSummary> summary = summarise(run_domain_study(options));
  ASSERT_EQ(summary.size(), 2u);
  for (const LawSummary& s : summary) EXPECT_EQ(s.success.rate, 1.0) << s.law->info.name;
  EXPECT_LT(summary[0].median_path_ratio, 1.003);
  EXPECT_LT(summary[1].median_path_ratio, 1.008);
}

TEST(DomainStudy, PerturbationsChangeTheOutcome) {
  DomainOptions clean;
  clean.sweep = Sweep::combined;
  clean.samples = 10;
  clean.laws = {find_law<6>("pmj")};
  DomainOptions noisy = clean;
  noisy.perturbation.depth_scale = 1.3;
  const auto a = run_domain_study(clean), b = run_domain_study(noisy);
  int differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differing += a[i].iterations != b[i].iterations ? 1 : 0;
  EXPECT_GT(differing, 0);
  EXPECT_EQ(describe(noisy.perturbation), "depth x1.3");
  EXPECT_EQ(describe(clean.perturbation), "none");
}

}  // namespace
}  // namespace esm
