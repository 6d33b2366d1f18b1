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
