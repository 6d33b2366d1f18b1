// Tests of the command-line tools' shared code (examples/tools): planner allocation and parameters, the
// execution trajectory (simplified path, preshape, approach, close, lift), link tracks, the Oracle planner, the
// JSON form, the physics check and the shared command-line options.
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "tools/CommonOptions.h"
#include "tools/JsonWriter.h"
#include "tools/Physics.h"
#include "tools/PlanRunner.h"
#include "../test_common.h"

using namespace ompl_grasp;
using namespace ompl_grasp::tools;

namespace
{
    GraspProblem::Config tableConfig(const std::string &scene = "motion_bench_maker/table")
    {
        GraspProblem::Config cfg;
        cfg.robot = ompl_grasp_test::robotUrdf();
        cfg.scene = ompl_grasp_test::sourcePath("scenes/" + scene + ".yaml");
        return cfg;
    }

    PlanOptions tableOptions(const std::string &planner = "BiGraspRRT")
    {
        PlanOptions o;
        o.robot = ompl_grasp_test::robotUrdf();
        o.scene = ompl_grasp_test::sourcePath("scenes/motion_bench_maker/table.yaml");
        o.planner = planner;
        o.timeLimit = 10.0;
        return o;
    }

    /** Solve with BiGraspRRT; the problem keeps the solution. */
    GraspResult solve(GraspProblem &problem)
    {
        auto &ss = problem.simpleSetup();
        ss.setPlanner(std::make_shared<BiGraspRRT>(problem.spaceInformation()));
        EXPECT_TRUE(ss.solve(ompl_grasp_test::iterationBudget(5000)));  // needs < 100: no wall-clock dependence
        return problem.graspResult();
    }

    class Quiet : public ::testing::Test
    {
    protected:
        void SetUp() override
        {
            ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
        }
    };
}  // namespace

using PlannerFactory = Quiet;
/** Seeded: ctest runs each case in its own process, and the planner does not check that a grasp can be
    lifted (on the table scene about 1 grasp in 3 cannot: the elbow meets a box), so unseeded runs would test
    the lift only by chance. Seed 2 plans a liftable grasp. */
class Execution_ : public Quiet
{
protected:
    void SetUp() override
    {
        Quiet::SetUp();
        ompl::RNG::setSeed(2);
    }
};
using PlanRunnerTest = Quiet;

TEST_F(PlannerFactory, EveryNameMakesThatPlanner)
{
    GraspProblem problem(tableConfig());
    for (const std::string &name : plannerNames())
    {
        auto p = makePlanner(name, problem.spaceInformation());
        ASSERT_TRUE(p);
        EXPECT_EQ(p->getName(), name);
        EXPECT_EQ(isGraspPlanner(name), name == "GraspRRT" || name == "BiGraspRRT");
    }
    EXPECT_ERROR_MATCHES(makePlanner("RRTStar", problem.spaceInformation()),
                         "unknown planner 'RRTStar' \\(known: GraspRRT, BiGraspRRT, RRTConnect");
}

TEST_F(PlannerFactory, KeyValueParsing)
{
    EXPECT_EQ(parseKeyValue("range=0.5", "--param"), std::make_pair(std::string("range"), std::string("0.5")));
    EXPECT_EQ(parseKeyValue(" range = 0.5 ", "--param"), std::make_pair(std::string("range"), std::string("0.5")));
    EXPECT_EQ(parseKeyValue("a=b=c", "--param").second, "b=c");
    EXPECT_ERROR_MATCHES(parseKeyValue("range", "--param"), "--param: expected key=value, got 'range'");
    EXPECT_ERROR_MATCHES(parseKeyValue("=1", "--param"), "expected key=value");
    EXPECT_ERROR_MATCHES(parseKeyValue("range=", "--param"), "expected key=value");
}

TEST_F(PlannerFactory, ParametersAreSetOrRejectedWithAMessage)
{
    GraspProblem problem(tableConfig());
    auto p = makePlanner("BiGraspRRT", problem.spaceInformation());
    setPlannerParams(*p, {{"range", "0.75"}, {"scorer", "harada"}, {"new_goal_probability", "0.2"}});
    auto *b = dynamic_cast<BiGraspRRT *>(p.get());
    ASSERT_NE(b, nullptr);
    EXPECT_DOUBLE_EQ(b->getRange(), 0.75);
    EXPECT_EQ(b->getScorer(), "harada");
    EXPECT_DOUBLE_EQ(b->getNewGoalProbability(), 0.2);
    EXPECT_ERROR_MATCHES(setPlannerParams(*p, {{"bogus", "1"}}),
                         "BiGraspRRT: unknown parameter 'bogus' \\(known: .*new_goal_probability.*\\)");
    EXPECT_ERROR_MATCHES(setPlannerParams(*p, {{"range", "abc"}}), "invalid value 'abc' for parameter 'range'");
    EXPECT_ERROR_MATCHES(setPlannerParams(*p, {{"grasp_probability", "2"}}), "grasp_probability");
    EXPECT_ERROR_MATCHES(setPlannerParams(*p, {{"scorer", "best"}}), "scorer");
    auto rrt = makePlanner("RRTConnect", problem.spaceInformation());
    EXPECT_ERROR_MATCHES(setPlannerParams(*rrt, {{"scorer", "lp"}}), "RRTConnect: unknown parameter 'scorer'");
}

TEST_F(PlannerFactory, BadScorerAndTimeLimitAreErrors)
{
    PlanOptions o = tableOptions();
    o.scorer = "best";
    EXPECT_THROW(makeProblemConfig(o), Error);
    o = tableOptions();
    o.timeLimit = 0.0;
    EXPECT_ERROR_MATCHES(runPlan(o), "time limit");
    o.timeLimit = std::nan("");
    EXPECT_ERROR_MATCHES(runPlan(o), "time limit");
    o = tableOptions();
    o.target = "NoSuchObject";
    EXPECT_ERROR_MATCHES(runPlan(o), "unknown object id 'NoSuchObject'");
}

TEST_F(Execution_, TrajectoryPhasesDurationsAndBound)
{
    GraspProblem problem(tableConfig());
    const GraspResult grasp = solve(problem);
    ASSERT_TRUE(grasp.valid) << grasp.reason;
    const Execution ex = computeExecution(problem, grasp);
    ASSERT_TRUE(ex.ok) << ex.reason;
    EXPECT_TRUE(ex.approachVerified);
    EXPECT_TRUE(ex.liftOk) << ex.reason;
    const Trajectory &t = ex.trajectory;

    // phases in order, contiguous, covering the trajectory
    const std::vector<std::string> names{"transfer", "preshape", "approach", "close", "lift"};
    ASSERT_EQ(t.phases.size(), names.size());
    for (std::size_t i = 0; i < names.size(); ++i)
    {
        EXPECT_EQ(t.phases[i].name, names[i]);
        if (i > 0)
        {
            EXPECT_DOUBLE_EQ(t.phases[i].start, t.phases[i - 1].end);
        }
    }
    EXPECT_NEAR(t.phases.back().end, t.duration, 1e-12);

    // path: start ... pre-grasp, grasp; the simplified part stays valid
    ASSERT_GE(ex.path.size(), 3u);
    EXPECT_LE(ex.path.size(), ex.rawStates);
    EXPECT_LT((ex.path.front() - problem.startState()).norm(), 1e-12);
    EXPECT_LT((ex.path[ex.path.size() - 2] - grasp.preGraspState).norm(), 1e-12);
    EXPECT_LT((ex.path.back() - grasp.graspState).norm(), 1e-12);
    auto si = problem.spaceInformation();
    ompl::base::State *a = si->allocState(), *b = si->allocState();
    for (std::size_t i = 0; i + 2 < ex.path.size(); ++i)
    {
        ArmStateSpace::copyFromArm(ex.path[i], a);
        ArmStateSpace::copyFromArm(ex.path[i + 1], b);
        EXPECT_TRUE(si->checkMotion(a, b)) << "segment " << i;
    }
    si->freeState(a);
    si->freeState(b);

    // the velocity-limited lower bound is the sum over segments of max_j |dq_j| / v_j
    const ArmVector &v = problem.robotModel()->armVelocity();
    double bound = 0.0;
    for (std::size_t i = 0; i + 1 < ex.path.size(); ++i)
        bound += (ex.path[i + 1] - ex.path[i]).cwiseAbs().cwiseQuotient(v).maxCoeff();
    EXPECT_NEAR(ex.lowerBound, bound, 1e-9);
    EXPECT_GE(ex.armMotionDuration, ex.lowerBound - 1e-12);
    EXPECT_LE(ex.armMotionDuration, 1.3 * ex.lowerBound);  // issue 6 goal on the bundled table scene
    EXPECT_NEAR(ex.armMotionDuration, (t.phases[0].end - t.phases[0].start) + (t.phases[2].end - t.phases[2].start),
                1e-12);

    // joint velocities within the URDF limits at every sample
    for (const TrajectoryPoint &p : t.points)
        for (int j = 0; j < kArmDof; ++j)
            EXPECT_LE(std::abs(p.qd[j]), v[j] * (1.0 + 1e-9)) << "t = " << p.t << " joint " << j;

    // hand: travel configuration at the start, preshape during the approach, closed at the end
    EXPECT_LT((t.points.front().hand - problem.validityChecker()->handConfiguration()).norm(), 1e-12);
    EXPECT_LT((t.sampleHand(0.5 * (t.phases[2].start + t.phases[2].end)) - grasp.preshape).norm(), 1e-12);
    EXPECT_LT((t.points.back().hand - grasp.handJoints).norm(), 1e-12);
}

TEST_F(Execution_, TransferAndApproachAreCollisionFreeWithTheMovingHand)
{
    GraspProblem problem(tableConfig());
    const GraspResult grasp = solve(problem);
    ASSERT_TRUE(grasp.valid) << grasp.reason;
    const Execution ex = computeExecution(problem, grasp);
    ASSERT_TRUE(ex.ok);
    const Trajectory &t = ex.trajectory;
    CollisionData cd(*problem.collisionScene());
    const double end = t.findPhase("approach")->end;
    for (double time = 0.0; time < end - 0.02; time += 0.003)  // the last mm before contact excluded
    {
        CollisionReport report;
        EXPECT_FALSE(inCollision(*problem.collisionScene(), cd, t.sample(time), t.sampleHand(time), &report))
            << "t = " << time << ": " << report.describe(*problem.collisionScene());
    }
}

TEST_F(Execution_, LiftRaisesTheGraspFrameVertically)
{
    GraspProblem problem(tableConfig());
    const GraspResult grasp = solve(problem);
    ASSERT_TRUE(grasp.valid) << grasp.reason;
    ExecutionOptions opt;
    const Execution ex = computeExecution(problem, grasp, opt);
    ASSERT_TRUE(ex.liftOk) << ex.reason;
    const RobotModel &model = *problem.robotModel();
    RobotData data(model);
    armForwardKinematics(model, data, grasp.graspState);
    const Eigen::Isometry3d X0 = framePose(data, model.graspFrame());
    const TrajectoryPhase *lift = ex.trajectory.findPhase("lift");
    ASSERT_NE(lift, nullptr);
    EXPECT_GT(lift->end, lift->start);
    for (double time = lift->start; time <= lift->end + 1e-9; time += 0.01)
    {
        armForwardKinematics(model, data, ex.trajectory.sample(time));
        const Eigen::Isometry3d &X = framePose(data, model.graspFrame());
        const Eigen::Vector3d d = X.translation() - X0.translation();
        EXPECT_LE(std::hypot(d.x(), d.y()), opt.liftTolerance + 1e-3) << "t = " << time;
        EXPECT_GE(d.z(), -1e-3);
        EXPECT_LE(d.z(), opt.liftHeight + 1e-3);
    }
    armForwardKinematics(model, data, ex.lift.back());
    const Eigen::Isometry3d &X1 = framePose(data, model.graspFrame());
    EXPECT_NEAR(X1.translation().z() - X0.translation().z(), opt.liftHeight, 1e-3);
    EXPECT_LT(Eigen::AngleAxisd(X1.linear() * X0.linear().transpose()).angle(), 1e-2);

    // no lift asked: the phase has no motion
    opt.liftHeight = 0.0;
    const Execution flat = computeExecution(problem, grasp, opt);
    ASSERT_TRUE(flat.ok);
    EXPECT_EQ(flat.lift.size(), 1u);
    EXPECT_DOUBLE_EQ(flat.trajectory.findPhase("lift")->end, flat.trajectory.findPhase("lift")->start);
}

TEST_F(Execution_, InvalidOptionsAndMissingGraspAreReported)
{
    GraspProblem problem(tableConfig());
    GraspResult none;
    none.reason = "nothing planned";
    const Execution ex = computeExecution(problem, none);
    EXPECT_FALSE(ex.ok);
    EXPECT_NE(ex.reason.find("nothing planned"), std::string::npos);
    ExecutionOptions bad;
    bad.liftHeight = -0.1;
    EXPECT_ERROR_MATCHES(computeExecution(problem, none, bad), "liftHeight");
    bad = ExecutionOptions();
    bad.handSpeed = 0.0;
    EXPECT_ERROR_MATCHES(computeExecution(problem, none, bad), "handSpeed");
    bad = ExecutionOptions();
    bad.spreadSpeed = std::nan("");
    EXPECT_ERROR_MATCHES(computeExecution(problem, none, bad), "spreadSpeed");
    bad = ExecutionOptions();
    bad.liftTolerance = -1.0;
    EXPECT_ERROR_MATCHES(computeExecution(problem, none, bad), "liftTolerance");
}

TEST_F(Execution_, WithoutOverlapThePreshapeIsASeparatePhase)
{
    GraspProblem problem(tableConfig());
    const GraspResult grasp = solve(problem);
    ASSERT_TRUE(grasp.valid) << grasp.reason;
    ExecutionOptions opt;
    opt.overlapPreshape = false;
    const Execution ex = computeExecution(problem, grasp, opt);
    ASSERT_TRUE(ex.ok);
    const TrajectoryPhase *pre = ex.trajectory.findPhase("preshape");
    const double travel = (grasp.preshape - problem.validityChecker()->handConfiguration()).cwiseAbs().maxCoeff();
    EXPECT_NEAR(pre->end - pre->start, travel / opt.spreadSpeed, 1e-9);
    // the transfer keeps the travel hand
    EXPECT_LT((ex.trajectory.sampleHand(0.5 * ex.trajectory.findPhase("transfer")->end) -
               problem.validityChecker()->handConfiguration())
                  .norm(),
              1e-12);
}

TEST_F(Execution_, TransferCornersBlendedSafelyOrSwitchedOff)
{
    GraspProblem problem(tableConfig("motion_bench_maker/box"));
    const GraspResult grasp = solve(problem);
    ASSERT_TRUE(grasp.valid) << grasp.reason;
    const Execution blended = computeExecution(problem, grasp);
    ASSERT_TRUE(blended.ok) << blended.reason;
    const TrajectoryPhase *bt = blended.trajectory.findPhase("transfer");
    ASSERT_NE(bt, nullptr);
    // the same polyline with a stop at every corner
    const std::vector<ArmVector> transfer(blended.path.begin(), blended.path.end() - 1);
    TrajectoryLimits limits;
    limits.maxVelocity = problem.robotModel()->armVelocity();
    const Trajectory stops = timeParameterize(transfer, limits);
    const int corners = static_cast<int>(transfer.size()) - 2;
    ASSERT_GE(corners, 1);
    EXPECT_EQ(bt->blendedCorners + bt->stoppedCorners, corners);
    EXPECT_GE(bt->blendedCorners, 1);  // seed 2 on the box: the blends are free
    EXPECT_LT(bt->end - bt->start, stops.duration - 0.05);
    EXPECT_GE(blended.armMotionDuration, blended.lowerBound - 1e-12);
    for (const TrajectoryPiece &p : blended.trajectory.pieces)
        if (p.blend)
        {
            EXPECT_LE(p.t1, bt->end);  // the approach and the lift stay straight
        }

    // limits at every sample, exact ends, and no collision (with the hand the trajectory has) along the transfer:
    // the blends every 2 ms; the straight pieces are the planner's segments, which hold at the planner's own
    // discrete motion check (SpaceInformation::checkMotion at GraspProblem::Config::validityResolution), and
    // may graze an object between its checks (a miss of 0.2 % of a 1.7 rad segment was seen here)
    const Trajectory &t = blended.trajectory;
    const ompl::base::SpaceInformationPtr &si = problem.spaceInformation();
    ompl::base::State *s0 = si->allocState(), *s1 = si->allocState();
    for (const TrajectoryPiece &p : t.pieces)
        if (!p.blend && p.t1 <= bt->end && p.q0 != p.q1)
        {
            ArmStateSpace::copyFromArm(p.q0, s0);
            ArmStateSpace::copyFromArm(p.q1, s1);
            EXPECT_TRUE(si->checkMotion(s0, s1)) << "straight piece at t = " << p.t0;
        }
    si->freeState(s0);
    si->freeState(s1);
    auto inBlend = [&t](double time) {
        for (const TrajectoryPiece &p : t.pieces)
            if (p.blend && p.t0 <= time && time <= p.t1)
                return true;
        return false;
    };
    const ArmVector &v = problem.robotModel()->armVelocity();
    for (const TrajectoryPoint &p : t.points)
        for (int j = 0; j < kArmDof; ++j)
            ASSERT_LE(std::abs(p.qd[j]), v[j] * (1.0 + 1e-9)) << "t = " << p.t << " joint " << j;
    EXPECT_EQ(t.sample(0.0), transfer.front());
    EXPECT_EQ(t.sample(bt->end), transfer.back());
    CollisionData cd(*problem.collisionScene());
    for (double time = 0.0; time <= bt->end; time += 0.002)
    {
        CollisionReport report;
        ASSERT_TRUE(problem.robotModel()->withinArmLimits(t.sample(time))) << "t = " << time;
        if (!inBlend(time))
            continue;
        ASSERT_FALSE(inCollision(*problem.collisionScene(), cd, t.sample(time), t.sampleHand(time), &report))
            << "t = " << time << ": " << report.describe(*problem.collisionScene());
    }

    // switched off: every corner stops, as before blending existed
    ExecutionOptions off;
    off.blendCorners = false;
    const Execution plain = computeExecution(problem, grasp, off);
    ASSERT_TRUE(plain.ok);
    const TrajectoryPhase *pt = plain.trajectory.findPhase("transfer");
    EXPECT_EQ(pt->blendedCorners + pt->stoppedCorners, 0);
    for (const TrajectoryPiece &p : plain.trajectory.pieces)
        EXPECT_FALSE(p.blend);

    // retimed time-optimally (TOPP-RA on the blended curve): every corner blended or stopped, faster than stops
    // at every corner, within the limits, collision-free where it leaves the polyline (its shortcut path can
    // differ from the blended run's: the PathSimplifier draws from OMPL's global RNG)
    ExecutionOptions optimal;
    optimal.timeOptimal = true;
    const Execution fast = computeExecution(problem, grasp, optimal);
    ASSERT_TRUE(fast.ok) << fast.reason;
    const TrajectoryPhase *ft = fast.trajectory.findPhase("transfer");
    ASSERT_NE(ft, nullptr);
    const std::vector<ArmVector> fastTransfer(fast.path.begin(), fast.path.end() - 1);
    const double fastStops = timeParameterize(fastTransfer, limits).duration;
    if (fastTransfer.size() >= 3)
    {
        EXPECT_EQ(ft->blendedCorners + ft->stoppedCorners, static_cast<int>(fastTransfer.size()) - 2);
        EXPECT_LT(ft->end - ft->start, fastStops);
    }
    EXPECT_EQ(fast.trajectory.sample(ft->end), fastTransfer.back());
    for (const TrajectoryPoint &p : fast.trajectory.points)
        for (int j = 0; j < kArmDof; ++j)
            ASSERT_LE(std::abs(p.qd[j]), v[j] * (1.0 + 1e-9)) << "t = " << p.t << " joint " << j;
    for (double time = 0.0; time <= ft->end; time += 0.002)
    {
        CollisionReport report;
        const Trajectory &f = fast.trajectory;
        ASSERT_TRUE(problem.robotModel()->withinArmLimits(f.sample(time))) << "t = " << time;
        bool curved = false;
        for (const TrajectoryPiece &p : f.pieces)
            curved = curved || (p.blend && p.t0 <= time && time <= p.t1);
        if (curved)
        {
            ASSERT_FALSE(inCollision(*problem.collisionScene(), cd, f.sample(time), f.sampleHand(time), &report))
                << "t = " << time << ": " << report.describe(*problem.collisionScene());
        }
    }

    ExecutionOptions bad;
    for (double value : {0.0, -0.01, std::nan("")})
    {
        bad.blendResolution = value;
        EXPECT_ERROR_MATCHES(computeExecution(problem, grasp, bad), "ExecutionOptions.blendResolution");
    }
}

TEST_F(PlanRunnerTest, RunPlanFillsTheRecord)
{
    const PlanRecord r = runPlan(tableOptions());
    ASSERT_TRUE(r.success) << r.reason;
    EXPECT_TRUE(r.reason.empty());
    EXPECT_EQ(r.target, "Can1");
    EXPECT_EQ(r.planner, "BiGraspRRT");
    EXPECT_EQ(r.scorer, "epsilon");
    EXPECT_GT(r.planTime, 0.0);
    EXPECT_LE(r.timeRrt + r.timeApproach + r.timeScoring + r.timeIk, r.planTime + 1e-6);
    EXPECT_TRUE(r.grasp.valid);
    EXPECT_GE(r.grasp.contacts.size(), 3u);
    EXPECT_EQ(r.armJointNames.size(), static_cast<std::size_t>(kArmDof));
    EXPECT_EQ(r.handJointNames.size(), static_cast<std::size_t>(r.grasp.handJoints.size()));
    EXPECT_GT(r.executionDuration, r.armMotionDuration);
    EXPECT_GT(r.executionLowerBound, 0.0);
    EXPECT_FALSE(r.treePoints.empty());
    EXPECT_FALSE(r.objects.empty());
    for (const Contact &c : r.grasp.contacts)
        EXPECT_EQ(contactLinkName(r, c).rfind("bh_", 0), 0u) << contactLinkName(r, c);

    // link tracks: one pose per sample for every robot collision primitive, matching FK at the start
    GraspProblem problem(tableConfig());
    ASSERT_EQ(r.links.size(), problem.collisionScene()->robotGeometries().size());
    RobotData data(*problem.robotModel());
    forwardKinematics(*problem.robotModel(), data, r.trajectory.points.front().q, r.trajectory.points.front().hand);
    for (std::size_t g = 0; g < r.links.size(); ++g)
    {
        ASSERT_EQ(r.links[g].X_WS.size(), r.trajectory.points.size());
        const RobotGeometry &geom = problem.collisionScene()->robotGeometries()[g];
        EXPECT_TRUE(r.links[g].X_WS.front().isApprox(data.X_WL[geom.link] * geom.X_LS, 1e-12));
        EXPECT_EQ(r.links[g].link, problem.robotModel()->links()[geom.link].name);
    }

    const std::string summary = summaryText(r);
    EXPECT_NE(summary.find("success: yes"), std::string::npos);
    EXPECT_NE(summary.find("lower bound"), std::string::npos);
}

TEST_F(PlanRunnerTest, StockPlannerBreakdownComesFromTheGoalRegion)
{
    PlanOptions o = tableOptions("RRTConnect");
    o.scorer = "lp";
    const PlanRecord r = runPlan(o);
    ASSERT_TRUE(r.success) << r.reason;
    EXPECT_EQ(r.scorer, "lp");
    EXPECT_GT(r.graspAttempts, 0);
    EXPECT_GT(r.timeIk, 0.0);
    EXPECT_GT(r.timeScoring, 0.0);
    EXPECT_NEAR(r.timeRrt + r.timeApproach + r.timeScoring + r.timeIk, r.planTime, 1e-6);
}

TEST_F(PlanRunnerTest, UnreachableTargetFailsWithAReason)
{
    PlanOptions o = tableOptions("BiGraspRRT");
    o.basePose = BasePose{-2.5, 0.0, 0.5, 0.0};  // 3 m from the can
    o.timeLimit = 60.0;                           // the goal region gives up long before
    const PlanRecord r = runPlan(o);
    EXPECT_FALSE(r.success);
    EXPECT_NE(r.reason.find("Can1"), std::string::npos) << r.reason;
    EXPECT_NE(r.reason.find("closest IK error"), std::string::npos) << r.reason;
    EXPECT_TRUE(r.trajectory.points.empty());
    EXPECT_NE(summaryText(r).find("success: no"), std::string::npos);
    // the report draws the robot at its start state (one pose per primitive) and no grasps (none was found)
    ASSERT_FALSE(r.links.empty());
    for (const auto &link : r.links)
        EXPECT_EQ(link.X_WS.size(), 1u) << link.link;
    EXPECT_TRUE(r.foundGrasps.empty());
}

TEST_F(PlanRunnerTest, FailedPlanKeepsTheGraspsItFound)
{
    // a failed run whose goal region holds a grasp: the view lists it with the closed hand's primitives
    // one findGrasp() call tries attemptsPerSample candidates only: call it until one is found (as the
    // planners do); the bound keeps a broken region from looping
    PlanOptions o = tableOptions("BiGraspRRT");
    GraspProblem problem(makeProblemConfig(o));
    Grasp g;
    bool found = false;
    for (int call = 0; call < 200 && !found; ++call)
        found = problem.goalRegion()->findGrasp(g);
    ASSERT_TRUE(found);
    problem.goalRegion()->addGrasp(g);
    PlanRecord r;
    fillFailureView(problem, r);
    ASSERT_EQ(r.foundGrasps.size(), problem.goalRegion()->graspCount());
    ASSERT_FALSE(r.foundGrasps.empty());
    EXPECT_LT((r.foundGrasps[0].X_WG.translation() - g.X_WG.translation()).norm(), 1e-9);
    EXPECT_FALSE(r.foundGrasps[0].hand.empty());
    for (const auto &h : r.foundGrasps[0].hand)
        EXPECT_LT(h.first, r.links.size());
    for (const auto &link : r.links)
        EXPECT_EQ(link.X_WS.size(), 1u);
}

TEST_F(PlanRunnerTest, OracleSolvesToTheKnownGrasp)
{
    GraspProblem problem(tableConfig());
    Grasp grasp;
    ASSERT_TRUE(findReachableGrasp(problem, 10.0, grasp));
    EXPECT_EQ(problem.goalRegion()->graspCount(), 0u);
    EXPECT_FALSE(problem.simpleSetup().haveSolutionPath());
    auto &ss = problem.simpleSetup();
    auto oracle = std::make_shared<OraclePlanner>(problem.spaceInformation(), grasp, problem.goalRegion());
    EXPECT_EQ(oracle->getName(), "Oracle");
    setPlannerParams(*oracle, {{"range", "1.5"}});
    ss.setPlanner(oracle);
    ASSERT_EQ(ss.solve(ompl_grasp_test::iterationBudget(5000)), ompl::base::PlannerStatus::EXACT_SOLUTION);
    const auto &path = ss.getSolutionPath();
    EXPECT_LT((ArmStateSpace::toArm(path.getState(path.getStateCount() - 1)) - grasp.q).norm(), 1e-12);
    EXPECT_LT((ArmStateSpace::toArm(path.getState(path.getStateCount() - 2)) - grasp.preGrasp).norm(), 1e-12);
    const GraspResult r = problem.graspResult();
    EXPECT_TRUE(r.valid) << r.reason;
    const Execution ex = computeExecution(problem, r);
    EXPECT_TRUE(ex.ok && ex.approachVerified);
    // clear() and again
    problem.goalRegion()->clear();
    ss.clear();
    EXPECT_EQ(ss.solve(ompl_grasp_test::iterationBudget(5000)), ompl::base::PlannerStatus::EXACT_SOLUTION);
}

TEST_F(PlanRunnerTest, JsonCarriesTheDocumentedFields)
{
    PlanOptions o = tableOptions();
    o.params = {{"range", "2.0"}};
    const PlanRecord r = runPlan(o);
    ASSERT_TRUE(r.success) << r.reason;
    const nlohmann::json j = nlohmann::json::parse(planRecordToJson(r));
    for (const char *key : {"schema", "robot", "scene", "target", "planner", "seed", "params", "success", "reason",
                            "plan_time", "breakdown", "grasp_quality", "scorer", "pre_grasp_state", "grasp_state",
                            "hand_joints", "preshape", "contacts", "path", "execution_duration",
                            "execution_lower_bound", "arm_motion_duration", "phases", "lift", "transfer_timing"})
        EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["transfer_timing"], "blend");
    EXPECT_FALSE(j["phases"][0]["time_optimal"].get<bool>());
    EXPECT_EQ(j["planner"], "BiGraspRRT");
    EXPECT_EQ(j["params"]["range"], "2.0");
    EXPECT_EQ(j["path"].size(), r.path.size());
    EXPECT_EQ(j["path"][0].size(), static_cast<std::size_t>(kArmDof));
    EXPECT_EQ(j["grasp_state"].size(), static_cast<std::size_t>(kArmDof));
    EXPECT_EQ(j["hand_joints"].size(), r.handJointNames.size());
    EXPECT_DOUBLE_EQ(j["hand_joints"][r.handJointNames[1]].get<double>(), r.grasp.handJoints[1]);
    EXPECT_EQ(j["contacts"].size(), r.grasp.contacts.size());
    EXPECT_EQ(j["contacts"][0]["position"].size(), 3u);
    EXPECT_EQ(j["contacts"][0]["normal"].size(), 3u);
    EXPECT_TRUE(j["contacts"][0]["link"].is_string());
    for (const char *key : {"rrt", "approach", "scoring", "ik", "certify"})
        EXPECT_TRUE(j["breakdown"][key].is_number()) << key;
    EXPECT_DOUBLE_EQ(j["execution_duration"].get<double>(), r.executionDuration);
    EXPECT_DOUBLE_EQ(j["plan_time"].get<double>(), r.planTime);

    // failures: grasp fields are null, the reason is there
    PlanRecord failed;
    failed.reason = "no grasp";
    const nlohmann::json f = nlohmann::json::parse(planRecordToJson(failed));
    EXPECT_FALSE(f["success"].get<bool>());
    EXPECT_TRUE(f["grasp_state"].is_null());
    EXPECT_TRUE(f["execution_duration"].is_null());
    EXPECT_EQ(f["reason"], "no grasp");

    EXPECT_ERROR_MATCHES(writeJsonFile(r, "/nonexistent-dir/x.json"), "/nonexistent-dir/x.json: cannot open");
}

// ---- physics check (--validate-physics) and the shared command-line options ----

using PhysicsCheckTest = Quiet;
using CommonOptionsTest = Quiet;

TEST_F(PhysicsCheckTest, SummaryLineAndJsonBlock)
{
    PlanRecord r;
    EXPECT_EQ(physicsSummary(r), "");  // not run
    EXPECT_FALSE(nlohmann::json::parse(planRecordToJson(r)).contains("physics"));
    PhysicsCheck pass;
    pass.pass = pass.lifted = true;
    pass.drift = 0.0041;
    storePhysics(pass, r);
    EXPECT_TRUE(r.physicsRan && r.physicsPass && r.physicsLifted);
    EXPECT_EQ(physicsSummary(r), "physics: pass  drift 0.004 m  lifted yes\n");
    PhysicsCheck fail;
    fail.drift = 0.1;
    fail.reason = "the object never left its support";
    storePhysics(fail, r);
    EXPECT_EQ(physicsSummary(r), "physics: FAIL  drift 0.100 m  lifted no  (the object never left its support)\n");
    const nlohmann::json j = nlohmann::json::parse(planRecordToJson(r))["physics"];
    EXPECT_TRUE(j["pass"].is_boolean() && j["lifted"].is_boolean());
    EXPECT_FALSE(j["pass"].get<bool>());
    EXPECT_DOUBLE_EQ(j["drift_m"].get<double>(), 0.1);
    EXPECT_EQ(j["reason"], "the object never left its support");
}

TEST_F(PhysicsCheckTest, InvalidGraspOrNoMuJoCoIsAnError)
{
    GraspProblem problem(tableConfig());
    GraspResult none;  // valid = false
    none.reason = "no solution";
    if (physicsAvailable())
        EXPECT_ERROR_MATCHES(checkPhysics(problem, none), "no valid grasp to validate \\(no solution\\)");
    else
        EXPECT_ERROR_MATCHES(checkPhysics(problem, none), "built without MuJoCo \\(OMPL_GRASP_WITH_MUJOCO=OFF\\)");
}

TEST_F(PhysicsCheckTest, RunPlanValidatesTheGraspWhenAsked)
{
    PlanOptions o = tableOptions();
    o.scene = ompl_grasp_test::sourcePath("scenes/shape_cylinder.yaml");
    o.validatePhysics = true;
    ompl::RNG::setSeed(1);
    if (!physicsAvailable())
    {
        EXPECT_ERROR_MATCHES(runPlan(o), "built without MuJoCo");
        return;
    }
    const PlanRecord r = runPlan(o);
    ASSERT_TRUE(r.success) << r.reason;
    ASSERT_TRUE(r.physicsRan);
    EXPECT_TRUE(std::isfinite(r.physicsDrift) && r.physicsDrift >= 0.0);
    EXPECT_EQ(r.physicsPass, r.physicsReason.empty()) << r.physicsReason;
    if (r.physicsPass)
    {
        EXPECT_TRUE(r.physicsLifted);
    }
    EXPECT_NE(summaryText(r).find("physics: "), std::string::npos);
    // the check is deterministic: the same grasp gives the same result
    GraspProblem problem(tableConfig("shape_cylinder"));
    const PhysicsCheck again = checkPhysics(problem, r.grasp);
    EXPECT_EQ(again.pass, r.physicsPass);
    EXPECT_DOUBLE_EQ(again.drift, r.physicsDrift);
    // not asked: not run
    o.validatePhysics = false;
    EXPECT_FALSE(runPlan(o).physicsRan);
}

namespace
{
    /** Parse \a args (after the program name) with the common options; returns parseCommandLine()'s code. */
    int parseCommon(std::vector<std::string> args, CommonOptions &values)
    {
        CLI::App app{"test"};
        addCommonOptions(app, values, "key=value", "physics");
        args.insert(args.begin(), "tool");
        std::vector<char *> argv;
        for (std::string &a : args)
            argv.push_back(a.data());
        testing::internal::CaptureStdout();
        testing::internal::CaptureStderr();
        const int code = parseCommandLine(app, static_cast<int>(argv.size()), argv.data());
        testing::internal::GetCapturedStdout();
        testing::internal::GetCapturedStderr();
        return code;
    }
}  // namespace

TEST_F(CommonOptionsTest, ParsesAndAppliesTheSharedOptions)
{
    CommonOptions v;
    ASSERT_EQ(parseCommon({"--robot", "r.urdf", "--scene", "s.yaml", "--target", "Can1", "--time", "2.5", "--seed",
                           "7", "--base", "0.1", "0.2", "0.3", "0.4", "--start", "0", "1", "2", "3", "4", "5", "6",
                           "--param", "range=1", "scorer=lp", "--scorer", "harada"},
                          v),
              -1);
    EXPECT_EQ(v.plan.robot, "r.urdf");
    EXPECT_EQ(v.plan.scene, "s.yaml");
    EXPECT_EQ(v.plan.target, "Can1");
    EXPECT_DOUBLE_EQ(v.plan.timeLimit, 2.5);
    EXPECT_EQ(v.plan.scorer, "harada");
    EXPECT_EQ(v.params, (std::vector<std::string>{"range=1", "scorer=lp"}));
    EXPECT_FALSE(v.validatePhysics);
    EXPECT_FALSE(v.noBlend);
    applyCommonOptions(v);
    EXPECT_TRUE(v.execution.blendCorners);
    EXPECT_EQ(ompl::RNG::getSeed(), 7u);
    ASSERT_TRUE(v.plan.basePose && v.plan.start);
    EXPECT_DOUBLE_EQ(v.plan.basePose->yaw, 0.4);
    EXPECT_DOUBLE_EQ((*v.plan.start)[6], 6.0);
}

TEST_F(CommonOptionsTest, BadCommandLinesAreRejected)
{
    CommonOptions v;
    EXPECT_EQ(parseCommon({"--help"}, v), 0);
    EXPECT_EQ(parseCommon({"--robot", "r.urdf", "--scene", "s.yaml", "--seed", "1"}, v), 2);  // --time missing
    CommonOptions w;
    EXPECT_EQ(parseCommon({"--robot", "r", "--scene", "s", "--time", "1", "--seed", "1", "--base", "0", "0"}, w), 2);
    CommonOptions zero;
    ASSERT_EQ(parseCommon({"--robot", "r", "--scene", "s", "--time", "1", "--seed", "0"}, zero), -1);
    EXPECT_ERROR_MATCHES(applyCommonOptions(zero), "--seed must be >= 1");
    CommonOptions physics;
    ASSERT_EQ(parseCommon({"--robot", "r", "--scene", "s", "--time", "1", "--seed", "1", "--validate-physics"},
                          physics),
              -1);
    EXPECT_TRUE(physics.validatePhysics);
    CommonOptions noBlend;
    ASSERT_EQ(parseCommon({"--robot", "r", "--scene", "s", "--time", "1", "--seed", "1", "--no-blend"}, noBlend), -1);
    EXPECT_TRUE(noBlend.noBlend);
    applyCommonOptions(noBlend);
    EXPECT_FALSE(noBlend.execution.blendCorners);
    EXPECT_FALSE(noBlend.execution.timeOptimal);
    // --timing rest | blend | optimal; --no-blend is rest and conflicts with the others
    const char *timings[3] = {"rest", "blend", "optimal"};
    for (int k = 0; k < 3; ++k)
    {
        CommonOptions t;
        ASSERT_EQ(parseCommon({"--robot", "r", "--scene", "s", "--time", "1", "--seed", "1", "--timing", timings[k]}, t), -1);
        applyCommonOptions(t);
        EXPECT_EQ(t.execution.blendCorners, k > 0) << timings[k];
        EXPECT_EQ(t.execution.timeOptimal, k == 2) << timings[k];
        EXPECT_STREQ(transferTimingName(t.execution.blendCorners, t.execution.timeOptimal), timings[k]);
    }
    CommonOptions badTiming;
    EXPECT_EQ(parseCommon({"--robot", "r", "--scene", "s", "--time", "1", "--seed", "1", "--timing", "fast"}, badTiming), 2);
    CommonOptions conflict;
    ASSERT_EQ(parseCommon({"--robot", "r", "--scene", "s", "--time", "1", "--seed", "1", "--no-blend", "--timing", "optimal"},
                          conflict),
              -1);
    EXPECT_ERROR_MATCHES(applyCommonOptions(conflict), "--no-blend conflicts with --timing optimal");
    if (physicsAvailable())
        EXPECT_NO_THROW(applyCommonOptions(physics));
    else
        EXPECT_ERROR_MATCHES(applyCommonOptions(physics), "built without MuJoCo");
}

TEST_F(Execution_, GraspsOfTheRegionCanBeLifted)
{
    // GraspGoalOptions::liftCheckHeight (0.1 m by default) rejects grasps whose vertical lift is infeasible (on
    // the table scene the elbow could meet a box): every planned grasp then lifts.
    for (unsigned seed = 1; seed <= 6; ++seed)
    {
        GraspProblem problem(tableConfig());
        auto &ss = problem.simpleSetup();
        ss.setPlanner(std::make_shared<BiGraspRRT>(problem.spaceInformation()));
        ASSERT_TRUE(ss.solve(ompl_grasp_test::iterationBudget(5000)));
        const GraspResult grasp = problem.graspResult();
        ASSERT_TRUE(grasp.valid) << grasp.reason;
        const Execution ex = computeExecution(problem, grasp);
        ASSERT_TRUE(ex.ok) << ex.reason;
        EXPECT_TRUE(ex.liftOk) << "run " << seed << ": " << ex.reason;
    }
    // the region counts the grasps it rejected for their lift (on the bookshelf about one in four: the shelf
    // above); without the check there are none
    long rejected[2] = {0, 0};
    for (double height : {0.1, 0.0})
    {
        auto cfg = tableConfig("motion_bench_maker/bookshelf_small");
        cfg.goal.liftCheckHeight = height;
        GraspProblem problem(cfg);
        Grasp g;
        for (int k = 0; k < 40 && problem.goalRegion()->graspCount() < 10; ++k)
            problem.goalRegion()->findGrasp(g);
        rejected[height > 0.0 ? 0 : 1] = problem.goalRegion()->statistics().liftFailed;
    }
    EXPECT_GT(rejected[0], 0);
    EXPECT_EQ(rejected[1], 0);
    auto bad = tableConfig();
    bad.goal.liftCheckHeight = -0.1;
    EXPECT_ERROR_MATCHES(GraspProblem problem(bad), "liftCheckHeight must be finite and >= 0");
    bad.goal.liftCheckHeight = std::nan("");
    EXPECT_ERROR_MATCHES(GraspProblem problem(bad), "liftCheckHeight must be finite and >= 0");
}
