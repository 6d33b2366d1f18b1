#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/ompl_plugins/TimeParameterization.h"
#include "../test_common.h"

using namespace ompl_grasp;

namespace
{
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    constexpr double kInf = std::numeric_limits<double>::infinity();

    ArmVector arm(double a, double b, double c, double d, double e, double f, double g)
    {
        ArmVector q;
        q << a, b, c, d, e, f, g;
        return q;
    }

    Eigen::VectorXd handVector(std::initializer_list<double> values)
    {
        Eigen::VectorXd h(static_cast<Eigen::Index>(values.size()));
        Eigen::Index i = 0;
        for (double v : values)
            h[i++] = v;
        return h;
    }

    /* Points on the straight line a -> b, n >= 2 of them including both ends. */
    std::vector<ArmVector> subdivide(const ArmVector &a, const ArmVector &b, int n)
    {
        std::vector<ArmVector> path;
        for (int i = 0; i < n; ++i)
            path.push_back(a + (b - a) * (static_cast<double>(i) / (n - 1)));
        return path;
    }

    /* Densify a polyline so that no step exceeds maxStep (rad), like OMPL's PathGeometric::interpolate. */
    std::vector<ArmVector> densify(const std::vector<ArmVector> &corners, double maxStep)
    {
        std::vector<ArmVector> path{corners.front()};
        for (std::size_t i = 0; i + 1 < corners.size(); ++i)
        {
            const int steps = std::max(1, static_cast<int>(std::ceil((corners[i + 1] - corners[i]).norm() / maxStep)));
            for (int s = 1; s <= steps; ++s)
                path.push_back(corners[i] + (corners[i + 1] - corners[i]) * (static_cast<double>(s) / steps));
        }
        return path;
    }

    double distanceToSegment(const ArmVector &q, const ArmVector &a, const ArmVector &b)
    {
        const ArmVector c = b - a;
        const double l2 = c.squaredNorm();
        const double s = l2 > 0.0 ? std::min(1.0, std::max(0.0, (q - a).dot(c) / l2)) : 0.0;
        return (q - a - s * c).norm();
    }

    double distanceToPolyline(const ArmVector &q, const std::vector<ArmVector> &path)
    {
        double d = (q - path.front()).norm();
        for (std::size_t i = 0; i + 1 < path.size(); ++i)
            d = std::min(d, distanceToSegment(q, path[i], path[i + 1]));
        return d;
    }

    /* Finite-difference velocity and acceleration of the samples within the limits (relative tolerance
       1e-9 on velocity, 1e-6 on acceleration, plus rounding of the differences). */
    void expectLimitsRespected(const Trajectory &traj, const TrajectoryLimits &limits)
    {
        const double dt = traj.dt;
        ASSERT_GT(dt, 0.0);
        for (std::size_t k = 0; k < traj.points.size(); ++k)
        {
            const TrajectoryPoint &p = traj.points[k];
            for (int j = 0; j < kArmDof; ++j)
                ASSERT_LE(std::abs(p.qd[j]), limits.maxVelocity[j] * (1 + 1e-9)) << "sample " << k << " joint " << j;
            if (k + 1 < traj.points.size())
            {
                const ArmVector v = (traj.points[k + 1].q - p.q) / dt;
                for (int j = 0; j < kArmDof; ++j)
                    ASSERT_LE(std::abs(v[j]), limits.maxVelocity[j] * (1 + 1e-9) + 1e-10)
                        << "interval " << k << " joint " << j;
            }
            if (k > 0 && k + 1 < traj.points.size())
            {
                const ArmVector a = (traj.points[k + 1].q - 2.0 * p.q + traj.points[k - 1].q) / (dt * dt);
                for (int j = 0; j < kArmDof; ++j)
                    ASSERT_LE(std::abs(a[j]), limits.maxAcceleration[j] * (1 + 1e-6) + 1e-8)
                        << "sample " << k << " joint " << j;
            }
        }
    }

    void expectOnPath(const Trajectory &traj, const std::vector<ArmVector> &path, double tol)
    {
        double worst = 0.0;
        for (const TrajectoryPoint &p : traj.points)
            worst = std::max(worst, distanceToPolyline(p.q, path));
        EXPECT_LE(worst, tol);
    }

    void expectRestAtEnds(const Trajectory &traj, const ArmVector &first, const ArmVector &last)
    {
        ASSERT_FALSE(traj.points.empty());
        EXPECT_EQ(traj.points.front().t, 0.0);
        EXPECT_LE((traj.points.front().q - first).norm(), 1e-12);
        EXPECT_LE(traj.points.front().qd.norm(), 1e-12);
        EXPECT_LE((traj.points.back().q - last).norm(), 1e-12);
        EXPECT_EQ(traj.points.back().qd.norm(), 0.0);
        EXPECT_GE(traj.points.back().t, traj.duration - 1e-9);
        // the last interval too: braking to rest moves each joint at most a_j dt^2 / 2 in it
        if (traj.points.size() >= 2)
        {
            const ArmVector step = (traj.points.back().q - traj.points[traj.points.size() - 2].q).cwiseAbs();
            const ArmVector bound = 0.5 * traj.dt * traj.dt * TrajectoryLimits().maxAcceleration;
            for (int j = 0; j < kArmDof; ++j)
                EXPECT_LE(step[j], bound[j] * (1 + 1e-6) + 1e-12) << "joint " << j;
        }
    }

    double velocityLowerBound(const std::vector<ArmVector> &path, const ArmVector &v)
    {
        double lb = 0.0;
        for (std::size_t i = 0; i + 1 < path.size(); ++i)
            lb += (path[i + 1] - path[i]).cwiseAbs().cwiseQuotient(v).maxCoeff();
        return lb;
    }

    /* Path speed limits of a straight move along delta. */
    void pathLimits(const ArmVector &delta, const TrajectoryLimits &limits, double &vs, double &as)
    {
        const ArmVector u = delta.normalized();
        vs = kInf;
        as = kInf;
        for (int j = 0; j < kArmDof; ++j)
            if (u[j] != 0.0)
            {
                vs = std::min(vs, limits.maxVelocity[j] / std::abs(u[j]));
                as = std::min(as, limits.maxAcceleration[j] / std::abs(u[j]));
            }
    }

    struct PathCase
    {
        std::string name;
        std::vector<ArmVector> path;
        double maxRatio;  // expected bound on armMotionDuration / lowerBound
    };

    std::ostream &operator<<(std::ostream &os, const PathCase &c)
    {
        return os << c.name;
    }

    std::vector<PathCase> pathCases()
    {
        const ArmVector start = arm(0, -1.9, 0, 3.0, 0, 0, 0);
        const ArmVector ready = arm(0, -0.5, 0, 1.5, 0, 0.5, 0);
        const ArmVector reach = arm(0.9, 0.4, -0.6, 1.1, 0.7, -0.8, 1.4);
        const ArmVector side = arm(-1.2, 0.2, 0.8, 0.9, -1.0, 0.6, -0.4);
        std::vector<PathCase> cases;
        cases.push_back({"single_j1_1.5rad", {arm(-0.75, 0, 0, 1, 0, 0, 0), arm(0.75, 0, 0, 1, 0, 0, 0)}, 1.17});
        // ratio 1 + v^2 / (a L): 1.16 for J1 (1.571 rad/s, 10 rad/s^2, 1.5 rad), 1.018 for J7 (1.047, 20, 3 rad)
        cases.push_back({"single_wrist_j7_3rad", {arm(0, 0, 0, 1, 0, 0, -1.5), arm(0, 0, 0, 1, 0, 0, 1.5)}, 1.02});
        cases.push_back({"start_to_reach_straight", {start, reach}, 1.3});
        cases.push_back({"start_to_reach_densified_0.05", densify({start, reach}, 0.05), 1.3});
        cases.push_back({"planner_like_2_corners_densified", densify({start, ready, reach}, 0.05), 1.5});
        cases.push_back({"tour_4_corners", {start, ready, reach, side, ready}, 1.6});
        cases.push_back({"short_hops_0.05rad", {ready, ready + arm(0.05, 0, 0, 0, 0, 0, 0),
                                                ready + arm(0.05, 0.05, 0, 0, 0, 0, 0),
                                                ready + arm(0.05, 0.05, 0.05, 0, 0, 0, 0)},
                         5.0});
        return cases;
    }

    class PathCaseTest : public ::testing::TestWithParam<PathCase>
    {
    };
}  // namespace

TEST(TrajectoryLimits, DefaultsAreTheWamSets)
{
    const TrajectoryLimits limits;
    EXPECT_TRUE(limits.maxVelocity.isApprox(arm(1.571, 1.047, 2.094, 2.094, 4.189, 4.189, 1.047)));
    EXPECT_TRUE(wamConservativeVelocity().isApprox(arm(0.75, 0.75, 2.0, 2.0, 2.5, 2.5, 2.5)));
    EXPECT_TRUE(limits.maxAcceleration.isApprox(arm(10, 6, 10, 10, 20, 20, 20)));
    EXPECT_NO_THROW(limits.validate());
}

TEST_P(PathCaseTest, LimitsPathRestAndRatio)
{
    const PathCase &c = GetParam();
    const TrajectoryLimits limits;
    const Trajectory traj = timeParameterize(c.path, limits, 0.01);

    expectLimitsRespected(traj, limits);
    expectOnPath(traj, c.path, 1e-9);
    expectRestAtEnds(traj, c.path.front(), c.path.back());

    EXPECT_NEAR(traj.lowerBound, velocityLowerBound(c.path, limits.maxVelocity), 1e-9);
    EXPECT_DOUBLE_EQ(traj.armMotionDuration, traj.duration);
    EXPECT_GE(traj.armMotionDuration, traj.lowerBound);
    const double ratio = traj.armMotionDuration / traj.lowerBound;
    EXPECT_LE(ratio, c.maxRatio);
    std::cout << "[ ratio    ] " << c.name << ": duration " << traj.duration << " s, lower bound " << traj.lowerBound
              << " s, ratio " << ratio << "\n";

    ASSERT_EQ(traj.phases.size(), 1u);
    EXPECT_EQ(traj.phases[0].name, "path");
    EXPECT_TRUE(traj.phases[0].armMotion);
    EXPECT_DOUBLE_EQ(traj.phases[0].end, traj.duration);
}

INSTANTIATE_TEST_SUITE_P(Paths, PathCaseTest, ::testing::ValuesIn(pathCases()),
                         [](const ::testing::TestParamInfo<PathCase> &info)
                         {
                             std::string name = info.param.name;
                             std::replace_if(name.begin(), name.end(), [](char ch) { return !std::isalnum(ch); }, '_');
                             return name;
                         });

TEST(TimeParameterize, ManyDeterministicPaths)
{
    // 40 polylines from a fixed formula (no randomness): 2..12 corners, segment lengths from 1e-4 to ~3 rad,
    // some segments densified, some corners with tiny turning angles.
    TrajectoryLimits limits;
    for (int n = 0; n < 40; ++n)
    {
        std::vector<ArmVector> corners;
        const int count = 2 + n % 11;
        for (int i = 0; i < count; ++i)
        {
            ArmVector q;
            for (int j = 0; j < kArmDof; ++j)
                q[j] = 1.5 * std::sin(0.7 * n + 1.3 * i * (j + 1) + 0.37 * j);
            if (i % 4 == 3)  // a tiny hop
                q = corners.back() + ArmVector::Constant(1e-4 * (1 + n % 3));
            if (i % 5 == 4)  // nearly straight on: 0.5 deg turn
            {
                const ArmVector prev = corners[corners.size() - 1] - corners[corners.size() - 2];
                ArmVector side = ArmVector::Zero();
                side[(n + i) % kArmDof] = 1.0;
                side -= side.dot(prev.normalized()) * prev.normalized();
                q = corners.back() + prev + std::tan(0.5 * 3.14159265358979 / 180.0) * prev.norm() * side.normalized();
            }
            corners.push_back(q);
        }
        const std::vector<ArmVector> path = n % 2 ? densify(corners, 0.03) : corners;
        limits.maxAcceleration = wamDefaultAcceleration() * (0.5 + 0.1 * (n % 7));
        const double dt = n % 3 == 0 ? 0.002 : 0.01;
        const Trajectory traj = timeParameterize(path, limits, dt);
        SCOPED_TRACE("path " + std::to_string(n));
        expectLimitsRespected(traj, limits);
        expectOnPath(traj, path, 1e-9);
        EXPECT_LE((traj.points.front().q - path.front()).norm(), 1e-12);
        EXPECT_LE((traj.points.back().q - path.back()).norm(), 1e-12);
        EXPECT_GE(traj.armMotionDuration, traj.lowerBound);
        // densifying never changes the time
        if (n % 2)
        {
            EXPECT_NEAR(traj.duration, timeParameterize(corners, limits, dt).duration, 1e-9);
        }
    }
}

TEST(TimeParameterize, LongSingleSegmentMatchesBangCoastBang)
{
    const TrajectoryLimits limits;
    const ArmVector a = arm(0.3, -1.5, 0.2, 2.8, -0.5, 0.4, -1.0);
    const ArmVector b = arm(-1.2, 0.6, -0.9, 0.8, 0.9, -1.0, 1.6);
    const Trajectory traj = timeParameterize({a, b}, limits);
    double vs, as;
    pathLimits(b - a, limits, vs, as);
    const double length = (b - a).norm();
    ASSERT_GT(length, vs * vs / as);  // long enough to cruise
    EXPECT_NEAR(traj.duration, length / vs + vs / as, 1e-12);
    EXPECT_NEAR(traj.lowerBound, length / vs, 1e-12);
    EXPECT_GE(traj.duration, traj.lowerBound);
    EXPECT_LE(traj.duration, 1.3 * traj.lowerBound);
    // cruises at the velocity limit of the limiting joint
    const ArmVector qd = traj.sampleVelocity(0.5 * traj.duration);
    EXPECT_NEAR(qd.cwiseAbs().cwiseQuotient(limits.maxVelocity).maxCoeff(), 1.0, 1e-12);
}

TEST(TrajectoryBuilder, SetLimitsSlowsTheFollowingPathsOnly)
{
    const TrajectoryLimits limits;
    const ArmVector a = arm(0.3, -1.5, 0.2, 2.8, -0.5, 0.4, -1.0);
    const ArmVector b = arm(-1.2, 0.6, -0.9, 0.8, 0.9, -1.0, 1.6);
    const Eigen::VectorXd hand = Eigen::VectorXd::Zero(2);
    TrajectoryLimits slow = limits;
    slow.maxVelocity *= 0.5;
    slow.maxAcceleration *= 0.25;
    TrajectoryBuilder tb(limits);
    tb.addArmPath({a, b}, hand, "fast");
    tb.setLimits(slow);
    tb.addArmPath({b, a}, hand, "slow");
    tb.setLimits(limits);
    tb.addArmPath({a, b}, hand, "fast again");
    const Trajectory t = tb.build();
    ASSERT_EQ(t.phases.size(), 3u);
    const double fast = t.phases[0].end - t.phases[0].start, slowed = t.phases[1].end - t.phases[1].start;
    EXPECT_NEAR(slowed, 2.0 * fast, 1e-9);  // half the speed and a quarter of the acceleration: twice the time
    EXPECT_NEAR(t.phases[2].end - t.phases[2].start, fast, 1e-9);
    // the lower bounds keep the construction limits
    EXPECT_NEAR(t.phases[1].lowerBound, t.phases[0].lowerBound, 1e-12);
    TrajectoryLimits bad = limits;
    bad.maxVelocity[0] = 0.0;
    EXPECT_THROW(tb.setLimits(bad), Error);
}

TEST(TimeParameterize, ShortSegmentIsATriangle)
{
    const TrajectoryLimits limits;
    const ArmVector a = arm(0, 0, 0, 1, 0, 0, 0);
    const ArmVector b = arm(0.1, 0, 0, 1, 0, 0, 0);  // J1: vs = 1.571, as = 10 -> needs 0.247 rad to cruise
    const double as = limits.maxAcceleration[0];
    ASSERT_LT(0.1, limits.maxVelocity[0] * limits.maxVelocity[0] / as);
    const Trajectory traj = timeParameterize({a, b}, limits);
    EXPECT_NEAR(traj.duration, 2.0 * std::sqrt(0.1 / as), 1e-12);
    expectLimitsRespected(traj, limits);
    // peak speed below the limit
    EXPECT_NEAR(traj.sampleVelocity(0.5 * traj.duration)[0], std::sqrt(0.1 * as), 1e-9);
}

TEST(TimeParameterize, CollinearWaypointsDoNotStop)
{
    const TrajectoryLimits limits;
    const ArmVector a = arm(-1.0, -1.2, 0.5, 2.5, -0.8, 0.9, -1.5);
    const ArmVector b = arm(1.1, 0.7, -0.6, 0.9, 0.6, -0.9, 1.5);
    const Trajectory two = timeParameterize({a, b}, limits);
    const Trajectory hundred = timeParameterize(subdivide(a, b, 100), limits);
    EXPECT_NEAR(hundred.duration, two.duration, 1e-9);
    EXPECT_NEAR(hundred.lowerBound, two.lowerBound, 1e-9);
    ASSERT_EQ(hundred.points.size(), two.points.size());
    for (std::size_t k = 0; k < two.points.size(); ++k)
        ASSERT_LE((hundred.points[k].q - two.points[k].q).norm(), 1e-9) << k;
    EXPECT_EQ(hundred.pieces.size(), 3u);  // accelerate, cruise, brake

    // duplicated waypoints do not matter either
    std::vector<ArmVector> duplicated{a, a, subdivide(a, b, 5)[2], subdivide(a, b, 5)[2], b, b};
    EXPECT_NEAR(timeParameterize(duplicated, limits).duration, two.duration, 1e-9);
}

TEST(TimeParameterize, CornersStop)
{
    const TrajectoryLimits limits;
    const ArmVector a = arm(0, 0, 0, 1, 0, 0, 0);
    const ArmVector b = arm(1, 0, 0, 1, 0, 0, 0);
    const ArmVector c = arm(1, 1, 0, 1, 0, 0, 0);
    const double ab = timeParameterize({a, b}, limits).duration;
    const double bc = timeParameterize({b, c}, limits).duration;
    std::vector<ArmVector> abc = subdivide(a, b, 7);
    const std::vector<ArmVector> tail = subdivide(b, c, 9);
    abc.insert(abc.end(), tail.begin() + 1, tail.end());
    const Trajectory traj = timeParameterize(abc, limits);
    EXPECT_NEAR(traj.duration, ab + bc, 1e-9);
    EXPECT_LE(traj.sampleVelocity(ab).norm(), 1e-9);
    EXPECT_LE((traj.sample(ab) - b).norm(), 1e-12);
    expectOnPath(traj, abc, 1e-12);

    // a reversal (a -> b -> a) is a corner although all points are collinear
    const Trajectory back = timeParameterize({a, b, a}, limits);
    EXPECT_NEAR(back.duration, 2.0 * ab, 1e-9);
    EXPECT_LE((back.sample(ab) - b).norm(), 1e-12);
    expectRestAtEnds(back, a, a);
    // so is a partial reversal inside a collinear run
    const Trajectory partial = timeParameterize({a, b, a + 0.5 * (b - a)}, limits);
    EXPECT_LE((partial.sample(ab) - b).norm(), 1e-12);
}

TEST(TimeParameterize, PathToleranceMergesNoisyWaypoints)
{
    TrajectoryLimits limits;
    const ArmVector a = arm(-1.0, -1.0, 0.5, 2.0, -0.8, 0.9, -1.5);
    const ArmVector b = arm(1.0, 0.8, -0.6, 1.0, 0.6, -0.9, 1.5);
    std::vector<ArmVector> noisy = subdivide(a, b, 21);
    for (std::size_t i = 1; i + 1 < noisy.size(); ++i)
        noisy[i][(i * 3) % kArmDof] += (i % 2 ? 1.0 : -1.0) * 1e-4;
    const double straight = timeParameterize({a, b}, limits).duration;

    const Trajectory strict = timeParameterize(noisy, limits);  // default 1e-6: every noisy point is a corner
    EXPECT_GT(strict.duration, 1.5 * straight);
    expectOnPath(strict, noisy, 1e-9);

    limits.pathTolerance = 1e-3;
    const Trajectory loose = timeParameterize(noisy, limits);
    EXPECT_NEAR(loose.duration, straight, 1e-3 * straight);
    expectOnPath(loose, noisy, 1e-3);
    expectRestAtEnds(loose, a, b);
    expectLimitsRespected(loose, limits);
    EXPECT_LE(loose.duration, 1.3 * loose.lowerBound);

    // tolerance 0 still merges points collinear up to rounding
    limits.pathTolerance = 0.0;
    EXPECT_NEAR(timeParameterize(subdivide(a, b, 50), limits).duration, straight, 1e-9);
}

TEST(TimeParameterize, SamplingGrid)
{
    const TrajectoryLimits limits;
    const ArmVector a = arm(0, -1, 0, 2, 0, 0, 0);
    const ArmVector b = arm(0.7, -0.2, 0.3, 1.2, 0.5, 0.4, -0.6);
    for (double dt : {0.01, 0.007, 0.002, 0.5})
    {
        const Trajectory traj = timeParameterize({a, b}, limits, dt);
        EXPECT_EQ(traj.dt, dt);
        const std::size_t expected = static_cast<std::size_t>(std::ceil(traj.duration / dt - 1e-9)) + 1;
        ASSERT_EQ(traj.points.size(), expected) << dt;
        for (std::size_t k = 0; k < traj.points.size(); ++k)
            ASSERT_EQ(traj.points[k].t, static_cast<double>(k) * dt);
        EXPECT_GE(traj.points.back().t, traj.duration - 1e-9 * dt);
        EXPECT_LT(traj.points.back().t - dt, traj.duration);
        expectRestAtEnds(traj, a, b);
        expectOnPath(traj, {a, b}, 1e-12);
        if (dt < 0.1)
        {
            expectLimitsRespected(traj, limits);
        }
    }
}

TEST(TimeParameterize, SampleMatchesPointsAndClamps)
{
    const TrajectoryLimits limits;
    const ArmVector a = arm(0, -1, 0, 2, 0, 0, 0);
    const ArmVector b = arm(0.7, -0.2, 0.3, 1.2, 0.5, 0.4, -0.6);
    const ArmVector c = arm(0.2, 0.1, 0.3, 1.6, 0.5, 0.4, 0.6);
    const Trajectory traj = timeParameterize({a, b, c}, limits);
    for (const TrajectoryPoint &p : traj.points)
    {
        ASSERT_LE((traj.sample(p.t) - p.q).norm(), 1e-12);
        if (p.t < traj.duration)
        {
            ASSERT_LE((traj.sampleVelocity(p.t) - p.qd).norm(), 1e-12);
        }
    }
    EXPECT_EQ(traj.sample(-1.0), a);
    EXPECT_EQ(traj.sample(traj.duration + 5.0), c);
    EXPECT_EQ(traj.sampleVelocity(traj.duration + 5.0), ArmVector::Zero());
    EXPECT_EQ(traj.sampleHand(0.3).size(), 0);
    // exact velocity agrees with a central difference of the exact position
    for (double t : {0.11, 0.37, 0.5 * traj.duration, traj.duration - 0.05})
    {
        const double h = 1e-6;
        const ArmVector fd = (traj.sample(t + h) - traj.sample(t - h)) / (2 * h);
        EXPECT_LE((fd - traj.sampleVelocity(t)).norm(), 1e-6) << t;
    }

    // a trajectory with points only is interpolated linearly
    Trajectory pointsOnly;
    pointsOnly.points.resize(2);
    pointsOnly.points[0].t = 0.0;
    pointsOnly.points[0].q = a;
    pointsOnly.points[1].t = 1.0;
    pointsOnly.points[1].q = b;
    pointsOnly.duration = 1.0;
    EXPECT_LE((pointsOnly.sample(0.25) - (0.75 * a + 0.25 * b)).norm(), 1e-15);
    EXPECT_EQ(pointsOnly.sample(2.0), b);
}

TEST(TimeParameterize, SingleWaypointIsZeroDuration)
{
    const ArmVector a = arm(0, -1, 0, 2, 0, 0, 0);
    const Trajectory traj = timeParameterize({a}, TrajectoryLimits());
    EXPECT_EQ(traj.duration, 0.0);
    EXPECT_EQ(traj.lowerBound, 0.0);
    ASSERT_EQ(traj.points.size(), 1u);
    EXPECT_EQ(traj.points[0].q, a);
    EXPECT_EQ(traj.sample(1.0), a);
    // two identical waypoints as well
    EXPECT_EQ(timeParameterize({a, a}, TrajectoryLimits()).duration, 0.0);
}

TEST(TrajectoryBuilder, ApproachCloseLift)
{
    const TrajectoryLimits limits;
    const ArmVector start = arm(0, -1.9, 0, 3.0, 0, 0, 0);
    const ArmVector pre = arm(0.4, -0.3, 0.1, 1.6, 0.2, 0.6, 0.3);
    const ArmVector grasp = arm(0.45, -0.2, 0.1, 1.5, 0.2, 0.65, 0.3);
    const ArmVector lifted = arm(0.45, -0.35, 0.1, 1.45, 0.2, 0.55, 0.3);
    const std::vector<ArmVector> approach = densify({start, pre, grasp}, 0.05);
    const std::vector<ArmVector> lift = subdivide(grasp, lifted, 10);
    // spread, f1 proximal, f2 proximal, f3 proximal
    const Eigen::VectorXd preshape = handVector({0.5, 0.2, 0.2, 0.0});
    const Eigen::VectorXd closed = handVector({0.5, 2.44, 1.9, 2.2});

    TrajectoryBuilder builder(limits, 0.01);
    builder.addArmPath(approach, preshape, "approach");
    builder.addHandMotion(preshape, closed, kBarrettHandCloseSpeed, "close");
    builder.addArmPath(lift, closed, "lift");
    const Trajectory traj = builder.build();

    ASSERT_EQ(traj.phases.size(), 3u);
    const TrajectoryPhase *ap = traj.findPhase("approach");
    const TrajectoryPhase *cl = traj.findPhase("close");
    const TrajectoryPhase *li = traj.findPhase("lift");
    ASSERT_TRUE(ap && cl && li);
    EXPECT_EQ(traj.findPhase("nonexistent"), nullptr);
    EXPECT_EQ(ap->start, 0.0);
    EXPECT_EQ(cl->start, ap->end);
    EXPECT_EQ(li->start, cl->end);
    EXPECT_EQ(li->end, traj.duration);
    EXPECT_TRUE(ap->armMotion && li->armMotion && !cl->armMotion);

    // hand phase: the largest travel (2.24 rad on f1) at 2.44 rad/s
    EXPECT_NEAR(cl->end - cl->start, (2.44 - 0.2) / 2.44, 1e-12);
    EXPECT_NEAR(traj.armMotionDuration, (ap->end - ap->start) + (li->end - li->start), 1e-12);
    EXPECT_NEAR(traj.lowerBound, ap->lowerBound + li->lowerBound, 1e-12);
    EXPECT_NEAR(ap->lowerBound, velocityLowerBound(approach, limits.maxVelocity), 1e-12);
    EXPECT_GE(traj.armMotionDuration, traj.lowerBound);

    // arm held and hand linear during the close; hand held during arm motion
    const double mid = 0.5 * (cl->start + cl->end);
    EXPECT_LE((traj.sample(mid) - grasp).norm(), 1e-12);
    EXPECT_LE((traj.sampleHand(mid) - 0.5 * (preshape + closed)).norm(), 1e-12);
    for (const TrajectoryPoint &p : traj.points)
    {
        ASSERT_EQ(p.hand.size(), 4);
        if (p.t <= ap->end)
        {
            ASSERT_LE((p.hand - preshape).norm(), 1e-12) << p.t;
        }
        else if (p.t >= li->start)
        {
            ASSERT_LE((p.hand - closed).norm(), 1e-12) << p.t;
        }
        else
        {
            ASSERT_LE((p.q - grasp).norm(), 1e-12) << p.t;
            ASSERT_EQ(p.qd.norm(), 0.0);
        }
    }
    std::vector<ArmVector> whole = approach;
    whole.insert(whole.end(), lift.begin() + 1, lift.end());
    expectOnPath(traj, whole, 1e-9);
    expectLimitsRespected(traj, limits);
    expectRestAtEnds(traj, start, lifted);
    EXPECT_LE((traj.points.back().hand - closed).norm(), 0.0);

    std::cout << "[ ratio    ] approach (2 corners, densified): " << (ap->end - ap->start) / ap->lowerBound
              << ", lift (straight, 10 pts): " << (li->end - li->start) / li->lowerBound
              << ", close " << (cl->end - cl->start) << " s, total " << traj.duration << " s\n";

    // graspAndLift is the same three phases
    const Trajectory same = graspAndLift(approach, preshape, closed, lift, limits);
    EXPECT_EQ(same.points.size(), traj.points.size());
    EXPECT_DOUBLE_EQ(same.duration, traj.duration);
    ASSERT_EQ(same.phases.size(), 3u);
    EXPECT_EQ(same.phases[1].name, "close");
}

TEST(TrajectoryBuilder, HandMotionFirstNeedsAnArmConfiguration)
{
    const ArmVector q = arm(0, -1, 0, 2, 0, 0, 0);
    const Eigen::VectorXd open = handVector({0.0, 0.0, 0.0, 0.0});
    const Eigen::VectorXd closed = handVector({0.0, 1.22, 1.22, 1.22});
    TrajectoryBuilder builder(TrajectoryLimits(), 0.01);
    EXPECT_ERROR_MATCHES(builder.addHandMotion(open, closed, 2.44, "close"), "call addArmPath first");
    builder.addArmPath({q}, open, "hold");
    builder.addHandMotion(open, closed, 2.44, "close");
    const Trajectory traj = builder.build();
    EXPECT_NEAR(traj.duration, 0.5, 1e-12);
    EXPECT_EQ(traj.armMotionDuration, 0.0);
    EXPECT_EQ(traj.points.size(), 51u);
    EXPECT_LE((traj.points.back().hand - closed).norm(), 0.0);
    EXPECT_LE((traj.points[25].hand - 0.5 * closed).norm(), 1e-12);
    // a slower hand takes proportionally longer; no travel takes no time
    TrajectoryBuilder slow(TrajectoryLimits(), 0.01);
    slow.addArmPath({q}, open, "hold");
    slow.addHandMotion(open, closed, 1.22, "close");
    slow.addHandMotion(closed, closed, 1.22, "nothing");
    EXPECT_NEAR(slow.build().duration, 1.0, 1e-12);
}

TEST(Trajectory, CsvHeaderAndRows)
{
    const ArmVector a = arm(0, -1, 0, 2, 0, 0, 0);
    const ArmVector b = arm(0.3, -0.8, 0.1, 1.8, 0.1, 0.2, 0.3);
    const Eigen::VectorXd preshape = handVector({0.1, 0.2});
    const Eigen::VectorXd closed = handVector({0.1, 1.5});
    const Trajectory traj = graspAndLift({a, b}, preshape, closed, {b, a}, TrajectoryLimits());
    const std::vector<std::string> armNames{"j1", "j2", "j3", "j4", "j5", "j6", "j7"};
    const std::vector<std::string> handNames{"bh_spread", "bh_f1"};
    const std::string csv = traj.toCsv(armNames, handNames);

    std::istringstream in(csv);
    std::string line;
    std::vector<std::string> lines;
    while (std::getline(in, line))
        lines.push_back(line);
    ASSERT_EQ(lines.size(), traj.points.size() + 1);
    EXPECT_EQ(lines[0], "t,j1,j2,j3,j4,j5,j6,j7,bh_spread,bh_f1");
    EXPECT_EQ(csv.back(), '\n');
    for (std::size_t k = 1; k < lines.size(); ++k)
        ASSERT_EQ(std::count(lines[k].begin(), lines[k].end(), ','), 9) << lines[k];
    // a middle row parses back to the sample
    const std::size_t k = traj.points.size() / 2;
    std::istringstream row(lines[k + 1]);
    std::vector<double> values;
    std::string field;
    while (std::getline(row, field, ','))
        values.push_back(std::stod(field));
    ASSERT_EQ(values.size(), 10u);
    EXPECT_NEAR(values[0], traj.points[k].t, 1e-9);
    for (int j = 0; j < kArmDof; ++j)
        EXPECT_NEAR(values[1 + j], traj.points[k].q[j], 1e-9);
    EXPECT_NEAR(values[9], traj.points[k].hand[1], 1e-9);

    // no hand: only the arm columns
    const Trajectory armOnly = timeParameterize({a, b}, TrajectoryLimits());
    EXPECT_EQ(armOnly.toCsv(armNames, {}).substr(0, 23), "t,j1,j2,j3,j4,j5,j6,j7\n");

    EXPECT_ERROR_MATCHES(traj.toCsv({"j1", "j2"}, handNames), "armNames: expected 6 to 7 names \\(one per arm joint\\), got 2");
    EXPECT_ERROR_MATCHES(traj.toCsv(armNames, {"bh_spread"}), "handNames: expected 2 names .*got 1");
    EXPECT_ERROR_MATCHES(traj.toCsv(armNames, {"bh_spread", ""}), "handNames\\[1\\]: empty column name");
    EXPECT_ERROR_MATCHES(traj.toCsv({"j1", "j2", "j3", "j4", "j,5", "j6", "j7"}, handNames),
                         "armNames\\[4\\]: column name 'j,5' contains a comma");
}

TEST(TimeParameterizeErrors, BadPaths)
{
    const TrajectoryLimits limits;
    const ArmVector a = arm(0, -1, 0, 2, 0, 0, 0);
    ArmVector bad = a;
    bad[3] = kNaN;
    EXPECT_ERROR_MATCHES(timeParameterize({}, limits), "phase 'path': waypoints: empty path");
    EXPECT_ERROR_MATCHES(timeParameterize({a, bad}, limits), "waypoints\\[1\\]\\[3\\]: expected a finite joint value");
    bad[3] = kInf;
    EXPECT_ERROR_MATCHES(timeParameterize({bad}, limits), "waypoints\\[0\\]\\[3\\]: expected a finite joint value");
}

TEST(TimeParameterizeErrors, BadLimitsAndDt)
{
    const ArmVector a = arm(0, -1, 0, 2, 0, 0, 0);
    const std::vector<ArmVector> path{a, a + ArmVector::Constant(0.1)};
    for (double value : {0.0, -1.0, kNaN, kInf})
    {
        TrajectoryLimits limits;
        limits.maxVelocity[2] = value;
        EXPECT_ERROR_MATCHES(timeParameterize(path, limits),
                             "TrajectoryLimits.maxVelocity\\[2\\]: expected a finite value > 0");
        limits = TrajectoryLimits();
        limits.maxAcceleration[6] = value;
        EXPECT_ERROR_MATCHES(timeParameterize(path, limits),
                             "TrajectoryLimits.maxAcceleration\\[6\\]: expected a finite value > 0");
        EXPECT_ERROR_MATCHES(timeParameterize(path, TrajectoryLimits(), value),
                             "dt: expected a finite sampling period > 0");
        EXPECT_ERROR_MATCHES((void)TrajectoryBuilder(TrajectoryLimits(), value),
                             "dt: expected a finite sampling period > 0");
    }
    for (double value : {-1e-9, kNaN, kInf})
    {
        TrajectoryLimits limits;
        limits.pathTolerance = value;
        EXPECT_ERROR_MATCHES(limits.validate(), "TrajectoryLimits.pathTolerance: expected a finite value >= 0");
    }
    EXPECT_ERROR_MATCHES(timeParameterize(path, TrajectoryLimits(), 1e-12), "would need .* samples.*increase dt");
}

TEST(TimeParameterizeErrors, BadBuilderInput)
{
    const ArmVector a = arm(0, -1, 0, 2, 0, 0, 0);
    const ArmVector b = arm(0.2, -1, 0, 2, 0, 0, 0);
    const Eigen::VectorXd hand4 = handVector({0, 0, 0, 0});
    const Eigen::VectorXd closed4 = handVector({0, 1, 1, 1});
    const Eigen::VectorXd hand3 = handVector({0, 0, 0});

    TrajectoryBuilder empty(TrajectoryLimits(), 0.01);
    EXPECT_ERROR_MATCHES(empty.build(), "nothing to build");
    Eigen::VectorXd nanHand = hand4;
    nanHand[2] = kNaN;
    EXPECT_ERROR_MATCHES(empty.addArmPath({a, b}, nanHand, "approach"),
                         "phase 'approach': hand\\[2\\]: expected a finite value");

    TrajectoryBuilder builder(TrajectoryLimits(), 0.01);
    builder.addArmPath({a, b}, hand4, "approach");
    EXPECT_ERROR_MATCHES(builder.addArmPath({b, a}, hand3, "lift"), "phase 'lift': hand: expected 4 values .*got 3");
    EXPECT_ERROR_MATCHES(builder.addArmPath({b, a}, closed4, "lift"), "hand: differs from the current hand by 1 rad");
    EXPECT_ERROR_MATCHES(builder.addArmPath({a, b}, hand4, "lift"),
                         "waypoints\\[0\\]: differs from the current arm configuration by 0.2");
    EXPECT_ERROR_MATCHES(builder.addHandMotion(hand3, hand3, 2.44, "close"), "phase 'close': from: expected 4 values");
    EXPECT_ERROR_MATCHES(builder.addHandMotion(hand4, hand3, 2.44, "close"), "to: expected 4 values .*got 3");
    EXPECT_ERROR_MATCHES(builder.addHandMotion(closed4, hand4, 2.44, "close"), "from: differs from the current hand");
    EXPECT_ERROR_MATCHES(builder.addHandMotion(hand4, nanHand, 2.44, "close"), "to\\[2\\]: expected a finite value");
    for (double speed : {0.0, -2.44, kNaN, kInf})
        EXPECT_ERROR_MATCHES(builder.addHandMotion(hand4, closed4, speed, "close"),
                             "handSpeed: expected a finite value > 0");
    // the failed calls left the builder unchanged
    const Trajectory traj = builder.build();
    EXPECT_EQ(traj.phases.size(), 1u);
    EXPECT_EQ(traj.points.back().q, b);

    Trajectory none;
    EXPECT_ERROR_MATCHES(none.sample(0.0), "Trajectory::sample: empty trajectory");
    EXPECT_ERROR_MATCHES(traj.sample(kNaN), "t: expected a time, got NaN");
}

namespace
{
    /* The corners used by the blending tests: a planner-like tour with real corners of various angles, one
       reversal and a short segment. */
    std::vector<ArmVector> blendTour()
    {
        return {arm(0, -1.9, 0, 3.0, 0, 0, 0),        arm(0, -0.5, 0, 1.5, 0, 0.5, 0),
                arm(0.9, 0.4, -0.6, 1.1, 0.7, -0.8, 1.4), arm(0.95, 0.35, -0.55, 1.1, 0.7, -0.8, 1.4),
                arm(-1.2, 0.2, 0.8, 0.9, -1.0, 0.6, -0.4), arm(0.0, -0.2, 0.2, 1.2, 0, 0, 0)};
    }

    CornerBlending acceptAll()
    {
        CornerBlending b;
        b.enabled = true;
        b.isValid = [](const ArmVector &) { return true; };
        return b;
    }

    Trajectory blended(const std::vector<ArmVector> &path, const CornerBlending &blending,
                       const TrajectoryLimits &limits = TrajectoryLimits(), double dt = 0.01)
    {
        TrajectoryBuilder builder(limits, dt);
        builder.addArmPath(path, Eigen::VectorXd(), "transfer", blending);
        return builder.build();
    }

    /* Exact checks on the pieces: contiguous in time, continuous in position and velocity, joint velocities
       (at both ends of each piece: they are linear in between) and accelerations within the limits. */
    void expectExactLimitsAndContinuity(const Trajectory &traj, const TrajectoryLimits &limits)
    {
        ASSERT_FALSE(traj.pieces.empty());
        EXPECT_EQ(traj.pieces.front().t0, 0.0);
        EXPECT_NEAR(traj.pieces.back().t1, traj.duration, 1e-12);
        for (std::size_t i = 0; i < traj.pieces.size(); ++i)
        {
            const TrajectoryPiece &p = traj.pieces[i];
            const double span = p.t1 - p.t0;
            ASSERT_GE(span, 0.0) << "piece " << i;
            const ArmVector qEnd = p.q0 + p.v0 * span + 0.5 * span * span * p.acc;
            const ArmVector vEnd = p.v0 + p.acc * span;
            EXPECT_LE((qEnd - p.q1).norm(), 1e-9) << "piece " << i;
            for (int j = 0; j < kArmDof; ++j)
            {
                EXPECT_LE(std::abs(p.v0[j]), limits.maxVelocity[j] * (1 + 1e-9)) << "piece " << i << " joint " << j;
                EXPECT_LE(std::abs(vEnd[j]), limits.maxVelocity[j] * (1 + 1e-9)) << "piece " << i << " joint " << j;
                EXPECT_LE(std::abs(p.acc[j]), limits.maxAcceleration[j] * (1 + 1e-9))
                    << "piece " << i << " joint " << j;
            }
            if (i + 1 < traj.pieces.size())
            {
                const TrajectoryPiece &n = traj.pieces[i + 1];
                EXPECT_EQ(n.t0, p.t1) << "piece " << i;
                EXPECT_LE((n.q0 - p.q1).norm(), 1e-9) << "piece " << i;
                EXPECT_LE((n.v0 - vEnd).norm(), 1e-9) << "piece " << i;
            }
        }
        // and by dense sampling of the exact trajectory
        for (double t = 0.0; t <= traj.duration; t += 1e-3)
        {
            const ArmVector v = traj.sampleVelocity(t);
            for (int j = 0; j < kArmDof; ++j)
                ASSERT_LE(std::abs(v[j]), limits.maxVelocity[j] * (1 + 1e-9)) << "t " << t << " joint " << j;
        }
    }

    /* Largest distance of the points of piece p from the triangle (q0, corner, q1), by sampling. */
    double distanceFromTriangle(const TrajectoryPiece &p, const ArmVector &corner)
    {
        const ArmVector e1 = corner - p.q0, e2 = p.q1 - p.q0;
        Eigen::Matrix2d g;
        g << e1.dot(e1), e1.dot(e2), e1.dot(e2), e2.dot(e2);
        double worst = 0.0;
        for (int m = 0; m <= 50; ++m)
        {
            const double s = (p.t1 - p.t0) * m / 50.0;
            const ArmVector r = p.v0 * s + 0.5 * s * s * p.acc;  // q - q0
            const Eigen::Vector2d ab = g.ldlt().solve(Eigen::Vector2d(e1.dot(r), e2.dot(r)));
            const double a = std::max(0.0, ab[0]), b = std::max(0.0, ab[1]);
            const double sum = a + b;
            const Eigen::Vector2d inside = sum > 1.0 ? Eigen::Vector2d(a / sum, b / sum) : Eigen::Vector2d(a, b);
            worst = std::max(worst, (r - inside[0] * e1 - inside[1] * e2).norm());
        }
        return worst;
    }
}  // namespace

TEST(CornerBlending, LimitsContinuityExactEndsAndFaster)
{
    const TrajectoryLimits limits;
    const std::vector<ArmVector> path = blendTour();
    const Trajectory stops = timeParameterize(path, limits);
    const Trajectory traj = blended(path, acceptAll(), limits);
    expectExactLimitsAndContinuity(traj, limits);
    expectLimitsRespected(traj, limits);
    expectRestAtEnds(traj, path.front(), path.back());
    EXPECT_EQ(traj.sample(0.0), path.front());
    EXPECT_EQ(traj.sample(traj.duration), path.back());
    EXPECT_EQ(traj.sampleVelocity(0.0).norm(), 0.0);

    const TrajectoryPhase &phase = traj.phases.front();
    EXPECT_EQ(phase.blendedCorners, 4);
    EXPECT_EQ(phase.stoppedCorners, 0);
    EXPECT_EQ(stops.phases.front().blendedCorners + stops.phases.front().stoppedCorners, 0);
    EXPECT_GE(traj.duration, traj.lowerBound);
    EXPECT_LT(traj.duration, stops.duration - 0.3);
    EXPECT_NEAR(blendedPathDuration(path, limits), traj.duration, 1e-9);
    std::cout << "[ blend    ] tour: stops " << stops.duration << " s, blended " << traj.duration
              << " s, lower bound " << traj.lowerBound << " s\n";

    // the start and end blends run along the first and last segment
    int blends = 0;
    for (const TrajectoryPiece &p : traj.pieces)
        if (!p.blend)
            EXPECT_LE(distanceToPolyline(0.5 * (p.q0 + p.q1), path), 1e-9);
        else
            ++blends;
    EXPECT_EQ(blends, 4);
}

TEST(CornerBlending, BlendIsTheBezierInsideTheTriangle)
{
    const TrajectoryLimits limits;
    const std::vector<ArmVector> path = blendTour();
    const Trajectory traj = blended(path, acceptAll(), limits);
    std::size_t corner = 1;
    for (const TrajectoryPiece &p : traj.pieces)
    {
        if (!p.blend)
            continue;
        ASSERT_LT(corner + 1, path.size());
        const ArmVector &w = path[corner++];
        EXPECT_LE(distanceFromTriangle(p, w), 1e-9);
        // q0 on the incoming segment, q1 on the outgoing one; mid-blend deviation |dv| tb / 8
        EXPECT_LE(distanceToSegment(p.q0, path[corner - 2], w), 1e-9);
        EXPECT_LE(distanceToSegment(p.q1, w, path[corner]), 1e-9);
        const double tb = p.t1 - p.t0;
        const ArmVector dv = p.acc * tb;
        const ArmVector mid = p.q0 + p.v0 * (0.5 * tb) + 0.125 * tb * tb * p.acc;
        EXPECT_NEAR((mid - w).norm(), dv.norm() * tb / 8.0, 1e-9);
        EXPECT_GT((mid - w).norm(), 1e-4);  // it does cut the corner
        // tb = max_j |dv_j| / a_j: one joint at its acceleration limit
        EXPECT_NEAR(p.acc.cwiseAbs().cwiseQuotient(limits.maxAcceleration).maxCoeff(), 1.0, 1e-9);
    }
    EXPECT_EQ(corner, path.size() - 1);
}

TEST(CornerBlending, OverlappingBlendsSlowTheShortSegments)
{
    const TrajectoryLimits limits;
    const ArmVector ready = arm(0, -0.5, 0, 1.5, 0, 0.5, 0);
    const std::vector<ArmVector> hops{ready, ready + arm(0.05, 0, 0, 0, 0, 0, 0),
                                      ready + arm(0.05, 0.05, 0, 0, 0, 0, 0), ready + arm(0.05, 0.05, 0.05, 0, 0, 0, 0),
                                      ready + arm(-0.5, 0.05, 0.05, 0, 0, 0, 0)};
    const Trajectory traj = blended(hops, acceptAll(), limits);
    expectExactLimitsAndContinuity(traj, limits);
    expectLimitsRespected(traj, limits);
    expectRestAtEnds(traj, hops.front(), hops.back());
    EXPECT_LT(traj.duration, timeParameterize(hops, limits).duration);
    // the same with a reversal (a -> b -> a)
    const ArmVector b = ready + arm(1.0, 0, 0, 0, 0, 0, 0);
    const Trajectory back = blended({ready, b, ready}, acceptAll(), limits);
    expectExactLimitsAndContinuity(back, limits);
    expectRestAtEnds(back, ready, ready);
    EXPECT_LE(back.duration, timeParameterize({ready, b, ready}, limits).duration + 1e-9);
}

TEST(CornerBlending, RejectedBlendFallsBackToAStop)
{
    const TrajectoryLimits limits;
    const std::vector<ArmVector> path = blendTour();
    const Trajectory stops = timeParameterize(path, limits);

    // nothing off the polyline is valid: every corner stops, as without blending
    CornerBlending onPath = acceptAll();
    onPath.isValid = [&](const ArmVector &q) { return distanceToPolyline(q, path) <= 1e-9; };
    const Trajectory none = blended(path, onPath, limits);
    EXPECT_EQ(none.phases.front().blendedCorners, 0);
    EXPECT_EQ(none.phases.front().stoppedCorners, 4);
    EXPECT_NEAR(none.duration, stops.duration, 1e-9);
    expectOnPath(none, path, 1e-9);
    for (std::size_t k = 0; k < stops.points.size(); ++k)
        ASSERT_LE((none.points[k].q - stops.points[k].q).norm(), 1e-9) << k;

    // only near corner 1 (states off the path within 0.3 rad of it) rejected: that corner stops (its segments
    // are long, so a stop is cheaper than shrinking), the others blend
    CornerBlending nearCorner = acceptAll();
    int calls = 0;
    nearCorner.isValid = [&](const ArmVector &q) {
        ++calls;
        return (q - path[1]).norm() > 0.3 || distanceToPolyline(q, path) <= 1e-9;
    };
    const Trajectory one = blended(path, nearCorner, limits);
    EXPECT_GT(calls, 0);
    EXPECT_EQ(one.phases.front().stoppedCorners, 1);
    EXPECT_EQ(one.phases.front().blendedCorners, 3);
    expectExactLimitsAndContinuity(one, limits);
    for (double t = 0.0; t <= one.duration; t += 1e-3)
        ASSERT_TRUE(nearCorner.isValid(one.sample(t))) << "t " << t;
    bool stoppedAtCorner = false;
    for (const TrajectoryPiece &p : one.pieces)
        if ((p.q1 - path[1]).norm() < 1e-12 && (p.v0 + p.acc * (p.t1 - p.t0)).norm() < 1e-12)
            stoppedAtCorner = true;
    EXPECT_TRUE(stoppedAtCorner);
    EXPECT_GT(one.duration, blended(path, acceptAll(), limits).duration);
    EXPECT_LT(one.duration, stops.duration);

    // a tolerance on the deviation from the polyline (half the largest deviation of the full blends): shrunk
    // blends (slower segments) where that is faster than a stop, never a state beyond the tolerance, never
    // slower than stopping at every corner
    const ArmVector ready = arm(0, -0.5, 0, 1.5, 0, 0.5, 0);
    std::vector<ArmVector> zigzag{ready};
    for (int k = 1; k <= 6; ++k)
        zigzag.push_back(zigzag.back() + (k % 2 ? arm(0.06, 0, 0, 0, 0, 0, 0) : arm(0, 0.06, 0, 0, 0, 0, 0)));
    const Trajectory all = blended(zigzag, acceptAll(), limits);
    double deviation = 0.0;
    for (double t = 0.0; t <= all.duration; t += 1e-3)
        deviation = std::max(deviation, distanceToPolyline(all.sample(t), zigzag));
    const double stopped = timeParameterize(zigzag, limits).duration;
    for (int shrinks : {0, 1, 5})
    {
        CornerBlending tolerant = acceptAll();
        tolerant.maxShrinks = shrinks;
        tolerant.isValid = [&](const ArmVector &q) { return distanceToPolyline(q, zigzag) <= 0.5 * deviation; };
        const Trajectory t = blended(zigzag, tolerant, limits);
        expectExactLimitsAndContinuity(t, limits);
        for (double time = 0.0; time <= t.duration; time += 1e-3)
            ASSERT_TRUE(tolerant.isValid(t.sample(time))) << "shrinks " << shrinks << " t " << time;
        EXPECT_EQ(t.phases.front().blendedCorners + t.phases.front().stoppedCorners, 5);
        EXPECT_GE(t.duration, all.duration - 1e-9);
        EXPECT_LE(t.duration, stopped + 1e-9);
        if (shrinks == 0)
        {
            EXPECT_EQ(t.phases.front().stoppedCorners, 5);
        }

        std::cout << "[ blend    ] zigzag 0.06 rad, tolerance " << 0.5 * deviation << " rad, " << shrinks
                  << " shrinks: " << t.duration << " s (" << t.phases.front().blendedCorners << " blended; all blended "
                  << all.duration << " s, all stopped " << stopped << " s)\n";
    }
}

TEST(CornerBlending, DeterministicAndOffByDefault)
{
    const TrajectoryLimits limits;
    const std::vector<ArmVector> path = densify(blendTour(), 0.05);
    const Trajectory a = blended(path, acceptAll(), limits);
    const Trajectory b = blended(path, acceptAll(), limits);
    ASSERT_EQ(a.points.size(), b.points.size());
    for (std::size_t k = 0; k < a.points.size(); ++k)
    {
        ASSERT_EQ(a.points[k].q, b.points[k].q);
        ASSERT_EQ(a.points[k].qd, b.points[k].qd);
    }
    EXPECT_EQ(a.phases.front().blendedCorners, 4);  // the densified points are merged first

    // disabled (the default): the same as the three-argument call, an empty callback is fine
    TrajectoryBuilder plain(limits, 0.01), off(limits, 0.01);
    plain.addArmPath(path, Eigen::VectorXd(), "transfer");
    off.addArmPath(path, Eigen::VectorXd(), "transfer", CornerBlending());
    const Trajectory p = plain.build(), o = off.build();
    EXPECT_EQ(p.duration, o.duration);
    ASSERT_EQ(p.points.size(), o.points.size());
    for (std::size_t k = 0; k < p.points.size(); ++k)
        ASSERT_EQ(p.points[k].q, o.points[k].q);
    EXPECT_NEAR(p.duration, timeParameterize(blendTour(), limits).duration, 1e-9);

    // a single segment has no corner: the rest-to-rest profile
    const Trajectory single = blended({path.front(), path.back()}, acceptAll(), limits);
    EXPECT_NEAR(single.duration, timeParameterize({path.front(), path.back()}, limits).duration, 1e-12);
    EXPECT_NEAR(blendedPathDuration({path.front(), path.back()}, limits), single.duration, 1e-12);
    EXPECT_EQ(blendedPathDuration({path.front()}, limits), 0.0);
}

TEST(CornerBlending, BadInput)
{
    const std::vector<ArmVector> path = blendTour();
    TrajectoryBuilder builder(TrajectoryLimits(), 0.01);
    CornerBlending b = acceptAll();
    for (double value : {0.0, -0.01, kNaN, kInf})
    {
        b.resolution = value;
        EXPECT_ERROR_MATCHES(builder.addArmPath(path, Eigen::VectorXd(), "transfer", b),
                             "phase 'transfer': CornerBlending.resolution: expected a finite check resolution > 0");
    }
    b = acceptAll();
    for (int shrinks : {-1, 21})
    {
        b.maxShrinks = shrinks;
        EXPECT_ERROR_MATCHES(builder.addArmPath(path, Eigen::VectorXd(), "transfer", b),
                             "CornerBlending.maxShrinks: expected 0 .. 20");
    }
    b = acceptAll();
    b.isValid = nullptr;
    EXPECT_ERROR_MATCHES(builder.addArmPath(path, Eigen::VectorXd(), "transfer", b),
                         "CornerBlending.isValid: empty validity callback \\(required when blending is enabled\\)");
    std::vector<ArmVector> bad = path;
    bad[3][1] = kNaN;
    EXPECT_ERROR_MATCHES(builder.addArmPath(bad, Eigen::VectorXd(), "transfer", acceptAll()),
                         "waypoints\\[3\\]\\[1\\]: expected a finite joint value");
    EXPECT_ERROR_MATCHES(blendedPathDuration(bad, TrajectoryLimits()),
                         "blendedPathDuration: waypoints\\[3\\]\\[1\\]: expected a finite joint value");
    TrajectoryLimits badLimits;
    badLimits.maxAcceleration[0] = 0.0;
    EXPECT_ERROR_MATCHES(blendedPathDuration(path, badLimits), "TrajectoryLimits.maxAcceleration\\[0\\]");
    // the failed calls added nothing
    EXPECT_ERROR_MATCHES(builder.build(), "nothing to build");
}
