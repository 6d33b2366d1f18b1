#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/ompl_plugins/GraspProblem.h"
#include "../test_common.h"

using namespace ompl_grasp;

namespace
{
    const char *kScenes[] = {"motion_bench_maker/table",  "motion_bench_maker/box", "motion_bench_maker/bookshelf_small",
                             "shape_sphere",              "shape_ellipsoid",        "shape_box",
                             "shape_cylinder",            "shape_capsule",          "shape_cone",
                             "shape_truncated_cone"};

    GraspProblem::Config config(const std::string &scene)
    {
        GraspProblem::Config cfg;
        cfg.robot = ompl_grasp_test::robotUrdf();
        cfg.scene = ompl_grasp_test::sourcePath("scenes/" + scene + ".yaml");
        return cfg;
    }

    std::string writeTemp(const std::string &name, const std::string &text)
    {
        const std::string path = std::string(::testing::TempDir()) + name;
        std::ofstream(path) << text;
        return path;
    }
}  // namespace

class StockPlannerOnScene : public ::testing::TestWithParam<const char *>
{
};

TEST_P(StockPlannerOnScene, RRTConnectReachesVerifiedGrasp)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    int solved = 0;
    for (int seed = 1; seed <= 10; ++seed)
    {
        ompl::RNG::setSeed(seed);
        GraspProblem problem(config(GetParam()));
        auto &ss = problem.simpleSetup();
        ss.setPlanner(std::make_shared<ompl::geometric::RRTConnect>(ss.getSpaceInformation()));
        if (ss.solve(5.0) != ompl::base::PlannerStatus::EXACT_SOLUTION)
            continue;
        ++solved;
        const GraspResult r = problem.graspResult();
        EXPECT_TRUE(r.valid) << r.reason;
        EXPECT_GE(r.contacts.size(), 3u);
        EXPECT_TRUE(r.forceClosure);
        EXPECT_GT(r.quality, 0.0);
        // every state and motion of the executable path is valid
        auto path = problem.executionPath();
        EXPECT_TRUE(path.check());
        auto si = ss.getSpaceInformation();
        for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
            EXPECT_TRUE(si->checkMotion(path.getState(i), path.getState(i + 1)));
        EXPECT_LT((ArmStateSpace::toArm(path.getStates().back()) - r.graspState).norm(), 1e-12);
        // goal semantics: the grasp state satisfies the region
        double d = 1.0;
        EXPECT_TRUE(problem.goalRegion()->isSatisfied(path.getStates().back(), &d));
        EXPECT_LT(d, 1e-6);
        EXPECT_FALSE(problem.goalRegion()->isSatisfied(path.getStates().front(), &d));
    }
    EXPECT_GE(solved, 9) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(BundledScenes, StockPlannerOnScene, ::testing::ValuesIn(kScenes),
                         [](const ::testing::TestParamInfo<const char *> &info) {
                             std::string n = info.param;
                             for (auto &c : n)
                                 if (c == '/')
                                     c = '_';
                             return n;
                         });

TEST(GraspGoalRegion, DeterministicGivenSeed)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    std::vector<ArmVector> first;
    for (int run = 0; run < 2; ++run)
    {
        ompl::RNG::setSeed(77);
        GraspProblem problem(config("shape_cylinder"));
        auto goal = problem.goalRegion();
        auto si = problem.spaceInformation();
        ompl::base::State *s = si->allocState();
        for (int k = 0; k < 3; ++k)
        {
            goal->sampleGoal(s);
            if (run == 0)
                first.push_back(ArmStateSpace::toArm(s));
            else
                EXPECT_EQ(ArmStateSpace::toArm(s), first[k]);
        }
        si->freeState(s);
        EXPECT_EQ(goal->graspCount(), 3u);
    }
}

TEST(GraspGoalRegion, UnknownTargetIsAClearError)
{
    auto cfg = config("motion_bench_maker/table");
    cfg.target = "Can9";
    EXPECT_ERROR_MATCHES(GraspProblem problem(cfg), "unknown object id 'Can9'");
}

TEST(GraspGoalRegion, MultiPrimitiveTargetIsAClearError)
{
    const std::string yaml = R"(world:
  collision_objects:
    - id: Dumbbell
      primitives:
        - {type: sphere, dimensions: [0.03]}
        - {type: sphere, dimensions: [0.03]}
      primitive_poses:
        - {position: [0.7, 0, 0.8], orientation: [0, 0, 0, 1]}
        - {position: [0.7, 0.1, 0.8], orientation: [0, 0, 0, 1]}
ompl_grasp:
  base_pose: [0, 0, 0.5, 0]
  target: Dumbbell
  start: [0, -1.9, 0, 3.0, 0, 0, 0]
)";
    auto cfg = config("shape_sphere");
    cfg.scene = writeTemp("dumbbell.yaml", yaml);
    EXPECT_ERROR_MATCHES(GraspProblem problem(cfg), "target 'Dumbbell' must be a single primitive, it has 2");
}

TEST(GraspGoalRegion, OutOfReachFailsCleanlyWithReason)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const std::string yaml = R"(world:
  collision_objects:
    - id: FarCan
      primitives:
        - {type: cylinder, dimensions: [0.12, 0.03]}
      primitive_poses:
        - {position: [3.0, 0, 0.8], orientation: [0, 0, 0, 1]}
ompl_grasp:
  base_pose: [0, 0, 0.5, 0]
  target: FarCan
  start: [0, -1.9, 0, 3.0, 0, 0, 0]
)";
    auto cfg = config("shape_sphere");
    cfg.scene = writeTemp("farcan.yaml", yaml);
    cfg.goal.maxFailedAttempts = 300;
    GraspProblem problem(cfg);
    auto &ss = problem.simpleSetup();
    ss.setPlanner(std::make_shared<ompl::geometric::RRTConnect>(ss.getSpaceInformation()));
    const auto status = ss.solve(5.0);
    EXPECT_NE(status, ompl::base::PlannerStatus::EXACT_SOLUTION);
    EXPECT_FALSE(problem.goalRegion()->couldSample());
    const std::string why = problem.goalRegion()->failureReason();
    EXPECT_NE(why.find("FarCan out of reach: closest IK error"), std::string::npos) << why;
    EXPECT_FALSE(problem.graspResult().valid);
    EXPECT_FALSE(problem.graspResult().reason.empty());
}

TEST(GraspProblem, BadStartIsAClearError)
{
    auto cfg = config("motion_bench_maker/table");
    cfg.start = std::vector<double>{0, 2.5, 0, 0, 0, 0, 0};
    EXPECT_ERROR_MATCHES(GraspProblem problem(cfg), "start state outside the joint limits: wam_j2=2.5");
    cfg.start = std::vector<double>{0, 0, 0};
    EXPECT_ERROR_MATCHES(GraspProblem problem(cfg), "expected 7 values, got 3");
    cfg.start = std::vector<double>{0, -2.0, 0, 3.1, 0, 0, 0};
    EXPECT_ERROR_MATCHES(GraspProblem problem(cfg), "start state in collision");
    cfg.start.reset();
    cfg.robot = "/nonexistent.urdf";
    EXPECT_ERROR_MATCHES(GraspProblem problem(cfg), "/nonexistent.urdf: cannot open");
}
