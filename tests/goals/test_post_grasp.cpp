/* The post-grasp motion (goals/PostGraspMotion.h) and the attached object (validity/AttachedObject.h): lift by the
   clearance above, retreat out of a shelf, raise; the held object never driven through a board (issue 20). */
#include <cmath>

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/goals/PostGraspMotion.h"
#include "ompl_grasp/ompl_plugins/GraspProblem.h"
#include "../confined_scenes.h"

using namespace ompl_grasp;

namespace
{
    GraspProblem::Config shelfConfig(double clearance, int maxFailedAttempts = 4000)
    {
        GraspProblem::Config cfg;
        cfg.robot = ompl_grasp_test::robotUrdf();
        cfg.scene = ompl_grasp_test::shelfScene(clearance);
        cfg.goal.maxFailedAttempts = maxFailedAttempts;
        return cfg;
    }

    struct Held
    {
        std::shared_ptr<const CollisionScene> scene;  ///< target ignored
        AttachedObject object;
    };

    Held attachAt(const GraspProblem &problem, const Grasp &g)
    {
        Held h;
        h.scene = problem.collisionScene()->withObjectMode(problem.config().target, ObjectMode::Ignored);
        CollisionData cd(*h.scene);
        h.object = attachObject(*h.scene, cd, h.scene->objectIndex(problem.config().target),
                                static_cast<int>(problem.robotModel()->graspFrame()), g.q, g.handClosed);
        return h;
    }

    bool plan(const GraspProblem &problem, const Held &held, const Grasp &g, PostGraspMotion &m,
              PostGraspOptions o = PostGraspOptions())
    {
        PostGraspContext c;
        c.scene = held.scene.get();
        c.held = &held.object;
        c.reach = &problem.goalRegion()->armReach();
        c.analytic = &problem.goalRegion()->analyticIk();
        CollisionData cd(*held.scene);
        RobotData rd(*problem.robotModel());
        ompl::RNG rng(1);
        return planPostGrasp(c, cd, rd, rng, g.q, g.handClosed, o, m);
    }

    /** Every 1e-3 rad of lift, retreat and raise: robot and held object free (supports after the first 5 mm).
        Returns the held object's world position at the end. */
    Eigen::Vector3d denseCheck(const Held &held, const Grasp &g, const PostGraspMotion &m)
    {
        CollisionData cd(*held.scene);
        std::vector<ArmVector> all = m.lift;
        for (const auto *seg : {&m.retreat, &m.raise})
            for (std::size_t i = 1; i < seg->size(); ++i)
                all.push_back((*seg)[i]);
        double z0 = 0.0;
        Eigen::Vector3d last = Eigen::Vector3d::Zero();
        for (std::size_t i = 0; i + 1 < all.size(); ++i)
        {
            const ArmVector d = all[i + 1] - all[i];
            const int n = std::max(1, static_cast<int>(std::ceil(d.cwiseAbs().maxCoeff() / 1e-3)));
            for (int k = 0; k <= n; ++k)
            {
                const ArmVector q = all[i] + d * (static_cast<double>(k) / n);
                updateRobotGeometry(*held.scene, cd, q, g.handClosed);
                const Eigen::Vector3d p = held.object.geometryPose(0, cd.robot.X_WL[held.object.link]).translation();
                if (i == 0 && k == 0)
                    z0 = p.z();
                CollisionReport report;
                EXPECT_FALSE(inCollisionHolding(*held.scene, cd, held.object, q, g.handClosed, p.z() - z0 >= 0.005,
                                                &report))
                    << "segment " << i << " step " << k << ": " << report.describe(*held.scene);
                last = p;
            }
        }
        return last;
    }
}  // namespace

TEST(PostGraspMotion, OptionsAreValidated)
{
    PostGraspOptions o;
    EXPECT_NO_THROW(o.validate());
    o.minLiftHeight = 0.2;
    EXPECT_ERROR_MATCHES(o.validate(), "PostGraspOptions.minLiftHeight \\(0.2[0-9]*\\) must not exceed liftHeight");
    o = PostGraspOptions();
    o.retreatStep = 0.0;
    EXPECT_ERROR_MATCHES(o.validate(), "PostGraspOptions.retreatStep must be finite and > 0");
    o = PostGraspOptions();
    o.attach.touchDistance = -1.0;
    EXPECT_ERROR_MATCHES(o.validate(), "AttachOptions.touchDistance");
    o = PostGraspOptions();
    o.liftClearance = std::nan("");
    EXPECT_ERROR_MATCHES(o.validate(), "PostGraspOptions.liftClearance");
}

TEST(PostGraspMotion, OpenTableLiftsTheFullHeightWithoutRetreat)
{
    ompl::RNG::setSeed(2);
    GraspProblem problem(ompl_grasp_test::sceneConfig("motion_bench_maker/table"));
    Grasp g;
    bool found = false;
    for (int i = 0; i < 50 && !found; ++i)
        found = problem.goalRegion()->findGrasp(g);
    ASSERT_TRUE(found);
    const Held held = attachAt(problem, g);
    EXPECT_TRUE(held.object.supports.empty());  // this can stands 2 cm above the table top
    PostGraspMotion m;
    ASSERT_TRUE(plan(problem, held, g, m)) << m.reason;
    EXPECT_NEAR(m.liftHeight, 0.1, 1e-9);
    EXPECT_TRUE(m.retreat.empty());
    EXPECT_TRUE(m.raise.empty());
    ASSERT_GE(m.lift.size(), 2u);
    EXPECT_LT((m.lift.front() - g.q).norm(), 1e-12);
    const Eigen::Vector3d end = denseCheck(held, g, m);
    EXPECT_NEAR(end.z(), 0.8 + 0.1, 0.01);  // the can stood at z 0.8
}

TEST(PostGraspMotion, ShelfLiftsByTheClearanceRetreatsAndRaises)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    int planned = 0;
    for (int seed = 1; seed <= 4; ++seed)
    {
        ompl::RNG::setSeed(seed);
        GraspProblem problem(shelfConfig(0.07));
        Grasp g;
        bool found = false;
        for (int i = 0; i < 50 && !found; ++i)
            found = problem.goalRegion()->findGrasp(g);
        ASSERT_TRUE(found) << problem.goalRegion()->failureReason();
        const Held held = attachAt(problem, g);
        ASSERT_EQ(held.object.supports.size(), 1u);  // the can stands on the bottom board
        EXPECT_EQ(held.scene->objects()[held.object.supports[0]].id, "shelf_bottom");
        PostGraspMotion m;
        ASSERT_TRUE(plan(problem, held, g, m)) << m.reason;  // the region accepted it: the same check
        ++planned;
        EXPECT_GE(m.liftHeight, 0.01 - 1e-9);
        EXPECT_LE(m.liftHeight, 0.07);  // never more than the free height under the board
        EXPECT_GT(m.retreatDistance, 0.0);
        EXPECT_LE(m.liftHeight + m.raiseHeight, 0.1 + 1e-9);
        const Eigen::Vector3d end = denseCheck(held, g, m);
        // out of the shelf (front x = 0.4) and 0.1 m above where it stood
        EXPECT_LT(end.x(), 0.4 - 0.03) << "seed " << seed;
        EXPECT_NEAR(end.z(), 1.09 + 0.1, 0.01);
    }
    EXPECT_EQ(planned, 4);
}

TEST(PostGraspMotion, NoClearanceToLiftIsRejectedWithAReason)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(1);
    // 4 mm above the can: with 1 cm kept below the board no lift of at least 1 cm is possible
    GraspProblem problem(shelfConfig(0.004, 300));
    Grasp g;
    EXPECT_FALSE(problem.goalRegion()->findGrasp(g));
    const GraspGoalStatistics s = problem.goalRegion()->statistics();
    EXPECT_GT(s.liftFailed, 0);
    EXPECT_NE(problem.goalRegion()->failureReason().find("no clearance to lift"), std::string::npos)
        << problem.goalRegion()->failureReason();
}

TEST(AttachedObject, CollisionsOfTheHeldObjectAreReportedAsSuch)
{
    ompl::RNG::setSeed(3);
    GraspProblem problem(shelfConfig(0.07));
    Grasp g;
    bool found = false;
    for (int i = 0; i < 50 && !found; ++i)
        found = problem.goalRegion()->findGrasp(g);
    ASSERT_TRUE(found);
    Held held = attachAt(problem, g);
    CollisionData cd(*held.scene);
    updateRobotGeometry(*held.scene, cd, g.q, g.handClosed);
    EXPECT_FALSE(attachedInCollisionPlaced(*held.scene, cd, held.object, false));
    // the same object fixed 0.1 m higher in the link frame meets the top board
    for (auto &X : held.object.X_LS)
        X.translation() += cd.robot.X_WL[held.object.link].linear().transpose() * Eigen::Vector3d(0, 0, 0.1);
    CollisionReport report;
    ASSERT_TRUE(attachedInCollisionPlaced(*held.scene, cd, held.object, true, &report));
    EXPECT_EQ(report.heldObject, held.scene->objectIndex("Can"));
    EXPECT_NE(report.describe(*held.scene).find("held object 'Can' collides with object 'shelf_top'"), std::string::npos)
        << report.describe(*held.scene);
    EXPECT_ERROR_MATCHES(attachObject(*held.scene, cd, 99, 0, g.q, g.handClosed), "attachObject: object index 99");
}

TEST(PostGraspMotion, ARaiseEndsLiftClearanceBelowTheBoardAbove)
{
    // the board's underside exactly liftHeight (0.1 m) above the can's top: a raise to the full height inside the
    // shelf would end touching it, so the motion either ends outside the shelf or 1 cm (liftClearance) below it
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    int planned = 0;
    for (int seed = 1; seed <= 4; ++seed)
    {
        ompl::RNG::setSeed(seed);
        GraspProblem::Config cfg = shelfConfig(0.10);
        cfg.scene = ompl_grasp_test::shelfScene(0.10, 0.6);
        GraspProblem problem(cfg);
        Grasp g;
        bool found = false;
        for (int i = 0; i < 50 && !found; ++i)
            found = problem.goalRegion()->findGrasp(g);
        if (!found)
            continue;
        const Held held = attachAt(problem, g);
        PostGraspMotion m;
        ASSERT_TRUE(plan(problem, held, g, m)) << m.reason;
        ++planned;
        const Eigen::Vector3d end = denseCheck(held, g, m);  // the can's centre
        const double boardUnderside = 1.16 + 0.10, canTop = end.z() + 0.07;
        const bool outside = end.x() < 0.4 - 0.03;
        EXPECT_TRUE(outside || canTop <= boardUnderside - PostGraspOptions().liftClearance + 1e-6)
            << "seed " << seed << ": can at " << end.transpose() << ", its top " << boardUnderside - canTop
            << " m below the board";
    }
    EXPECT_GE(planned, 2);
}
