/* Robots other than the WAM (issue 15): the bundled Panda + Franka Hand and UR5e (6 joints) + parallel gripper, and an
   arm with a revolute-jaw gripper that the library has never seen, built here from a URDF and a hand file alone. */
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/ompl_plugins/BiGraspRRT.h"
#include "ompl_grasp/ompl_plugins/GraspProblem.h"
#include "ompl_grasp/state_spaces/ArmStateSpace.h"
#include "ompl_grasp/validity/CertifiedMotionValidator.h"
#include "ompl_grasp/validity/CollisionScene.h"
#include "ompl_grasp/validity/HandModel.h"
#include "../bundled_scenes.h"

using namespace ompl_grasp;
using ompl_grasp_test::iterationBudget;

namespace
{
    // termination-condition evaluations (the goal search counts one per grasp attempt): 4x test_planners.cpp's, the
    // Panda's numerical IK and narrow jaw take more attempts per grasp than the WAM
    constexpr long kBudget = 20000;

    /** Plans with BiGraspRRT and checks the result: an exact solution whose states and motions are valid, a valid
        grasp with at least the hand's minimum contacts, all of them on hand links. */
    GraspResult planAndCheck(const GraspProblem::Config &cfg, int seed)
    {
        ompl::RNG::setSeed(seed);
        GraspProblem problem(cfg);
        auto planner = std::make_shared<BiGraspRRT>(problem.spaceInformation());
        problem.simpleSetup().setPlanner(planner);
        EXPECT_EQ(problem.simpleSetup().solve(iterationBudget(kBudget)), ompl::base::PlannerStatus::EXACT_SOLUTION)
            << cfg.scene << " seed " << seed;
        if (!problem.simpleSetup().haveExactSolutionPath())
            return {};
        auto &path = problem.simpleSetup().getSolutionPath();
        const auto si = problem.spaceInformation();
        for (std::size_t i = 0; i < path.getStateCount(); ++i)
            EXPECT_TRUE(si->isValid(path.getState(i))) << "state " << i;
        for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
            EXPECT_TRUE(si->checkMotion(path.getState(i), path.getState(i + 1))) << "motion " << i;
        const GraspResult r = problem.graspResult();
        EXPECT_TRUE(r.valid) << r.reason;
        const HandModel &hand = problem.goalRegion()->graspChecker().hand();
        EXPECT_GE(static_cast<int>(r.contacts.size()), problem.robotModel()->hand().minContacts);
        for (const Contact &c : r.contacts)
            EXPECT_TRUE(hand.isHandLink(c.link));
        return r;
    }

    /** A 7-joint arm with a two-finger revolute gripper (or, with \a threeFingers, a hand of three two-joint fingers:
        one on one side of the palm, two on the other; with \a sixJoints, its third joint fixed: a 6-joint arm), written
        here: nothing in the library knows its names. */
    std::string testArmUrdf(bool threeFingers = false, bool sixJoints = false)
    {
        std::ostringstream u;
        auto cyl = [&](double len, double r, const char *xyz, const char *rpy = "0 0 0") {
            u << "<collision><origin xyz=\"" << xyz << "\" rpy=\"" << rpy << "\"/><geometry><cylinder length=\"" << len
              << "\" radius=\"" << r << "\"/></geometry></collision>";
        };
        auto box = [&](const char *size, const char *xyz) {
            u << "<collision><origin xyz=\"" << xyz << "\"/><geometry><box size=\"" << size << "\"/></geometry></collision>";
        };
        auto joint = [&](const char *name, const char *type, const char *parent, const char *child, const char *xyz,
                         const char *axis, double lo, double hi) {
            u << "<joint name=\"" << name << "\" type=\"" << type << "\"><parent link=\"" << parent
              << "\"/><child link=\"" << child << "\"/><origin xyz=\"" << xyz << "\" rpy=\"0 0 0\"/><axis xyz=\"" << axis
              << "\"/><limit lower=\"" << lo << "\" upper=\"" << hi << "\" velocity=\"1.5\" effort=\"50\"/></joint>\n";
        };
        u << "<?xml version=\"1.0\"?>\n<robot name=\"test_arm\">\n";
        u << "<link name=\"base\">";
        cyl(0.2, 0.08, "0 0 0.1");
        u << "</link>\n";
        joint("j1", "revolute", "base", "l1", "0 0 0.2", "0 0 1", -2.9, 2.9);
        u << "<link name=\"l1\">";
        cyl(0.12, 0.07, "0 0 0.06");
        u << "</link>\n";
        joint("j2", "revolute", "l1", "l2", "0 0 0.15", "0 1 0", -2.0, 2.0);
        u << "<link name=\"l2\">";
        cyl(0.28, 0.05, "0 0 0.17");
        u << "</link>\n";
        joint("j3", sixJoints ? "fixed" : "revolute", "l2", "l3", "0 0 0.32", "0 0 1", -2.9, 2.9);
        u << "<link name=\"l3\"/>\n";
        joint("j4", "revolute", "l3", "l4", "0.03 0 0.05", "0 1 0", -0.1, 2.8);
        u << "<link name=\"l4\">";
        cyl(0.25, 0.04, "-0.03 0 0.16");
        u << "</link>\n";
        joint("j5", "revolute", "l4", "l5", "-0.03 0 0.3", "0 0 1", -2.9, 2.9);
        u << "<link name=\"l5\"/>\n";
        joint("j6", "revolute", "l5", "l6", "0 0 0", "0 1 0", -1.9, 1.9);
        u << "<link name=\"l6\">";
        cyl(0.06, 0.04, "0 0 0.03");
        u << "</link>\n";
        joint("j7", "revolute", "l6", "l7", "0 0 0.07", "0 0 1", -2.9, 2.9);
        u << "<link name=\"l7\"/>\n";
        u << "<joint name=\"gripper_mount\" type=\"fixed\"><parent link=\"l7\"/><child link=\"palm\"/>"
             "<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/></joint>\n";
        u << "<link name=\"palm\">";
        box("0.13 0.05 0.04", "0 0 0.02");
        u << "</link>\n";
        if (threeFingers)
        {
            // two-joint fingers pivoting about the palm's y axis: a at x = -0.05, b and c at x = +0.05, y = +-0.03
            const char *names[3] = {"a", "b", "c"}, *origins[3] = {"-0.05 0 0.04", "0.05 0.03 0.04", "0.05 -0.03 0.04"};
            const char *axes[3] = {"0 1 0", "0 -1 0", "0 -1 0"};
            for (int f = 0; f < 3; ++f)
            {
                const std::string n = names[f], l1 = "finger_" + n + "1", l2 = "finger_" + n + "2";
                joint((l1 + "_joint").c_str(), "revolute", "palm", l1.c_str(), origins[f], axes[f], 0.0, 1.2);
                u << "<link name=\"" << l1 << "\">";
                box("0.015 0.02 0.05", "0 0 0.025");
                u << "</link>\n";
                joint((l2 + "_joint").c_str(), "revolute", l1.c_str(), l2.c_str(), "0 0 0.05", axes[f], 0.0, 1.2);
                u << "<link name=\"" << l2 << "\">";
                box("0.015 0.02 0.04", "0 0 0.02");
                u << "</link>\n";
            }
            u << "<joint name=\"tcp_joint\" type=\"fixed\"><parent link=\"palm\"/><child link=\"tcp\"/>"
                 "<origin xyz=\"0 0 0.095\" rpy=\"0 0 0\"/></joint>\n<link name=\"tcp\"/>\n</robot>\n";
            return u.str();
        }
        // fingers pivot about the palm's y axis, 0.05 m either side of its centre; they close by turning inward
        joint("finger_a_joint", "revolute", "palm", "finger_a", "-0.05 0 0.04", "0 1 0", 0.0, 0.6);
        u << "<link name=\"finger_a\">";
        box("0.015 0.02 0.08", "0 0 0.04");
        u << "</link>\n";
        joint("finger_b_joint", "revolute", "palm", "finger_b", "0.05 0 0.04", "0 -1 0", 0.0, 0.6);
        u << "<link name=\"finger_b\">";
        box("0.015 0.02 0.08", "0 0 0.04");
        u << "</link>\n";
        u << "<joint name=\"tcp_joint\" type=\"fixed\"><parent link=\"palm\"/><child link=\"tcp\"/>"
             "<origin xyz=\"0 0 0.095\" rpy=\"0 0 0\"/></joint>\n<link name=\"tcp\"/>\n</robot>\n";
        return u.str();
    }

    const char *kTestGripper = R"(family: parallel_jaw
palm_link: palm
grasp_frame: tcp
mount_joint: gripper_mount
fingers:
  - {name: a, joints: [finger_a_joint], close_direction: 1}
  - {name: b, joints: [finger_b_joint], close_direction: 1}
finger_force: {min: 10, max: 40}
ready: [0, 0.3, 0, 1.8, 0, 1.0, 0]
)";

    const char *kThreeFingerHand = R"(family: multi_finger
palm_link: palm
grasp_frame: tcp
mount_joint: gripper_mount
fingers:
  - {name: a, joints: [finger_a1_joint, finger_a2_joint], coupling: [1, 0.5], close_direction: 1}
  - {name: b, joints: [finger_b1_joint, finger_b2_joint], coupling: [1, 0.5], close_direction: 1}
  - {name: c, joints: [finger_c1_joint, finger_c2_joint], coupling: [1, 0.5], close_direction: 1}
finger_force: {min: 5, max: 30}
ready: [0, 0.3, 0, 1.8, 0, 1.0, 0]
)";
}  // namespace

namespace
{
    /** One scene per test: OMPL takes a seed only before its first random number in the process. */
    void pandaPlansOn(const char *scene, int seed)
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        GraspProblem::Config cfg = ompl_grasp_test::sceneConfig(scene);
        cfg.robot = ompl_grasp_test::sourcePath("robots/panda.urdf");
        const GraspResult r = planAndCheck(cfg, seed);
        EXPECT_EQ(r.scorer, "lp") << scene;  // the parallel jaw's default scorer
    }
}  // namespace

TEST(OtherRobots, PandaPlansOnTheTable)
{
    pandaPlansOn("motion_bench_maker/table", 3);
}

TEST(OtherRobots, PandaPlansInTheBox)
{
    pandaPlansOn("motion_bench_maker/box", 3);
}

TEST(OtherRobots, PandaPlansOnTheBookshelf)
{
    pandaPlansOn("motion_bench_maker/bookshelf_small", 3);
}

TEST(OtherRobots, Ur5ePlansInTheBoxFromItsPlacement)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    GraspProblem::Config cfg = ompl_grasp_test::sceneConfig("motion_bench_maker/box");
    cfg.robot = ompl_grasp_test::sourcePath("robots/ur5e_2f85.urdf");
    planAndCheck(cfg, 3);  // ompl_grasp.robots.ur5e places it; the start is its ready configuration
}

TEST(OtherRobots, Ur5ePlansOnTheBookshelfFromItsPlacement)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    GraspProblem::Config cfg = ompl_grasp_test::sceneConfig("motion_bench_maker/bookshelf_small");
    cfg.robot = ompl_grasp_test::sourcePath("robots/ur5e_2f85.urdf");
    planAndCheck(cfg, 3);
}

TEST(OtherRobots, ParallelJawGraspsKeepTheJawsSquareAndThePostureSeedIsOptional)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    // the parallel jaw's candidates do not turn the closing direction (flat pads touch at one edge when turned);
    // the BarrettHand's keep the full tilt and roll
    GraspProblem::Config cfg = ompl_grasp_test::sceneConfig("motion_bench_maker/table");
    GraspProblem wam(cfg);
    EXPECT_FALSE(std::isfinite(wam.goalRegion()->options().approach.maxClosingTurn));
    cfg.robot = ompl_grasp_test::sourcePath("robots/panda.urdf");
    GraspProblem panda(cfg);
    EXPECT_EQ(panda.goalRegion()->options().approach.maxClosingTurn, 0.0);
    cfg.goal.approach.maxClosingTurn = 0.05;  // a value given is kept
    EXPECT_EQ(GraspProblem(cfg).goalRegion()->options().approach.maxClosingTurn, 0.05);
    // grasps are found with and without the start state as the IK posture seed
    for (bool posture : {true, false})
    {
        cfg.goal.ikPostureSeed = posture;
        GraspProblem p(cfg);
        Grasp g;
        int found = 0;
        for (int k = 0; k < 40 && found < 2; ++k)
            found += p.goalRegion()->findGrasp(g) ? 1 : 0;
        EXPECT_EQ(found, 2) << "posture seed " << posture;
        for (std::size_t i = 0; i < p.goalRegion()->graspCount(); ++i)
            EXPECT_TRUE(p.robotModel()->withinArmLimits(p.goalRegion()->grasp(i).q));
    }
    ArmVector outside = panda.startState();
    outside[0] = 10.0;
    EXPECT_ERROR_MATCHES(panda.goalRegion()->setIkPostureSeed(outside), "setIkPostureSeed: .*within the arm's joint limits");
}

TEST(OtherRobots, AStartWrittenForAnotherRobotIsRefusedSayingWhatToDo)
{
    // shape_cylinder.yaml does not place the Panda: its top-level start is the WAM's folded pose, outside the
    // Panda's limits; the error names the scene field, the joints and the fix
    GraspProblem::Config cfg = ompl_grasp_test::sceneConfig("shape_cylinder");
    cfg.robot = ompl_grasp_test::sourcePath("robots/panda.urdf");
    EXPECT_ERROR_MATCHES(GraspProblem p(cfg), "shape_cylinder.yaml: ompl_grasp.start: outside the joint limits of robot "
                                              "'panda': panda_joint2=-1.9 not in .*place it under ompl_grasp.robots.panda");
    cfg.start = std::vector<double>{0, -0.3, 0, -2.2, 0, 2.0, 0.8};  // a start given for it is used
    EXPECT_NO_THROW(GraspProblem p(cfg));
}

TEST(OtherRobots, ABallWiderThanTheJawsIsRefusedSayingHowWide)
{
    // a 0.1 m ball for the Panda's 0.08 m jaws: no candidate at all, and the reason gives both widths
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    std::string yaml = ompl_grasp_test::readFile(ompl_grasp_test::sourcePath("scenes/motion_bench_maker/table.yaml"));
    const std::string can = "type: cylinder\n          dimensions: [0.12, 0.03]";
    ASSERT_NE(yaml.find(can), std::string::npos);
    yaml.replace(yaml.find(can), can.size(), "type: sphere\n          dimensions: [0.05]");
    GraspProblem::Config cfg;
    cfg.robot = ompl_grasp_test::sourcePath("robots/panda.urdf");
    cfg.scene = ompl_grasp_test::writeTemp("wide_ball.yaml", yaml);
    GraspProblem p(cfg);
    Grasp g;
    for (int k = 0; k < 20; ++k)
        EXPECT_FALSE(p.goalRegion()->findGrasp(g));
    EXPECT_TRUE(std::regex_search(p.goalRegion()->failureReason(),
                                  std::regex("does not fit the hand for any approach rule: the narrowest width the "
                                             "fingers would close across is 0.1 m, wider than the open hand's "
                                             "aperture 0.0[78][0-9]* m")))
        << p.goalRegion()->failureReason();
}

TEST(OtherRobots, AnArmTheLibraryHasNeverSeenPlansFromItsUrdfAndHandFileAlone)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const std::filesystem::path dir = ompl_grasp_test::processTempDir("ompl_grasp_test_arm");
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "test_arm.urdf") << testArmUrdf();
    std::ofstream(dir / "test_arm.hand.yaml") << kTestGripper;  // found beside the URDF
    GraspProblem::Config cfg = ompl_grasp_test::sceneConfig("motion_bench_maker/table");
    cfg.robot = (dir / "test_arm.urdf").string();
    cfg.basePose = BasePose{0.3, 0, 0.55, 0};
    cfg.start = std::vector<double>{0, 0.3, 0, 1.8, 0, 1.0, 0};  // its ready configuration (the scene's start is the WAM's)
    GraspProblem probe(cfg);
    EXPECT_EQ(probe.robotModel()->hand().family, HandFamily::ParallelJaw);
    EXPECT_EQ(probe.robotModel()->graspFrame(), probe.robotModel()->linkIndex("tcp"));
    const HandGeometry g = probe.goalRegion()->graspChecker().hand().openGeometry();
    EXPECT_NEAR(g.aperture, 0.1 - 0.015, 1e-9);
    planAndCheck(cfg, 5);
}

TEST(OtherRobots, ASixJointArmTheLibraryHasNeverSeenPlansFromItsUrdfAndHandFileAlone)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const std::filesystem::path dir = ompl_grasp_test::processTempDir("ompl_grasp_test_arm6");
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "arm6.urdf") << testArmUrdf(false, true);
    std::string hand = kTestGripper;
    hand.replace(hand.find("ready: [0, 0.3, 0, 1.8, 0, 1.0, 0]"), 34, "ready: [0, 0.3, 1.8, 0, 1.0, 0]");
    std::ofstream(dir / "arm6.hand.yaml") << hand;
    GraspProblem::Config cfg = ompl_grasp_test::sceneConfig("motion_bench_maker/table");
    cfg.robot = (dir / "arm6.urdf").string();
    cfg.basePose = BasePose{0.3, 0, 0.55, 0};
    cfg.start = std::vector<double>{0, 0.3, 1.8, 0, 1.0, 0};
    {
        GraspProblem probe(cfg);
        EXPECT_EQ(probe.robotModel()->armDof(), 6);
        EXPECT_EQ(probe.spaceInformation()->getStateDimension(), 6u);
    }
    planAndCheck(cfg, 5);
}

TEST(OtherRobots, AGraspFrameMissingFromTheUrdfIsReported)
{
    const std::filesystem::path dir = ompl_grasp_test::processTempDir("ompl_grasp_test_arm_nogf");
    std::filesystem::create_directories(dir);
    std::string urdf = testArmUrdf();
    urdf.replace(urdf.find("<link name=\"tcp\"/>"), 18, "<link name=\"tool\"/>");
    urdf.replace(urdf.find("<child link=\"tcp\"/>"), 19, "<child link=\"tool\"/>");
    std::ofstream(dir / "arm.urdf") << urdf;
    std::ofstream(dir / "arm.hand.yaml") << kTestGripper;
    EXPECT_ERROR_MATCHES(RobotModel::fromUrdfFile((dir / "arm.urdf").string()),
                         "arm.urdf: URDF has no link 'tcp' \\(the grasp frame; field 'grasp_frame' of .*arm.hand.yaml\\)");
}

TEST(OtherRobots, ASixJointArmPlansAndItsPathIsCertified)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(2);
    // a scene that does not place the UR5e: its start is the WAM's 7 values, refused with the count and what to do
    GraspProblem::Config box = ompl_grasp_test::sceneConfig("shape_cylinder");
    box.robot = ompl_grasp_test::sourcePath("robots/ur5e_2f85.urdf");
    box.basePose = BasePose{0.3, 0, 0.75, 0};
    EXPECT_ERROR_MATCHES(GraspProblem p(box), "ompl_grasp.start: expected 6 values, got 7 \\(robot 'ur5e' has 6 arm "
                                              "joints; give a start for it, or place it under ompl_grasp.robots.ur5e");
    // the table scene places it (ompl_grasp.robots.ur5e); the start is its ready configuration
    GraspProblem::Config cfg = ompl_grasp_test::sceneConfig("motion_bench_maker/table");
    cfg.robot = box.robot;
    GraspProblem problem(cfg);
    EXPECT_LT((problem.startState() - (ArmVector() << 0, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0, 0).finished())
                  .norm(),
              1e-9);
    ASSERT_EQ(problem.spaceInformation()->getStateDimension(), 6u);
    EXPECT_EQ(problem.spaceInformation()->getStateSpace()->as<ompl::base::RealVectorStateSpace>()->getDimensionName(5),
              "wrist_3_joint");
    problem.simpleSetup().setPlanner(std::make_shared<BiGraspRRT>(problem.spaceInformation()));
    ASSERT_EQ(problem.simpleSetup().solve(iterationBudget(kBudget)), ompl::base::PlannerStatus::EXACT_SOLUTION);
    const GraspResult r = problem.graspResult();
    ASSERT_TRUE(r.valid) << r.reason;
    EXPECT_EQ(r.graspState[6], 0.0);
    const auto path = problem.executionPath();
    ASSERT_GE(path.getStateCount(), 2u);
    CertifiedMotionValidator certifier(problem.spaceInformation(), problem.collisionScene(),
                                       problem.goalRegion()->graspChecker().hand().preshape(0.0));
    // the transfer up to the pre-grasp travels with the open hand (the last segment is the approach)
    for (std::size_t i = 0; i + 2 < path.getStateCount(); ++i)
    {
        const ArmVector a = ArmStateSpace::toArm(path.getState(i)), b = ArmStateSpace::toArm(path.getState(i + 1));
        EXPECT_EQ(a[6], 0.0);
        EXPECT_TRUE(certifier.certify(a, b).certified()) << "segment " << i;
    }
}

TEST(OtherRobots, AThreeFingerHandClosesEachFingerUntilItsLinksTouchAndPlans)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const std::filesystem::path dir = ompl_grasp_test::processTempDir("ompl_grasp_test_three_finger");
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "arm3.urdf") << testArmUrdf(true);
    std::ofstream(dir / "arm3.hand.yaml") << kThreeFingerHand;
    GraspProblem::Config cfg = ompl_grasp_test::sceneConfig("motion_bench_maker/table");
    cfg.robot = (dir / "arm3.urdf").string();
    cfg.basePose = BasePose{0.3, 0, 0.55, 0};
    cfg.start = std::vector<double>{0, 0.3, 0, 1.8, 0, 1.0, 0};
    {
        GraspProblem probe(cfg);
        const HandModel &hand = probe.goalRegion()->graspChecker().hand();
        EXPECT_EQ(hand.family(), HandFamily::MultiFinger);
        EXPECT_EQ(hand.motorCount(), 3);
        EXPECT_NEAR(hand.openGeometry().aperture, 0.1 - 0.015, 1e-9);
    }
    const GraspResult r = planAndCheck(cfg, 4);
    ASSERT_TRUE(r.valid) << r.reason;
    // every finger closed past its open state; a finger whose first link touched has its second joint further on
    const RobotModelPtr model = RobotModel::fromUrdfFile(cfg.robot);
    int touching = 0;
    for (const char *f : {"a", "b", "c"})
    {
        const std::string n(f);
        const double q1 = r.handJoints[model->handJointIndex("finger_" + n + "1_joint")];
        const double q2 = r.handJoints[model->handJointIndex("finger_" + n + "2_joint")];
        EXPECT_GT(q1 + q2, 0.0) << f;
        for (const Contact &c : r.contacts)
            touching += model->links()[c.link].name.rfind("finger_" + n, 0) == 0 ? 1 : 0;
    }
    EXPECT_GE(touching, 2);
}

TEST(OtherRobots, AMultiFingerHandNeedsTwoFingers)
{
    EXPECT_ERROR_MATCHES(parseHandDescription("family: multi_finger\npalm_link: palm\nfingers:\n  - {joints: [j]}\n",
                                              "one.hand.yaml"),
                         "one.hand.yaml: field 'fingers': a multi_finger hand has at least 2 fingers, got 1");
}
