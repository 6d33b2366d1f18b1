#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/goals/ApproachRules.h"
#include "ompl_grasp/ompl_plugins/BiGraspRRT.h"
#include "ompl_grasp/ompl_plugins/GraspProblem.h"
#include "ompl_grasp/state_spaces/IkSolver.h"
#include "ompl_grasp/validity/Mesh.h"
#include "ompl_grasp/validity/PhysicsReplay.h"
#include "ompl_grasp/validity/PhysicsValidation.h"
#include "../test_common.h"

using namespace ompl_grasp;

namespace
{
    /** One BiGraspRRT grasp of the upright cylinder of scenes/shape_cylinder.yaml (spread-0 rules), planned once per
        process with a fixed seed (each ctest case is its own process, so the seed takes effect). */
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
            cfg.goal.approach.circlePreshapeWeight = 0.0;  // the side grasp these cases were built around
            out.problem = std::make_unique<GraspProblem>(cfg);
            auto planner = std::make_shared<BiGraspRRT>(out.problem->spaceInformation());
            out.problem->simpleSetup().setPlanner(planner);
            out.problem->simpleSetup().solve(ompl_grasp_test::iterationBudget(5000));  // needs ~10, on any machine
            out.grasp = out.problem->graspResult();
            return out;
        }();
        return p;
    }

    /** BiGraspRRT on \a problem within \a evaluations state evaluations; true for an exact solution. */
    bool solvedByBiGraspRRT(GraspProblem &problem, long evaluations = 5000)
    {
        problem.simpleSetup().setPlanner(std::make_shared<BiGraspRRT>(problem.spaceInformation()));
        return problem.simpleSetup().solve(ompl_grasp_test::iterationBudget(evaluations)) ==
               ompl::base::PlannerStatus::EXACT_SOLUTION;
    }
    PhysicsResult validate(const PlannedGrasp &p, const ArmVector &pre, const ArmVector &grasp,
                           const PhysicsOptions &options = {})
    {
        return validateGraspPhysics(*p.problem->robotModel(), p.problem->scene().objects, p.problem->config().target,
                                    pre, grasp, p.grasp.preshape, p.grasp.handJoints, options);
    }

    /** Waypoints (1 cm apart, IK seeded by the previous one) moving the grasp frame from its pose at \a q0 by
        \a move (world, m) at a fixed orientation; the first is \a q0. Fails the test when IK does. */
    std::vector<ArmVector> straightMove(const RobotModel &model, const ArmVector &q0, const Eigen::Vector3d &move)
    {
        RobotData data(model);
        armForwardKinematics(model, data, q0);
        const Eigen::Isometry3d X0 = framePose(data, model.graspFrame());
        std::vector<ArmVector> out{q0};
        const int n = std::max(1, static_cast<int>(std::ceil(move.norm() / 0.01)));
        ompl::RNG rng(3);
        for (int k = 1; k <= n; ++k)
        {
            IkRequest req;
            req.X_WF = X0;
            req.X_WF.translation() += move * (static_cast<double>(k) / n);
            req.seed = &out.back();
            req.maxAttempts = 1;
            req.positionTolerance = 1e-5;
            req.orientationTolerance = 1e-4;
            req.maxIterations = 300;
            IkResult res;
            EXPECT_TRUE(solveIk(model, data, req, rng, res)) << "IK step " << k << " of " << move.transpose();
            out.push_back(res.q);
        }
        return out;
    }

    Eigen::Vector3d graspFrameAt(const RobotModel &model, const ArmVector &q)
    {
        RobotData data(model);
        armForwardKinematics(model, data, q);
        return framePose(data, model.graspFrame()).translation();
    }

    /** A box scene object. */
    SceneObject boxObject(const std::string &id, const Eigen::Vector3d &size, const Eigen::Vector3d &centre)
    {
        SceneObject o;
        o.id = id;
        ScenePrimitive p;
        p.shape.type = ShapeType::Box;
        p.shape.dimensions = {size.x(), size.y(), size.z()};
        p.X_WS.translation() = centre;
        o.primitives.push_back(p);
        return o;
    }

    /** The planned grasp validated with \a motion in the scene's objects plus \a extra. */
    PhysicsResult validateWith(const PlannedGrasp &p, const PhysicsMotion &motion, const PhysicsOptions &options = {},
                               const std::vector<SceneObject> &extra = {})
    {
        std::vector<SceneObject> objects = p.problem->scene().objects;
        objects.insert(objects.end(), extra.begin(), extra.end());
        return validateGraspPhysics(*p.problem->robotModel(), objects, p.problem->config().target,
                                    p.grasp.preGraspState, p.grasp.graspState, p.grasp.preshape, p.grasp.handJoints,
                                    motion, options);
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
    EXPECT_EQ(r.timestep, PhysicsOptions().timestep);  // stable: not repeated at a finer step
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

TEST(PhysicsValidation, BackdrivableFingersVariantHoldsTheCan)
{
    // fingers that yield to the object (not the default worm-drive model): the planned cylinder grasp holds with
    // them too, with the fingers on the can, and the run is deterministic
    const PlannedGrasp &p = plannedGrasp();
    ASSERT_TRUE(p.grasp.valid) << p.grasp.reason;
    PhysicsOptions o;
    o.nonBackdrivableFingers = false;
    const PhysicsResult a = validate(p, p.grasp.preGraspState, p.grasp.graspState, o);
    const PhysicsResult b = validate(p, p.grasp.preGraspState, p.grasp.graspState, o);
    EXPECT_TRUE(a.pass) << a.reason;
    EXPECT_GE(a.handContacts, 2);
    EXPECT_EQ(a.drift, b.drift);
    EXPECT_EQ(a.closedHand, b.closedHand);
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

TEST(PhysicsValidation, ConvexMeshAndPlaneObstaclesBecomeGeomsNonConvexMeshIsRefused)
{
    Inputs in;
    // a convex mesh (a tetrahedron) and a floor plane beside the target
    SceneObject extra;
    extra.id = "Extras";
    auto tetra = std::make_shared<TriangleMesh>();
    tetra->vertices = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}};
    tetra->triangles = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};  // mixed winding: the check does not care
    extra.meshes.push_back({tetra, Eigen::Isometry3d(Eigen::Translation3d(0.9, -0.3, 0.72)), "", Eigen::Vector3d::Ones()});
    ScenePlane floor;
    floor.coef = Eigen::Vector4d(0, 0, 1, 0);
    extra.planes.push_back(floor);
    in.scene.objects.push_back(extra);
    const std::string xml = physicsModelXml(*in.model, in.scene.objects, "Target");
    EXPECT_NE(xml.find(":Extras:mesh:0\" type=\"mesh\""), std::string::npos);
    EXPECT_NE(xml.find(":Extras:plane:0\" type=\"plane\""), std::string::npos);
    EXPECT_NO_THROW(in.run());

    // an L-shaped (non-convex) prism: refused with a clear error
    auto ell = std::make_shared<TriangleMesh>(
        loadMeshFile(ompl_grasp_test::sourcePath("scenes/objects/l_bracket.obj")));
    in.scene.objects.back().meshes[0].mesh = ell;
    EXPECT_ERROR_MATCHES(physicsModelXml(*in.model, in.scene.objects, "Target"),
                         "physics check: mesh obstacle 'Extras' \\(mesh 0\\) is not convex");
    EXPECT_ERROR_MATCHES(in.run(), "is not convex");
}

TEST(PhysicsValidation, MeshTargetIsSimulatedAsItsHull)
{
    // the cylinder target replaced by a mesh of it with every other triangle wound inward and a stray inner
    // vertex: MuJoCo gets its convex hull (closed, outward), so the messy winding is no error
    Inputs in;
    SceneObject &target = in.scene.objects[0];
    ASSERT_EQ(target.id, "Target");
    const ShapeSpec cyl = target.primitives[0].shape;
    auto mesh = std::make_shared<TriangleMesh>();
    const int n = 24;
    for (int k = 0; k < n; ++k)
        for (double z : {-cyl.dimensions[0] / 2, cyl.dimensions[0] / 2})
            mesh->vertices.emplace_back(cyl.dimensions[1] * std::cos(2 * M_PI * k / n),
                                        cyl.dimensions[1] * std::sin(2 * M_PI * k / n), z);
    mesh->vertices.emplace_back(0, 0, 0);  // unused inside the hull
    for (int k = 0; k < n; ++k)
    {
        const int a = 2 * k, b = 2 * ((k + 1) % n);
        mesh->triangles.emplace_back(a, b, b + 1);
        mesh->triangles.emplace_back(a, a + 1, b + 1);  // the other winding
    }
    target.meshes.push_back({mesh, target.primitives[0].X_WS, "", Eigen::Vector3d::Ones()});
    target.primitives.clear();
    const std::string xml = physicsModelXml(*in.model, in.scene.objects, "Target");
    EXPECT_NE(xml.find("object:Target:mesh0\" type=\"mesh\""), std::string::npos);
    EXPECT_NO_THROW(in.run());  // the hand closes in the air: a clean result, no MuJoCo error
    // a flat mesh has no hull: the error names the target
    for (Eigen::Vector3d &v : mesh->vertices)
        v.z() = 0.0;
    EXPECT_ERROR_MATCHES(physicsModelXml(*in.model, in.scene.objects, "Target"),
                         "validateGraspPhysics: target 'Target' mesh 0: the points span no volume");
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
                         "closedHand\\[1\\] \\(bh_j12\\) = 3 not in \\[-0.8\\d*, 2.4");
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
        {"postGraspSpeed", [](PhysicsOptions &o) { o.postGraspSpeed = 0.0; }},
        {"postGraspAcceleration", [nan](PhysicsOptions &o) { o.postGraspAcceleration = nan; }},
        {"shakeClearance", [](PhysicsOptions &o) { o.shakeClearance = -0.01; }},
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

TEST(PhysicsValidation, ReplayFollowsThePostGraspWaypoints)
{
    // a made-up post-grasp motion: up 6 cm, sideways 8 cm, up 4 cm; each segment replayed rest-to-rest
    const PlannedGrasp &p = plannedGrasp();
    ASSERT_TRUE(p.grasp.valid) << p.grasp.reason;
    const RobotModel &model = *p.problem->robotModel();
    PhysicsMotion motion;
    motion.postGrasp.push_back({"lift", straightMove(model, p.grasp.graspState, {0, 0, 0.06})});
    motion.postGrasp.push_back({"carry", straightMove(model, motion.postGrasp[0].waypoints.back(), {0, -0.08, 0})});
    motion.postGrasp.push_back({"raise", straightMove(model, motion.postGrasp[1].waypoints.back(), {0, 0, 0.04})});
    const PhysicsResult r = validateWith(p, motion);
    EXPECT_TRUE(r.pass) << r.reason;
    EXPECT_EQ(r.outcome, PhysicsOutcome::Held);
    EXPECT_EQ(r.postGraspRuns, 3);
    // durations from postGraspSpeed 0.1 m/s and postGraspAcceleration 1 m/s^2: 0.6 + 0.8 + sqrt(5.77 0.04) s
    EXPECT_NEAR(r.postGraspDuration, 0.6 + 0.8 + std::sqrt(5.7735 * 0.04), 2e-3);
    // the full shake ends where it started: at the last waypoint, the object carried along (within its drift)
    const Eigen::Vector3d end = graspFrameAt(model, motion.postGrasp[2].waypoints.back());
    EXPECT_LT((r.X_WG.translation() - end).norm(), 1e-3);
    const Eigen::Vector3d moved = r.X_WO.translation() - p.problem->scene().objects[0].primitives[0].X_WS.translation();
    EXPECT_LT((moved - Eigen::Vector3d(0, -0.08, 0.1)).norm(), r.drift + 0.005) << moved.transpose();
    EXPECT_EQ(r.shakeAxis, Eigen::Vector3d::UnitZ());
    EXPECT_EQ(r.shakeAmplitude, 0.05);
    EXPECT_TRUE(r.shakeNote.empty()) << r.shakeNote;
}

TEST(PhysicsValidation, PlannedPostGraspMotionReplayed)
{
    // GraspProblem::postGraspMotion on the table: a full 0.1 m lift, replayed as one run like the default lift
    const PlannedGrasp &p = plannedGrasp();
    ASSERT_TRUE(p.grasp.valid) << p.grasp.reason;
    const PostGraspMotion post = p.problem->postGraspMotion(p.grasp);
    ASSERT_TRUE(post.ok) << post.reason;
    PhysicsMotion motion;
    motion.postGrasp = {{"lift", post.lift}, {"retreat", post.retreat}, {"raise", post.raise}};
    const PhysicsResult r = validateWith(p, motion);
    EXPECT_TRUE(r.pass) << r.reason;
    EXPECT_EQ(r.postGraspRuns, 1);
    EXPECT_NEAR(r.postGraspDuration, 1.0, 1e-3);
    EXPECT_LT((r.X_WG.translation() - graspFrameAt(*p.problem->robotModel(), post.lift.back())).norm(), 1e-3);
}

TEST(PhysicsValidation, ShakeThatWouldHitTheTableIsMovedUp)
{
    // lifted only 5 cm, a +-5 cm shake along z would drive the can into the table: it is shaken about a centre
    // higher up, which keeps the 1 cm clearance of the grown can (reported)
    const PlannedGrasp &p = plannedGrasp();
    ASSERT_TRUE(p.grasp.valid) << p.grasp.reason;
    PhysicsOptions o;
    o.liftHeight = 0.05;
    const PhysicsResult r = validate(p, p.grasp.preGraspState, p.grasp.graspState, o);
    EXPECT_TRUE(r.pass) << r.reason;
    EXPECT_EQ(r.shakeAxis, Eigen::Vector3d::UnitZ());
    EXPECT_EQ(r.shakeAmplitude, 0.05);
    EXPECT_EQ(r.shakeFrequency, 1.0);
    EXPECT_NE(r.shakeNote.find("world z free from -0.0"), std::string::npos) << r.shakeNote;
    EXPECT_NE(r.shakeNote.find("table_top"), std::string::npos) << r.shakeNote;
    EXPECT_NE(r.shakeNote.find("about a centre moved by 0.0"), std::string::npos) << r.shakeNote;
    // unchecked, the same shake runs the can into the table, which is not a slip
    o.adaptShake = false;
    const PhysicsResult fixed = validate(p, p.grasp.preGraspState, p.grasp.graspState, o);
    EXPECT_FALSE(fixed.pass);
    EXPECT_EQ(fixed.outcome, PhysicsOutcome::HitObstacle) << fixed.reason;
    EXPECT_EQ(fixed.obstacle, "table_top");
    EXPECT_NE(fixed.reason.find("brought it back down onto its support"), std::string::npos) << fixed.reason;
    EXPECT_EQ(fixed.phase, "shake");
}

TEST(PhysicsValidation, ShakeUnderABoardMovesToAnotherAxis)
{
    // a small board 4 cm above the lifted can (2 cm above the palm) and the table 5 cm below it leave no room
    // for +-5 cm along z with the 1 cm clearance: the shake goes along world x instead
    const PlannedGrasp &p = plannedGrasp();
    ASSERT_TRUE(p.grasp.valid) << p.grasp.reason;
    const SceneObject &can = p.problem->scene().objects[0];
    const Eigen::Vector3d c = can.primitives[0].X_WS.translation();  // can h 0.12
    PhysicsOptions o;
    o.liftHeight = 0.05;
    const SceneObject board = boxObject("Board", {0.08, 0.08, 0.01}, c + Eigen::Vector3d(0, 0, 0.06 + 0.05 + 0.045));
    const PhysicsResult r = validateWith(p, PhysicsMotion(), o, {board});
    EXPECT_TRUE(r.pass) << r.reason;
    EXPECT_EQ(r.shakeAxis, Eigen::Vector3d::UnitX()) << r.shakeNote;
    EXPECT_EQ(r.shakeAmplitude, 0.05);
    EXPECT_NE(r.shakeNote.find("Board"), std::string::npos) << r.shakeNote;
    EXPECT_NE(r.shakeNote.find("shaken along world x"), std::string::npos) << r.shakeNote;
}

TEST(PhysicsValidation, MotionIntoABlockIsAnObstacleHitNotASlip)
{
    // the planned motion lowers the can onto a block beside it: "hit an obstacle while held", the grasp held
    const PlannedGrasp &p = plannedGrasp();
    ASSERT_TRUE(p.grasp.valid) << p.grasp.reason;
    const RobotModel &model = *p.problem->robotModel();
    const Eigen::Vector3d c = p.problem->scene().objects[0].primitives[0].X_WS.translation();
    const SceneObject block = boxObject("Block", {0.1, 0.1, 0.03}, {c.x(), c.y() - 0.14, c.z() - 0.06 + 0.015});
    PhysicsMotion motion;
    motion.postGrasp.push_back({"lift", straightMove(model, p.grasp.graspState, {0, 0, 0.06})});
    motion.postGrasp.push_back({"carry", straightMove(model, motion.postGrasp[0].waypoints.back(), {0, -0.14, 0})});
    motion.postGrasp.push_back({"lower", straightMove(model, motion.postGrasp[1].waypoints.back(), {0, 0, -0.05})});
    const PhysicsResult r = validateWith(p, motion, {}, {block});
    EXPECT_FALSE(r.pass);
    EXPECT_EQ(r.outcome, PhysicsOutcome::HitObstacle) << r.reason;
    EXPECT_EQ(r.obstacle, "Block");
    EXPECT_EQ(r.phase, "lower");
    EXPECT_EQ(r.reason.rfind("object hit an obstacle while held (Block)", 0), 0u) << r.reason;
    EXPECT_LE(r.drift, PhysicsOptions().maxDrift);
}

TEST(PhysicsValidation, RobotIntoABoardIsReported)
{
    // a board over the palm (not over the can) in the way of the vertical lift: the robot hits it
    const PlannedGrasp &p = plannedGrasp();
    ASSERT_TRUE(p.grasp.valid) << p.grasp.reason;
    const RobotModel &model = *p.problem->robotModel();
    RobotData data(model);
    forwardKinematics(model, data, p.grasp.graspState, p.grasp.handJoints);
    const Eigen::Isometry3d X_WP = data.X_WL[model.requireLink("bh_palm")];
    const Eigen::Vector3d palm = X_WP * Eigen::Vector3d(0, 0, 0.04);  // the palm cylinder's centre
    const SceneObject board = boxObject("Board", {0.06, 0.06, 0.01}, palm + Eigen::Vector3d(0, 0, 0.045 + 0.04));
    const PhysicsResult r = validateWith(p, PhysicsMotion(), {}, {board});
    EXPECT_FALSE(r.pass);
    EXPECT_EQ(r.outcome, PhysicsOutcome::RobotHitObstacle) << r.reason;
    EXPECT_EQ(r.obstacle, "Board");
    EXPECT_EQ(r.reason.rfind("robot hit an obstacle while holding the object", 0), 0u) << r.reason;
    EXPECT_EQ(r.phase, "lift");
}

TEST(PhysicsValidation, WeakGraspSlips)
{
    // low friction (mu 0.1 for a 1 kg can: the fingers would need ~100 N): the hand lifts the can off the table,
    // then it slides in the hand
    const PlannedGrasp &p = plannedGrasp();
    ASSERT_TRUE(p.grasp.valid) << p.grasp.reason;
    PhysicsOptions o;
    o.friction = 0.1;
    o.objectMass = 1.0;
    o.nonBackdrivableFingers = false;  // worm-driven fingers cage this can: it then holds, or (heavier) never lifts
    const PhysicsResult r = validate(p, p.grasp.preGraspState, p.grasp.graspState, o);
    EXPECT_FALSE(r.pass);
    EXPECT_EQ(r.outcome, PhysicsOutcome::Slipped) << r.reason;
    EXPECT_EQ(r.reason.rfind("object slipped", 0), 0u) << r.reason;
    EXPECT_NE(r.reason.find("drift"), std::string::npos) << r.reason;
}

TEST(PhysicsValidation, FloatingTargetStandsOnAPad)
{
    // a target 2 cm above the table gets a pad (part of the table); 6 cm above, or resting, none
    Inputs in;
    std::vector<SceneObject> objects = in.scene.objects;
    objects[0].primitives[0].X_WS.translation().z() += 0.02;
    EXPECT_NE(physicsModelXml(*in.model, objects, "Target").find("name=\"pad:2:table_top\""), std::string::npos);
    objects[0].primitives[0].X_WS.translation().z() += 0.04;
    EXPECT_EQ(physicsModelXml(*in.model, objects, "Target").find("pad:"), std::string::npos);
    EXPECT_EQ(physicsModelXml(*in.model, in.scene.objects, "Target").find("pad:"), std::string::npos);
}

TEST(PhysicsValidation, BadMotionThrows)
{
    const PlannedGrasp &p = plannedGrasp();
    ASSERT_TRUE(p.grasp.valid) << p.grasp.reason;
    const RobotModel &model = *p.problem->robotModel();
    const std::vector<ArmVector> lift = straightMove(model, p.grasp.graspState, {0, 0, 0.03});
    PhysicsMotion m;
    m.postGrasp = {{"lift", lift}, {"retreat", {lift.front(), lift.back()}}};  // does not start at the lift's end
    EXPECT_ERROR_MATCHES(validateWith(p, m), "motion.postGrasp\\[1\\] \\(retreat\\) starts 0.0[0-9]* rad from where "
                                             "the previous segment ended");
    m.postGrasp = {{"lift", {lift.back(), lift.front()}}};
    EXPECT_ERROR_MATCHES(validateWith(p, m), "motion.postGrasp\\[0\\] \\(lift\\) starts .* rad from where the grasp "
                                             "state is");
    m.postGrasp = {{"lift", lift}};
    m.postGrasp[0].waypoints[2][4] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_ERROR_MATCHES(validateWith(p, m), "motion.postGrasp\\[0\\] \\(lift\\) waypoint 2: values must be finite");
    m.postGrasp = {{"lift", lift}};
    m.postGrasp[0].waypoints[1][1] = 2.5;
    EXPECT_ERROR_MATCHES(validateWith(p, m),
                         "motion.postGrasp\\[0\\] \\(lift\\) waypoint 1\\[1\\] \\(wam_j2\\) = 2.5 not in \\[-2, 2\\]");
    // empty segments are skipped; all empty: the default lift
    m.postGrasp = {{"lift", {}}, {"retreat", {}}};
    EXPECT_NO_THROW(validateWith(p, m, [] {
        PhysicsOptions o;
        o.shakeDuration = 0.0;
        return o;
    }()));
}

TEST(PhysicsValidation, NarrowShelfGraspReplayedOutOfTheShelf)
{
    // scenes/confined_narrow_shelf.yaml: the planned motion lifts what the top board allows, retreats out of the
    // compartment and raises; the replay carries the can out and the shake is fitted outside
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(1);
    GraspProblem::Config cfg;
    cfg.robot = ompl_grasp_test::robotUrdf();
    cfg.scene = ompl_grasp_test::sourcePath("scenes/confined_narrow_shelf.yaml");
    GraspProblem problem(cfg);
    problem.simpleSetup().setPlanner(std::make_shared<BiGraspRRT>(problem.spaceInformation()));
    problem.simpleSetup().solve(ompl_grasp_test::iterationBudget(30000));
    const GraspResult g = problem.graspResult();
    ASSERT_TRUE(g.valid) << g.reason;
    const PostGraspMotion post = problem.postGraspMotion(g);
    ASSERT_TRUE(post.ok) << post.reason;
    EXPECT_LT(post.liftHeight, 0.07);
    EXPECT_GT(post.retreatDistance, 0.1);
    PhysicsMotion motion;
    motion.postGrasp = {{"lift", post.lift}, {"retreat", post.retreat}, {"raise", post.raise}};
    const PhysicsResult r =
        validateGraspPhysics(*problem.robotModel(), problem.scene().objects, problem.config().target, g.preGraspState,
                             g.graspState, g.preshape, g.handJoints, motion);
    EXPECT_TRUE(r.pass) << r.reason;
    EXPECT_EQ(r.postGraspRuns, 3);
    EXPECT_GT(r.shakeAmplitude, 0.0) << r.shakeNote;
    // the can ends in front of the shelf (front edge x = 0.4), held above its board (top z = 1.02)
    EXPECT_LT(r.X_WO.translation().x() + 0.03, 0.4) << r.shakeNote;
    EXPECT_GT(r.X_WO.translation().z() - 0.07, 1.02) << r.shakeNote;
}

TEST(PhysicsValidation, ParallelJawHoldsAScannedCanWithItsFullSqueeze)
{
    // the UR5e's 2F-85 squeezes with ~125 N: with soft contacts (time constant 0.01 s) the can sank 9 mm into the
    // pads and crept out of the grip (0 of 4 mesh targets held); with the default stiff contacts it holds
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(1);
    GraspProblem::Config cfg;
    cfg.robot = ompl_grasp_test::sourcePath("robots/ur5e_2f85.urdf");
    cfg.scene = ompl_grasp_test::sourcePath("scenes/mesh_targets/scanned_can.yaml");
    cfg.basePose = BasePose{0.25, 0.0, 0.7, 0.0};
    cfg.start = std::vector<double>{0, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0};
    int planned = 0, held = 0;
    std::string reasons;
    for (int k = 0; k < 3; ++k)
    {
        GraspProblem problem(cfg);
        problem.simpleSetup().setPlanner(std::make_shared<BiGraspRRT>(problem.spaceInformation()));
        if (problem.simpleSetup().solve(ompl_grasp_test::iterationBudget(20000)) !=
            ompl::base::PlannerStatus::EXACT_SOLUTION)
            continue;
        const GraspResult g = problem.graspResult();
        if (!g.valid)
            continue;
        ++planned;
        PhysicsMotion motion;
        const PostGraspMotion post = problem.postGraspMotion(g);
        if (post.ok)
            motion.postGrasp = {{"lift", post.lift}, {"retreat", post.retreat}, {"raise", post.raise}};
        const PhysicsResult r = validateGraspPhysics(*problem.robotModel(), problem.scene().objects,
                                                     problem.config().target, g.preGraspState, g.graspState,
                                                     g.preshape, g.handJoints, motion);
        held += r.pass ? 1 : 0;
        reasons += r.pass ? "" : r.reason + "; ";
    }
    EXPECT_EQ(planned, 3);
    EXPECT_GE(held, 2) << reasons;  // 3 of 3 in the Release build; one may differ where rounding changes the plan
}

TEST(PhysicsValidation, OpenedFingersHoldAWideCanAndAreNotPushedOpen)
{
    // a 0.12 m can (wider than the straight fingers' 0.081 m gap), planned by BiGraspRRT with opened fingers and
    // replayed with the planned post-grasp motion: it holds, and no finger ends below its (negative) preshape angle
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    std::string yaml = ompl_grasp_test::readFile(ompl_grasp_test::sourcePath("scenes/shape_cylinder.yaml"));
    yaml.replace(yaml.find("dimensions: [0.12, 0.03]"), 24, "dimensions: [0.12, 0.06]");
    const std::string path = (ompl_grasp_test::processTempDir("ompl_grasp_test") / "wide_can.yaml").string();
    std::ofstream(path) << yaml;
    GraspProblem::Config cfg;
    cfg.robot = ompl_grasp_test::robotUrdf();
    cfg.scene = path;
    ompl::RNG::setSeed(1);
    GraspProblem problem(cfg);
    ASSERT_TRUE(solvedByBiGraspRRT(problem));
    const GraspResult g = problem.graspResult();
    ASSERT_TRUE(g.valid) << g.reason;
    EXPECT_GT(g.fingerOpening, 0.0);
    const RobotModel &model = *problem.robotModel();
    const PhysicsResult r = validateGraspPhysics(model, problem.scene().objects, problem.config().target,
                                                 g.preGraspState, g.graspState, g.preshape, g.handJoints);
    EXPECT_TRUE(r.pass) << r.reason;
    for (const char *j : {"bh_j12", "bh_j22", "bh_j32"})
    {
        const int k = model.handJointIndex(j);
        EXPECT_NEAR(g.preshape[k], -g.fingerOpening, 1e-12) << j;
        EXPECT_GE(r.closedHand[k], g.preshape[k] - 1e-9) << j;
    }
}

TEST(PhysicsValidation, CirclePreshapeGraspOfABallHoldsWithTheSynchronisedClose)
{
    // a circle-preshape grasp (sphere_directions only) of the 0.08 m ball: F3's knuckle is nearer the ball than F1's
    // and F2's, so at one closing speed F3 touches first and rolls the ball out; closed as the trajectory
    // interpolates the hand (every finger at its planned contact at once) it holds
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    GraspProblem::Config cfg;
    cfg.robot = ompl_grasp_test::robotUrdf();
    cfg.scene = ompl_grasp_test::sourcePath("scenes/shape_sphere.yaml");
    cfg.goal.approach.ruleWeights = {1.0, 0.0};  // sphere_directions, sphere_two_opposing_one
    ompl::RNG::setSeed(1);
    GraspProblem problem(cfg);
    ASSERT_TRUE(solvedByBiGraspRRT(problem));
    const GraspResult g = problem.graspResult();
    ASSERT_TRUE(g.valid) << g.reason;
    ASSERT_NEAR(g.spread, spread::circle, 1e-9);
    auto run = [&](bool synchronised) {
        PhysicsOptions o;
        o.synchronisedClose = synchronised;
        return validateGraspPhysics(*problem.robotModel(), problem.scene().objects, problem.config().target,
                                    g.preGraspState, g.graspState, g.preshape, g.handJoints, o);
    };
    const PhysicsResult r = run(true);
    EXPECT_TRUE(r.pass) << r.reason;
    EXPECT_GE(r.handContacts, 3);
    const PhysicsResult unsynchronised = run(false);
    EXPECT_FALSE(unsynchronised.pass) << "drift " << unsynchronised.drift;
}

// ---- replayPickAndPlace (the conveyor's physics check) ----

namespace
{
    /** A piecewise-linear joint path through \a q at times \a t (clamped at the ends). */
    std::function<ArmVector(double)> polyline(std::vector<double> t, std::vector<ArmVector> q)
    {
        return [t = std::move(t), q = std::move(q)](double s) {
            if (s <= t.front())
                return q.front();
            for (std::size_t k = 1; k < t.size(); ++k)
                if (s <= t[k])
                    return ArmVector(q[k - 1] + (q[k] - q[k - 1]) * ((s - t[k - 1]) / (t[k] - t[k - 1])));
            return q.back();
        };
    }
}  // namespace

TEST(PhysicsReplay, PickLiftAndReleaseOntoTheTable)
{
    const PlannedGrasp &p = plannedGrasp();
    ASSERT_TRUE(p.grasp.valid) << p.grasp.reason;
    const RobotModel &model = *p.problem->robotModel();
    const std::vector<ArmVector> lift = straightMove(model, p.grasp.graspState, Eigen::Vector3d(0, 0, 0.1));
    std::vector<double> t{0.0, 0.3, 0.8, 1.6};
    std::vector<ArmVector> q{p.grasp.preGraspState, p.grasp.preGraspState, p.grasp.graspState, p.grasp.graspState};
    for (std::size_t k = 1; k < lift.size(); ++k)
    {
        t.push_back(1.6 + 1.0 * static_cast<double>(k) / (lift.size() - 1));
        q.push_back(lift[k]);
    }
    PickPlaceScript s;
    s.arm = polyline(t, q);
    s.hand = [&](double) { return Eigen::VectorXd(p.grasp.preshape); };
    s.closeStart = 0.8;
    s.closedHand = p.grasp.handJoints;
    s.releaseStart = 3.0;
    s.releaseEnd = 3.3;
    s.duration = 3.5;
    s.settleTime = 2.0;  // a can dropped 0.1 m onto its base may rock on its rim for a second
    const PickPlaceResult r = replayPickAndPlace(model, p.problem->scene().objects, "Target", s);
    EXPECT_FALSE(r.unstable) << r.reason;
    EXPECT_TRUE(r.lifted);
    EXPECT_LE(r.drift, 0.02);
    EXPECT_GE(r.handContacts, 2);
    EXPECT_TRUE(r.hitWhileHeld.empty()) << r.hitWhileHeld;
    // released 0.1 m up, it falls back onto the table and comes to rest there
    EXPECT_EQ(r.restingOn, "table_top");
    EXPECT_TRUE(r.atRest);
    EXPECT_NEAR(r.simulatedTime, 5.5, 0.01);
    EXPECT_NEAR(static_cast<double>(r.trace.size()), 5.5 / s.traceInterval + 1, 1.5);
    // the same input, the same result
    const PickPlaceResult again = replayPickAndPlace(model, p.problem->scene().objects, "Target", s);
    EXPECT_EQ(again.X_WO.translation(), r.X_WO.translation());
}

TEST(PhysicsReplay, ObjectsRideTheMovingSupport)
{
    const Inputs in;
    PickPlaceScript s;
    s.arm = [&](double) { return in.q; };
    s.hand = [&](double) { return Eigen::VectorXd(in.open); };
    s.closedHand = in.open;
    s.closeStart = 0.9;
    s.releaseStart = s.releaseEnd = s.duration = 1.0;
    s.settleTime = 0.0;
    s.movingSupport = "table_top";
    s.supportVelocity = Eigen::Vector3d(0.1, 0.0, 0.0);
    s.targetVelocity = s.supportVelocity;
    const Eigen::Vector3d start = in.scene.object("Target").primitives[0].X_WS.translation();
    const PickPlaceResult r = replayPickAndPlace(*in.model, in.scene.objects, "Target", s);
    EXPECT_FALSE(r.unstable) << r.reason;
    EXPECT_FALSE(r.lifted);
    EXPECT_EQ(r.restingOn, "table_top");
    EXPECT_FALSE(r.atRest);  // it moves with the belt
    const Eigen::Vector3d moved = r.X_WO.translation() - start;
    EXPECT_NEAR(moved.x(), 0.1, 0.01) << moved.transpose();
    EXPECT_NEAR(moved.y(), 0.0, 0.005);
    EXPECT_NEAR(moved.z(), 0.0, 0.005);
    // a still support: the object stays
    s.movingSupport.clear();
    s.supportVelocity.setZero();
    s.targetVelocity.setZero();
    const PickPlaceResult still = replayPickAndPlace(*in.model, in.scene.objects, "Target", s);
    EXPECT_LT((still.X_WO.translation() - start).norm(), 0.003);
    EXPECT_TRUE(still.atRest);
}

TEST(PhysicsReplay, BadScriptsAreErrorsNamingTheField)
{
    const Inputs in;
    PickPlaceScript good;
    good.arm = [&](double) { return in.q; };
    good.hand = [&](double) { return Eigen::VectorXd(in.open); };
    good.closedHand = in.open;
    good.closeStart = 0.1;
    good.releaseStart = good.releaseEnd = good.duration = 0.2;
    auto expectError = [&](PickPlaceScript s, const std::string &needle) {
        try
        {
            replayPickAndPlace(*in.model, in.scene.objects, "Target", s);
            ADD_FAILURE() << "no error for " << needle;
        }
        catch (const Error &e)
        {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    };
    PickPlaceScript s = good;
    s.arm = nullptr;
    expectError(s, "script.arm");
    s = good;
    s.closeStart = 0.3;
    expectError(s, "closeStart < releaseStart");
    s = good;
    s.duration = std::numeric_limits<double>::quiet_NaN();
    expectError(s, "script.duration");
    s = good;
    s.closedHand = Eigen::VectorXd::Zero(1);
    expectError(s, "script.closedHand");
    s = good;
    s.hand = [](double) { return Eigen::VectorXd::Zero(2); };
    expectError(s, "wrong size");
    s = good;
    s.movingSupport = "nope";
    s.supportVelocity = Eigen::Vector3d(0.1, 0, 0);
    expectError(s, "unknown moving object 'nope'");
    s = good;
    s.supportVelocity = Eigen::Vector3d(0.1, 0, 0);
    expectError(s, "without script.movingSupport");
    s = good;
    s.targetVelocity = Eigen::Vector3d(50, 0, 0);
    expectError(s, "10 m/s");
    EXPECT_NO_THROW(replayPickAndPlace(*in.model, in.scene.objects, "Target", good));
}
