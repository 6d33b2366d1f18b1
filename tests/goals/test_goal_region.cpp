#include <cmath>
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/ompl_plugins/GraspProblem.h"
#include "../bundled_scenes.h"

using namespace ompl_grasp;

class StockPlannerOnScene : public ::testing::TestWithParam<const char *>
{
};

namespace
{
    /* RRTConnect's budget in termination-condition evaluations (ompl_grasp_test::iterationBudget), not seconds: a
       seeded run ends the same way on any machine and in the sanitized build. The seeds below need at most 34.4k
       (bookshelf_small, seed 4; the other scenes at most 4.8k). */
    constexpr long kRRTConnectBudget = 50000;
}  // namespace

TEST_P(StockPlannerOnScene, RRTConnectReachesVerifiedGrasp)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    int solved = 0;
    for (int seed = 1; seed <= 10; ++seed)
    {
        ompl::RNG::setSeed(seed);
        GraspProblem problem(ompl_grasp_test::sceneConfig(GetParam()));
        auto &ss = problem.simpleSetup();
        ss.setPlanner(std::make_shared<ompl::geometric::RRTConnect>(ss.getSpaceInformation()));
        if (ss.solve(ompl_grasp_test::iterationBudget(kRRTConnectBudget)) != ompl::base::PlannerStatus::EXACT_SOLUTION)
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

INSTANTIATE_TEST_SUITE_P(BundledScenes, StockPlannerOnScene, ::testing::ValuesIn(ompl_grasp_test::kBundledScenes),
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
        GraspProblem problem(ompl_grasp_test::sceneConfig("shape_cylinder"));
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
    auto cfg = ompl_grasp_test::sceneConfig("motion_bench_maker/table");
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
    auto cfg = ompl_grasp_test::sceneConfig("shape_sphere");
    cfg.scene = ompl_grasp_test::writeTemp("dumbbell.yaml", yaml);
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
    auto cfg = ompl_grasp_test::sceneConfig("shape_sphere");
    cfg.scene = ompl_grasp_test::writeTemp("farcan.yaml", yaml);
    cfg.goal.maxFailedAttempts = 300;
    GraspProblem problem(cfg);
    auto &ss = problem.simpleSetup();
    ss.setPlanner(std::make_shared<ompl::geometric::RRTConnect>(ss.getSpaceInformation()));
    // the goal region gives up after its 300 attempts, whatever the machine's speed; the budget only ends a hang
    const auto status = ss.solve(ompl_grasp_test::iterationBudget(kRRTConnectBudget));
    EXPECT_NE(status, ompl::base::PlannerStatus::EXACT_SOLUTION);
    EXPECT_FALSE(problem.goalRegion()->couldSample());
    const std::string why = problem.goalRegion()->failureReason();
    EXPECT_NE(why.find("FarCan out of reach: closest IK error"), std::string::npos) << why;
    EXPECT_FALSE(problem.graspResult().valid);
    EXPECT_FALSE(problem.graspResult().reason.empty());
}

TEST(GraspProblem, BadStartIsAClearError)
{
    auto cfg = ompl_grasp_test::sceneConfig("motion_bench_maker/table");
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

TEST(GraspGoalRegion, CirclePreshapeIsCentredOnTheKnuckles)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    // circumcentre of F3 (A1, 0) and F1/F2 (-A1 cos s, +-(Aw + A1 sin s)), Aw = 0.025, A1 = 0.05, s = 60 deg:
    // on the G x axis at c = (A1^2 sin^2 s - (Aw + A1 sin s)^2) / (2 A1 (1 + cos s)) = -0.0186 m
    const double s = M_PI / 3, aw = 0.025, a1 = 0.05;
    const double expected =
        (a1 * a1 * std::sin(s) * std::sin(s) - std::pow(aw + a1 * std::sin(s), 2)) / (2.0 * a1 * (1.0 + std::cos(s)));
    EXPECT_NEAR(expected, -0.0186, 1e-4);
    for (bool centre : {true, false})
    {
        auto cfg = ompl_grasp_test::sceneConfig("shape_cylinder");
        cfg.goal.centreCirclePreshape = centre;
        GraspProblem problem(cfg);
        const auto &region = problem.goalRegion();
        const auto &rules = region->approachRules().rules();
        ASSERT_EQ(rules.size(), 5u);
        for (std::size_t r = 0; r < rules.size(); ++r)
        {
            const Eigen::Vector3d off = region->approachOffset(static_cast<int>(r));
            if (centre && rules[r].spread == spread::circle)
                EXPECT_LT((off - Eigen::Vector3d(expected, 0.0, 0.0)).norm(), 1e-9) << rules[r].name;
            else
                EXPECT_EQ(off, Eigen::Vector3d::Zero()) << rules[r].name;
        }
        EXPECT_EQ(region->approachOffset(-1), Eigen::Vector3d::Zero());
        EXPECT_EQ(region->approachOffset(99), Eigen::Vector3d::Zero());
        // grasps are still found, and every stored grasp state is valid with the planning (spread 0) hand
        Grasp g;
        int found = 0;
        for (int k = 0; k < 20 && found < 3; ++k)
            found += region->findGrasp(g) ? 1 : 0;
        EXPECT_GE(found, 1);
        for (std::size_t i = 0; i < region->graspCount(); ++i)
            EXPECT_TRUE(problem.validityChecker()->isValid(region->grasp(i).q));
    }
}

TEST(GraspGoalRegion, SlideMayEndAtAnObstacleAroundSmallObjects)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    // shape_sphere: a 0.04 m sphere on the table; from straight above, the open hand (spread 0) passes around it
    // and its fingertips (0.075 m past G) meet the table before the palm meets the sphere
    for (double stop : {0.02, -1.0})
    {
        auto cfg = ompl_grasp_test::sceneConfig("shape_sphere");
        cfg.goal.obstacleStopDistance = stop;
        GraspProblem problem(cfg);
        const auto &region = problem.goalRegion();
        EXPECT_EQ(region->options().obstacleStopDistance, stop);
        Eigen::Isometry3d X_WG0 = Eigen::Isometry3d::Identity();
        X_WG0.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // G z down
        X_WG0.translation() = region->targetPose().translation() + Eigen::Vector3d(0, 0, 0.04 + 0.08);
        Eigen::Isometry3d X_WG;
        const bool ok = region->slideToContact(X_WG0, spread::twoOpposingOne, X_WG);
        if (stop < 0.0)
        {
            EXPECT_FALSE(ok);
            continue;
        }
        ASSERT_TRUE(ok);
        // the grasp frame ended near the top of the sphere, the fingertips just above the table top (z 0.72)
        const double zTop = region->targetPose().translation().z() + 0.04;
        EXPECT_NEAR(X_WG.translation().z(), 0.72 + 0.075, 3e-3);
        EXPECT_LE(region->primitive()->signedDistance(region->targetPose().inverse() * X_WG.translation()), 0.02);
        EXPECT_LT(X_WG.translation().z(), zTop + 0.02);
    }
}

TEST(GraspGoalRegion, CirclePreshapeFallbackWhenNothingElseWorks)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(3);
    {
        // a can in an open box: the side approaches are blocked, only top grasps exist; without the spread-0
        // cap pinches (capPinchWeight 0) only circle-preshape ones
        auto boxCfg = ompl_grasp_test::sceneConfig("motion_bench_maker/box");
        boxCfg.goal.approach.capPinchWeight = 0.0;
        boxCfg.goal.approach.circlePreshapeWeight = 0.0;  // the circle rules only in the fallback
        GraspProblem problem(boxCfg);
        const auto &region = problem.goalRegion();
        EXPECT_FALSE(region->usingFallbackRules());
        Grasp g;
        bool found = false;
        for (int k = 0; k < 60 && !found; ++k)
            found = region->findGrasp(g);
        ASSERT_TRUE(found) << region->failureReason();
        EXPECT_TRUE(region->usingFallbackRules());
        EXPECT_TRUE(region->acceptingPinches());
        EXPECT_GE(region->statistics().attempts, region->options().circleFallbackAttempts);
        EXPECT_EQ(region->fallbackApproachRules().rules()[static_cast<std::size_t>(g.rule)].spread, spread::circle);
        problem.goalRegion()->clear();
        EXPECT_FALSE(region->usingFallbackRules());
        EXPECT_FALSE(region->acceptingPinches());
    }
    {
        GraspProblem problem(ompl_grasp_test::sceneConfig("shape_cylinder"));
        const auto &region = problem.goalRegion();
        Grasp g;
        bool found = false;
        for (int k = 0; k < 5 && !found; ++k)
            found = region->findGrasp(g);
        ASSERT_TRUE(found);
        EXPECT_FALSE(region->usingFallbackRules());
        EXPECT_EQ(g.spread, spread::twoOpposingOne);
    }
    auto cfg = ompl_grasp_test::sceneConfig("shape_cylinder");
    cfg.goal.fallbackAttempts = -1;
    EXPECT_ERROR_MATCHES(GraspProblem problem(cfg), "fallbackAttempts must be >= 0, got -1");
    cfg = ompl_grasp_test::sceneConfig("shape_cylinder");
    cfg.goal.circleFallbackAttempts = -2;
    EXPECT_ERROR_MATCHES(GraspProblem problem(cfg), "circleFallbackAttempts must be >= 0, got -2");
    cfg = ompl_grasp_test::sceneConfig("shape_cylinder");
    cfg.goal.obstacleStopDistance = std::nan("");
    EXPECT_ERROR_MATCHES(GraspProblem problem(cfg), "obstacleStopDistance must be finite");
}

TEST(GraspGoalRegion, EnclosingGraspsArePreferredOverPinches)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    for (int prefer : {4, 0})
    {
        ompl::RNG::setSeed(5);
        auto cfg = ompl_grasp_test::sceneConfig("shape_cylinder");
        cfg.goal.preferredMinContacts = prefer;
        GraspProblem problem(cfg);
        const auto &region = problem.goalRegion();
        Grasp g;
        int found = 0;
        for (int k = 0; k < 40 && found < 5; ++k)
            found += region->findGrasp(g) ? 1 : 0;
        ASSERT_EQ(found, 5);
        if (prefer == 4 && !region->acceptingPinches())
        {
            for (std::size_t i = 0; i < region->graspCount(); ++i)
                EXPECT_GE(region->grasp(i).contacts.size(), 4u);
        }
    }
    // a lying ellipsoid only admits fingertip pinches: they are accepted once the fallback is active
    ompl::RNG::setSeed(5);
    GraspProblem problem(ompl_grasp_test::sceneConfig("shape_ellipsoid"));
    const auto &region = problem.goalRegion();
    Grasp g;
    bool found = false;
    for (int k = 0; k < 100 && !found; ++k)
        found = region->findGrasp(g);
    ASSERT_TRUE(found) << region->failureReason();
    if (g.contacts.size() < 4u)
    {
        EXPECT_TRUE(region->acceptingPinches());
    }
}

TEST(GraspGoalRegion, SlideSkippingGivesTheSameGrasps)
{
    // slideSkipsClearPairs only skips pair tests whose answer is known (apart): the same candidates, slides,
    // grasps and counters as checking every pair at every step
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    for (const char *scene : {"motion_bench_maker/table", "motion_bench_maker/box", "shape_sphere", "shape_cone",
                              "shape_truncated_cone", "shape_ellipsoid"})
    {
        std::vector<Grasp> grasps[2];
        GraspGoalStatistics stats[2];
        for (int skip = 0; skip < 2; ++skip)
        {
            ompl::RNG::setSeed(11);
            auto cfg = ompl_grasp_test::sceneConfig(scene);
            cfg.goal.slideSkipsClearPairs = skip == 1;
            GraspProblem problem(cfg);
            const auto &region = problem.goalRegion();
            Grasp g;
            for (int k = 0; k < 200 && grasps[skip].size() < 4; ++k)
                if (region->findGrasp(g))
                    grasps[skip].push_back(g);
            stats[skip] = region->statistics();
        }
        ASSERT_EQ(grasps[0].size(), grasps[1].size()) << scene;
        EXPECT_GE(grasps[1].size(), 1u) << scene;
        for (std::size_t i = 0; i < grasps[0].size(); ++i)
        {
            EXPECT_EQ(grasps[0][i].q, grasps[1][i].q) << scene;
            EXPECT_EQ(grasps[0][i].X_WG.matrix(), grasps[1][i].X_WG.matrix()) << scene;
            EXPECT_EQ(grasps[0][i].contacts.size(), grasps[1][i].contacts.size()) << scene;
        }
        EXPECT_EQ(stats[0].attempts, stats[1].attempts) << scene;
        EXPECT_EQ(stats[0].handBlocked, stats[1].handBlocked) << scene;
        EXPECT_EQ(stats[0].ikFailed, stats[1].ikFailed) << scene;
        EXPECT_EQ(stats[0].armInCollision, stats[1].armInCollision) << scene;
    }
}

TEST(GraspGoalRegion, CapPinchGivesACanInABoxTopGraspsWithoutAFallback)
{
    // a can in an open box admits only top grasps: with the circle rules kept for the fallback, the spread-0 cap
    // pinch finds them before any fallback
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(3);
    auto cfg = ompl_grasp_test::sceneConfig("motion_bench_maker/box");
    cfg.goal.approach.circlePreshapeWeight = 0.0;
    GraspProblem problem(cfg);
    const auto &region = problem.goalRegion();
    Grasp g;
    bool found = false;
    for (int k = 0; k < 10 && !found; ++k)
        found = region->findGrasp(g);
    ASSERT_TRUE(found) << region->failureReason();
    EXPECT_FALSE(region->usingFallbackRules());
    EXPECT_FALSE(region->acceptingPinches());
    EXPECT_EQ(region->approachRules().rules()[static_cast<std::size_t>(g.rule)].name, "cylinder_top_cap_pinch");
    EXPECT_EQ(g.spread, spread::twoOpposingOne);
    EXPECT_GE(static_cast<int>(g.contacts.size()), region->options().preferredMinContacts);
    EXPECT_TRUE(problem.validityChecker()->isValid(g.q));
}

TEST(GraspGoalRegion, IkRetriesOnArmCollision)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    // the table scene: the can among boxes, where many IK solutions put the elbow into a box
    long collided[2] = {0, 0}, found[2] = {0, 0};
    for (int retries : {0, 2})
    {
        ompl::RNG::setSeed(5);
        auto cfg = ompl_grasp_test::sceneConfig("motion_bench_maker/table");
        cfg.goal.ikCollisionRetries = retries;
        GraspProblem problem(cfg);
        const auto &region = problem.goalRegion();
        Grasp g;
        for (int k = 0; k < 10; ++k)
            region->findGrasp(g);
        const GraspGoalStatistics st = region->statistics();
        collided[retries > 0] = st.armInCollision;
        found[retries > 0] = st.found;
        for (std::size_t i = 0; i < region->graspCount(); ++i)
            EXPECT_TRUE(problem.validityChecker()->isValid(region->grasp(i).q));
    }
    EXPECT_GT(collided[0], 0);
    EXPECT_GE(found[1], 1);
    auto cfg = ompl_grasp_test::sceneConfig("shape_cylinder");
    cfg.goal.ikCollisionRetries = -1;
    EXPECT_ERROR_MATCHES(GraspProblem problem(cfg), "ikCollisionRetries must be >= 0, got -1");
}

namespace
{
    /** Every grasp the region holds is a valid state whose grasp frame is within \a tolerance (m) of the
        grasp's pose. */
    void expectGraspsValidAndAtTheirPoses(const GraspProblem &problem, double tolerance)
    {
        const auto &region = problem.goalRegion();
        const RobotModel &model = *problem.robotModel();
        RobotData data(model);
        for (std::size_t i = 0; i < region->graspCount(); ++i)
        {
            const Grasp &gi = region->grasp(i);
            EXPECT_TRUE(problem.validityChecker()->isValid(gi.q));
            armForwardKinematics(model, data, gi.q);
            EXPECT_LT((data.X_WL[model.graspFrame()].translation() - gi.X_WG.translation()).norm(), tolerance);
        }
    }
}  // namespace

TEST(GraspGoalRegion, IkSeedCacheFindsValidGraspsAndIsOptional)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    // seeded from earlier solutions (8, the default), from a single one, or always random (0): every grasp found
    // is a valid, collision-free state of its pose, before and after clear()
    for (int cache : {8, 1, 0})
    {
        ompl::RNG::setSeed(7);
        auto cfg = ompl_grasp_test::sceneConfig("motion_bench_maker/table");
        cfg.goal.ikSeedCache = cache;
        GraspProblem problem(cfg);
        const auto &region = problem.goalRegion();
        Grasp g;
        for (int round = 0; round < 2; ++round)
        {
            int found = 0;
            for (int k = 0; k < 6; ++k)
                found += region->findGrasp(g) ? 1 : 0;
            EXPECT_GE(found, 1) << "ikSeedCache " << cache;
            expectGraspsValidAndAtTheirPoses(problem, 2e-3);
            region->clear();
        }
    }
    auto cfg = ompl_grasp_test::sceneConfig("shape_cylinder");
    cfg.goal.ikSeedCache = -1;
    EXPECT_ERROR_MATCHES(GraspProblem problem(cfg), "ikSeedCache must be >= 0, got -1");
}

TEST(GraspGoalRegion, ClosedFormAndNumericIkBothGiveExactValidGrasps)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    // the closed-form IK (default) and the damped least squares: valid, collision-free grasp states that reach
    // their pose (the closed form to rounding), with a pre-grasp on the same branch
    // (and without the IK check before the slide)
    for (int variant : {0, 1, 2})
        for (const char *scene : {"motion_bench_maker/table", "shape_cone"})
        {
            const bool analytic = variant != 1;
            ompl::RNG::setSeed(3);
            auto cfg = ompl_grasp_test::sceneConfig(scene);
            cfg.goal.analyticIk = analytic;
            cfg.goal.ikBeforeSlide = variant == 0;
            GraspProblem problem(cfg);
            const auto &region = problem.goalRegion();
            Grasp g;
            int found = 0;
            for (int k = 0; k < 6; ++k)
                found += region->findGrasp(g) ? 1 : 0;  // a call tries attemptsPerSample candidates
            EXPECT_GE(found, 2) << scene << (analytic ? " closed form" : " numeric");
            expectGraspsValidAndAtTheirPoses(problem, analytic ? 1e-9 : 2e-3);
            for (std::size_t i = 0; i < region->graspCount(); ++i)
            {
                const Grasp &gi = region->grasp(i);
                EXPECT_TRUE(problem.validityChecker()->isValid(gi.preGrasp));
                EXPECT_LT((gi.preGrasp - gi.q).cwiseAbs().maxCoeff(), 1.0) << "pre-grasp on another branch";
            }
        }
    auto cfg = ompl_grasp_test::sceneConfig("shape_cylinder");
    cfg.goal.ikRedundancySamples = 0;
    EXPECT_ERROR_MATCHES(GraspProblem problem(cfg), "ikRedundancySamples must be >= 1, got 0");
}

TEST(GraspGoalRegion, PassedOverPinchesAreKeptForTheFallback)
{
    // a ball on the table: nearly every grasp is a three-fingertip pinch. With fallbackPinches the pinches seen
    // while enclosing grasps were preferred are kept; the third activates the fallback and the best one is
    // returned at once, long before fallbackAttempts failed attempts
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    long attempts[2] = {0, 0};
    for (int pinches : {3, 0})
    {
        ompl::RNG::setSeed(8);
        auto cfg = ompl_grasp_test::sceneConfig("shape_sphere");
        cfg.goal.fallbackPinches = pinches;
        cfg.goal.approach.circlePreshapeWeight = 0.0;  // spread-0 rules only, as this case was measured
        GraspProblem problem(cfg);
        const auto &region = problem.goalRegion();
        Grasp g;
        bool found = false;
        for (int k = 0; k < 50 && !found; ++k)
            found = region->findGrasp(g);
        ASSERT_TRUE(found) << region->failureReason();
        attempts[pinches == 0] = region->statistics().attempts;
        EXPECT_EQ(region->statistics().found, 1);
        ASSERT_EQ(region->graspCount(), 1u);
        const Grasp stored = region->grasp(0);
        EXPECT_EQ(stored.q, g.q);
        // a complete grasp: valid state, valid pre-grasp, force closure, and (for this ball) a pinch
        EXPECT_TRUE(problem.validityChecker()->isValid(g.q));
        EXPECT_TRUE(problem.validityChecker()->isValid(g.preGrasp));
        EXPECT_TRUE(g.forceClosure);
        // the pre-grasp of a kept pinch is computed when it is returned: the stand-off pose, behind the grasp
        {
            const RobotModel &model = *problem.robotModel();
            RobotData data(model);
            armForwardKinematics(model, data, g.preGrasp);
            const Eigen::Vector3d back = g.X_WG.translation() - g.X_WG.linear().col(2) * g.approachDistance;
            EXPECT_LT((data.X_WL[model.graspFrame()].translation() - back).norm(), 5e-3);
        }
        ompl::base::ScopedState<> state(problem.spaceInformation());
        ArmStateSpace::copyFromArm(g.q, state.get());
        EXPECT_TRUE(region->isSatisfied(state.get()));
        if (g.contacts.size() < 4u)
        {
            EXPECT_TRUE(region->acceptingPinches());
            if (pinches == 0)
            {
                EXPECT_GE(region->statistics().attempts, region->options().fallbackAttempts);
            }
        }
        region->clear();
        EXPECT_FALSE(region->acceptingPinches());
        EXPECT_EQ(region->graspCount(), 0u);
    }
    EXPECT_LT(attempts[0], attempts[1]);
    auto cfg = ompl_grasp_test::sceneConfig("shape_sphere");
    cfg.goal.fallbackPinches = -1;
    EXPECT_ERROR_MATCHES(GraspProblem problem(cfg), "fallbackPinches must be >= 0, got -1");
}

TEST(GraspGoalRegion, FallbacksTakeEffectWithinOneSearch)
{
    // one findGrasp() call of many attempts: once fallbackAttempts attempts have failed the same call accepts
    // pinches (the ball on the table offers almost nothing else)
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(4);
    auto cfg = ompl_grasp_test::sceneConfig("shape_sphere");
    cfg.goal.attemptsPerSample = 2000;
    cfg.goal.fallbackPinches = 0;  // no kept pinches: only the attempt count
    cfg.goal.fallbackAttempts = 20;
    cfg.goal.preferredMinContacts = 100;  // no grasp is preferred: only the fallback accepts any
    GraspProblem problem(cfg);
    const auto &region = problem.goalRegion();
    Grasp g;
    ASSERT_TRUE(region->findGrasp(g)) << region->failureReason();
    EXPECT_TRUE(region->acceptingPinches());
    EXPECT_GT(region->statistics().attempts, 20);
    EXPECT_LT(region->statistics().attempts, 2000);
    EXPECT_EQ(region->statistics().found, 1);
}

TEST(GraspGoalRegion, WideTargetsOpenTheFingersNarrowOnesDoNot)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    // the bundled 0.06 m can fits the straight fingers (0.081 m apart): no opening, the hand as before
    {
        GraspProblem narrow(ompl_grasp_test::sceneConfig("shape_cylinder"));
        EXPECT_EQ(narrow.goalRegion()->options().grasp.fingerOpening, 0.0);
        EXPECT_EQ(narrow.goalRegion()->graspChecker().hand().opening(), 0.0);
        EXPECT_NEAR(narrow.goalRegion()->options().approach.hand->aperture, 0.081, 1e-3);
    }
    // a 0.12 m can does not: the preshapes open the fingers until 13 mm are left beside it on each side (the
    // default fingerClearance + openingMargin); the arm still travels with the straight fingers
    std::string yaml = ompl_grasp_test::readFile(ompl_grasp_test::sourcePath("scenes/shape_cylinder.yaml"));
    yaml.replace(yaml.find("dimensions: [0.12, 0.03]"), 24, "dimensions: [0.12, 0.06]");
    auto cfg = ompl_grasp_test::sceneConfig("shape_cylinder");
    cfg.scene = ompl_grasp_test::writeTemp("shape_cylinder_wide.yaml", yaml);
    ompl::RNG::setSeed(2);
    GraspProblem wide(cfg);
    const auto &region = wide.goalRegion();
    const double opening = region->options().grasp.fingerOpening;
    EXPECT_GT(opening, 0.2);
    EXPECT_LE(opening, wide.robotModel()->hand().maxOpening);
    EXPECT_EQ(region->graspChecker().hand().opening(), opening);
    EXPECT_GE(region->options().approach.hand->aperture, 0.12 + 2.0 * 0.013 - 1e-9);
    EXPECT_LT(region->options().approach.hand->aperture, 0.12 + 2.0 * 0.013 + 0.005);
    EXPECT_EQ(wide.validityChecker()->handConfiguration(), wide.robotModel()->openHand());

    Grasp g;
    bool found = false;
    for (int k = 0; k < 20 && !found; ++k)
        found = region->findGrasp(g);
    ASSERT_TRUE(found) << region->failureReason();
    EXPECT_EQ(g.preshape, region->graspChecker().hand().preshape(g.spread));
    EXPECT_NEAR(g.preshape[wide.robotModel()->handJointIndex("bh_j32")], -opening, 1e-12);
    EXPECT_GE(static_cast<int>(g.contacts.size()), 3);
    // the arm reaches the pre-grasp with the straight fingers (clear of the can there); at the grasp only the
    // opened ones are clear: the straight ones would be inside the can
    EXPECT_TRUE(wide.validityChecker()->isValid(g.preGrasp));
    EXPECT_FALSE(wide.validityChecker()->isValid(g.q));
    const ArmValidityChecker opened(wide.spaceInformation(), wide.collisionScene(), g.preshape);
    EXPECT_TRUE(opened.isValid(g.q));

    // an explicit opening is used as given; bad values name the field
    cfg.goal.fingerOpening = 0.3;
    EXPECT_NEAR(GraspProblem(cfg).goalRegion()->options().grasp.fingerOpening, 0.3, 1e-12);
    cfg.goal.fingerOpening = std::nan("");
    EXPECT_ERROR_MATCHES(GraspProblem{cfg}, "GraspGoalOptions.fingerOpening must be finite");
    cfg.goal.fingerOpening = -1.0;
    cfg.goal.openingMargin = -0.01;
    EXPECT_ERROR_MATCHES(GraspProblem{cfg}, "GraspGoalOptions.openingMargin must be finite and >= 0");
}
