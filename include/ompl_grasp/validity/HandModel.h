/* ompl_grasp: the hand closing interface (one closing model per hand family) and its shared machinery. */
#ifndef OMPL_GRASP_VALIDITY_HAND_MODEL_H
#define OMPL_GRASP_VALIDITY_HAND_MODEL_H

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <ompl/util/ClassForward.h>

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

    /** \brief A hand on a CollisionScene, closing on one target: the interface the goal region, the grasp checker
        and the planners use, with one implementation per HandFamily (BarrettHand, ParallelJawHand). The joints and
        links come from the robot model's HandDescription. Immutable after construction; close() is thread-safe
        with one HandCloseData per thread.

        The base class holds what every closing model shares: the geometries of the palm and of each finger, the
        target's and the obstacles' geometries, the blocked-link test and the contact extraction (FCL nearest
        points on the real geometry, within HandCloseOptions::contactDistance). */
    class HandModel
    {
    public:
        /** \param target index of the grasped object in scene->objects(). */
        HandModel(CollisionScenePtr scene, int target);
        virtual ~HandModel() = default;
        HandModel(const HandModel &) = delete;
        HandModel &operator=(const HandModel &) = delete;

        const CollisionScenePtr &scene() const
        {
            return scene_;
        }
        int target() const
        {
            return target_;
        }
        const HandDescription &description() const
        {
            return scene_->robot()->hand();
        }
        HandFamily family() const
        {
            return description().family;
        }

        /** \brief Hand vector of the open hand with preshape value \a spread (Barrett: the spread angle, rad;
            hands without a preshape ignore it). */
        virtual Eigen::VectorXd preshape(double spread) const = 0;

        /** \brief Hand vector the arm travels with (the planner's validity checker's): the open hand at the first
            preshape without the finger opening a wide object adds (BarrettHand with opening() > 0: the fingers open
            at the pre-grasp, where the spread turns); the others: preshape(0). */
        virtual Eigen::VectorXd travelHand() const
        {
            return preshape(0.0);
        }

        /** \brief How far (rad, >= 0) the preshapes open the fingers beyond travelHand() (see createHandModel()). */
        virtual double opening() const
        {
            return 0.0;
        }

        /** \brief Close the hand with the arm at \a qArm from preshape \a spread. Returns true when the hand closed
            normally (it may still have too few contacts); false when it started in penetration or was
            interrupted. */
        virtual bool close(const ArmVector &qArm, double spread, const HandCloseOptions &options, HandCloseData &data,
                           HandCloseResult &result) const = 0;

        /** \brief The open hand's dimensions in the grasp frame G, measured from the robot model (conservatively,
            from the links' bounding boxes); \a circleSpread is the Barrett circle preshape (ignored by others).
            Pure kinematics (allocates; not for hot paths). */
        virtual HandGeometry openGeometry(double circleSpread = 1.0471975511965976) const = 0;

        /** \brief Centre (in G, z = 0) of the region the fingers of preshape \a spread surround, where the goal
            region centres an any-roll rule (Barrett: the circumcentre of the knuckles; others: the origin). */
        virtual Eigen::Vector3d preshapeCentre_G(double spread) const;

        /** \brief Number of finger motors (columns of contactJacobian()). */
        virtual int motorCount() const = 0;

        /** \brief Hand Jacobian for LP3: rows per contact (v_n, v_t, v_o[, omega_n]) in grasp_quality's
            contactFrame(), columns the finger motors (each driving its finger's joints at the description's coupling
            ratios, in the closing direction). Contacts on the palm give zero rows. Needs the link poses of the last
            close() in \a data. */
        Eigen::MatrixXd contactJacobian(const std::vector<Contact> &contacts, ContactModel model,
                                        const HandCloseData &data) const;

        /** \brief Finger (index into HandDescription::fingers) that link \a link belongs to; -1 for the palm and for
            links that are not part of the hand. */
        int fingerOfLink(int link) const;

        /** \brief True when \a link is a finger or palm link of this hand. */
        bool isHandLink(int link) const;

    protected:
        /** \brief The motor (contactJacobian column) that drives finger \a f. */
        virtual int motorOfFinger(int f) const = 0;

        /** \brief Places the links of finger \a f (in the order of FingerDescription::linkIds) and their geometries
            at \a qHand, from the poses of their parent links in data. */
        void placeFinger(int f, const Eigen::VectorXd &qHand, HandCloseData &data) const;
        /** \brief True when one of \a geoms penetrates the target or an obstacle (\a obstacle set for the latter). */
        bool linkBlocked(const std::vector<int> &geoms, const HandCloseOptions &options, HandCloseData &data,
                         bool &obstacle) const;
        /** \brief Appends the contact of link \a link (the nearest point of the target within contactDistance). */
        bool addContact(int link, const std::vector<int> &geoms, const HandCloseOptions &options, HandCloseData &data,
                        std::vector<Contact> &contacts) const;
        /** \brief Whether the open hand (palm and fingers, at the pose in data) already penetrates something; sets
            result.penetrating and the reason. */
        bool openHandBlocked(const HandCloseOptions &options, HandCloseData &data, HandCloseResult &result) const;
        /** \brief Appends the contacts of every contact link (HandDescription::contactLinkIds). */
        void collectContacts(const HandCloseOptions &options, HandCloseData &data, HandCloseResult &result) const;
        /** \brief Corners (in G) of the bounding boxes of \a geoms with the hand at \a qHand and the arm at zero. */
        std::vector<Eigen::Vector3d> cornersInG(const Eigen::VectorXd &qHand, const std::vector<int> &geoms) const;
        /** \brief Robot geometry indices of link \a link. */
        std::vector<int> geomsOfLink(int link) const;

        CollisionScenePtr scene_;
        int target_;
        std::vector<int> palmGeoms_;
        std::vector<std::vector<int>> fingerGeoms_;  ///< per finger: every geometry of its links
        std::vector<std::vector<int>> linkGeoms_;    ///< per robot link: its geometries
        std::vector<int> targetGeoms_;               ///< object geometry indices of the target
        std::vector<int> obstacleGeoms_;             ///< object geometry indices the hand must not enter
    };

    OMPL_CLASS_FORWARD(HandModel);

    /** \brief The closing model of the robot's hand family (HandDescription::family) on \a scene. \a opening (rad,
        >= 0; barrett only, clamped to HandDescription::maxOpening, ignored by the other families) opens every
        preshape's proximal joints that much beyond the travel hand, for objects wider than its aperture. Throws
        ompl_grasp::Error when the robot has no hand description (no hand file and not the bundled BH8-280) or
        \a opening is negative or not finite. */
    HandModelPtr createHandModel(CollisionScenePtr scene, int target, double opening = 0.0);
}  // namespace ompl_grasp

#endif
