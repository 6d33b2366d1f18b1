/* ompl_grasp: the approach-trajectory step shared by GraspRRT and BiGraspRRT (internal). */
#ifndef OMPL_GRASP_OMPL_PLUGINS_DETAIL_GRASP_APPROACH_H
#define OMPL_GRASP_OMPL_PLUGINS_DETAIL_GRASP_APPROACH_H

#include <vector>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>

#include "ompl_grasp/goals/GraspGoalRegion.h"

namespace ompl_grasp
{
    namespace detail
    {
        /** \brief Settings of the Jacobian pseudo-inverse approach (Vahrenkamp et al. 2010). */
        struct ApproachSettings
        {
            double stepTranslation = 0.01;            ///< m per step (cap)
            double stepRotation = 0.17453292519943295;  ///< rad per step (cap, 10 deg)
            int maxSteps = 300;
            double arriveDistance = 1e-3;             ///< poseDistance below which the target is reached
            double damping = 0.01;                    ///< DLS damping of the pseudo-inverse
            int refinements = 3;                      ///< step halvings when a step collides
        };

        /** \brief Outcome of one approach run. */
        struct ApproachOutcome
        {
            std::vector<ArmVector> states;  ///< valid approach states in order (without the start)
            bool collided = false;          ///< stopped at a collision (normally: the hand touched the target)
            bool arrived = false;
            bool trapped = false;           ///< the pose distance stopped decreasing
            bool interrupted = false;
        };

        /** \brief Target grasp pose for a hand at \a X_WG: the target surface point closest to the grasp centre,
            the approach axis (G z) along the inward surface normal there, the roll kept as close to the current
            one as possible (for solids of revolution seen from the side: G y along the axis, so the fingers
            close around it). \a spread receives the preshape: circle for spheres, capsule ends and caps
            (approach within 30 deg of the axis), else two-opposing-one. */
        Eigen::Isometry3d approachTarget(const GraspGoalRegion &region, const Eigen::Isometry3d &X_WG, double &spread);

        /** \brief Move from \a qStart toward \a X_target with damped pseudo-inverse steps (capped per step),
            keeping every step whose motion from the previous state is valid for \a si; stops on arrival, when the
            pose distance grows or stalls (trapped), on collision (after halving the step \a refinements times to
            get closer) or when \a ptc fires. Allocation only for the output states. */
        void runApproach(const ompl::base::SpaceInformationPtr &si, const RobotModel &model, RobotData &data,
                         const ArmVector &qStart, const Eigen::Isometry3d &X_target, const ApproachSettings &settings,
                         const ompl::base::PlannerTerminationCondition &ptc, ompl::base::State *scratchA,
                         ompl::base::State *scratchB, ApproachOutcome &out);
    }  // namespace detail
}  // namespace ompl_grasp

#endif
