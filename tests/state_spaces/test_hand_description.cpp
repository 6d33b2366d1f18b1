/* Hand description files, prismatic joints, the bundled Panda model and arms with 6 joints (the bundled UR5e). */
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/state_spaces/IkSolver.h"
#include "ompl_grasp/state_spaces/RobotModel.h"
#include "../test_common.h"

using namespace ompl_grasp;

namespace
{
    std::string pandaUrdf()
    {
        return ompl_grasp_test::sourcePath("robots/panda.urdf");
    }

    /** The Panda model loaded with a hand description given as YAML text. */
    RobotModelPtr pandaWithHand(const std::string &yaml)
    {
        RobotModelOptions o;
        o.hand = parseHandDescription(yaml, "test.hand.yaml");
        return RobotModel::fromUrdfFile(pandaUrdf(), o);
    }

    const char *kPandaHand = R"(
family: parallel_jaw
palm_link: panda_hand
mount_joint: panda_hand_joint
fingers:
  - {name: left, joints: [panda_finger_joint1], close_direction: -1}
  - {name: right, joints: [panda_finger_joint2], close_direction: -1}
)";

    /** Craig's modified DH transform: Rx(alpha) Tx(a) Rz(theta) Tz(d). */
    Eigen::Isometry3d mdh(double a, double d, double alpha, double theta)
    {
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.rotate(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()));
        X.translate(Eigen::Vector3d(a, 0, 0));
        X.rotate(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
        X.translate(Eigen::Vector3d(0, 0, d));
        return X;
    }
}  // namespace

TEST(HandDescription, WamHandFileMatchesTheBuiltInDescription)
{
    const RobotModelPtr file = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
    RobotModelOptions builtIn;
    builtIn.hand = defaultBarrettHand();
    const RobotModelPtr code = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf(), builtIn);
    EXPECT_NE(file->hand().source.find("wam7_bh280.hand.yaml"), std::string::npos);
    ASSERT_EQ(file->hand().fingers.size(), 3u);
    for (std::size_t f = 0; f < 3; ++f)
    {
        EXPECT_EQ(file->hand().fingers[f].jointIds, code->hand().fingers[f].jointIds);
        EXPECT_EQ(file->hand().fingers[f].linkIds, code->hand().fingers[f].linkIds);
    }
    EXPECT_EQ(file->hand().contactLinkIds, code->hand().contactLinkIds);
    EXPECT_EQ(file->openHand(), code->openHand());
    for (std::size_t l = 0; l < file->links().size(); ++l)
        EXPECT_EQ(file->links()[l].isHand, code->links()[l].isHand) << file->links()[l].name;
}

TEST(HandDescription, PandaLoadsWithItsHandFile)
{
    const RobotModelPtr m = RobotModel::fromUrdfFile(pandaUrdf());
    EXPECT_EQ(m->name(), "panda");
    EXPECT_EQ(m->hand().family, HandFamily::ParallelJaw);
    ASSERT_EQ(m->hand().fingers.size(), 2u);
    EXPECT_EQ(m->hand().minContacts, 2);
    ASSERT_EQ(m->hand().ready.size(), 7u);
    ASSERT_EQ(m->handDof(), 2);
    // open: both fingers at 0.04 m (they close toward 0)
    const Eigen::VectorXd open = m->openHand();
    EXPECT_DOUBLE_EQ(open[0], 0.04);
    EXPECT_DOUBLE_EQ(open[1], 0.04);
    EXPECT_TRUE(m->links()[m->linkIndex("panda_leftfinger")].isHand);
    EXPECT_FALSE(m->links()[m->linkIndex("panda_link7")].isHand);
    EXPECT_EQ(m->joints()[m->hand().fingers[0].jointIds[0]].type, JointType::Prismatic);
}

TEST(HandDescription, PandaForwardKinematicsMatchesTheModifiedDhTable)
{
    const RobotModelPtr m = RobotModel::fromUrdfFile(pandaUrdf());
    const double pi = M_PI;
    const double a[7] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088}, d[7] = {0.333, 0, 0.316, 0, 0.384, 0, 0};
    const double alpha[7] = {0, -pi / 2, pi / 2, pi / 2, -pi / 2, pi / 2, pi / 2};
    ompl::RNG rng(7);
    RobotData data(*m);
    for (int trial = 0; trial < 200; ++trial)
    {
        ArmVector q;
        for (int i = 0; i < 7; ++i)
            q[i] = rng.uniformReal(m->armLower()[i], m->armUpper()[i]);
        forwardKinematics(*m, data, q, m->openHand());
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        for (int i = 0; i < 7; ++i)
            X = X * mdh(a[i], d[i], alpha[i], q[i]);
        X.translate(Eigen::Vector3d(0, 0, 0.107));                                 // flange
        X.rotate(Eigen::AngleAxisd(-pi / 4, Eigen::Vector3d::UnitZ()));             // hand
        X.translate(Eigen::Vector3d(0, 0, 0.1034));                                // TCP
        X.rotate(Eigen::AngleAxisd(pi / 2, Eigen::Vector3d::UnitZ()));              // G x = closing axis
        EXPECT_LT((X.matrix() - data.X_WL[m->graspFrame()].matrix()).norm(), 1e-9);
    }
}

TEST(HandDescription, PrismaticFingerMovesAlongItsAxis)
{
    const RobotModelPtr m = RobotModel::fromUrdfFile(pandaUrdf());
    RobotData data(*m);
    Eigen::VectorXd h = m->openHand();
    const ArmVector q = ArmVector::Zero();
    forwardKinematics(*m, data, q, h);
    const int left = m->linkIndex("panda_leftfinger"), hand = m->linkIndex("panda_hand");
    const Eigen::Vector3d p0 = data.X_WL[hand].inverse() * data.X_WL[left].translation();
    h[m->joints()[m->hand().fingers[0].jointIds[0]].index] = 0.01;
    forwardKinematics(*m, data, q, h);
    const Eigen::Vector3d p1 = data.X_WL[hand].inverse() * data.X_WL[left].translation();
    EXPECT_NEAR(p0.y() - p1.y(), 0.03, 1e-12);
    EXPECT_NEAR(p0.z(), 0.0584, 1e-12);
}

TEST(HandDescription, BadFilesAreRejectedNamingTheField)
{
    EXPECT_ERROR_MATCHES(loadHandDescription("/nonexistent/x.hand.yaml"), "x.hand.yaml: cannot open");
    EXPECT_ERROR_MATCHES(parseHandDescription("family: [", "h.yaml"), "h.yaml: malformed YAML");
    EXPECT_ERROR_MATCHES(parseHandDescription("family: claw\npalm_link: p\nfingers: [{joints: [a]}]", "h.yaml"),
                         "h.yaml: field 'family': unknown family 'claw'");
    EXPECT_ERROR_MATCHES(parseHandDescription("family: multi_finger\npalm_link: p\nfingers: [{joints: [a]}]", "h.yaml"),
                         "field 'fingers': a multi_finger hand has at least 2 fingers, got 1");
    EXPECT_ERROR_MATCHES(parseHandDescription("family: parallel_jaw\nfingers: [{joints: [a]}]", "h.yaml"),
                         "field 'palm_link': missing");
    EXPECT_ERROR_MATCHES(parseHandDescription("family: parallel_jaw\npalm_link: p\nfingers: [{joints: [a]}]", "h.yaml"),
                         "field 'fingers': a parallel_jaw hand has 2 fingers");
    EXPECT_ERROR_MATCHES(parseHandDescription("family: parallel_jaw\npalm_link: p\nfingers: [{joints: [a], "
                                              "close_direction: 2}, {joints: [b]}]",
                                              "h.yaml"),
                         "fingers\\[0\\].close_direction': must be 1");
    EXPECT_ERROR_MATCHES(parseHandDescription("family: parallel_jaw\npalm_link: p\nfingers: [{joints: [a]}, {joints: "
                                              "[b]}]\nfinger_force: {min: 5, max: 1}",
                                              "h.yaml"),
                         "field 'finger_force': needs 0 < min <= max");
    EXPECT_ERROR_MATCHES(parseHandDescription("family: parallel_jaw\npalm_link: p\nfingers: [{joints: [a]}, {joints: "
                                              "[b]}]\ncolour: red",
                                              "h.yaml"),
                         "field 'colour': unknown field");
}

TEST(HandDescription, NamesTheUrdfLacksAreRejected)
{
    const std::string base = kPandaHand;
    auto replaced = [&](const std::string &from, const std::string &to) {
        std::string s = base;
        s.replace(s.find(from), from.size(), to);
        return s;
    };
    EXPECT_ERROR_MATCHES(pandaWithHand(replaced("panda_finger_joint1", "no_such_joint")),
                         "test.hand.yaml: field 'fingers\\[0\\].joints': the URDF has no joint 'no_such_joint'");
    EXPECT_ERROR_MATCHES(pandaWithHand(replaced("palm_link: panda_hand", "palm_link: no_link")),
                         "field 'palm_link': the URDF has no link 'no_link'");
    EXPECT_ERROR_MATCHES(pandaWithHand(replaced("mount_joint: panda_hand_joint", "mount_joint: nope")),
                         "field 'mount_joint': the URDF .* has no joint 'nope'");
    EXPECT_ERROR_MATCHES(pandaWithHand(replaced("panda_finger_joint1", "panda_joint7")),
                         "joint 'panda_joint7' belongs to the arm chain");
    EXPECT_ERROR_MATCHES(pandaWithHand(replaced("panda_finger_joint1", "panda_joint8")),
                         "joint 'panda_joint8' is fixed");
    EXPECT_ERROR_MATCHES(pandaWithHand(replaced("panda_finger_joint1", "panda_finger_joint2")),
                         "joint 'panda_finger_joint2' is in two fingers");
    // a barrett finger whose distal does not follow its proximal: not a chain
    const std::string wamBad = R"(
family: barrett
palm_link: bh_palm
mount_joint: bh_mount_joint
fingers:
  - {joints: [bh_j12, bh_j23]}
  - {joints: [bh_j22, bh_j13]}
  - {joints: [bh_j32, bh_j33]}
preshape: {joints: [bh_j11], values: [0]}
)";
    RobotModelOptions o;
    o.hand = parseHandDescription(wamBad, "wam.hand.yaml");
    EXPECT_ERROR_MATCHES(RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf(), o),
                         "field 'fingers\\[0\\].joints': not a chain: joint 'bh_j23'");
    EXPECT_ERROR_MATCHES(pandaWithHand(base + "ready: [0, 0, 0]\n"), "field 'ready': expected 7");
    EXPECT_ERROR_MATCHES(pandaWithHand(base + "ready: [0, 0, 0, 0, 0, 0, 0]\n"), "field 'ready': outside the arm");
}

TEST(HandDescription, ArmPrismaticJointAndBadLimitsAreRejected)
{
    std::string urdf = ompl_grasp_test::readFile(pandaUrdf());
    std::string prismatic = urdf;
    const std::string j4 = "<joint name=\"panda_joint4\" type=\"revolute\">";
    prismatic.replace(prismatic.find(j4), j4.size(), "<joint name=\"panda_joint4\" type=\"prismatic\">");
    RobotModelOptions o;
    o.hand = parseHandDescription(kPandaHand, "test.hand.yaml");
    EXPECT_ERROR_MATCHES(RobotModel::fromUrdfString(prismatic, o, "p.urdf"),
                         "p.urdf: arm joint 'panda_joint4' is prismatic");
    std::string limits = urdf;
    const std::string l1 = "<limit lower=\"0\" upper=\"0.04\"";
    limits.replace(limits.find(l1), l1.size(), "<limit lower=\"0.05\" upper=\"0.04\"");
    EXPECT_ERROR_MATCHES(RobotModel::fromUrdfString(limits, o, "p.urdf"),
                         "p.urdf: joint 'panda_finger_joint1': limit lower 0.05.* must be <= upper 0.04");
}

// ---- arms with 6 joints: the bundled UR5e + 85 mm parallel gripper ----

namespace
{
    std::string ur5eUrdf()
    {
        return ompl_grasp_test::sourcePath("robots/ur5e_2f85.urdf");
    }

    /** Standard (distal) DH: Rz(theta) Tz(d) Tx(a) Rx(alpha). */
    Eigen::Isometry3d sdh(double d, double a, double alpha, double theta)
    {
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.rotate(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
        X.translate(Eigen::Vector3d(a, 0, d));
        X.rotate(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()));
        return X;
    }

    /** A random configuration of the model's arm (entries past armDof() 0). */
    ArmVector randomArm(const RobotModel &m, ompl::RNG &rng)
    {
        ArmVector q = ArmVector::Zero();
        for (int i = 0; i < m.armDof(); ++i)
            q[i] = rng.uniformReal(m.armLower()[i], m.armUpper()[i]);
        return q;
    }
}  // namespace

TEST(SixJointArm, Ur5eForwardKinematicsMatchesTheStandardDhTable)
{
    const RobotModelPtr m = RobotModel::fromUrdfFile(ur5eUrdf());
    ASSERT_EQ(m->armDof(), 6);
    EXPECT_EQ(m->hand().family, HandFamily::ParallelJaw);  // robots/ur5e_2f85.hand.yaml, found beside the URDF
    const double pi = M_PI;
    const double d[6] = {0.1625, 0, 0, 0.1333, 0.0997, 0.0996}, a[6] = {0, -0.425, -0.3922, 0, 0, 0};
    const double alpha[6] = {pi / 2, 0, 0, pi / 2, -pi / 2, 0};
    ompl::RNG rng(11);
    RobotData data(*m);
    for (int trial = 0; trial < 200; ++trial)
    {
        const ArmVector q = randomArm(*m, rng);
        forwardKinematics(*m, data, q, m->openHand());
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        for (int i = 0; i < 6; ++i)
            X = X * sdh(d[i], a[i], alpha[i], q[i]);
        X.translate(Eigen::Vector3d(0, 0, 0.14));                        // TCP between the pads
        X.rotate(Eigen::AngleAxisd(pi / 2, Eigen::Vector3d::UnitZ()));  // G x = closing axis
        EXPECT_LT((X.matrix() - data.X_WL[m->graspFrame()].matrix()).norm(), 1e-9);
    }
}

TEST(SixJointArm, UnusedEntriesOfTheArmVectorsStayZero)
{
    const RobotModelPtr m = RobotModel::fromUrdfFile(ur5eUrdf());
    EXPECT_EQ(m->armJointNames().size(), 6u);
    EXPECT_EQ(m->armLower()[6], 0.0);
    EXPECT_EQ(m->armUpper()[6], 0.0);
    EXPECT_GT(m->armVelocity()[6], 0.0);  // timings divide by it
    ompl::RNG rng(3);
    RobotData data(*m);
    Jacobian6 J = Jacobian6::Constant(7.0);
    armForwardKinematics(*m, data, randomArm(*m, rng));
    computeFrameJacobian(*m, data, m->graspFrame(), J);
    EXPECT_EQ(J.col(6).norm(), 0.0);
    EXPECT_GT(J.col(5).norm(), 0.5);
    // the numerical IK reaches poses of the arm and never moves the unused entry
    int solved = 0;
    for (int trial = 0; trial < 20; ++trial)
    {
        armForwardKinematics(*m, data, randomArm(*m, rng));
        IkRequest req;
        req.X_WF = data.X_WL[m->graspFrame()];
        req.maxAttempts = 20;
        IkResult res;
        if (solveIk(*m, data, req, rng, res))
        {
            ++solved;
            EXPECT_EQ(res.q[6], 0.0);
            EXPECT_TRUE(m->withinArmLimits(res.q));
        }
    }
    EXPECT_GE(solved, 18);
}

TEST(SixJointArm, ArmsWithTooFewOrTooManyJointsAreRefusedWithTheCount)
{
    std::ifstream in(ur5eUrdf());
    std::stringstream text;
    text << in.rdbuf();
    RobotModelOptions o;
    o.hand = parseHandDescription(std::string(R"(family: parallel_jaw
palm_link: gripper_base
grasp_frame: grasp_frame
fingers:
  - {name: left, joints: [gripper_finger_joint], close_direction: -1}
  - {name: right, joints: [gripper_right_finger_joint], close_direction: -1}
)"), "test.hand.yaml");
    std::string five = text.str();
    // wrist 3 made fixed: 5 movable arm joints
    const std::size_t at = five.find("<joint name=\"wrist_3_joint\" type=\"revolute\">");
    ASSERT_NE(at, std::string::npos);
    five.replace(five.find("revolute", at), 8, "fixed");
    EXPECT_ERROR_MATCHES(RobotModel::fromUrdfString(five, o, "five.urdf"),
                         "five.urdf: expected 6 to 7 movable joints on the chain from 'base_link' to 'grasp_frame', got 5");
}

TEST(HandDescription, MaxOpeningKeepsTheTravelHandStraightAndIsChecked)
{
    // the bundled BH8-280: the proximal joints open down to -0.8 rad, the open (travel) hand keeps them at 0
    const RobotModelPtr file = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
    EXPECT_DOUBLE_EQ(file->hand().maxOpening, 0.8);
    RobotModelOptions builtIn;
    builtIn.hand = defaultBarrettHand();
    const RobotModelPtr code = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf(), builtIn);
    EXPECT_DOUBLE_EQ(code->hand().maxOpening, 0.8);  // the built-in description reads it from the URDF's limits
    for (const RobotModelPtr &m : {file, code})
    {
        const Eigen::VectorXd open = m->openHand();
        for (const FingerDescription &f : m->hand().fingers)
            for (int j : f.jointIds)
                EXPECT_NEAR(open[m->joints()[j].index], 0.0, 1e-12) << m->joints()[j].name;
    }
    // the Panda's jaw has none
    EXPECT_DOUBLE_EQ(pandaWithHand(kPandaHand).get()->hand().maxOpening, 0.0);

    const std::string wam = ompl_grasp_test::readFile(ompl_grasp_test::sourcePath("robots/wam7_bh280.hand.yaml"));
    auto withOpening = [&](const std::string &value) {
        std::string s = wam;
        s.replace(s.find("max_opening: 0.8"), 16, "max_opening: " + value);
        return s;
    };
    EXPECT_ERROR_MATCHES(parseHandDescription(withOpening("-0.1"), "w.hand.yaml"),
                         "w.hand.yaml: field 'max_opening': must be a finite angle >= 0");
    EXPECT_ERROR_MATCHES(parseHandDescription(withOpening(".nan"), "w.hand.yaml"), "field 'max_opening'");
    RobotModelOptions tooFar;
    tooFar.hand = parseHandDescription(withOpening("4.0"), "w.hand.yaml");
    EXPECT_ERROR_MATCHES(RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf(), tooFar),
                         "w.hand.yaml: field 'max_opening': 4.000000 rad is more than the range of joint 'bh_j12'");
    EXPECT_ERROR_MATCHES(pandaWithHand(std::string(kPandaHand) + "max_opening: 0.01\n"),
                         "field 'max_opening': only the barrett family opens its fingers");
}
