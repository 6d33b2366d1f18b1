/* ompl_grasp: BarrettHand BH8-280 closing simulation (TorqueSwitch breakaway) and contacts. */
#ifndef OMPL_GRASP_VALIDITY_BARRETT_HAND_H
#define OMPL_GRASP_VALIDITY_BARRETT_HAND_H

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "ompl_grasp/validity/CollisionScene.h"
#include "ompl_grasp/validity/HandGeometry.h"
#include "ompl_grasp/validity/grasp_quality.h"

namespace ompl_grasp
{
    /** \brief Closing options. */
    struct HandCloseOptions
    {
        /** \brief Proximal increment per step (rad); the distal follows at 1/3 of it before breakaway and
            at the full increment after it. */
        double step = 0.02;
        /** \brief A stopped link's angle is refined by bisection to this resolution (rad). */
        double refineTolerance = 1e-3;
        /** \brief A hand link closer than this to the target (m) is in contact. */
        double contactDistance = 2e-3;
        /** \brief Friction coefficient given to every contact (rubber pads on plastic/metal: 0.5
            conservative, GraspIt uses 1.0). */
        double mu = 0.5;
        /** \brief Optional exact inward normal of the target at a world point on its surface (the goal
            layer passes the primitive's analytic normal). Without it the normal comes from FCL's nearest
            points (exact for separated convex shapes). */
        std::function<Eigen::Vector3d(const Eigen::Vector3d &p_W)> inwardNormal;
        /** \brief Optional lower bound on the distance (m; <= 0 inside) from a world point to the target's collision
            geometry, e.g. the primitive's exact signed distance (the goal layer passes it). A hand link whose cover
            spheres (RobotGeometry::coverCentres) are all farther than their radius from the target is not checked
            against it with FCL: the closing is the same, with fewer GJK/MPR queries. */
        std::function<double(const Eigen::Vector3d &p_W)> targetDistance;
        /** \brief Optional early exit, polled once per closing step (e.g. an OMPL termination
            condition); closing stops and reports "interrupted". */
        std::function<bool()> interrupted;
    };

    /** \brief Outcome of one closing. */
    struct HandCloseResult
    {
        Eigen::VectorXd qHand;          ///< final hand vector (model order)
        std::vector<Contact> contacts;  ///< world frame; normal points into the target; link = robot link index
        bool obstacleHit = false;       ///< some hand link stopped at an obstacle (not the target)
        bool penetrating = false;       ///< the open hand already penetrated the target or an obstacle: no closing
        bool interrupted = false;
        int steps = 0;
        std::string reason;             ///< why closing ended early / failed ("" on a normal close)
    };

    /** \brief Per-thread scratch for BarrettHand::close (sized once). */
    struct HandCloseData
    {
        explicit HandCloseData(const CollisionScene &scene);
        CollisionData collision;
        HandCloseResult result;
    };

    /** \brief The BH8-280 on a CollisionScene: joint and link roles are found by name in the robot model
        (spread bh_j11/bh_j21, proximal bh_j12/bh_j22/bh_j32, distal bh_j13/bh_j23/bh_j33; palm bh_palm),
        throwing Error when the model lacks them.

        close(): set the preshape (spread, fingers open), check the open hand, then step every moving finger
        toward closed. A proximal link that would penetrate the target or an obstacle stops (its angle
        refined by bisection) and its distal keeps closing (breakaway); a distal link that is blocked stops
        its whole finger; a finger at its joint limit stops. Contacts are the hand links (palm included)
        within contactDistance of the target: the nearest point on the target surface, its inward normal
        and the link index. Allocation-free after the first call per thread, except for the contacts of
        the result. */
    class BarrettHand
    {
    public:
        /** \param target index of the grasped object in scene->objects(). */
        BarrettHand(CollisionScenePtr scene, int target);

        const CollisionScenePtr &scene() const
        {
            return scene_;
        }
        int target() const
        {
            return target_;
        }
        /** \brief Hand vector of the open hand at \a spread (rad, clamped into [0, pi]). */
        Eigen::VectorXd preshape(double spread) const;

        /** \brief Close the hand with the arm at \a qArm. Returns true when the hand closed normally (it may
            still have < 3 contacts); false when it started in penetration or was interrupted. */
        bool close(const ArmVector &qArm, double spread, const HandCloseOptions &options, HandCloseData &data,
                   HandCloseResult &result) const;

        /** \brief Hand Jacobian for LP3 (rows: per contact (v_n, v_t, v_o[, omega_n]) in the contact frame of
            grasp_quality's contactFrame(); columns: the 3 finger motors F1, F2, F3, each driving its proximal
            joint at rate 1 and its distal at 1/3). Contacts on the palm give zero rows. Needs the link poses
            of the last close() in \a data. */
        Eigen::MatrixXd contactJacobian(const std::vector<Contact> &contacts, ContactModel model,
                                        const HandCloseData &data) const;

        /** \brief Knuckles (origins of the proximal flexion joints bh_j12, bh_j22, bh_j32) of F1, F2, F3 in the
            grasp frame G (m) with the open hand at \a spread (rad, clamped like preshape()). Pure kinematics of the
            robot model (allocates; not for hot paths). */
        std::array<Eigen::Vector3d, 3> knuckles_G(double spread) const;

        /** \brief The open hand's dimensions (HandGeometry) measured from the robot model: the corners of the finger
            and palm links' bounding boxes (RobotGeometry::halfExtents) in the grasp frame G, with the fingers open
            (preshape()) at spread 0, and at \a circleSpread (rad) for HandGeometry::circleAperture. The inner extents
            come from box corners, so the apertures are never larger than the true ones. Pure kinematics (allocates;
            not for hot paths). Throws Error when the fingers do not straddle the palm axis at spread 0. */
        HandGeometry openGeometry(double circleSpread = 1.0471975511965976) const;

        /** \brief Finger (0, 1, 2 for F1, F2, F3) that link index \a link belongs to; -1 for the palm and for links
            that are not part of the hand. */
        int fingerOfLink(int link) const;

        /** \brief True when \a link is a finger or palm link of this hand. */
        bool isHandLink(int link) const;

    private:
        struct Finger
        {
            int proximalJoint = -1, distalJoint = -1;  ///< joint indices (model)
            int proximalIndex = -1, distalIndex = -1;  ///< hand-vector indices
            int proximalLink = -1, distalLink = -1;
            std::vector<int> proximalGeoms, distalGeoms;  ///< robot geometry indices
        };

        bool linkBlocked(const std::vector<int> &geoms, const HandCloseOptions &options, HandCloseData &data,
                         bool &obstacle) const;
        void placeFinger(const Finger &f, const Eigen::VectorXd &qHand, HandCloseData &data) const;
        void placeGeoms(const std::vector<int> &geoms, CollisionData &data) const;
        bool addContact(int link, const std::vector<int> &geoms, const HandCloseOptions &options,
                        HandCloseData &data, std::vector<Contact> &contacts) const;

        CollisionScenePtr scene_;
        int target_;
        int spreadIndex_ = -1;
        int palmLink_ = -1;
        std::vector<int> palmGeoms_;
        std::array<Finger, 3> fingers_;
        std::vector<int> targetGeoms_;    ///< object geometry indices of the target
        std::vector<int> obstacleGeoms_;  ///< object geometry indices the hand must not enter
    };
}  // namespace ompl_grasp

#endif
