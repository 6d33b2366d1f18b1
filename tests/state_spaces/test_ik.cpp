#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/state_spaces/IkSolver.h"
#include "../test_common.h"

using namespace ompl_grasp;

namespace
{
    RobotModelOptions baseAt(const Eigen::Isometry3d &X_WB)
    {
        RobotModelOptions o;
        o.X_WB = X_WB;
        return o;
    }
}  // namespace

TEST(IkSolver, RoundTripOnRandomReachablePoses)
{
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf(), baseAt(basePose(0.2, -0.1, 0.4, 0.3)));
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

namespace
{
    /** The WAM with J2 moved 5 cm off the J1 axis: the shoulder axes no longer meet. */
    std::string shoulderOffsetUrdf()
    {
        std::string urdf = ompl_grasp_test::readFile(ompl_grasp_test::robotUrdf());
        const std::string j2 = "<origin xyz=\"0 0 0\" rpy=\"-1.5707963267948966 0 0\"/>";
        const std::size_t at = urdf.find(j2);
        if (at != std::string::npos)
            urdf.replace(at, j2.size(), "<origin xyz=\"0.05 0 0\" rpy=\"-1.5707963267948966 0 0\"/>");
        return urdf;
    }
}  // namespace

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
    // J2 off the J1 axis: the shoulder axes no longer meet, so no reach bound is claimed
    ASSERT_NE(shoulderOffsetUrdf(), ompl_grasp_test::readFile(ompl_grasp_test::robotUrdf()));
    auto model = RobotModel::fromUrdfString(shoulderOffsetUrdf());
    ASSERT_TRUE(model);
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

// ------------------------------------------------------------------------------------ closed-form IK

namespace
{
    ArmVector randomArm(const RobotModel &model, ompl::RNG &rng)
    {
        ArmVector q;
        for (int j = 0; j < kArmDof; ++j)
            q[j] = rng.uniformReal(model.armLower()[j], model.armUpper()[j]);
        return q;
    }
}  // namespace

TEST(AnalyticArmIk, EverySolutionOfTheWamReproducesThePoseAndTheConfigurationIsAmongThem)
{
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf(), baseAt(basePose(0.2, -0.1, 0.4, 0.3)));
    const AnalyticArmIk ik = computeAnalyticArmIk(*model);
    ASSERT_TRUE(ik.valid);
    EXPECT_EQ(ik.frame, model->graspFrame());
    RobotData data(*model);
    ompl::RNG rng(5);
    ArmVector sol[AnalyticArmIk::kMaxSolutions];
    int total = 0;
    for (int k = 0; k < 2000; ++k)
    {
        const ArmVector q = randomArm(*model, rng);
        armForwardKinematics(*model, data, q);
        const Eigen::Isometry3d X = data.X_WL[model->graspFrame()];
        const int n = ik.solve(X, q[2], sol);
        ASSERT_GE(n, 1);
        ASSERT_LE(n, AnalyticArmIk::kMaxSolutions);
        total += n;
        double nearest = 1e9;
        for (int s = 0; s < n; ++s)
        {
            EXPECT_TRUE(model->withinArmLimits(sol[s]));
            EXPECT_NEAR(sol[s][2], q[2], 1e-12);
            armForwardKinematics(*model, data, sol[s]);
            const auto e = poseError(data.X_WL[model->graspFrame()], X);
            EXPECT_LT(e.head<3>().norm(), 1e-9);
            EXPECT_LT(e.tail<3>().norm(), 1e-8);
            nearest = std::min(nearest, (sol[s] - q).norm());
        }
        EXPECT_LT(nearest, 1e-6) << "configuration " << q.transpose() << " not among the " << n << " solutions";
    }
    EXPECT_GT(total, 2000);  // several branches per pose on average
}

TEST(AnalyticArmIk, SolveIkWithItReachesEveryRandomPoseExactly)
{
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf(), baseAt(basePose(0.2, -0.1, 0.4, 0.3)));
    const AnalyticArmIk ik = computeAnalyticArmIk(*model);
    const ArmReach reach = computeArmReach(*model);
    RobotData data(*model);
    ompl::RNG rng(42);
    const int trials = 1000;
    int ok = 0, okNumeric = 0;
    for (int k = 0; k < trials; ++k)
    {
        armForwardKinematics(*model, data, randomArm(*model, rng));
        IkRequest req;
        req.X_WF = data.X_WL[model->graspFrame()];
        req.reach = &reach;
        req.maxAttempts = 4;
        IkResult num;
        okNumeric += solveIk(*model, data, req, rng, num);
        req.analytic = &ik;
        IkResult res;
        if (solveIk(*model, data, req, rng, res))
        {
            ++ok;
            EXPECT_TRUE(model->withinArmLimits(res.q));
            EXPECT_EQ(res.iterations, 0);
            EXPECT_LT(res.positionError, 1e-9);
            armForwardKinematics(*model, data, res.q);
            EXPECT_LT(poseError(data.X_WL[model->graspFrame()], req.X_WF).norm(), 1e-8);
        }
    }
    // 16 values of q3 find nearly every pose; the damped least squares with 4 restarts finds fewer
    EXPECT_GE(ok, trials * 97 / 100) << ok << " of " << trials;
    EXPECT_GE(ok, okNumeric);
}

TEST(AnalyticArmIk, ASeedKeepsTheArmOnItsBranch)
{
    // the lift check's pattern: a 1 cm pose step, solved from the last solution
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
    const AnalyticArmIk ik = computeAnalyticArmIk(*model);
    RobotData data(*model);
    ompl::RNG rng(3);
    const int trials = 1000;
    int solved = 0, smooth = 0, strictSolved = 0, numericSolved = 0;
    for (int k = 0; k < trials; ++k)
    {
        const ArmVector q = randomArm(*model, rng);
        armForwardKinematics(*model, data, q);
        IkRequest req;
        req.X_WF = data.X_WL[model->graspFrame()];
        req.X_WF.translation().z() += 0.01;
        req.seed = &q;
        req.maxAttempts = 1;  // the numeric solver: from the seed only
        IkResult num;
        numericSolved += solveIk(*model, data, req, rng, num);
        req.analytic = &ik;
        IkResult res;
        if (!solveIk(*model, data, req, rng, res))
            continue;
        ++solved;
        const double jump = (res.q - q).cwiseAbs().maxCoeff();
        smooth += jump <= 0.3;
        if (jump <= 0.3)
        {
            EXPECT_LE(std::abs(res.q[2] - q[2]), 0.2 + 1e-12);
        }
        // with maxSeedDistance a jump is never accepted
        IkRequest strict = req;
        strict.maxSeedDistance = 0.3;
        IkResult near;
        if (solveIk(*model, data, strict, rng, near))
        {
            ++strictSolved;
            EXPECT_LE((near.q - q).cwiseAbs().maxCoeff(), 0.3);
        }
    }
    // Some steps leave the limits (about 9 % of random configurations, for both solvers); near a shoulder or
    // wrist singularity (q2 or q6 near 0) the step may need a larger joint motion. Nearly all stay on the seed's
    // branch.
    EXPECT_GE(solved, numericSolved) << solved << " against " << numericSolved;
    EXPECT_GE(smooth, solved * 95 / 100) << smooth << " of " << solved;
    EXPECT_GE(strictSolved, smooth);
    // the seed's own pose gives the seed back, without random draws
    const ArmVector q = randomArm(*model, rng);
    armForwardKinematics(*model, data, q);
    IkRequest req;
    req.X_WF = data.X_WL[model->graspFrame()];
    req.seed = &q;
    req.analytic = &ik;
    ompl::RNG a(1), fresh(1);
    IkResult ra;
    ASSERT_TRUE(solveIk(*model, data, req, a, ra));
    EXPECT_LT((ra.q - q).norm(), 1e-6);
    EXPECT_EQ(a.uniformReal(0.0, 1.0), fresh.uniformReal(0.0, 1.0));
}

TEST(AnalyticArmIk, DeterministicGivenTheRngSeed)
{
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
    const AnalyticArmIk ik = computeAnalyticArmIk(*model);
    RobotData data(*model);
    IkRequest req;
    req.X_WF.translation() << 0.5, 0.2, 0.6;
    req.X_WF.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    req.analytic = &ik;
    ompl::RNG a(9), b(9), c(10);
    IkResult ra, rb, rc;
    ASSERT_TRUE(solveIk(*model, data, req, a, ra));
    ASSERT_TRUE(solveIk(*model, data, req, b, rb));
    EXPECT_EQ(ra.q, rb.q);
    // another stream draws other q3 values: another of the pose's solutions
    ASSERT_TRUE(solveIk(*model, data, req, c, rc));
    EXPECT_NE(ra.q, rc.q);
}

TEST(AnalyticArmIk, UnreachableAndNonFinitePosesFailCleanly)
{
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
    const AnalyticArmIk ik = computeAnalyticArmIk(*model);
    RobotData data(*model);
    ompl::RNG rng(1);
    ArmVector sol[AnalyticArmIk::kMaxSolutions];
    // beyond the reach: no elbow angle fits, no solution, an honest distance
    IkRequest req;
    req.X_WF.translation() << 3.0, 0.0, 0.5;
    req.analytic = &ik;
    EXPECT_EQ(ik.solve(req.X_WF, 0.0, sol), 0);
    IkResult res;
    EXPECT_FALSE(solveIk(*model, data, req, rng, res));
    EXPECT_EQ(res.attempts, 0);  // no elbow angle fits: no q3 value is tried
    EXPECT_GT(res.positionError, 1.5);
    EXPECT_LT(res.positionError, 3.0);
    EXPECT_TRUE(model->withinArmLimits(res.q));
    // NaN pose or q3
    Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
    bad.translation() << std::nan(""), 0.0, 0.5;
    EXPECT_EQ(ik.solve(bad, 0.0, sol), 0);
    EXPECT_EQ(ik.solve(Eigen::Isometry3d::Identity(), std::nan(""), sol), 0);
    req.X_WF = bad;
    EXPECT_FALSE(solveIk(*model, data, req, rng, res));
    // q3 beyond its limits (and not within them by 2 pi): none
    armForwardKinematics(*model, data, ArmVector::Constant(0.1));
    EXPECT_EQ(ik.solve(data.X_WL[model->graspFrame()], 3.0, sol), 0);
    EXPECT_GT(ik.solve(data.X_WL[model->graspFrame()], 0.1, sol), 0);
}

TEST(AnalyticArmIk, ChainsWithoutTheStructureGetNoClosedFormAndSolveIkStaysNumeric)
{
    auto model = RobotModel::fromUrdfString(shoulderOffsetUrdf());
    ASSERT_TRUE(model);
    const AnalyticArmIk ik = computeAnalyticArmIk(*model);
    EXPECT_FALSE(ik.valid);
    ArmVector sol[AnalyticArmIk::kMaxSolutions];
    EXPECT_EQ(ik.solve(Eigen::Isometry3d::Identity(), 0.0, sol), 0);
    RobotData data(*model);
    ompl::RNG pick(2);
    armForwardKinematics(*model, data, randomArm(*model, pick));
    IkRequest a;
    a.X_WF = data.X_WL[model->graspFrame()];
    IkRequest b = a;
    b.analytic = &ik;
    ompl::RNG ra(7), rb(7);
    IkResult resA, resB;
    EXPECT_EQ(solveIk(*model, data, a, ra, resA), solveIk(*model, data, b, rb, resB));
    EXPECT_EQ(resA.q, resB.q);
    EXPECT_GT(resB.iterations, 0);
}
