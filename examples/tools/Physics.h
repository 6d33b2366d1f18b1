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
            bool pass = false;    ///< lifted, carried and shaken without slipping or touching the scene
            bool lifted = false;  ///< the object rose with the hand
            double drift = 0.0;   ///< m, largest drift of the object in the grasp frame after the close
            std::string reason;   ///< why it failed ("" on pass)
            std::string outcome;  ///< toString(PhysicsOutcome): "held", "slipped", "hit obstacle", ...
            double simulatedTime = 0.0;  ///< s of simulated time
            /** \brief The planned post-grasp motion was replayed (false: it was not ok, the vertical lift was). */
            bool replayedPostGrasp = false;
            /** \brief The shake that was run (world axis, zero for none; m; Hz) and what was changed ("" none). */
            Eigen::Vector3d shakeAxis = Eigen::Vector3d::Zero();
            double shakeAmplitude = 0.0;
            double shakeFrequency = 0.0;
            std::string shakeNote;
        };

        /** \brief Replay \a grasp of \a problem's target in MuJoCo: validateGraspPhysics(robot model, scene
            objects, target, preGraspState, graspState, preshape, handJoints) with the planned post-grasp motion
            (problem.postGraspMotion(grasp): lift, retreat, raise; a vertical lift when that is not ok), then the
            shake fitted into the scene (checked for collisions with the object attached to the hand), with
            the default PhysicsOptions (0.3 kg object, mu 0.5, shake +-0.05 m at 1 Hz for 2 s, pass at drift <=
            0.02 m). Deterministic. Throws ompl_grasp::Error when \a grasp is not valid ("no valid grasp to
            validate"), when the tools were built without MuJoCo (physicsUnavailableMessage()), or for input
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
