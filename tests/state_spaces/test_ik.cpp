#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/state_spaces/IkSolver.h"
#include "../test_common.h"

using namespace ompl_grasp;

TEST(IkSolver, RoundTripOnRandomReachablePoses)
{
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf(), {basePose(0.2, -0.1, 0.4, 0.3)});
    RobotData data(*model);
    ompl::RNG rng(42);
    const int trials = 500;
    int ok = 0;
    for (int k = 0; k < trials; ++k)
    {
        ArmVector q;
        for (int i = 0; i < kArmDof; ++i)
            q[i] = rng.uniformReal(model->armLower()[i], model->armUpper()[i]);
        armForwardKinematics(*model, data, q);
        IkRequest req;
        req.X_WF = data.X_WL[model->graspFrame()];
        IkResult res;
        if (solveIk(*model, data, req, rng, res))
        {
            ++ok;
            EXPECT_LE(res.positionError, req.positionTolerance);
            EXPECT_LE(res.orientationError, req.orientationTolerance);
            EXPECT_TRUE(model->withinArmLimits(res.q));
            armForwardKinematics(*model, data, res.q);
            const auto e = poseError(data.X_WL[model->graspFrame()], req.X_WF);
            EXPECT_LE(e.head<3>().norm(), 1e-3);
            EXPECT_LE(e.tail<3>().norm(), 1e-2);
        }
    }
    EXPECT_GE(ok, trials * 99 / 100) << ok << " of " << trials;
}

TEST(IkSolver, UnreachableReturnsFalse)
{
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
    RobotData data(*model);
    ompl::RNG rng(1);
    IkRequest req;
    req.X_WF.translation() << 3.0, 0.0, 0.5;
    IkResult res;
    EXPECT_FALSE(solveIk(*model, data, req, rng, res));
    EXPECT_FALSE(res.success);
    EXPECT_GT(res.positionError, 1.5);
    EXPECT_EQ(res.attempts, req.maxAttempts);
}

TEST(IkSolver, AbandoningNonConvergingAttemptsKeepsReachablePosesAndFailsSooner)
{
    // random reachable poses with GraspGoalRegion's setting (4 restarts, give up above 5 cm after 20 iterations):
    // nearly as many are solved; an unreachable pose (no reach prefilter) fails with far fewer iterations
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
    RobotData data(*model);
    ompl::RNG rng(9);
    const int trials = 1000;
    int ok[2] = {0, 0};  // without, with abandoning
    for (int k = 0; k < trials; ++k)
    {
        ArmVector q;
        for (int i = 0; i < kArmDof; ++i)
            q[i] = rng.uniformReal(model->armLower()[i], model->armUpper()[i]);
        armForwardKinematics(*model, data, q);
        for (int abandon : {0, 1})
        {
            IkRequest req;
            req.X_WF = data.X_WL[model->graspFrame()];
            req.maxAttempts = 4;
            req.abandonAfter = abandon ? 20 : 0;
            IkResult res;
            if (solveIk(*model, data, req, rng, res))
            {
                ++ok[abandon];
                EXPECT_LE(res.positionError, req.positionTolerance);
                EXPECT_LE(res.orientationError, req.orientationTolerance);
            }
        }
    }
    EXPECT_GE(ok[0], trials * 85 / 100) << ok[0] << " of " << trials;
    EXPECT_GE(ok[1], ok[0] - trials * 4 / 100) << ok[1] << " against " << ok[0] << " of " << trials;

    IkRequest far;
    far.X_WF.translation() << 1.6, 0.0, 0.5;
    far.maxAttempts = 4;
    IkResult full, abandoned;
    EXPECT_FALSE(solveIk(*model, data, far, rng, full));
    far.abandonAfter = 20;
    EXPECT_FALSE(solveIk(*model, data, far, rng, abandoned));
    EXPECT_EQ(abandoned.attempts, 4);
    EXPECT_LE(abandoned.iterations, 4 * 20);
    EXPECT_LT(abandoned.iterations, full.iterations);
}

TEST(IkSolver, NonFiniteTargetFailsCleanly)
{
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
    RobotData data(*model);
    ompl::RNG rng(1);
    IkRequest req;
    req.X_WF.translation() << std::nan(""), 0.0, 0.5;
    IkResult res;
    EXPECT_FALSE(solveIk(*model, data, req, rng, res));
}

TEST(IkSolver, DeterministicGivenSeed)
{
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
    RobotData data(*model);
    IkRequest req;
    req.X_WF = Eigen::Isometry3d::Identity();
    req.X_WF.translation() << 0.5, 0.2, 0.6;
    req.X_WF.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    ompl::RNG a(9), b(9);
    IkResult ra, rb;
    solveIk(*model, data, req, a, ra);
    solveIk(*model, data, req, b, rb);
    EXPECT_EQ(ra.success, rb.success);
    EXPECT_EQ(ra.q, rb.q);
}

// ------------------------------------------------------------------------------------ reachability prefilter

TEST(ArmReach, WamHasASphericalShoulderAndWrist)
{
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
    const ArmReach reach = computeArmReach(*model);
    ASSERT_TRUE(reach.valid);
    EXPECT_EQ(reach.frame, model->graspFrame());
    // shoulder centre: on the J1 axis, 0.346 m above the base; upper arm 0.55 m and forearm 0.3 m with the
    // 0.045 m elbow offsets: at most sqrt(0.55^2 + 0.045^2) + sqrt(0.3^2 + 0.045^2) = 0.855 m apart
    EXPECT_LT((reach.p_WS - model->basePose() * Eigen::Vector3d(0, 0, 0.346)).norm(), 1e-9);
    EXPECT_NEAR(reach.maxDistance, std::hypot(0.55, 0.045) + std::hypot(0.3, 0.045), 2e-3);
    EXPECT_GT(reach.minDistance, 0.0);
    EXPECT_LT(reach.minDistance, reach.maxDistance);
    // every configuration's tool pose passes the test (the bound is necessary, never too tight)
    RobotData data(*model);
    ompl::RNG rng(4);
    double seenMin = 1e9, seenMax = 0.0;
    for (int i = 0; i < 2000; ++i)
    {
        ArmVector q;
        for (int j = 0; j < kArmDof; ++j)
            q[j] = rng.uniformReal(model->armLower()[j], model->armUpper()[j]);
        armForwardKinematics(*model, data, q);
        const Eigen::Isometry3d &X = data.X_WL[model->graspFrame()];
        EXPECT_EQ(reach.violation(X), 0.0);
        EXPECT_TRUE(reach.mayReach(X, 0.0, 0.0));
        const double d = (X * reach.p_FC - reach.p_WS).norm();
        seenMin = std::min(seenMin, d);
        seenMax = std::max(seenMax, d);
    }
    // and not loose: random configurations come close to both ends
    EXPECT_LT(seenMin - reach.minDistance, 0.05);
    EXPECT_LT(reach.maxDistance - seenMax, 0.01);
}

TEST(ArmReach, UnreachablePosesFailAtOnceWithoutRestarts)
{
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
    const ArmReach reach = computeArmReach(*model);
    RobotData data(*model);
    IkRequest req;
    req.X_WF.translation() << 3.0, 0.0, 0.5;
    req.reach = &reach;
    ompl::RNG rng(1);
    IkResult res;
    EXPECT_FALSE(solveIk(*model, data, req, rng, res));
    EXPECT_EQ(res.attempts, 0);
    EXPECT_NEAR(res.positionError, reach.violation(req.X_WF), 1e-12);
    EXPECT_GT(res.positionError, 1.5);
    EXPECT_TRUE(model->withinArmLimits(res.q));
    // no random draws were spent: the stream continues as if solveIk had not been called
    ompl::RNG fresh(1);
    EXPECT_EQ(rng.uniformReal(0.0, 1.0), fresh.uniformReal(0.0, 1.0));

    // reachable poses: the prefilter changes nothing (same solution from the same seed)
    ompl::RNG pick(9);
    for (int i = 0; i < 50; ++i)
    {
        ArmVector q;
        for (int j = 0; j < kArmDof; ++j)
            q[j] = pick.uniformReal(model->armLower()[j], model->armUpper()[j]);
        armForwardKinematics(*model, data, q);
        IkRequest a;
        a.X_WF = data.X_WL[model->graspFrame()];
        IkRequest b = a;
        b.reach = &reach;
        ompl::RNG ra(100 + i), rb(100 + i);
        IkResult resA, resB;
        const bool okA = solveIk(*model, data, a, ra, resA);
        const bool okB = solveIk(*model, data, b, rb, resB);
        EXPECT_EQ(okA, okB);
        EXPECT_EQ(resA.q, resB.q);
    }
}

TEST(ArmReach, SlidesAreTestedOverTheirWholeLength)
{
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
    const ArmReach reach = computeArmReach(*model);
    ASSERT_TRUE(reach.valid);
    // a tool pose whose wrist centre lies 0.2 m beyond the reach, pointing (z) at the shoulder
    const Eigen::Vector3d dir(1.0, 0.0, 0.0);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(-0.5 * M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();  // z = -x
    X.translation() = reach.p_WS + (reach.maxDistance + 0.2) * dir - X.linear() * reach.p_FC;
    EXPECT_NEAR((X * reach.p_FC - reach.p_WS).norm(), reach.maxDistance + 0.2, 1e-9);
    EXPECT_NEAR(reach.violation(X), 0.2, 1e-9);
    EXPECT_FALSE(reach.mayReach(X, 1e-3, 1e-2));
    EXPECT_FALSE(reach.mayReachAlong(X, 0.1, 1e-3, 1e-2));  // 0.1 m toward the shoulder: still 0.1 m out
    EXPECT_NEAR(reach.violationAlong(X, 0.1), 0.1, 1e-9);
    EXPECT_TRUE(reach.mayReachAlong(X, 0.25, 1e-3, 1e-2));  // the slide enters the reachable shell
    EXPECT_EQ(reach.violationAlong(X, 0.25), 0.0);
    EXPECT_EQ(reach.violationAlong(X, -1.0), reach.violation(X));  // a negative travel is no travel
    // tolerances widen the test by position + orientation x |p_FC|
    EXPECT_TRUE(reach.mayReach(X, 0.2 + 1e-9, 0.0));
    EXPECT_FALSE(reach.mayReach(X, 0.2 - 1e-6, 0.0));
    EXPECT_TRUE(reach.mayReach(X, 0.0, 0.2 / reach.p_FC.norm() + 1e-9));
}

TEST(ArmReach, ChainsWithoutTheStructureAreNotFiltered)
{
    // move J2 off the J1 axis: the shoulder axes no longer meet, so no reach bound is claimed
    std::string urdf = ompl_grasp_test::readFile(ompl_grasp_test::robotUrdf());
    const std::string j2 = "<origin xyz=\"0 0 0\" rpy=\"-1.5707963267948966 0 0\"/>";
    const std::size_t at = urdf.find(j2);
    ASSERT_NE(at, std::string::npos);
    urdf.replace(at, j2.size(), "<origin xyz=\"0.05 0 0\" rpy=\"-1.5707963267948966 0 0\"/>");
    auto model = RobotModel::fromUrdfString(urdf);
    const ArmReach reach = computeArmReach(*model);
    EXPECT_FALSE(reach.valid);
    Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
    far.translation() << 5.0, 0.0, 0.0;
    EXPECT_EQ(reach.violation(far), 0.0);
    EXPECT_TRUE(reach.mayReach(far, 0.0, 0.0));
    EXPECT_TRUE(reach.mayReachAlong(far, 0.1, 0.0, 0.0));
    // and solveIk with it behaves as without it
    RobotData data(*model);
    IkRequest req;
    req.X_WF = far;
    req.reach = &reach;
    req.maxAttempts = 2;
    ompl::RNG rng(1);
    IkResult res;
    EXPECT_FALSE(solveIk(*model, data, req, rng, res));
    EXPECT_EQ(res.attempts, 2);
}
