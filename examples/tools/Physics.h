/* ompl_grasp tools: the --validate-physics check of a planned grasp (MuJoCo lift and shake, ompl_grasp_physics)
   when the tools are built with it (OMPL_GRASP_HAVE_PHYSICS), and its text form. */
#ifndef OMPL_GRASP_EXAMPLES_TOOLS_PHYSICS_H
#define OMPL_GRASP_EXAMPLES_TOOLS_PHYSICS_H

#include <string>

#include <ompl_grasp/ompl_grasp.h>

#include "tools/PlanRecord.h"

namespace ompl_grasp
{
    namespace tools
    {
        /** \brief True when the tools were built with ompl_grasp_physics (CMake OMPL_GRASP_WITH_MUJOCO=ON). */
        bool physicsAvailable();

        /** \brief "--validate-physics: built without MuJoCo (OMPL_GRASP_WITH_MUJOCO=OFF)". */
        std::string physicsUnavailableMessage();

        /** \brief Outcome of checkPhysics() (validateGraspPhysics()'s PhysicsResult, the fields the tools
            report). */
        struct PhysicsCheck
        {
            bool pass = false;    ///< lifted, no support contact after lift-off, drift within the limit
            bool lifted = false;  ///< the object rose with the hand
            double drift = 0.0;   ///< m, largest drift of the object in the grasp frame during lift and shake
            std::string reason;   ///< why it failed ("" on pass)
            double simulatedTime = 0.0;  ///< s of simulated time
        };

        /** \brief Lift and shake \a grasp of \a problem's target in MuJoCo: validateGraspPhysics(robot model, scene
            objects, target, preGraspState, graspState, preshape, handJoints) with the default PhysicsOptions (0.3
            kg object, mu 0.5, lift 0.1 m along world z, shake +-0.05 m at 1 Hz for 2 s, pass at drift <= 0.02 m).
            Deterministic. Throws ompl_grasp::Error when \a grasp is not valid ("no valid grasp to validate"),
            when the tools were built without MuJoCo (physicsUnavailableMessage()), or for input
            validateGraspPhysics() rejects. */
        PhysicsCheck checkPhysics(const GraspProblem &problem, const GraspResult &grasp);

        /** \brief Copy \a check into the record's physics fields (physicsRan = true). */
        void storePhysics(const PhysicsCheck &check, PlanRecord &record);

        /** \brief The summary line of a record's physics check, e.g.
            "physics: pass  drift 0.004 m  lifted yes\n" or "physics: FAIL  drift 0.031 m  lifted yes  (reason)\n";
            "" when record.physicsRan is false. */
        std::string physicsSummary(const PlanRecord &record);
    }  // namespace tools
}  // namespace ompl_grasp

#endif
