#include <cmath>

#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/state_spaces/ArmStateSpace.h"
#include "ompl_grasp/state_spaces/RobotModel.h"
#include "../bundled_scenes.h"
#include "../test_common.h"

using namespace ompl_grasp;
using ompl_grasp_test::readFile;
using ompl_grasp_test::robotUrdf;

namespace
{
    /** Independent standard-DH forward kinematics of the WAM flange (robot-facts.md table). */
    Eigen::Matrix4d dhFlange(const ArmVector &q)
    {
        const double a[7] = {0, 0, 0.045, -0.045, 0, 0, 0};
        const double alpha[7] = {-M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, 0};
        const double d[7] = {0, 0, 0.55, 0, 0.3, 0, 0.06};
        Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
        T(2, 3) = 0.346;
        for (int i = 0; i < 7; ++i)
        {
            const double ct = std::cos(q[i]), st = std::sin(q[i]), ca = std::cos(alpha[i]), sa = std::sin(alpha[i]);
            Eigen::Matrix4d A;
            A << ct, -st * ca, st * sa, a[i] * ct, st, ct * ca, -ct * sa, a[i] * st, 0, sa, ca, d[i], 0, 0, 0, 1;
            T = T * A;
        }
        return T;
    }

    ArmVector randomArm(const RobotModel &m, ompl::RNG &rng)
    {
        ArmVector q;
        for (int i = 0; i < kArmDof; ++i)
            q[i] = rng.uniformReal(m.armLower()[i], m.armUpper()[i]);
        return q;
    }
}  // namespace

TEST(RobotModel, LoadsWamWithHand)
{
    auto model = RobotModel::fromUrdfFile(robotUrdf());
    EXPECT_EQ(model->armJointNames().size(), 7u);
    EXPECT_EQ(model->armJointNames()[0], "wam_j1");
    EXPECT_EQ(model->armJointNames()[6], "wam_j7");
    EXPECT_EQ(model->handDof(), 8);
    EXPECT_GE(model->linkIndex("grasp_frame"), 0);
    EXPECT_EQ(model->graspFrame(), model->linkIndex("grasp_frame"));
    EXPECT_DOUBLE_EQ(model->armLower()[3], -0.9);
    EXPECT_DOUBLE_EQ(model->armUpper()[3], 3.1);
    EXPECT_DOUBLE_EQ(model->armVelocity()[0], 1.571);
    EXPECT_TRUE(model->links()[model->linkIndex("bh_f1_dist")].isHand);
    EXPECT_FALSE(model->links()[model->linkIndex("wam_link3")].isHand);
    EXPECT_NE(model->summary().find("wam_j4"), std::string::npos);
}

TEST(RobotModel, ForwardKinematicsMatchesDh)
{
    auto model = RobotModel::fromUrdfFile(robotUrdf());
    RobotData data(*model);
    const int flange = model->requireLink("wam_flange");
    ompl::RNG rng(7);
    const Eigen::VectorXd hand = model->openHand();
    for (int k = 0; k < 1000; ++k)
    {
        const ArmVector q = randomArm(*model, rng);
        forwardKinematics(*model, data, q, hand);
        const Eigen::Matrix4d expected = dhFlange(q);
        EXPECT_LT((data.X_WL[flange].matrix() - expected).cwiseAbs().maxCoeff(), 1e-9) << "q = " << q.transpose();
        // arm-only FK gives the same grasp frame
        const Eigen::Isometry3d G = data.X_WL[model->graspFrame()];
        armForwardKinematics(*model, data, q);
        EXPECT_LT((data.X_WL[model->graspFrame()].matrix() - G.matrix()).cwiseAbs().maxCoeff(), 1e-12);
    }
}

TEST(RobotModel, GraspFrameIsOnFlangeAxis)
{
    auto model = RobotModel::fromUrdfFile(robotUrdf());
    RobotData data(*model);
    ompl::RNG rng(3);
    const ArmVector q = randomArm(*model, rng);
    forwardKinematics(*model, data, q, model->openHand());
    const Eigen::Isometry3d wrist = data.X_WL[model->requireLink("wam_link7")];
    const Eigen::Isometry3d G = data.X_WL[model->graspFrame()];
    const Eigen::Vector3d local = wrist.inverse() * G.translation();
    EXPECT_NEAR(local.z(), 0.18, 1e-12);
    EXPECT_NEAR(local.head<2>().norm(), 0.0, 1e-12);
}

TEST(RobotModel, BasePoseAndHandYaw)
{
    RobotModelOptions opt;
    opt.X_WB = basePose(0.3, -0.2, 0.5, 0.7);
    opt.handYaw = 0.4;
    auto moved = RobotModel::fromUrdfFile(robotUrdf(), opt);
    auto plain = RobotModel::fromUrdfFile(robotUrdf());
    RobotData dm(*moved), dp(*plain);
    ompl::RNG rng(5);
    const ArmVector q = randomArm(*plain, rng);
    forwardKinematics(*moved, dm, q, moved->openHand());
    forwardKinematics(*plain, dp, q, plain->openHand());
    const Eigen::Isometry3d expectedFlange = opt.X_WB * dp.X_WL[plain->requireLink("wam_flange")];
    EXPECT_LT((dm.X_WL[moved->requireLink("wam_flange")].matrix() - expectedFlange.matrix()).norm(), 1e-12);
    const Eigen::Isometry3d expectedPalm =
        opt.X_WB * dp.X_WL[plain->requireLink("bh_palm")] * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ());
    EXPECT_LT((dm.X_WL[moved->requireLink("bh_palm")].matrix() - expectedPalm.matrix()).norm(), 1e-12);
}

TEST(RobotModel, JacobianMatchesFiniteDifferences)
{
    RobotModelOptions options;
    options.X_WB = basePose(0.1, 0.2, 0.3, 0.4);
    auto model = RobotModel::fromUrdfFile(robotUrdf(), options);
    RobotData data(*model);
    ompl::RNG rng(11);
    Jacobian6 J;
    const double h = 1e-6;
    for (int k = 0; k < 200; ++k)
    {
        const ArmVector q = randomArm(*model, rng);
        armForwardKinematics(*model, data, q);
        computeFrameJacobian(*model, data, model->graspFrame(), J);
        const Eigen::Isometry3d X0 = data.X_WL[model->graspFrame()];
        for (int i = 0; i < kArmDof; ++i)
        {
            ArmVector qp = q, qm = q;
            qp[i] += h;
            qm[i] -= h;
            armForwardKinematics(*model, data, qp);
            const Eigen::Isometry3d Xp = data.X_WL[model->graspFrame()];
            armForwardKinematics(*model, data, qm);
            const Eigen::Isometry3d Xm = data.X_WL[model->graspFrame()];
            Eigen::Matrix<double, 6, 1> fd;
            fd.head<3>() = (Xp.translation() - Xm.translation()) / (2 * h);
            const Eigen::AngleAxisd dR(Eigen::Matrix3d(Xp.linear() * Xm.linear().transpose()));
            fd.tail<3>() = dR.angle() * dR.axis() / (2 * h);
            EXPECT_LT((fd - J.col(i)).cwiseAbs().maxCoeff(), 1e-6) << "joint " << i;
        }
        (void)X0;
    }
}

TEST(RobotModel, MimicAndOpenHand)
{
    auto model = RobotModel::fromUrdfFile(robotUrdf());
    Eigen::VectorXd q = model->openHand();
    for (int i = 0; i < q.size(); ++i)
        EXPECT_DOUBLE_EQ(q[i], 0.0);
    q[model->handJointIndex("bh_j11")] = 0.9;
    q[model->handJointIndex("bh_j12")] = 1.2;
    model->applyMimic(q);
    EXPECT_DOUBLE_EQ(q[model->handJointIndex("bh_j21")], 0.9);
    EXPECT_NEAR(q[model->handJointIndex("bh_j13")], 0.4, 1e-12);
    EXPECT_DOUBLE_EQ(q[model->handJointIndex("bh_j23")], 0.0);
}

TEST(RobotModel, MimicChainsFoldAndCyclesAreErrors)
{
    const std::string wam = ompl_grasp_test::readFile(robotUrdf());
    auto replaced = [&](const std::string &from, const std::string &to) {
        std::string u = wam;
        const std::size_t at = u.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return at == std::string::npos ? u : u.replace(at, from.size(), to);
    };
    // bh_j23 mimics bh_j13, which mimics bh_j12: q23 = 2 (q12 / 3) + 0.1, whatever the joints' order
    const std::string chain = replaced("<mimic joint=\"bh_j22\" multiplier=\"0.3333333333333333\" offset=\"0\"/>",
                                       "<mimic joint=\"bh_j13\" multiplier=\"2\" offset=\"0.1\"/>");
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::writeTemp("mimic_chain.urdf", chain));
    Eigen::VectorXd q = model->openHand();
    q[model->handJointIndex("bh_j12")] = 0.9;
    model->applyMimic(q);
    EXPECT_NEAR(q[model->handJointIndex("bh_j13")], 0.3, 1e-12);
    EXPECT_NEAR(q[model->handJointIndex("bh_j23")], 0.7, 1e-12);
    // bh_j12 mimics bh_j13, which mimics bh_j12
    std::string cycle = replaced("<limit lower=\"-0.8\" upper=\"2.44\" velocity=\"1.5\" effort=\"5\"/>\n  </joint>",
                                 "<limit lower=\"-0.8\" upper=\"2.44\" velocity=\"1.5\" effort=\"5\"/>\n    "
                                 "<mimic joint=\"bh_j13\" multiplier=\"1\" offset=\"0\"/>\n  </joint>");
    EXPECT_ERROR_MATCHES(RobotModel::fromUrdfFile(ompl_grasp_test::writeTemp("mimic_cycle.urdf", cycle)),
                         "mimic_cycle.urdf: mimic cycle: 'bh_j1[23]' -> 'bh_j1[23]' -> 'bh_j1[23]'");
}

TEST(RobotModel, ArmJointsOfAnUnsupportedTypeAreErrors)
{
    const std::string wam = ompl_grasp_test::readFile(robotUrdf());
    const std::string j2 = "<joint name=\"wam_j2\" type=\"revolute\">";
    for (const char *type : {"planar", "floating", "prismatic"})
    {
        std::string u = wam;
        ASSERT_NE(u.find(j2), std::string::npos);
        u.replace(u.find(j2), j2.size(), std::string("<joint name=\"wam_j2\" type=\"") + type + "\">");
        const std::string expected = std::string(type) == "prismatic"
                                         ? "bad_joint.urdf: arm joint 'wam_j2' is prismatic: arm joints must be revolute"
                                         : "bad_joint.urdf: joint 'wam_j2': unsupported joint type";
        SCOPED_TRACE(type);
        EXPECT_ERROR_MATCHES(RobotModel::fromUrdfFile(ompl_grasp_test::writeTemp("bad_joint.urdf", u)), expected);
    }
}

TEST(RobotModel, ArmStateSpaceHasUrdfBounds)
{
    auto model = RobotModel::fromUrdfFile(robotUrdf());
    auto space = std::make_shared<ArmStateSpace>(model);
    EXPECT_EQ(space->getDimension(), 7u);
    EXPECT_DOUBLE_EQ(space->getBounds().low[4], -4.76);
    EXPECT_DOUBLE_EQ(space->getBounds().high[4], 1.24);
    EXPECT_EQ(space->getDimensionName(1), "wam_j2");
    ompl::base::State *s = space->allocState();
    ArmVector q;
    q << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7;
    ArmStateSpace::copyFromArm(q, s);
    EXPECT_EQ(ArmStateSpace::toArm(s), q);
    space->freeState(s);
}

// ---- bad input ----

TEST(RobotModelBadInput, MissingFile)
{
    EXPECT_ERROR_MATCHES(RobotModel::fromUrdfFile("/nonexistent/robot.urdf"), "/nonexistent/robot.urdf: cannot open");
}

TEST(RobotModelBadInput, MalformedXml)
{
    EXPECT_ERROR_MATCHES(RobotModel::fromUrdfString("<robot name='x'><link name='a'>", {}, "broken.urdf"),
                         "broken.urdf: malformed URDF");
    EXPECT_ERROR_MATCHES(RobotModel::fromUrdfString("", {}, "empty.urdf"), "empty.urdf: URDF is empty");
}

TEST(RobotModelBadInput, MissingGraspFrame)
{
    RobotModelOptions opt;
    opt.graspFrame = "tool0";
    EXPECT_ERROR_MATCHES(RobotModel::fromUrdfFile(robotUrdf(), opt), "no link 'tool0'");
}

TEST(RobotModelBadInput, WrongChain)
{
    // wam_j7 fixed: a 6-joint arm, which is fine; wam_j6 fixed too: 5 movable joints, too few for a 6-D grasp pose
    std::string xml = readFile(robotUrdf());
    for (const char *joint : {"wam_j7", "wam_j6"})
    {
        const std::string revolute = std::string("<joint name=\"") + joint + "\" type=\"revolute\">";
        const auto pos = xml.find(revolute);
        ASSERT_NE(pos, std::string::npos);
        xml.replace(pos, revolute.size(), std::string("<joint name=\"") + joint + "\" type=\"fixed\">");
        if (std::string(joint) == "wam_j7")
        {
            EXPECT_EQ(RobotModel::fromUrdfString(xml, {}, "six.urdf")->armDof(), 6);
        }
    }
    EXPECT_ERROR_MATCHES(RobotModel::fromUrdfString(xml, {}, "five.urdf"), "five.urdf: expected 6 to 7 movable joints.*got 5");
}

TEST(RobotModelBadInput, MissingMeshFileRejected)
{
    // meshes are supported (tests/validity/test_collision.cpp, UrdfMeshes.*); one that is not there is bad input
    const std::string xml = R"(<robot name="m"><link name="a"><collision><geometry><mesh filename="/nonexistent/x.stl"/></geometry></collision></link></robot>)";
    EXPECT_ERROR_MATCHES(RobotModel::fromUrdfString(xml, {}, "mesh.urdf"),
                         "mesh.urdf: link 'a': mesh file '/nonexistent/x.stl' not found");
}

TEST(RobotModelBadInput, NonFiniteBasePose)
{
    RobotModelOptions opt;
    opt.X_WB.translation().x() = std::nan("");
    EXPECT_ERROR_MATCHES(RobotModel::fromUrdfFile(robotUrdf(), opt), "base pose");
}

TEST(RobotModelBadInput, UnknownLinkLookup)
{
    auto model = RobotModel::fromUrdfFile(robotUrdf());
    EXPECT_ERROR_MATCHES(model->requireLink("nope"), "unknown link 'nope'");
}
