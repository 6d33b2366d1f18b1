/* ompl_grasp: Grasp-RRT (Vahrenkamp et al. 2010). */
#ifndef OMPL_GRASP_OMPL_PLUGINS_GRASP_RRT_H
#define OMPL_GRASP_OMPL_PLUGINS_GRASP_RRT_H

#include "ompl_grasp/ompl_plugins/BiGraspRRT.h"

namespace ompl_grasp
{
    OMPL_CLASS_FORWARD(GraspRRT);

    /** \brief Grasp-RRT: one tree from the start, extended RRT-Connect style toward random states; with
        probability `grasp_probability` (default 0.1) per iteration a random tree node starts an approach
        trajectory: the target pose is the object surface point closest to the node's grasp centre with the
        approach axis along the inward normal there; the arm moves toward it with damped Jacobian
        pseudo-inverse steps (at most `approach_step_translation` m and `approach_step_rotation` deg per step,
        `max_approach_steps` steps), every valid step joining the tree, until it arrives, gets trapped or
        touches; then the hand closes and GraspValidityChecker scores the grasp. Success: accepted, score >=
        `min_quality`, >= `min_contacts` contacts. The path ends at the grasp state, the approach (pre-grasp
        about the stand-off before it) leading there.

        Needs a GraspGoalRegion as the goal (setup() throws ompl_grasp::Error otherwise). Parameters and run
        properties as BiGraspRRT (new_goal_probability is accepted and ignored).

        @par External documentation
        N. Vahrenkamp, M. Do, T. Asfour, R. Dillmann, Integrated grasp and motion planning, ICRA 2010,
        DOI: 10.1109/ROBOT.2010.5509377. */
    class GraspRRT : public BiGraspRRT
    {
    public:
        explicit GraspRRT(const ompl::base::SpaceInformationPtr &si);

        void setup() override;
        ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
    };
}  // namespace ompl_grasp

#endif
