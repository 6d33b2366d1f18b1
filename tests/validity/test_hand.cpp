#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/goals/Primitive.h"
#include "ompl_grasp/validity/BarrettHand.h"
#include "ompl_grasp/validity/GraspValidityChecker.h"
#include "ompl_grasp/validity/HandModel.h"
#include "../test_common.h"

using namespace ompl_grasp;

namespace
{
    /** A robot at a fixed arm state with one object placed in the hand's grasp frame G. */
    struct HandFixture
    {
        RobotModelPtr model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
        ArmVector q;
        Eigen::Isometry3d X_WG;
        HandFixture()
        {
            q << 0.2, 0.6, 0.1, 1.6, 0.3, 0.6, 0.4;
            RobotData data(*model);
            forwardKinematics(*model, data, q, model->openHand());
            X_WG = data.X_WL[model->graspFrame()];
        }
        SceneObject object(const std::string &id, const ShapeSpec &shape, const Eigen::Isometry3d &X_GS) const
        {
            SceneObject o;
            o.id = id;
            ScenePrimitive p;
            p.shape = shape;
            p.X_WS = X_WG * X_GS;
            o.primitives.push_back(p);
            return o;
        }
        /** Cylinder axis along G's y axis (side grasp), centred at G + offset along the approach. */
        Eigen::Isometry3d sideCylinderPose(double alongApproach = 0.0) const
        {
            Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
            X.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
            X.translation() << 0, 0, alongApproach;
            return X;
        }
    };
}  // namespace

TEST(BarrettHand, ClosesOnCylinderWithForceClosure)
{
    HandFixture f;
    auto scene = std::make_shared<CollisionScene>(
        f.model, std::vector<SceneObject>{f.object("can", {ShapeType::Cylinder, {0.12, 0.03}}, f.sideCylinderPose())});
    BarrettHand hand(scene, 0);
    HandCloseData data(*scene);
    HandCloseResult res;
    HandCloseOptions opt;
    ASSERT_TRUE(hand.close(f.q, 0.0, opt, data, res)) << res.reason;
    EXPECT_FALSE(res.obstacleHit);
    EXPECT_GE(res.contacts.size(), 3u);
    const Eigen::Vector3d axis = f.X_WG.linear().col(1);
    const Eigen::Vector3d c = f.X_WG.translation();
    for (const Contact &ct : res.contacts)
    {
        // on the cylinder surface, normal pointing into it (toward the axis)
        const Eigen::Vector3d r = (ct.position - c) - axis * axis.dot(ct.position - c);
        EXPECT_NEAR(r.norm(), 0.03, 2e-3);
        EXPECT_GT(ct.normal.dot(-r.normalized()), 0.9);
        EXPECT_TRUE(hand.isHandLink(ct.link));
    }
    ForceClosureOptions fo;
    fo.center = c;
    fo.torqueScale = std::hypot(0.06, 0.03);
    const Eigen::MatrixXd J = hand.contactJacobian(res.contacts, fo.model, data);
    EXPECT_EQ(J.rows(), 4 * static_cast<int>(res.contacts.size()));
    fo.handJacobian = &J;
    const ForceClosureResult fc = checkForceClosure(res.contacts, fo);
    EXPECT_EQ(fc.rankG, 6);
    EXPECT_TRUE(fc.frictionalFormClosure) << "LP2 " << fc.formClosureMargin;
    // Six soft contacts, three finger motors: dim N(G) = 18 > n_q = 3, so internal forces the motors cannot
    // control exist (the seed's LP3 finds a compressive one): the strict Prattichizzo-Trinkle force closure
    // fails for this underactuated hand, as expected; GraspValidityChecker reports it but does not require it
    // by default (GraspValidityOptions::requireInternalForceControl).
    EXPECT_GT(fc.internalForceMargin, 0.0);
    EXPECT_FALSE(fc.forceClosure);
    GraspValidityOptions report;
    report.useHandJacobian = true;  // LP3 reported, not required
    GraspValidityChecker checker(scene, "can", createGraspScorer("epsilon"), c, fo.torqueScale, report);
    GraspEvaluation ev;
    EXPECT_TRUE(checker.evaluate(f.q, 0.0, ev)) << ev.reason;
    EXPECT_GT(ev.internalForceMargin, 0.0);
    GraspValidityOptions strict;
    strict.requireInternalForceControl = true;
    GraspValidityChecker strictChecker(scene, "can", createGraspScorer("epsilon"), c, fo.torqueScale, strict);
    EXPECT_FALSE(strictChecker.evaluate(f.q, 0.0, ev));
    EXPECT_NE(ev.reason.find("LP3"), std::string::npos) << ev.reason;
}

TEST(BarrettHand, ClosesOnSphereWithCirclePreshape)
{
    HandFixture f;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() << 0, 0, -0.0035;  // 1.5 mm in front of the palm (the palm surface is at z = -0.04)
    auto scene = std::make_shared<CollisionScene>(
        f.model, std::vector<SceneObject>{f.object("ball", {ShapeType::Sphere, {0.035}}, X)});
    GraspValidityChecker checker(scene, "ball", createGraspScorer("epsilon"), f.X_WG * X.translation(), 0.035);
    GraspEvaluation ev;
    EXPECT_TRUE(checker.evaluate(f.q, M_PI / 3, ev)) << ev.reason;
    EXPECT_GE(ev.contacts.size(), 3u);
    EXPECT_TRUE(ev.forceClosure);
    EXPECT_GT(ev.score, 0.0);
    EXPECT_EQ(ev.rankG, 6);
}

TEST(BarrettHand, ObstacleInTheWayIsReported)
{
    HandFixture f;
    Eigen::Isometry3d Xo = Eigen::Isometry3d::Identity();
    Xo.translation() << 0.0385, 0, -0.01;  // a thin plate between F3's proximal link and the can
    auto scene = std::make_shared<CollisionScene>(
        f.model, std::vector<SceneObject>{f.object("can", {ShapeType::Cylinder, {0.12, 0.03}}, f.sideCylinderPose()),
                                          f.object("plate", {ShapeType::Box, {0.003, 0.1, 0.04}}, Xo)});
    BarrettHand hand(scene, 0);
    HandCloseData data(*scene);
    HandCloseResult res;
    ASSERT_TRUE(hand.close(f.q, 0.0, HandCloseOptions(), data, res)) << res.reason;
    EXPECT_TRUE(res.obstacleHit);
    GraspValidityChecker checker(scene, "can", createGraspScorer("lp"), f.X_WG.translation(), 0.067);
    GraspEvaluation ev;
    EXPECT_FALSE(checker.evaluate(f.q, 0.0, ev));
    EXPECT_FALSE(ev.reason.empty());
}

TEST(BarrettHand, PenetratingStartIsRejected)
{
    HandFixture f;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() << 0, 0, -0.03;  // overlaps the palm
    auto scene = std::make_shared<CollisionScene>(
        f.model, std::vector<SceneObject>{f.object("ball", {ShapeType::Sphere, {0.04}}, X)});
    BarrettHand hand(scene, 0);
    HandCloseData data(*scene);
    HandCloseResult res;
    EXPECT_FALSE(hand.close(f.q, 0.0, HandCloseOptions(), data, res));
    EXPECT_TRUE(res.penetrating);
    EXPECT_NE(res.reason.find("penetrates the target"), std::string::npos);
}

TEST(BarrettHand, EmptyHandHasNoContacts)
{
    HandFixture f;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() << 0.5, 0, 0;  // far away
    auto scene = std::make_shared<CollisionScene>(
        f.model, std::vector<SceneObject>{f.object("ball", {ShapeType::Sphere, {0.03}}, X)});
    GraspValidityChecker checker(scene, "ball", createGraspScorer("harada"), f.X_WG * X.translation(), 0.03);
    GraspEvaluation ev;
    EXPECT_FALSE(checker.evaluate(f.q, 0.0, ev));
    EXPECT_TRUE(ev.contacts.empty());
    EXPECT_NE(ev.reason.find("only 0 contacts"), std::string::npos);
    // fully closed fingers reach their limits
    auto model = f.model;
    EXPECT_NEAR(ev.qHand[model->handJointIndex("bh_j12")], 2.44, 1e-9);
}

TEST(GraspScorers, ByNameAndBadInput)
{
    EXPECT_EQ(createGraspScorer("epsilon")->name(), "epsilon");
    EXPECT_EQ(createGraspScorer("lp")->name(), "lp");
    EXPECT_EQ(createGraspScorer("harada")->name(), "harada");
    EXPECT_ERROR_MATCHES(createGraspScorer("best"), "unknown grasp scorer 'best'");
    HandFixture f;
    auto scene = std::make_shared<CollisionScene>(f.model, std::vector<SceneObject>{
                                                               f.object("ball", {ShapeType::Sphere, {0.03}}, Eigen::Isometry3d::Identity())});
    EXPECT_ERROR_MATCHES(GraspValidityChecker(scene, "nope", createGraspScorer("lp"), Eigen::Vector3d::Zero(), 0.03),
                         "unknown target object 'nope'");
    EXPECT_ERROR_MATCHES(GraspValidityChecker(scene, "ball", createGraspScorer("lp"), Eigen::Vector3d::Zero(), 0.0),
                         "torqueScale");
}

TEST(BarrettHand, KnucklesFollowTheFacts)
{
    // Aw = 25 mm (palm centre to the F1/F2 spread pivots), A1 = 50 mm (pivot to knuckle); knuckles 0.045 m
    // behind the grasp frame (flexion axes 0.075 m past the flange, G 0.12 m past it)
    HandFixture f;
    auto scene = std::make_shared<CollisionScene>(
        f.model, std::vector<SceneObject>{f.object("ball", {ShapeType::Sphere, {0.03}}, Eigen::Isometry3d::Identity())});
    BarrettHand hand(scene, 0);
    for (double s : {0.0, M_PI / 3, M_PI / 2})
    {
        const auto k = hand.knuckles_G(s);
        EXPECT_LT((k[0] - Eigen::Vector3d(-0.05 * std::cos(s), 0.025 + 0.05 * std::sin(s), -0.045)).norm(), 1e-9);
        EXPECT_LT((k[1] - Eigen::Vector3d(-0.05 * std::cos(s), -0.025 - 0.05 * std::sin(s), -0.045)).norm(), 1e-9);
        EXPECT_LT((k[2] - Eigen::Vector3d(0.05, 0.0, -0.045)).norm(), 1e-9);
    }
}

TEST(GraspValidityChecker, FrictionSafetyFactor)
{
    HandFixture f;
    auto scene = std::make_shared<CollisionScene>(
        f.model, std::vector<SceneObject>{f.object("can", {ShapeType::Cylinder, {0.12, 0.03}}, f.sideCylinderPose())});
    const Eigen::Vector3d c = f.X_WG.translation();
    GraspEvaluation ev;
    GraspValidityOptions o;
    EXPECT_EQ(o.frictionSafetyFactor, 1.25);
    GraspValidityChecker byDefault(scene, "can", createGraspScorer("epsilon"), c, 0.067, o);
    EXPECT_TRUE(byDefault.evaluate(f.q, 0.0, ev)) << ev.reason;  // an enveloping side grasp keeps closure
    o.frictionSafetyFactor = 1.0;  // off
    GraspValidityChecker off(scene, "can", createGraspScorer("epsilon"), c, 0.067, o);
    EXPECT_TRUE(off.evaluate(f.q, 0.0, ev)) << ev.reason;
    o.frictionSafetyFactor = 1e6;  // (almost) frictionless: six soft contacts on a cylinder cannot hold it
    GraspValidityChecker strict(scene, "can", createGraspScorer("epsilon"), c, 0.067, o);
    EXPECT_FALSE(strict.evaluate(f.q, 0.0, ev));
    EXPECT_NE(ev.reason.find("no force closure with mu / 1e+06"), std::string::npos) << ev.reason;
    for (double bad : {0.5, std::nan(""), std::numeric_limits<double>::infinity()})
    {
        o.frictionSafetyFactor = bad;
        EXPECT_ERROR_MATCHES(GraspValidityChecker(scene, "can", createGraspScorer("epsilon"), c, 0.067, o),
                             "frictionSafetyFactor must be finite and >= 1");
    }
}

TEST(GraspValidityChecker, SqueezeCheckOptions)
{
    HandFixture f;
    auto scene = std::make_shared<CollisionScene>(
        f.model, std::vector<SceneObject>{f.object("can", {ShapeType::Cylinder, {0.12, 0.03}}, f.sideCylinderPose())});
    const Eigen::Vector3d c = f.X_WG.translation();
    GraspValidityOptions o;
    EXPECT_EQ(o.squeezeCheckBelowContacts, 4);
    EXPECT_EQ(o.squeeze.fingerForce, 5.0);
    EXPECT_EQ(o.squeeze.forceRatio, 2.0);
    GraspEvaluation ev;
    // every grasp is checked (more than the six contacts of this enveloping side grasp): a 50 kg can is too heavy
    // for the bounded squeeze
    o.squeezeCheckBelowContacts = 100;
    o.squeeze.objectMass = 50.0;
    GraspValidityChecker heavy(scene, "can", createGraspScorer("epsilon"), c, 0.067, o);
    EXPECT_TRUE(heavy.evaluate(f.q, 0.0, ev)) << ev.reason;  // evaluate() itself does not apply the squeeze test
    EXPECT_FALSE(heavy.squeezeHolds(ev.contacts));
    o.squeezeCheckBelowContacts = 0;  // off: the same grasp holds
    GraspValidityChecker off(scene, "can", createGraspScorer("epsilon"), c, 0.067, o);
    EXPECT_TRUE(off.evaluate(f.q, 0.0, ev)) << ev.reason;
    EXPECT_TRUE(off.squeezeHolds(ev.contacts));
    // evaluate(..., squeezeTest): the test inside, before the score (a failing grasp is not scored)
    o.squeezeCheckBelowContacts = 100;
    GraspValidityChecker inside(scene, "can", createGraspScorer("epsilon"), c, 0.067, o);
    EXPECT_FALSE(inside.evaluate(f.q, 0.0, ev, true));
    EXPECT_EQ(ev.reason, "the fingers' squeeze cannot hold the object's weight (squeezeBalance)");
    EXPECT_EQ(ev.score, 0.0);
    EXPECT_TRUE(ev.forceClosure);  // the force-closure tests came first and passed
    o.squeezeCheckBelowContacts = 0;  // the test off (the grasp holds): scored and accepted as before
    GraspValidityChecker light(scene, "can", createGraspScorer("epsilon"), c, 0.067, o);
    EXPECT_TRUE(light.evaluate(f.q, 0.0, ev, true)) << ev.reason;
    EXPECT_GT(ev.score, 0.0);

    o = GraspValidityOptions{};
    o.squeezeCheckBelowContacts = -1;
    EXPECT_ERROR_MATCHES(GraspValidityChecker(scene, "can", createGraspScorer("epsilon"), c, 0.067, o),
                         "squeezeCheckBelowContacts must be >= 0");
    o = GraspValidityOptions{};
    o.squeeze.fingerForce = 0.0;
    EXPECT_ERROR_MATCHES(GraspValidityChecker(scene, "can", createGraspScorer("epsilon"), c, 0.067, o),
                         "squeeze: squeezeBalance: options.fingerForce");
    o.squeeze = SqueezeBalanceOptions{};
    o.squeeze.acceleration = 20.0;
    EXPECT_ERROR_MATCHES(GraspValidityChecker(scene, "can", createGraspScorer("epsilon"), c, 0.067, o),
                         "options.acceleration");
}

TEST(BarrettHand, FingerOfLink)
{
    HandFixture f;
    auto scene = std::make_shared<CollisionScene>(
        f.model, std::vector<SceneObject>{f.object("can", {ShapeType::Cylinder, {0.12, 0.03}}, f.sideCylinderPose())});
    BarrettHand hand(scene, 0);
    const char *names[] = {"bh_f1_prox", "bh_f1_dist", "bh_f2_prox", "bh_f2_dist", "bh_f3_prox", "bh_f3_dist"};
    for (int k = 0; k < 6; ++k)
        EXPECT_EQ(hand.fingerOfLink(f.model->linkIndex(names[k])), k / 2) << names[k];
    EXPECT_EQ(hand.fingerOfLink(f.model->linkIndex("bh_palm")), -1);
    EXPECT_EQ(hand.fingerOfLink(-1), -1);
    EXPECT_EQ(hand.fingerOfLink(100000), -1);
}

TEST(BarrettHand, TargetDistanceBoundChangesNothing)
{
    // Every bundled primitive at random poses in the open hand, half of them with an obstacle beside it: closing
    // with the primitive's distance bound (HandCloseOptions::targetDistance, as the goal layer sets it) skips
    // FCL queries but gives the same outcome, joint angles and contacts as without it.
    HandFixture f;
    ompl::RNG rng(23);
    const std::vector<ShapeSpec> shapes = {{ShapeType::Sphere, {0.03}},
                                           {ShapeType::Box, {0.04, 0.045, 0.05}},
                                           {ShapeType::Cylinder, {0.06, 0.025}},
                                           {ShapeType::Cone, {0.06, 0.03}},
                                           {ShapeType::Ellipsoid, {0.025, 0.028, 0.032}},
                                           {ShapeType::Capsule, {0.03, 0.02}},
                                           {ShapeType::TruncatedCone, {0.05, 0.03, 0.02}}};
    int closed = 0, withContacts = 0;
    for (int n = 0; n < 140; ++n)
    {
        const ShapeSpec &shape = shapes[static_cast<std::size_t>(n) % shapes.size()];
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        double qd[4];
        rng.quaternion(qd);
        X.linear() = Eigen::Quaterniond(qd[3], qd[0], qd[1], qd[2]).normalized().toRotationMatrix();
        X.translation() << rng.uniformReal(-0.005, 0.005), rng.uniformReal(-0.005, 0.005), rng.uniformReal(-0.01, 0.01);
        std::vector<SceneObject> objects = {f.object("target", shape, X)};
        if (n % 2 == 1)
        {
            Eigen::Isometry3d B = Eigen::Isometry3d::Identity();
            B.translation() << rng.uniformReal(0.06, 0.1) * (rng.uniform01() < 0.5 ? -1.0 : 1.0),
                rng.uniformReal(-0.05, 0.05), rng.uniformReal(0.0, 0.08);
            objects.push_back(f.object("wall", {ShapeType::Box, {0.02, 0.2, 0.2}}, B));
        }
        auto scene = std::make_shared<CollisionScene>(f.model, objects);
        BarrettHand hand(scene, 0);
        HandCloseData data(*scene);
        const double spread = rng.uniformReal(0.0, M_PI / 3);
        const PrimitivePtr prim = Primitive::create(shape);
        const Eigen::Isometry3d X_OW = (f.X_WG * X).inverse();
        HandCloseOptions with, without;
        with.targetDistance = [&](const Eigen::Vector3d &p_W) { return prim->distanceLowerBound(X_OW * p_W); };
        HandCloseResult a, b;
        const bool okA = hand.close(f.q, spread, with, data, a);
        const bool okB = hand.close(f.q, spread, without, data, b);
        ASSERT_EQ(okA, okB) << "case " << n;
        EXPECT_EQ(a.reason, b.reason) << "case " << n;
        EXPECT_EQ(a.obstacleHit, b.obstacleHit) << "case " << n;
        EXPECT_EQ(a.steps, b.steps) << "case " << n;
        ASSERT_EQ(a.qHand.size(), b.qHand.size());
        EXPECT_EQ((a.qHand - b.qHand).cwiseAbs().maxCoeff(), 0.0) << "case " << n;
        ASSERT_EQ(a.contacts.size(), b.contacts.size()) << "case " << n;
        for (std::size_t i = 0; i < a.contacts.size(); ++i)
        {
            EXPECT_EQ(a.contacts[i].link, b.contacts[i].link);
            EXPECT_EQ((a.contacts[i].position - b.contacts[i].position).norm(), 0.0);
        }
        closed += okA ? 1 : 0;
        withContacts += a.contacts.size() >= 2 ? 1 : 0;
    }
    EXPECT_GT(closed, 70);        // most poses start free (98 of 140)
    EXPECT_GT(withContacts, 70);  // and end with contacts
}

namespace
{
    /** The Panda at its ready configuration with an object placed in its grasp frame G. */
    struct PandaFixture : HandFixture
    {
        PandaFixture()
        {
            model = RobotModel::fromUrdfFile(ompl_grasp_test::sourcePath("robots/panda.urdf"));
            for (int i = 0; i < kArmDof; ++i)
                q[i] = model->hand().ready[static_cast<std::size_t>(i)];
            RobotData data(*model);
            forwardKinematics(*model, data, q, model->openHand());
            X_WG = data.X_WL[model->graspFrame()];
        }
    };
}  // namespace

TEST(ParallelJawHand, MeasuresTheOpenJaw)
{
    PandaFixture f;
    auto scene = std::make_shared<CollisionScene>(
        f.model, std::vector<SceneObject>{f.object("box", {ShapeType::Box, {0.04, 0.04, 0.04}},
                                                   Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.3)))});
    const HandModelPtr hand = createHandModel(scene, 0);
    EXPECT_EQ(hand->family(), HandFamily::ParallelJaw);
    EXPECT_EQ(hand->motorCount(), 1);
    const HandGeometry g = hand->openGeometry();
    EXPECT_NEAR(g.aperture, 0.08, 1e-9);            // 0.04 m per finger, pads meeting at the centre when closed
    EXPECT_NEAR(g.fingertipReach, 0.0584 + 0.054 - 0.1034, 1e-9);
    EXPECT_NEAR(g.pairHalfWidth, 0.01, 1e-9);       // pads 0.02 m wide along G y
    EXPECT_EQ(g.circleAperture, 0.0);
    EXPECT_EQ(g.circleMinWidth, 0.0);
    EXPECT_NO_THROW(g.validate());
}

TEST(ParallelJawHand, ClosesOnABoxWithTwoPadContactsInForceClosure)
{
    PandaFixture f;
    const double width = 0.05;
    auto scene = std::make_shared<CollisionScene>(
        f.model, std::vector<SceneObject>{f.object("box", {ShapeType::Box, {width, 0.04, 0.06}},
                                                   Eigen::Isometry3d(Eigen::Translation3d(0.004, 0, 0)))});
    const HandModelPtr hand = createHandModel(scene, 0);
    HandCloseData data(*scene);
    HandCloseResult res;
    HandCloseOptions opt;
    ASSERT_TRUE(hand->close(f.q, 0.0, opt, data, res)) << res.reason;
    EXPECT_FALSE(res.obstacleHit);
    ASSERT_EQ(res.contacts.size(), 2u);
    // each finger stopped at its face of the (off-centre) box: openings width/2 +- 0.004
    EXPECT_NEAR(res.qHand[0] + res.qHand[1], width, 3e-4);
    EXPECT_NEAR(std::abs(res.qHand[0] - res.qHand[1]), 0.008, 3e-4);
    for (const Contact &c : res.contacts)
    {
        const Eigen::Vector3d p_G = f.X_WG.inverse() * c.position;
        EXPECT_NEAR(std::abs(p_G.x() - 0.004), width / 2, 2e-3);
        EXPECT_GT(std::abs((f.X_WG.linear().transpose() * c.normal).x()), 0.99);
        EXPECT_GE(hand->fingerOfLink(c.link), 0);
    }
    ForceClosureOptions fo;
    fo.center = f.X_WG * Eigen::Vector3d(0.004, 0, 0);
    fo.torqueScale = 0.05;
    const Eigen::MatrixXd J = hand->contactJacobian(res.contacts, fo.model, data);
    ASSERT_EQ(J.cols(), 1);
    // closing the jaw moves each pad into the object along its normal
    for (std::size_t i = 0; i < res.contacts.size(); ++i)
        EXPECT_NEAR(J(4 * static_cast<int>(i), 0), 1.0, 1e-6);
    const ForceClosureResult fc = checkForceClosure(res.contacts, fo);
    EXPECT_EQ(fc.rankG, 6);  // soft fingers: the pads' torsional friction spans the torque about the jaw axis
    EXPECT_TRUE(fc.frictionalFormClosure);
    // the epsilon metric (GraspIt: point contacts) cannot see the pads' torsional friction; the LP2 margin can
    GraspValidityChecker checker(scene, "box", createGraspScorer("lp"), fo.center, fo.torqueScale);
    GraspEvaluation ev;
    EXPECT_TRUE(checker.evaluate(f.q, 0.0, ev)) << ev.reason;
}

TEST(ParallelJawHand, TooWideAnObjectPenetratesTheOpenJaw)
{
    PandaFixture f;
    auto scene = std::make_shared<CollisionScene>(
        f.model, std::vector<SceneObject>{f.object("box", {ShapeType::Box, {0.09, 0.04, 0.04}}, Eigen::Isometry3d::Identity())});
    const HandModelPtr hand = createHandModel(scene, 0);
    HandCloseData data(*scene);
    HandCloseResult res;
    EXPECT_FALSE(hand->close(f.q, 0.0, HandCloseOptions(), data, res));
    EXPECT_TRUE(res.penetrating);
    EXPECT_NE(res.reason.find("finger"), std::string::npos) << res.reason;
}

TEST(ParallelJawHand, EmptyJawClosesFullyWithoutContacts)
{
    PandaFixture f;
    auto scene = std::make_shared<CollisionScene>(
        f.model, std::vector<SceneObject>{f.object("box", {ShapeType::Box, {0.03, 0.03, 0.03}},
                                                   Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.4)))});
    const HandModelPtr hand = createHandModel(scene, 0);
    HandCloseData data(*scene);
    HandCloseResult res;
    ASSERT_TRUE(hand->close(f.q, 0.0, HandCloseOptions(), data, res));
    EXPECT_TRUE(res.contacts.empty());
    EXPECT_NEAR(res.qHand[0], 0.0, 1e-12);
    EXPECT_NEAR(res.qHand[1], 0.0, 1e-12);
}

TEST(BarrettHand, OpenedFingersSurroundABallTheStraightOnesEnter)
{
    // a 0.12 m ball 2 mm below the palm surface (0.04 m behind G): inside the straight fingers' 0.081 m gap only
    // where they would cut it; opened by 0.6 rad they pass it and close around it
    HandFixture f;
    Eigen::Isometry3d X_GS = Eigen::Isometry3d::Identity();
    X_GS.translation() << 0, 0, -0.04 + 0.06 + 0.002;
    auto scene = std::make_shared<CollisionScene>(
        f.model, std::vector<SceneObject>{f.object("ball", {ShapeType::Sphere, {0.06}}, X_GS)});
    const BarrettHand straight(scene, 0), opened(scene, 0, 0.6);
    EXPECT_DOUBLE_EQ(straight.opening(), 0.0);
    EXPECT_DOUBLE_EQ(opened.opening(), 0.6);
    EXPECT_DOUBLE_EQ(BarrettHand(scene, 0, 5.0).opening(), f.model->hand().maxOpening);  // clamped
    EXPECT_ERROR_MATCHES(createHandModel(scene, 0, -0.1), "createHandModel: the finger opening must be finite");

    // the preshape opens the proximal joints by the opening, the distal ones by a third of it; the travel hand not
    const Eigen::VectorXd p = opened.preshape(0.0);
    for (const char *j : {"bh_j12", "bh_j22", "bh_j32"})
        EXPECT_NEAR(p[f.model->handJointIndex(j)], -0.6, 1e-12) << j;
    for (const char *j : {"bh_j13", "bh_j23", "bh_j33"})
        EXPECT_NEAR(p[f.model->handJointIndex(j)], -0.2, 1e-12) << j;
    EXPECT_EQ(opened.travelHand(), f.model->openHand());
    EXPECT_EQ(straight.travelHand(), straight.preshape(0.0));

    // the opened aperture (between the distal links) is wider; the fingertips reach less far along G z
    const HandGeometry gs = straight.openGeometry(), go = opened.openGeometry();
    EXPECT_NEAR(gs.aperture, 0.081, 1e-3);
    EXPECT_GT(go.aperture, gs.aperture + 2.0 * 0.07 * std::sin(0.6) - 1e-3);
    EXPECT_LT(go.fingertipReach, gs.fingertipReach);

    HandCloseData data(*scene);
    HandCloseResult res;
    HandCloseOptions opt;
    EXPECT_FALSE(straight.close(f.q, 0.0, opt, data, res));
    EXPECT_TRUE(res.penetrating);
    ASSERT_TRUE(opened.close(f.q, 0.0, opt, data, res)) << res.reason;
    EXPECT_FALSE(res.obstacleHit);
    EXPECT_GE(res.contacts.size(), 3u);
    int fingers = 0;
    for (int k = 0; k < 3; ++k)
        for (const Contact &c : res.contacts)
            if (opened.fingerOfLink(c.link) == k)
            {
                ++fingers;
                break;
            }
    EXPECT_EQ(fingers, 3);  // every finger wraps the ball
}
