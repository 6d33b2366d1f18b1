/* --certify: the returned trajectory proven collision-free (certifyTrajectory, issue 18). */
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <ompl/util/Console.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/ompl_plugins/TrajectoryCertification.h"
#include "tools/JsonWriter.h"
#include "tools/PlanRunner.h"
#include "ompl_grasp/validity/AttachedObject.h"
#include "../confined_scenes.h"

using namespace ompl_grasp;
using namespace ompl_grasp::tools;

namespace
{
    PlanOptions tableOptions()
    {
        PlanOptions o;
        o.robot = ompl_grasp_test::robotUrdf();
        o.scene = ompl_grasp_test::sourcePath("scenes/motion_bench_maker/table.yaml");
        o.planner = "BiGraspRRT";
        o.timeLimit = 30.0;  // a cap only: the table needs a few ms
        return o;
    }
}  // namespace

TEST(CertifyExecution, ModesParseAndBadOnesAreErrors)
{
    EXPECT_EQ(parseCertifyMode("off"), CertifyMode::Off);
    EXPECT_EQ(parseCertifyMode("final"), CertifyMode::Final);
    EXPECT_EQ(parseCertifyMode("all"), CertifyMode::All);
    EXPECT_STREQ(certifyModeName(CertifyMode::All), "all");
    EXPECT_ERROR_MATCHES(parseCertifyMode("yes"), "--certify: expected off, final or all, got 'yes'");
    TrajectoryCertifyOptions o;
    o.resolution = 0.0;
    EXPECT_ERROR_MATCHES(o.validate(), "TrajectoryCertifyOptions.resolution");
    o = TrajectoryCertifyOptions{};
    o.maxSamplingMargin = -1e-3;
    EXPECT_ERROR_MATCHES(o.validate(), "TrajectoryCertifyOptions.maxSamplingMargin");
    o = TrajectoryCertifyOptions{};
    o.minChord = 2.0 * o.resolution;
    EXPECT_ERROR_MATCHES(o.validate(), "TrajectoryCertifyOptions.minChord");
}

TEST(CertifyExecution, TablePlanIsCertifiedAndSaysSo)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    for (CertifyMode mode : {CertifyMode::Final, CertifyMode::All})
    {
        ompl::RNG::setSeed(2);
        ExecutionOptions e;
        e.certify = mode;
        const PlanRecord r = runPlan(tableOptions(), e);
        ASSERT_TRUE(r.success) << r.reason;
        EXPECT_TRUE(r.certified) << r.certifyNote;
        EXPECT_GT(r.certifyTime, 0.0);
        EXPECT_EQ(r.certifyMode, certifyModeName(mode));
        EXPECT_NE(summaryText(r).find("certified: yes"), std::string::npos);
        const nlohmann::json j = nlohmann::json::parse(planRecordToJson(r));
        EXPECT_TRUE(j.at("certified").get<bool>());
        EXPECT_GT(j.at("certify_time").get<double>(), 0.0);
    }
    ompl::RNG::setSeed(2);
    ExecutionOptions off;
    off.certify = CertifyMode::Off;
    const PlanRecord r = runPlan(tableOptions(), off);
    ASSERT_TRUE(r.success);
    EXPECT_FALSE(r.certified);
    EXPECT_EQ(summaryText(r).find("certified:"), std::string::npos);
}

TEST(CertifyExecution, AThinPlateOnTheTransferIsFound)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(2);
    ExecutionOptions e;
    e.certify = CertifyMode::Off;
    const PlanOptions o = tableOptions();
    GraspProblem problem(makeProblemConfig(o));
    problem.simpleSetup().setPlanner(makePlanner("BiGraspRRT", problem.spaceInformation()));
    ASSERT_TRUE(problem.simpleSetup().solve(30.0));
    const GraspResult g = problem.graspResult();
    const Execution ex = computeExecution(problem, g, e);
    ASSERT_TRUE(ex.ok);
    const TrajectoryPhase *transfer = ex.trajectory.findPhase("transfer");
    ASSERT_NE(transfer, nullptr);
    // a 1 mm plate through the wrist at the middle of the transfer, in a copy of the scene
    const RobotModel &model = *problem.robotModel();
    RobotData rd(model);
    armForwardKinematics(model, rd, ex.trajectory.sample(0.5 * (transfer->start + transfer->end)));
    const Eigen::Vector3d p = framePose(rd, model.graspFrame()).translation();
    std::string text = ompl_grasp_test::readFile(o.scene);
    std::ostringstream plate;
    plate << "    - header: {frame_id: base_link}\n      id: plate\n      primitives:\n        - type: box\n"
          << "          dimensions: [0.3, 0.3, 0.001]\n      primitive_poses:\n        - position: [" << p.x() << ", "
          << p.y() << ", " << p.z() << "]\n          orientation: [0, 0, 0, 1]\n";
    text.insert(text.find("\nompl_grasp:") + 1, plate.str());
    PlanOptions o2 = o;
    o2.scene = ompl_grasp_test::writeTemp("table_with_plate.yaml", text);
    GraspProblem withPlate(makeProblemConfig(o2));
    const TrajectoryCertificate c = certifyTrajectory(withPlate, g, ex.trajectory);
    EXPECT_FALSE(c.certified);
    EXPECT_EQ(c.phase, "transfer");
    EXPECT_NE(c.reason.find("plate"), std::string::npos) << c.reason;
    // the unchanged scene certifies the same trajectory
    EXPECT_TRUE(certifyTrajectory(problem, g, ex.trajectory).certified);
}

TEST(CertifyExecution, ALiftChordThatLeavesTheSupportIsCertified)
{
    // the bookshelf's lifts are single straight pieces: with long chords (1 s, 1 cm sampling bound) the lift's first
    // chord starts with the can on its board and ends above the release height; it is split at the crossing
    // (supports skipped below it), not rejected for the can touching the board at its start
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(3);
    ExecutionOptions e;
    e.certify = CertifyMode::Off;
    PlanOptions o = tableOptions();
    o.scene = ompl_grasp_test::sourcePath("scenes/motion_bench_maker/bookshelf_small.yaml");
    GraspProblem problem(makeProblemConfig(o));
    TrajectoryCertifyOptions longChords;
    longChords.resolution = 1.0;
    longChords.maxSamplingMargin = 0.01;
    int lifts = 0, certified = 0;
    for (int run = 0; run < 6; ++run)
    {
        problem.simpleSetup().clear();
        problem.simpleSetup().setPlanner(makePlanner("BiGraspRRT", problem.spaceInformation()));
        ASSERT_TRUE(problem.simpleSetup().solve(30.0));
        const GraspResult g = problem.graspResult();
        const Execution ex = computeExecution(problem, g, e);
        ASSERT_TRUE(ex.ok);
        if (ex.trajectory.findPhase("lift") == nullptr || !certifyTrajectory(problem, g, ex.trajectory).certified)
            continue;  // only trajectories the default chords certify
        ++lifts;
        // the long chords may fail to prove a transfer that passes close to an obstacle (conservative, "min step
        // reached"); what is checked is that the lift never fails
        const TrajectoryCertificate c = certifyTrajectory(problem, g, ex.trajectory, longChords);
        EXPECT_TRUE(c.certified || c.reason.find("lift") == std::string::npos) << "run " << run << ": " << c.reason;
        certified += c.certified ? 1 : 0;
    }
    EXPECT_GE(lifts, 3);
    EXPECT_GE(certified, 2);
}

TEST(CertifyExecution, ShelfPickNeverDrivesTheHeldCanThroughABoard)
{
    // 7 cm above the can: every trajectory sample after the close, with the can attached, is free of the boards
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(4);
    PlanOptions o = tableOptions();
    o.scene = ompl_grasp_test::shelfScene(0.07);
    for (int run = 0; run < 3; ++run)
    {
        const PlanRecord r = runPlan(o);
        ASSERT_TRUE(r.success) << r.reason;
        EXPECT_TRUE(r.certified) << r.certifyNote;
        ASSERT_NE(r.trajectory.findPhase("retreat"), nullptr);
        GraspProblem problem(makeProblemConfig(o));
        const auto held = problem.collisionScene()->withObjectMode("Can", ObjectMode::Ignored);
        CollisionData cd(*held);
        const AttachedObject can = attachObject(*held, cd, held->objectIndex("Can"),
                                                static_cast<int>(problem.robotModel()->graspFrame()),
                                                r.grasp.graspState, r.grasp.handJoints);
        const double z0 = can.geometryPose(0, can.X_WL).translation().z();
        double zEnd = z0, xEnd = 0.0;
        int checked = 0;
        for (const char *name : {"lift", "retreat", "raise"})
        {
            const TrajectoryPhase *phase = r.trajectory.findPhase(name);
            if (phase == nullptr)
                continue;
            for (const TrajectoryPoint &pt : r.trajectory.points)
            {
                if (pt.t < phase->start || pt.t > phase->end)
                    continue;
                updateRobotGeometry(*held, cd, pt.q, pt.hand);
                const Eigen::Vector3d p = can.geometryPose(0, cd.robot.X_WL[can.link]).translation();
                CollisionReport report;
                EXPECT_FALSE(inCollisionHolding(*held, cd, can, pt.q, pt.hand, p.z() - z0 >= 0.005, &report))
                    << name << " at t = " << pt.t << ": " << report.describe(*held);
                zEnd = p.z();
                xEnd = p.x();
                ++checked;
            }
        }
        EXPECT_GT(checked, 10);
        EXPECT_LT(xEnd, 0.4 - 0.03);     // out of the shelf (its front at x = 0.4)
        EXPECT_NEAR(zEnd, z0 + 0.1, 0.01);  // and raised 0.1 m
    }
}
