/* Tests for shortcutForDuration() and the closed-form segment durations. */
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/ompl_plugins/PathShortcut.h"
#include "ompl_grasp/state_spaces/ArmStateSpace.h"
#include "../test_common.h"

using namespace ompl_grasp;

namespace
{
    ArmVector arm(double a, double b, double c, double d, double e, double f, double g)
    {
        ArmVector q;
        q << a, b, c, d, e, f, g;
        return q;
    }

    /** Arm space with a box-shaped forbidden region in (q1, q2): |q1| < 0.3 and q2 < 0.6. */
    ompl::base::SpaceInformationPtr blockedSpace()
    {
        auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
        auto space = std::make_shared<ArmStateSpace>(model);
        auto si = std::make_shared<ompl::base::SpaceInformation>(space);
        si->setStateValidityChecker([](const ompl::base::State *s) {
            const ArmVector q = ArmStateSpace::toArm(s);
            return !(std::abs(q[0]) < 0.3 && q[1] < 0.6);
        });
        si->setStateValidityCheckingResolution(0.002);
        si->setup();
        return si;
    }

    bool pathValid(const ompl::base::SpaceInformationPtr &si, const std::vector<ArmVector> &path)
    {
        ompl::base::State *a = si->allocState(), *b = si->allocState();
        bool ok = true;
        for (std::size_t i = 0; i + 1 < path.size() && ok; ++i)
        {
            ArmStateSpace::copyFromArm(path[i], a);
            ArmStateSpace::copyFromArm(path[i + 1], b);
            ok = si->isValid(a) && si->checkMotion(a, b);
        }
        si->freeState(a);
        si->freeState(b);
        return ok;
    }

    /** A valid detour around the forbidden region with extra zig-zag waypoints. */
    std::vector<ArmVector> detour()
    {
        return {arm(-1.0, 0.0, 0, 1, 0, 0, 0),  arm(-0.8, 0.5, 0.3, 1, 0, 0, 0), arm(-0.5, 0.9, -0.2, 1.2, 0, 0, 0),
                arm(0.0, 1.0, 0.2, 1, 0.4, 0, 0), arm(0.5, 0.9, 0, 1.1, 0, 0, 0),  arm(0.8, 0.5, -0.3, 1, 0, 0.2, 0),
                arm(1.0, 0.0, 0, 1, 0, 0, 0)};
    }
}  // namespace

TEST(SegmentDuration, MatchesTheTrajectoryBuilder)
{
    const TrajectoryLimits limits;
    const std::vector<ArmVector> path = {arm(0, -1.9, 0, 3.0, 0, 0, 0), arm(0.5, -0.5, 0.2, 1.5, 0, 0.5, 0),
                                         arm(0.9, 0.4, -0.6, 1.1, 0.7, -0.8, 1.4), arm(0.9, 0.41, -0.6, 1.1, 0.7, -0.8, 1.4)};
    const Trajectory traj = timeParameterize(path, limits, 0.01);
    EXPECT_NEAR(polylineDuration(path, limits), traj.duration, 1e-9);
    EXPECT_EQ(segmentDuration(path[0], path[0], limits), 0.0);
}

TEST(ShortcutForDuration, ShortensKeepsEndsAndStaysValid)
{
    auto si = blockedSpace();
    const TrajectoryLimits limits;
    const std::vector<ArmVector> in = detour();
    ASSERT_TRUE(pathValid(si, in));
    ompl::RNG rng(7);
    const std::vector<ArmVector> out = shortcutForDuration(si, in, limits, rng);
    EXPECT_TRUE(pathValid(si, out));
    EXPECT_EQ(out.front(), in.front());
    EXPECT_EQ(out.back(), in.back());
    EXPECT_LT(out.size(), in.size());
    EXPECT_LT(polylineDuration(out, limits), 0.8 * polylineDuration(in, limits));
    // the direct motion is blocked, so at least one corner stays
    EXPECT_GE(out.size(), 3u);
}

TEST(ShortcutForDuration, SameSeedSameResult)
{
    auto si = blockedSpace();
    const TrajectoryLimits limits;
    ompl::RNG a(11), b(11);
    const auto pa = shortcutForDuration(si, detour(), limits, a);
    const auto pb = shortcutForDuration(si, detour(), limits, b);
    ASSERT_EQ(pa.size(), pb.size());
    for (std::size_t i = 0; i < pa.size(); ++i)
        EXPECT_EQ(pa[i], pb[i]);
}

TEST(ShortcutForDuration, ShortPathsUnchangedAndBadInputThrows)
{
    auto si = blockedSpace();
    TrajectoryLimits limits;
    ompl::RNG rng(1);
    const std::vector<ArmVector> two = {arm(-1, 0, 0, 1, 0, 0, 0), arm(-1, 1, 0, 1, 0, 0, 0)};
    EXPECT_EQ(shortcutForDuration(si, two, limits, rng).size(), 2u);
    std::vector<ArmVector> bad = detour();
    bad[2][3] = std::nan("");
    EXPECT_ERROR_MATCHES(shortcutForDuration(si, bad, limits, rng), "waypoint 2 is not finite");
    DurationShortcutOptions o;
    o.attempts = -1;
    EXPECT_ERROR_MATCHES(shortcutForDuration(si, detour(), limits, rng, o), "DurationShortcutOptions.attempts");
    o = DurationShortcutOptions();
    o.minGain = -1.0;
    EXPECT_ERROR_MATCHES(shortcutForDuration(si, detour(), limits, rng, o), "DurationShortcutOptions.minGain");
    limits.maxVelocity[1] = 0.0;
    EXPECT_ERROR_MATCHES(shortcutForDuration(si, detour(), limits, rng), "TrajectoryLimits.maxVelocity\\[1\\]");
}

TEST(ShortcutForDuration, BlendedObjectiveShortensTheBlendedDuration)
{
    auto si = blockedSpace();
    const TrajectoryLimits limits;
    const std::vector<ArmVector> in = detour();
    DurationShortcutOptions o;
    o.blended = true;
    ompl::RNG rng(7), again(7);
    const std::vector<ArmVector> out = shortcutForDuration(si, in, limits, rng, o);
    EXPECT_TRUE(pathValid(si, out));
    EXPECT_EQ(out.front(), in.front());
    EXPECT_EQ(out.back(), in.back());
    EXPECT_LT(blendedPathDuration(out, limits), 0.9 * blendedPathDuration(in, limits));
    // the blended duration never exceeds the rest-to-rest one; same seed, same path
    EXPECT_LE(blendedPathDuration(out, limits), polylineDuration(out, limits) + 1e-12);
    const std::vector<ArmVector> same = shortcutForDuration(si, in, limits, again, o);
    ASSERT_EQ(same.size(), out.size());
    for (std::size_t i = 0; i < out.size(); ++i)
        EXPECT_EQ(same[i], out[i]);
}
