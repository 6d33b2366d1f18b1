#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/ompl_plugins/TimeOptimal.h"
#include "ompl_grasp/ompl_plugins/TimeParameterization.h"
#include "../test_common.h"
#include "dp_reference.h"

using namespace ompl_grasp;

namespace
{
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

    ArmVector arm(double a, double b, double c, double d, double e, double f, double g)
    {
        ArmVector q;
        q << a, b, c, d, e, f, g;
        return q;
    }

    CornerBlending acceptAll()
    {
        CornerBlending b;
        b.enabled = true;
        b.isValid = [](const ArmVector &) { return true; };
        return b;
    }

    Trajectory build(const std::vector<ArmVector> &path, const CornerBlending &blending)
    {
        TrajectoryBuilder builder{TrajectoryLimits()};
        builder.addArmPath(path, Eigen::VectorXd(), "transfer", blending);
        return builder.build();
    }

    /* Random polylines in a box of the WAM's joint ranges, fixed seed. */
    std::vector<std::vector<ArmVector>> randomPolylines(int count)
    {
        std::mt19937 rng(16);
        std::uniform_real_distribution<double> joint(-1.5, 1.5);
        std::uniform_int_distribution<int> size(3, 6);
        std::vector<std::vector<ArmVector>> out;
        for (int c = 0; c < count; ++c)
        {
            std::vector<ArmVector> path(static_cast<std::size_t>(size(rng)));
            for (ArmVector &q : path)
                for (int j = 0; j < kArmDof; ++j)
                    q[j] = joint(rng);
            out.push_back(path);
        }
        return out;
    }

    /* Exact checks on TOPP-RA's pieces: contiguous, continuous in position and velocity, at rest at both ends,
       velocities (at both ends of each piece: linear in between) and accelerations within the limits; and on
       the path: the pieces at time k t match q(s(t)) of the profile (k the time scale) within curveTolerance. */
    void expectFeasibleOnPath(const PathGeometry &path, const TimeOptimalResult &r, const TrajectoryLimits &limits,
                              const TimeOptimalOptions &options)
    {
        ASSERT_FALSE(r.pieces.empty());
        EXPECT_EQ(r.pieces.front().t0, 0.0);
        EXPECT_EQ(r.pieces.back().t1, r.duration);
        EXPECT_NEAR(r.duration, r.profileDuration * r.timeScale, 1e-12 * r.duration);
        EXPECT_GE(r.timeScale, 1.0);
        EXPECT_LE(r.timeScale, 1.0 + 1e-4);
        EXPECT_EQ(r.pieces.front().v0, ArmVector::Zero());
        ArmVector start, end;
        path.evaluate(0.0, &start, nullptr, nullptr);
        path.evaluate(path.length(), &end, nullptr, nullptr);
        EXPECT_LE((r.pieces.front().q0 - start).cwiseAbs().maxCoeff(), 1e-12);
        EXPECT_LE((r.pieces.back().q1 - end).cwiseAbs().maxCoeff(), 1e-9);
        for (std::size_t i = 0; i < r.pieces.size(); ++i)
        {
            const TrajectoryPiece &p = r.pieces[i];
            const double span = p.t1 - p.t0;
            ASSERT_GT(span, 0.0) << "piece " << i;
            const ArmVector qEnd = p.q0 + p.v0 * span + 0.5 * span * span * p.acc;
            const ArmVector vEnd = p.v0 + p.acc * span;
            EXPECT_LE((qEnd - p.q1).cwiseAbs().maxCoeff(), 1e-9) << "piece " << i;
            for (int j = 0; j < kArmDof; ++j)
            {
                EXPECT_LE(std::abs(p.v0[j]), limits.maxVelocity[j] * (1 + 1e-9)) << "piece " << i << " joint " << j;
                EXPECT_LE(std::abs(vEnd[j]), limits.maxVelocity[j] * (1 + 1e-9)) << "piece " << i << " joint " << j;
                EXPECT_LE(std::abs(p.acc[j]), limits.maxAcceleration[j] * (1 + 1e-9))
                    << "piece " << i << " joint " << j;
            }
            if (i + 1 < r.pieces.size())
            {
                const TrajectoryPiece &n = r.pieces[i + 1];
                EXPECT_NEAR(n.t0, p.t1, 1e-12) << "piece " << i;
                EXPECT_LE((n.q0 - p.q1).cwiseAbs().maxCoeff(), 1e-9) << "piece " << i;
                EXPECT_LE((n.v0 - vEnd).cwiseAbs().maxCoeff(), 1e-6) << "piece " << i;
            }
            else
                EXPECT_LE(vEnd.cwiseAbs().maxCoeff(), 1e-6);
        }

        // on the path: the exact reparameterisation on each grid interval against the pieces
        Trajectory traj;
        traj.pieces = r.pieces;
        traj.duration = r.duration;
        const std::size_t N = r.u.size();
        ASSERT_EQ(r.x.size(), N + 1);
        ASSERT_EQ(r.s.size(), N + 1);
        double t = 0.0, worst = 0.0;
        for (std::size_t i = 0; i < N; ++i)
        {
            const double sd0 = std::sqrt(r.x[i]), sd1 = std::sqrt(r.x[i + 1]);
            const double h = 2.0 * (r.s[i + 1] - r.s[i]) / (sd0 + sd1);
            for (int m = 1; m < 4; ++m)
            {
                const double tau = h * m / 4.0;
                const double sigma = std::min(r.s[i] + sd0 * tau + 0.5 * r.u[i] * tau * tau, r.s[i + 1]);
                ArmVector q;
                path.evaluate(sigma, &q, nullptr, nullptr);
                worst = std::max(worst, (traj.sample(r.timeScale * (t + tau)) - q).cwiseAbs().maxCoeff());
            }
            t += h;
        }
        EXPECT_LE(worst, options.curveTolerance + 1e-9);
        EXPECT_NEAR(t, r.profileDuration, 1e-9 * t);
    }

    struct Case
    {
        const char *name;
        PathGeometry path;
        double blendedDuration;  // 0 for a path that is not a blended one
    };

    std::vector<Case> referenceCases()
    {
        std::vector<Case> cases;
        auto blended = [&cases](const char *name, const std::vector<ArmVector> &waypoints) {
            const Trajectory t = build(waypoints, acceptAll());
            cases.push_back({name, PathGeometry::fromTrajectoryPieces(t.pieces), t.duration});
        };
        const ArmVector a = arm(0, -1.9, 0, 3.0, 0, 0, 0), b = arm(1.2, -0.4, 0.5, 1.6, -0.7, 0.9, 0.3);
        const ArmVector c = arm(0, -0.5, 0, 1.5, 0, 0.5, 0), d = arm(0.9, 0.4, -0.6, 1.1, 0.7, -0.8, 1.4);
        cases.push_back({"straight J1 1.5 rad",
                         PathGeometry::fromWaypoints({ArmVector::Zero(), arm(1.5, 0, 0, 0, 0, 0, 0)}), 0.0});
        cases.push_back({"straight 7 joints", PathGeometry::fromWaypoints({a, b}), 0.0});
        cases.push_back({"polyline, rest at corners",
                         PathGeometry::fromWaypoints({a, b, arm(0.2, 0.1, -0.4, 1.0, 0.3, -0.2, 0.6)}), 0.0});
        // overlapping blends: the blended timing slows the short segments
        blended("short segments, blended",
                {a, c, arm(0.05, -0.45, 0.05, 1.45, 0, 0.5, 0.05), arm(0.1, -0.5, 0.1, 1.5, 0.05, 0.45, 0.1), d});
        blended("multi-corner, blended",
                {a, c, d, arm(-1.2, 0.2, 0.8, 0.9, -1.0, 0.6, -0.4), arm(0.0, -0.2, 0.2, 1.2, 0, 0, 0)});
        // J1 reverses in the blend and decides it (the blended timing stays optimal: q'' sdot^2 <= a there)
        blended("reversal corner, blended",
                {ArmVector::Zero(), arm(1.0, 0.3, 0, 0, 0, 0, 0), arm(0.1, 0.6, 0, 0, 0, 0, 0)});
        for (const std::vector<ArmVector> &random : randomPolylines(4))
            blended("random, blended", random);
        return cases;
    }
}  // namespace

TEST(TimeOptimal, StraightSegmentIsBangCoastBang)
{
    const TrajectoryLimits limits;
    const ArmVector a = ArmVector::Zero(), b = arm(1.5, 0, 0, 0, 0, 0, 0), c = arm(0.05, 0.02, 0, 0, 0, 0, 0);
    for (const ArmVector &end : {b, c})
    {
        const TimeOptimalResult r = computeTimeOptimal(PathGeometry::fromWaypoints({a, end}), limits);
        const double exact = segmentDuration(a, end, limits);
        EXPECT_GE(r.duration, exact * (1 - 1e-12));
        EXPECT_LE(r.duration, exact * 1.002);
        EXPECT_EQ(r.timeScale, 1.0);
        // merged: acceleration, (cruise,) braking and at most two switching intervals
        EXPECT_LE(r.pieces.size(), 5u);
    }
}

TEST(TimeOptimal, WithinFivePercentOfTheDynamicProgrammingOptimum)
{
    const TrajectoryLimits limits;
    for (const Case &c : referenceCases())
    {
        const TimeOptimalResult r = computeTimeOptimal(c.path, limits);
        const double dp = ompl_grasp_test::dynamicProgrammingOptimum(c.path, limits, 150, 1500);
        std::cout.precision(9);
        std::cout << "[ TOPP-RA  ] " << c.name << ": TOPP-RA " << r.duration << " s, DP reference " << dp
                  << " s, ratio " << r.duration / dp;
        if (c.blendedDuration > 0.0)
            std::cout << ", blended timing " << c.blendedDuration << " s (TOPP-RA / blended "
                      << r.duration / c.blendedDuration << ")";
        std::cout << "\n";
        EXPECT_LE(r.duration, 1.05 * dp) << c.name;
        EXPECT_GE(r.duration, 0.999 * dp) << c.name;
        if (c.blendedDuration > 0.0)
        {
            // the blended timing is one feasible timing of the same curve
            EXPECT_LE(r.duration, c.blendedDuration * 1.001) << c.name;
        }
    }
}

TEST(TimeOptimal, RespectsLimitsAndStaysOnThePath)
{
    const TrajectoryLimits limits;
    TimeOptimalOptions options;
    for (const Case &c : referenceCases())
    {
        SCOPED_TRACE(c.name);
        const TimeOptimalResult r = computeTimeOptimal(c.path, limits, options);
        expectFeasibleOnPath(c.path, r, limits, options);
    }
    // a coarse grid and a tight tolerance: the curve pieces subdivide
    options.gridSize = 50;
    options.curveTolerance = 1e-9;
    const Case c = referenceCases()[3];
    const TimeOptimalResult r = computeTimeOptimal(c.path, limits, options);
    expectFeasibleOnPath(c.path, r, limits, options);
    // other limits (conservative velocities, halved accelerations)
    TrajectoryLimits slow;
    slow.maxVelocity = wamConservativeVelocity();
    slow.maxAcceleration = 0.5 * wamDefaultAcceleration();
    expectFeasibleOnPath(c.path, computeTimeOptimal(c.path, slow), slow, TimeOptimalOptions());
}

TEST(TimeOptimal, RestAtRealCornersOnly)
{
    const TrajectoryLimits limits;
    const ArmVector a = ArmVector::Zero(), b = arm(0.5, 0.5, 0, 0, 0, 0, 0), c = arm(1.0, 1.0, 0, 0, 0, 0, 0);
    // collinear: one rest-to-rest motion; a corner: a stop, the sum of two segments
    const PathGeometry collinear = PathGeometry::fromWaypoints({a, b, c});
    EXPECT_FALSE(collinear.restBefore(1));
    EXPECT_NEAR(computeTimeOptimal(collinear, limits).duration, segmentDuration(a, c, limits),
                2e-3 * segmentDuration(a, c, limits));
    const ArmVector d = arm(0.5, 1.0, 0.3, 0, 0, 0, 0);
    const PathGeometry corner = PathGeometry::fromWaypoints({a, b, d});
    EXPECT_TRUE(corner.restBefore(1));
    const TimeOptimalResult r = computeTimeOptimal(corner, limits);
    const double restToRest = segmentDuration(a, b, limits) + segmentDuration(b, d, limits);
    EXPECT_GE(r.duration, restToRest * (1 - 1e-12));
    EXPECT_LE(r.duration, restToRest * 1.002);
    bool stoppedAtCorner = false;
    for (std::size_t i = 0; i + 1 < r.s.size(); ++i)
        if (std::abs(r.s[i] - corner.pieceStart(1)) < 1e-12)
            stoppedAtCorner = r.x[i] == 0.0;
    EXPECT_TRUE(stoppedAtCorner);
}

TEST(TimeOptimal, SameInputSameOutput)
{
    const Case c = referenceCases()[4];
    const TimeOptimalResult a = computeTimeOptimal(c.path, TrajectoryLimits());
    const TimeOptimalResult b = computeTimeOptimal(c.path, TrajectoryLimits());
    ASSERT_EQ(a.pieces.size(), b.pieces.size());
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.u, b.u);
    EXPECT_EQ(a.duration, b.duration);
    for (std::size_t i = 0; i < a.pieces.size(); ++i)
    {
        EXPECT_EQ(a.pieces[i].t1, b.pieces[i].t1);
        EXPECT_EQ(a.pieces[i].q1, b.pieces[i].q1);
        EXPECT_EQ(a.pieces[i].acc, b.pieces[i].acc);
    }
}

TEST(TimeOptimal, BadInput)
{
    const ArmVector a = ArmVector::Zero(), b = arm(0.5, 0.5, 0, 0, 0, 0, 0);
    EXPECT_ERROR_MATCHES(PathGeometry::fromWaypoints({a, arm(0, 0, 0, kNaN, 0, 0, 0)}),
                         "PathGeometry::fromWaypoints: waypoints\\[1\\]\\[3\\]: expected a finite value, got nan");
    EXPECT_ERROR_MATCHES(PathGeometry::fromWaypoints({a}), "expected at least 2 distinct waypoints");
    EXPECT_ERROR_MATCHES(PathGeometry::fromWaypoints({a, a}), "expected at least 2 distinct waypoints");
    EXPECT_ERROR_MATCHES(PathGeometry(std::vector<PathGeometry::Piece>()), "PathGeometry: pieces: empty path");
    PathGeometry::Piece p;
    p.tangent = b;
    p.length = 1.0;
    PathGeometry::Piece gap = p;
    gap.start = b + arm(0, 0, 0.1, 0, 0, 0, 0);
    EXPECT_ERROR_MATCHES(PathGeometry({p, gap}),
                         "PathGeometry: pieces\\[1\\].start: 0.1.* rad from the end of pieces\\[0\\]");
    PathGeometry::Piece still = p;
    still.tangent.setZero();
    EXPECT_ERROR_MATCHES(PathGeometry({still}), "pieces\\[0\\]: zero tangent and curvature");
    PathGeometry::Piece shortPiece = p;
    shortPiece.length = 0.0;
    EXPECT_ERROR_MATCHES(PathGeometry({shortPiece}), "pieces\\[0\\].length: expected a finite value > 0, got 0");
    EXPECT_ERROR_MATCHES(PathGeometry::fromTrajectoryPieces({}), "no piece moves the arm");

    const PathGeometry path = PathGeometry::fromWaypoints({a, b});
    TrajectoryLimits limits;
    limits.maxVelocity[2] = 0.0;
    EXPECT_ERROR_MATCHES(computeTimeOptimal(path, limits),
                         "TrajectoryLimits.maxVelocity\\[2\\]: expected a finite value > 0");
    limits = TrajectoryLimits();
    limits.maxAcceleration[5] = -1.0;
    EXPECT_ERROR_MATCHES(computeTimeOptimal(path, limits),
                         "TrajectoryLimits.maxAcceleration\\[5\\]: expected a finite value > 0");
    limits = TrajectoryLimits();
    limits.maxVelocity[0] = kNaN;
    EXPECT_ERROR_MATCHES(computeTimeOptimal(path, limits), "TrajectoryLimits.maxVelocity\\[0\\]");
    TimeOptimalOptions options;
    options.gridSize = 1;
    EXPECT_ERROR_MATCHES(computeTimeOptimal(path, TrajectoryLimits(), options),
                         "TimeOptimalOptions.gridSize: expected >= 2 grid points, got 1");
    options = TimeOptimalOptions();
    options.curveTolerance = 0.0;
    EXPECT_ERROR_MATCHES(computeTimeOptimal(path, TrajectoryLimits(), options),
                         "TimeOptimalOptions.curveTolerance: expected a finite value > 0");
    EXPECT_ERROR_MATCHES(computeTimeOptimal(PathGeometry(), TrajectoryLimits()),
                         "computeTimeOptimal: path: empty path");

    // the builder's option
    CornerBlending blending = acceptAll();
    blending.enabled = false;
    blending.timeOptimal = true;
    EXPECT_ERROR_MATCHES(build({a, b, arm(0.5, 1.0, 0, 0, 0, 0, 0)}, blending),
                         "CornerBlending.timeOptimal: requires enabled");
    blending = acceptAll();
    blending.timeOptimal = true;
    blending.gridSize = 1;
    EXPECT_ERROR_MATCHES(build({a, b, arm(0.5, 1.0, 0, 0, 0, 0, 0)}, blending),
                         "phase 'transfer': CornerBlending.gridSize: expected >= 2 grid points, got 1");
}

/* TrajectoryBuilder with CornerBlending::timeOptimal: the blended curve (with the callback's stops) retimed,
   faster, within the limits, on that curve. */
TEST(TimeOptimal, BuilderRetimesTheFinalBlendedCurve)
{
    // short segments (their blends overlap: the blended timing slows them) and a corner whose blend is rejected
    const std::vector<ArmVector> tour = {arm(0, -1.9, 0, 3.0, 0, 0, 0),
                                         arm(0, -0.5, 0, 1.5, 0, 0.5, 0),
                                         arm(0.05, -0.45, 0.05, 1.45, 0, 0.5, 0.05),
                                         arm(0.1, -0.5, 0.1, 1.5, 0.05, 0.45, 0.1),
                                         arm(0.9, 0.4, -0.6, 1.1, 0.7, -0.8, 1.4),
                                         arm(-1.2, 0.2, 0.8, 0.9, -1.0, 0.6, -0.4)};
    CornerBlending blending = acceptAll();
    const ArmVector rejected = tour[4];
    blending.isValid = [rejected](const ArmVector &q) { return (q - rejected).norm() > 0.8; };
    const Trajectory plain = build(tour, blending);
    blending.timeOptimal = true;
    const Trajectory fast = build(tour, blending);
    const TrajectoryPhase &pp = plain.phases.front(), &fp = fast.phases.front();
    EXPECT_EQ(pp.blendedCorners, fp.blendedCorners);
    EXPECT_EQ(pp.stoppedCorners, fp.stoppedCorners);
    EXPECT_GE(fp.stoppedCorners, 1);
    EXPECT_TRUE(fp.timeOptimal);
    EXPECT_FALSE(pp.timeOptimal);
    EXPECT_LT(fast.duration, plain.duration);
    EXPECT_EQ(fast.points.front().q, tour.front());
    EXPECT_LE((fast.points.back().q - tour.back()).cwiseAbs().maxCoeff(), 1e-9);
    std::cout << "[ TOPP-RA  ] builder, one stop: blended " << plain.duration << " s, time-optimal " << fast.duration
              << " s\n";

    // every retimed sample lies on the blended trajectory's curve (dense chords of it, 0.5 ms apart)
    std::vector<ArmVector> dense;
    for (double t = 0.0; t < plain.duration; t += 5e-4)
        dense.push_back(plain.sample(t));
    dense.push_back(plain.sample(plain.duration));
    double worst = 0.0;
    for (double t = 0.0; t <= fast.duration; t += 0.01)
    {
        const ArmVector q = fast.sample(t);
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k + 1 < dense.size(); ++k)
        {
            const ArmVector d = dense[k + 1] - dense[k];
            const double l2 = d.squaredNorm();
            const double a = l2 > 0.0 ? std::min(1.0, std::max(0.0, (q - dense[k]).dot(d) / l2)) : 0.0;
            best = std::min(best, (q - dense[k] - a * d).norm());
        }
        worst = std::max(worst, best);
    }
    EXPECT_LE(worst, 2e-6);
    // limits on the samples
    for (const TrajectoryPoint &p : fast.points)
        for (int j = 0; j < kArmDof; ++j)
            EXPECT_LE(std::abs(p.qd[j]), TrajectoryLimits().maxVelocity[j] * (1 + 1e-9));
}

/* A corner whose blend passes the validity check only when shrunk twice (it may deviate from the polyline by a
   third of the full blend's deviation): the blended timing stops there rather than slowing both segments 2.25x;
   retimed, the shrunk blend costs only a local slow-down, so the time-optimal transfer takes it. */
TEST(TimeOptimal, ShrunkBlendRetimedInsteadOfAStop)
{
    const ArmVector a = ArmVector::Zero(), b = arm(1.2, 0.6, 0, 0, 0, 0, 0), c = arm(0.4, 1.4, 0.5, 0, 0, 0, 0);
    auto distanceToPolyline = [&](const ArmVector &q) {
        double best = std::numeric_limits<double>::infinity();
        for (const auto &seg : {std::make_pair(a, b), std::make_pair(b, c)})
        {
            const ArmVector d = seg.second - seg.first;
            const double s = std::min(1.0, std::max(0.0, (q - seg.first).dot(d) / d.squaredNorm()));
            best = std::min(best, (q - seg.first - s * d).norm());
        }
        return best;
    };
    // the full blend's deviation, from an unchecked blended build
    const Trajectory free = build({a, b, c}, acceptAll());
    double deviation = 0.0;
    for (double t = 0.0; t <= free.duration; t += 1e-3)
        deviation = std::max(deviation, distanceToPolyline(free.sample(t)));
    ASSERT_GT(deviation, 0.01);
    CornerBlending blending = acceptAll();
    blending.isValid = [&](const ArmVector &q) { return distanceToPolyline(q) <= deviation / 3.0; };
    const Trajectory plain = build({a, b, c}, blending);
    blending.timeOptimal = true;
    const Trajectory fast = build({a, b, c}, blending);
    std::cout << "[ TOPP-RA  ] corner blend valid after 2 shrinks: blended " << plain.duration << " s ("
              << plain.phases[0].stoppedCorners << " stopped), time-optimal " << fast.duration << " s ("
              << fast.phases[0].stoppedCorners << " stopped), free blend " << free.duration << " s\n";
    EXPECT_EQ(fast.phases[0].blendedCorners, 1);
    EXPECT_TRUE(fast.phases[0].timeOptimal);
    EXPECT_LT(fast.duration, plain.duration);
    // the retimed curve stays within the accepted deviation
    for (double t = 0.0; t <= fast.duration; t += 1e-3)
        ASSERT_LE(distanceToPolyline(fast.sample(t)), deviation / 3.0 + 1e-6) << "t " << t;
}
