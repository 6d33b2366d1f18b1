/* ompl_grasp: the motion after the hand has closed: lift by the clearance above, retreat out of a confined space,
   raise; every step checked with the grasped object attached to the hand. */
#ifndef OMPL_GRASP_GOALS_POST_GRASP_MOTION_H
#define OMPL_GRASP_GOALS_POST_GRASP_MOTION_H

#include <string>
#include <vector>

#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/state_spaces/IkSolver.h"
#include "ompl_grasp/validity/AttachedObject.h"

namespace ompl_grasp
{
    /** \brief Settings of planPostGrasp() (m, rad). The sequence is: lift the grasp frame vertically by the free
        height above (at most liftHeight, at least minLiftHeight), then, if that was less than liftHeight, retreat
        along -z of the grasp frame (its horizontal part when -z points down) until a vertical raise to liftHeight
        above the grasp is free, then raise. The object ends liftHeight above where it was grasped, out of any shelf
        or box. */
    struct PostGraspOptions
    {
        /** \brief Height (m, > 0) the grasp frame ends above the grasp pose; the lift alone when nothing is above. */
        double liftHeight = 0.1;
        /** \brief Smallest lift (m, >= 0, <= liftHeight) that clears the support; a grasp with less free height
            above is rejected ("no clearance to lift"). */
        double minLiftHeight = 0.01;
        /** \brief Gap (m, >= 0) kept below the first obstacle met by the lift (hand, arm or held object). */
        double liftClearance = 0.01;
        /** \brief Length (m, > 0) of one retreat step; after each the raise is tried. */
        double retreatStep = 0.02;
        /** \brief Extra retreat (m, >= 0) past the first point from which the raise is free, when that is free too:
            the raise then keeps this distance from what blocked the earlier ones. */
        double raiseClearance = 0.02;
        /** \brief Longest retreat (m, >= 0; 0: no retreat, a lift limited by an obstacle is final). */
        double maxRetreat = 0.4;
        /** \brief Cartesian distance (m, > 0) between IK waypoints of lift, retreat and raise. */
        double cartesianStep = 0.01;
        /** \brief Largest joint step (rad, > 0) between checked states on the straight joint segments. */
        double jointResolution = 0.01;
        /** \brief The held object's supports are ignored until the grasp frame has risen this far (m, >= 0) above
            AttachedObject::supportDepth, so that lifting a can off its table does not count as hitting the table. */
        double supportRelease = 0.005;
        /** \brief How close (m) the grasp frame stays to the straight Cartesian line between kept waypoints
            (the IK chain is thinned to the fewest waypoints within it). */
        double pathTolerance = 0.002;
        /** \brief Thin the IK chains to the fewest waypoints within pathTolerance (for execution); false keeps
            every cartesianStep waypoint (a feasibility check, cheaper). */
        bool thin = true;
        /** \brief What the held object may touch (AttachOptions). */
        AttachOptions attach;
        /** \brief Throws Error naming the field ("PostGraspOptions.minLiftHeight ...") when out of range. */
        void validate() const;
    };

    /** \brief The planned post-grasp motion: arm waypoints of each segment (straight joint-space segments between
        them are what was checked and what is executed). lift starts at the grasp state; retreat and raise start
        where the previous segment ended (each is empty or holds at least two waypoints). */
    struct PostGraspMotion
    {
        bool ok = false;
        std::string reason;  ///< why not (empty when ok)
        double liftHeight = 0.0;       ///< m, the vertical lift
        double retreatDistance = 0.0;  ///< m, along retreatDirection
        double raiseHeight = 0.0;      ///< m, the vertical raise after the retreat
        Eigen::Vector3d retreatDirection = Eigen::Vector3d::Zero();  ///< world, unit (zero without a retreat)
        std::vector<ArmVector> lift, retreat, raise;
        void clear();
    };

    /** \brief What planPostGrasp() needs besides the grasp: the robot in the scene with the target Ignored (the
        held object is checked through \a held), and the IK helpers for the model's grasp frame (optional). */
    struct PostGraspContext
    {
        const CollisionScene *scene = nullptr;
        const AttachedObject *held = nullptr;
        const ArmReach *reach = nullptr;
        const AnalyticArmIk *analytic = nullptr;
    };

    /** \brief Plan lift, retreat and raise from grasp state \a qGrasp with the closed hand \a qHand (see
        PostGraspOptions). Each Cartesian step is solved by IK from the previous waypoint (no restarts: the arm stays
        on its IK branch, the grasp frame keeps its orientation within 1e-2 rad), every straight joint segment is
        checked every jointResolution rad inside the joint limits and collision-free for the robot and the held
        object. False with out.reason when no lift of at least minLiftHeight exists or no retreat within maxRetreat
        reaches a free raise. Uses \a data and \a robot as scratch; thread-safe with per-thread scratch. */
    bool planPostGrasp(const PostGraspContext &context, CollisionData &data, RobotData &robot, ompl::RNG &rng,
                       const ArmVector &qGrasp, const Eigen::VectorXd &qHand, const PostGraspOptions &options,
                       PostGraspMotion &out);
}  // namespace ompl_grasp

#endif
