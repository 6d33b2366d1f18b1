/* ompl_grasp: the hand description (which URDF joints and links form the hand, how it closes), model data. */
#ifndef OMPL_GRASP_STATE_SPACES_HAND_DESCRIPTION_H
#define OMPL_GRASP_STATE_SPACES_HAND_DESCRIPTION_H

#include <string>
#include <vector>

namespace ompl_grasp
{
    /** \brief Closing models (validity/HandModel.h has one algorithm per family). */
    enum class HandFamily
    {
        Barrett,     ///< BH8-280: three fingers, proximal + coupled distal, TorqueSwitch breakaway, spread preshape
        ParallelJaw,  ///< two fingers, each one movable joint (prismatic or revolute), closing toward each other
        MultiFinger   ///< two or more fingers, each a joint chain closing at its coupling ratios until each link touches
    };

    /** \brief "barrett" or "parallel_jaw". */
    const char *handFamilyName(HandFamily family);

    /** \brief One finger: a chain of joints from the palm outward, and how it closes. */
    struct FingerDescription
    {
        std::string name;
        /** \brief Movable joints, palm first; each joint's child link is the parent of the next joint. */
        std::vector<std::string> joints;
        /** \brief Joint rate per unit of the finger's motor (barrett: [1, 1/3], proximal and distal). */
        std::vector<double> coupling;
        /** \brief +1: the finger closes toward its joints' upper limits; -1: toward their lower limits. */
        int closeDirection = 1;

        // resolved against the robot model by RobotModel (indices into RobotModel::joints() / links())
        std::vector<int> jointIds;
        std::vector<int> linkIds;  ///< child link of each joint (and links fixed to it)
    };

    /** \brief What the hand description file (`<robot>.hand.yaml`, docs/ROBOT.md) says, resolved against the URDF.

        Names refer to URDF joints and links; RobotModel resolves and checks them (a name the URDF lacks, a finger
        that is not a chain, a joint that is fixed or belongs to the arm are errors naming the file and field). */
    struct HandDescription
    {
        std::string source = "<built-in BH8-280 description>";  ///< file it came from (for errors)
        HandFamily family = HandFamily::Barrett;
        std::string palmLink = "bh_palm";
        /** \brief The grasp frame link G (z = approach, x = closing direction); used unless RobotModelOptions::graspFrame
            is changed from its default ("" = RobotModelOptions::graspFrame). */
        std::string graspFrame;
        /** \brief Fixed joint at the wrist whose origin receives the load-time hand yaw; "" = none. */
        std::string mountJoint = "bh_mount_joint";
        std::vector<FingerDescription> fingers;
        /** \brief Preshape joints (the Barrett spread: bh_j11, whose mimic is bh_j21); may be empty. */
        std::vector<std::string> preshapeJoints;
        /** \brief Preshape values the approach rules use (rad), in the order of ApproachRules' spreads. */
        std::vector<double> preshapeValues;
        /** \brief TorqueSwitch: a stopped proximal lets its distal close on alone (barrett). */
        bool breakaway = true;
        /** \brief How far (rad, >= 0; yaml max_opening) the first joint of each finger may open beyond the open hand the
            arm travels with (barrett only): the open hand holds that joint maxOpening inside its limit on the opening
            side, and a preshape may open it up to the limit for objects wider than the open hand's aperture. < 0 (the
            built-in description, defaultBarrettHand()): from the URDF, how far the proximal joints' lower limit is
            below 0. */
        double maxOpening = 0.0;
        /** \brief Closing speed of the fingers' motor (rad/s or m/s of the first joint). */
        double closeSpeed = 2.44;
        /** \brief Normal force range of one finger contact in the squeeze test (N). */
        double minFingerForce = 5.0;
        double maxFingerForce = 10.0;
        /** \brief Friction coefficient of the pads. */
        double mu = 0.5;
        /** \brief Fewest contacts of an accepted grasp and the count the goal region prefers (0 = the goal options'
            defaults, 3 and 4 for the BH8-280; a parallel jaw: 2 and 2). */
        int minContacts = 0;
        int preferredContacts = 0;
        /** \brief Grasp scorer used when the goal options keep their default ("" = that default, epsilon; a parallel
            jaw: lp, since the epsilon metric's point contacts cannot see the pads' torsional friction). */
        std::string scorer;
        /** \brief Links that may touch the object; empty = the palm and every finger link. */
        std::vector<std::string> contactLinks;
        /** \brief Arm configuration used as the start when neither the scene nor the caller gives one (rad). */
        std::vector<double> ready;
        /** \brief Arm joint acceleration limits (rad/s^2) for time parameterisation; empty = the tools' defaults. */
        std::vector<double> acceleration;

        // resolved by RobotModel
        int palmLinkId = -1;
        std::vector<int> preshapeJointIds;
        std::vector<int> contactLinkIds;
    };

    /** \brief The BH8-280 of robots/wam7_bh280.urdf (what a robot without a hand file gets). */
    HandDescription defaultBarrettHand();

    /** \brief Parse a hand description file (names only; RobotModel resolves them). Throws ompl_grasp::Error
        naming the file and field on a missing file, bad YAML, an unknown family, missing or ill-typed fields. */
    HandDescription loadHandDescription(const std::string &path);

    /** \brief The same from YAML text; \a sourceName names it in errors. */
    HandDescription parseHandDescription(const std::string &yaml, const std::string &sourceName);
}  // namespace ompl_grasp

#endif
