#include <cmath>
#include <functional>
#include <limits>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/ompl_plugins/BiGraspRRT.h"
#include "ompl_grasp/ompl_plugins/GraspProblem.h"
#include "ompl_grasp/state_spaces/IkSolver.h"
#include "ompl_grasp/validity/PhysicsValidation.h"
#include "../test_common.h"

using namespace ompl_grasp;

namespace
{
    /** One BiGraspRRT grasp of the upright cylinder of scenes/shape_cylinder.yaml, planned once per process with a
        fixed seed (each ctest case is its own process, so the seed takes effect). */
    struct PlannedGrasp
    {
        std::unique_ptr<GraspProblem> problem;
        GraspResult grasp;
    };

    const PlannedGrasp &plannedGrasp()
    {
        static PlannedGrasp p = [] {
            ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
            ompl::RNG::setSeed(1);
            PlannedGrasp out;
            GraspProblem::Config cfg;
            cfg.robot = ompl_grasp_test::robotUrdf();
            cfg.scene = ompl_grasp_test::sourcePath("scenes/shape_cylinder.yaml");
            out.problem = std::make_unique<GraspProblem>(cfg);
            auto planner = std::make_shared<BiGraspRRT>(out.problem->spaceInformation());
            out.problem->simpleSetup().setPlanner(planner);
            out.problem->simpleSetup().solve(10.0);
            out.grasp = out.problem->graspResult();
            return out;
        }();
        return p;
    }

    PhysicsResult validate(const PlannedGrasp &p, const ArmVector &pre, const ArmVector &grasp,
                           const PhysicsOptions &options = {})
    {
        return validateGraspPhysics(*p.problem->robotModel(), p.problem->scene().objects, p.problem->config().target,
                                    pre, grasp, p.grasp.preshape, p.grasp.handJoints, options);
    }

    /** Inputs for the bad-input tests (no planning: errors come before any simulation). */
    struct Inputs
    {
        RobotModelPtr model;
        Scene scene;
        ArmVector q;
        Eigen::VectorXd open, closed;
        Inputs()
        {
            scene = loadScene(ompl_grasp_test::sourcePath("scenes/shape_cylinder.yaml"));
            RobotModelOptions ro;
            ro.X_WB = scene.basePose->toIsometry();
            model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf(), ro);
            for (int i = 0; i < kArmDof; ++i)
                q[i] = (*scene.start)[i];
            open = model->openHand();
            closed = open;
        }
        PhysicsResult run(const PhysicsOptions &o = {}) const
        {
            return validateGraspPhysics(*model, scene.objects, "Target", q, q, open, closed, o);
        }
    };
}  // namespace

TEST(PhysicsValidation, PlannedCylinderGraspPasses)
{
    const PlannedGrasp &p = plannedGrasp();
    ASSERT_TRUE(p.grasp.valid) << p.grasp.reason;
    const PhysicsResult r = validate(p, p.grasp.preGraspState, p.grasp.graspState);
    EXPECT_TRUE(r.pass) << r.reason;
    EXPECT_TRUE(r.lifted);
    EXPECT_TRUE(r.reason.empty());
    EXPECT_LE(r.drift, PhysicsOptions().maxDrift);
    EXPECT_GE(r.handContacts, 2);
    EXPECT_EQ(r.closedHand.size(), p.problem->robotModel()->handDof());
    // the whole script ran: settle + approach + close + hold + lift + shake
    EXPECT_GT(r.simulatedTime, PhysicsOptions().liftDuration + PhysicsOptions().shakeDuration);
}

TEST(PhysicsValidation, DeterministicAndShakeAlongX)
{
    const PlannedGrasp &p = plannedGrasp();
    ASSERT_TRUE(p.grasp.valid) << p.grasp.reason;
    const PhysicsResult a = validate(p, p.grasp.preGraspState, p.grasp.graspState);
    const PhysicsResult b = validate(p, p.grasp.preGraspState, p.grasp.graspState);
    EXPECT_EQ(a.pass, b.pass);
    EXPECT_EQ(a.drift, b.drift);
    EXPECT_EQ(a.simulatedTime, b.simulatedTime);
    PhysicsOptions o;
    o.shakeAxis = Eigen::Vector3d::UnitX();
    const PhysicsResult x = validate(p, p.grasp.preGraspState, p.grasp.graspState, o);
    EXPECT_TRUE(x.pass) << x.reason;
}

TEST(PhysicsValidation, ThreadSafe)
{
    const PlannedGrasp &p = plannedGrasp();
    ASSERT_TRUE(p.grasp.valid) << p.grasp.reason;
    const PhysicsResult serial = validate(p, p.grasp.preGraspState, p.grasp.graspState);
    PhysicsResult a, b;
    std::thread ta([&] { a = validate(p, p.grasp.preGraspState, p.grasp.graspState); });
    std::thread tb([&] { b = validate(p, p.grasp.preGraspState, p.grasp.graspState); });
    ta.join();
    tb.join();
    EXPECT_EQ(a.drift, serial.drift);
    EXPECT_EQ(b.drift, serial.drift);
    EXPECT_EQ(a.pass, serial.pass);
    EXPECT_EQ(b.pass, serial.pass);
}

TEST(PhysicsValidation, LockedProximalVariantRuns)
{
    // the worm-drive TorqueSwitch variant: the close ends with the fingers on the object either way
    const PlannedGrasp &p = plannedGrasp();
    ASSERT_TRUE(p.grasp.valid) << p.grasp.reason;
    PhysicsOptions o;
    o.lockProximalOnBreakaway = true;
    const PhysicsResult r = validate(p, p.grasp.preGraspState, p.grasp.graspState, o);
    EXPECT_EQ(r.closedHand.size(), p.problem->robotModel()->handDof());
    EXPECT_GE(r.handContacts, 2);
    EXPECT_EQ(r.pass, r.reason.empty());
}

TEST(PhysicsValidation, HandClosedInTheAirFails)
{
    // the planned hand pose moved 0.2 m up (IK seeded by the grasp state): the hand closes in the air above the
    // object and lifts nothing. (Closing at the 8 cm stand-off is no such test: the 0.12 m fingers reach the can.)
    const PlannedGrasp &p = plannedGrasp();
    ASSERT_TRUE(p.grasp.valid) << p.grasp.reason;
    const RobotModel &model = *p.problem->robotModel();
    RobotData data(model);
    IkRequest req;
    req.X_WF = p.grasp.X_WG;
    req.X_WF.translation().z() += 0.2;
    req.seed = &p.grasp.graspState;
    ompl::RNG rng(7);
    IkResult ik;
    ASSERT_TRUE(solveIk(model, data, req, rng, ik));
    const PhysicsResult r = validate(p, ik.q, ik.q);
    EXPECT_FALSE(r.pass);
    EXPECT_FALSE(r.lifted);
    EXPECT_EQ(r.handContacts, 0);
    EXPECT_NE(r.reason.find("never left its support"), std::string::npos) << r.reason;
}

TEST(PhysicsValidation, TooHeavyObjectSlipsOut)
{
    // 5 kg (49 N) exceeds what mu = 0.5 and the finger torques can hold: the object stays down or falls back
    const PlannedGrasp &p = plannedGrasp();
    ASSERT_TRUE(p.grasp.valid) << p.grasp.reason;
    PhysicsOptions o;
    o.objectMass = 5.0;
    const PhysicsResult r = validate(p, p.grasp.preGraspState, p.grasp.graspState, o);
    EXPECT_FALSE(r.pass);
    EXPECT_FALSE(r.reason.empty());
}

TEST(PhysicsValidation, LowFrictionFails)
{
    const PlannedGrasp &p = plannedGrasp();
    ASSERT_TRUE(p.grasp.valid) << p.grasp.reason;
    PhysicsOptions o;
    o.friction = 0.02;
    o.torsionalFriction = 0.0;
    const PhysicsResult r = validate(p, p.grasp.preGraspState, p.grasp.graspState, o);
    EXPECT_FALSE(r.pass);
    EXPECT_FALSE(r.reason.empty());
}

TEST(PhysicsValidation, ModelXmlNamesBodies)
{
    const Inputs in;
    const std::string xml = physicsModelXml(*in.model, in.scene.objects, "Target");
    EXPECT_NE(xml.find("<body name=\"object:Target\""), std::string::npos);
    EXPECT_NE(xml.find("<freejoint"), std::string::npos);
    EXPECT_NE(xml.find("name=\"link:bh_palm\""), std::string::npos);
    EXPECT_NE(xml.find("name=\"joint:wam_j1\""), std::string::npos);
    EXPECT_NE(xml.find("name=\"act:bh_j12\""), std::string::npos);
    EXPECT_NE(xml.find("condim=\"4\""), std::string::npos);
    PhysicsOptions o;
    o.torsionalFriction = 0.0;
    EXPECT_NE(physicsModelXml(*in.model, in.scene.objects, "Target", o).find("condim=\"3\""), std::string::npos);
}

TEST(PhysicsValidation, ConeTargetUsesMesh)
{
    // cones become convex meshes; the validation runs on them (closing in the air: a clean fail, no error)
    Inputs in;
    in.scene = loadScene(ompl_grasp_test::sourcePath("scenes/shape_cone.yaml"));
    const std::string xml = physicsModelXml(*in.model, in.scene.objects, "Target");
    EXPECT_NE(xml.find("<mesh name="), std::string::npos);
    const PhysicsResult r = in.run();
    EXPECT_FALSE(r.pass);
    EXPECT_FALSE(r.lifted);
}

TEST(PhysicsValidation, BadArmAndHandInputThrows)
{
    const Inputs in;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    ArmVector bad = in.q;
    bad[3] = nan;
    EXPECT_ERROR_MATCHES(validateGraspPhysics(*in.model, in.scene.objects, "Target", bad, in.q, in.open, in.closed),
                         "preGrasp: values must be finite");
    EXPECT_ERROR_MATCHES(validateGraspPhysics(*in.model, in.scene.objects, "Target", in.q, bad, in.open, in.closed),
                         "grasp: values must be finite");
    bad = in.q;
    bad[1] = 2.5;  // wam_j2 limit is +-2.0
    EXPECT_ERROR_MATCHES(validateGraspPhysics(*in.model, in.scene.objects, "Target", in.q, bad, in.open, in.closed),
                         "grasp\\[1\\] \\(wam_j2\\) = 2.5 not in \\[-2, 2\\]");
    EXPECT_ERROR_MATCHES(validateGraspPhysics(*in.model, in.scene.objects, "Target", bad, in.q, in.open, in.closed),
                         "preGrasp\\[1\\] \\(wam_j2\\)");
    const Eigen::VectorXd shortHand = Eigen::VectorXd::Zero(3);
    EXPECT_ERROR_MATCHES(validateGraspPhysics(*in.model, in.scene.objects, "Target", in.q, in.q, shortHand, in.closed),
                         "preshape: expected 8 values \\(hand vector\\), got 3");
    EXPECT_ERROR_MATCHES(validateGraspPhysics(*in.model, in.scene.objects, "Target", in.q, in.q, in.open, shortHand),
                         "closedHand: expected 8 values");
    Eigen::VectorXd nanHand = in.open;
    nanHand[2] = nan;
    EXPECT_ERROR_MATCHES(validateGraspPhysics(*in.model, in.scene.objects, "Target", in.q, in.q, nanHand, in.closed),
                         "preshape: values must be finite");
    EXPECT_ERROR_MATCHES(validateGraspPhysics(*in.model, in.scene.objects, "Target", in.q, in.q, in.open, nanHand),
                         "closedHand: values must be finite");
    Eigen::VectorXd farHand = in.open;
    farHand[1] = 3.0;  // bh_j12 closes to 2.44 at most
    EXPECT_ERROR_MATCHES(validateGraspPhysics(*in.model, in.scene.objects, "Target", in.q, in.q, in.open, farHand),
                         "closedHand\\[1\\] \\(bh_j12\\) = 3 not in \\[0, 2.4");
    EXPECT_ERROR_MATCHES(validateGraspPhysics(*in.model, in.scene.objects, "Target", in.q, in.q, farHand, in.closed),
                         "preshape\\[1\\] \\(bh_j12\\)");
}

TEST(PhysicsValidation, BadSceneInputThrows)
{
    const Inputs in;
    EXPECT_ERROR_MATCHES(
        validateGraspPhysics(*in.model, in.scene.objects, "Nope", in.q, in.q, in.open, in.closed),
        "unknown target 'Nope' \\(known: Target, Distractor, table_top");
    EXPECT_ERROR_MATCHES(physicsModelXml(*in.model, in.scene.objects, "Nope"), "unknown target 'Nope'");
    std::vector<SceneObject> objects = in.scene.objects;
    objects[0].primitives.clear();
    EXPECT_ERROR_MATCHES(validateGraspPhysics(*in.model, objects, "Target", in.q, in.q, in.open, in.closed),
                         "target 'Target' has no primitives");
    objects = in.scene.objects;
    objects[2].primitives[0].shape.dimensions = {0.8, -1.0, 0.04};
    EXPECT_ERROR_MATCHES(validateGraspPhysics(*in.model, objects, "Target", in.q, in.q, in.open, in.closed),
                         "object 'table_top' primitive 0");
    objects = in.scene.objects;
    objects[1].primitives[0].X_WS.translation().x() = std::numeric_limits<double>::infinity();
    EXPECT_ERROR_MATCHES(validateGraspPhysics(*in.model, objects, "Target", in.q, in.q, in.open, in.closed),
                         "object 'Distractor' primitive 0: pose is not finite");
}

TEST(PhysicsValidation, BadOptionsThrow)
{
    const Inputs in;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    using Edit = std::function<void(PhysicsOptions &)>;
    const std::vector<std::pair<const char *, Edit>> cases = {
        {"objectMass", [](PhysicsOptions &o) { o.objectMass = 0.0; }},
        {"objectMass", [nan](PhysicsOptions &o) { o.objectMass = nan; }},
        {"friction", [](PhysicsOptions &o) { o.friction = -0.5; }},
        {"friction", [nan](PhysicsOptions &o) { o.friction = nan; }},
        {"torsionalFriction", [](PhysicsOptions &o) { o.torsionalFriction = -0.001; }},
        {"liftHeight", [](PhysicsOptions &o) { o.liftHeight = 0.0; }},
        {"shakeAmplitude", [](PhysicsOptions &o) { o.shakeAmplitude = 0.2; }},
        {"shakeAmplitude", [](PhysicsOptions &o) { o.shakeAmplitude = -0.01; }},
        {"shakeFrequency", [](PhysicsOptions &o) { o.shakeFrequency = 0.0; }},
        {"shakeDuration", [](PhysicsOptions &o) { o.shakeDuration = -1.0; }},
        {"shakeAxis", [](PhysicsOptions &o) { o.shakeAxis = Eigen::Vector3d::Zero(); }},
        {"shakeAxis", [nan](PhysicsOptions &o) { o.shakeAxis.x() = nan; }},
        {"maxDrift", [](PhysicsOptions &o) { o.maxDrift = 0.0; }},
        {"timestep", [](PhysicsOptions &o) { o.timestep = 0.0; }},
        {"timestep", [](PhysicsOptions &o) { o.timestep = 0.01; }},
        {"fingerTorque", [](PhysicsOptions &o) { o.fingerTorque = 0.0; }},
        {"spreadTorque", [nan](PhysicsOptions &o) { o.spreadTorque = nan; }},
        {"handMass", [](PhysicsOptions &o) { o.handMass = -1.0; }},
        {"approachSpeed", [](PhysicsOptions &o) { o.approachSpeed = 0.0; }},
        {"closeSpeed", [](PhysicsOptions &o) { o.closeSpeed = 0.0; }},
        {"settleTime", [](PhysicsOptions &o) { o.settleTime = -0.1; }},
        {"holdTime", [nan](PhysicsOptions &o) { o.holdTime = nan; }},
        {"liftDuration", [](PhysicsOptions &o) { o.liftDuration = 0.0; }},
        {"impratio", [](PhysicsOptions &o) { o.impratio = 0.5; }},
        {"contactTimeConstant", [](PhysicsOptions &o) { o.contactTimeConstant = 0.001; }},
    };
    for (const auto &c : cases)
    {
        PhysicsOptions o;
        c.second(o);
        EXPECT_ERROR_MATCHES(in.run(o), std::string("options\\.") + c.first + " must be");
        EXPECT_ERROR_MATCHES(physicsModelXml(*in.model, in.scene.objects, "Target", o),
                             std::string("options\\.") + c.first + " must be");
    }
}
