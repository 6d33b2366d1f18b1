/* ompl_grasp tools: everything one planning run produced, for the summary, JSON, CSV, HTML and physics. */
#ifndef OMPL_GRASP_EXAMPLES_TOOLS_PLAN_RECORD_H
#define OMPL_GRASP_EXAMPLES_TOOLS_PLAN_RECORD_H

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <ompl_grasp/ompl_grasp.h>

namespace ompl_grasp
{
    namespace tools
    {
        /** \brief One robot collision primitive and its world pose at every trajectory sample (for drawing). */
        struct LinkTrack
        {
            std::string link;
            ShapeSpec shape;
            std::vector<Eigen::Isometry3d> X_WS;  ///< one per trajectory sample
        };

        /** \brief A grasp the goal region found (drawn in the report of a failed plan): its grasp frame and the
            hand's collision primitives at it, closed. */
        struct FoundGrasp
        {
            Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
            double quality = 0.0;
            /** \brief (index into PlanRecord::links, world pose of that primitive) for each hand primitive. */
            std::vector<std::pair<std::size_t, Eigen::Isometry3d>> hand;
        };

        /** \brief The outcome of one ompl_grasp_plan run. Filled by the planning tool; read by the writers. */
        struct PlanRecord
        {
            // inputs
            std::string robot, scene, target, planner;
            unsigned int seed = 0;
            double timeLimit = 0.0;
            std::vector<std::pair<std::string, std::string>> params;

            // outcome
            bool success = false;
            std::string reason;          ///< why not (empty on success)
            double planTime = 0.0;       ///< s, wall time of solve()
            double timeRrt = 0.0, timeApproach = 0.0, timeScoring = 0.0, timeIk = 0.0;  ///< s
            long graspAttempts = 0;
            GraspResult grasp;           ///< contacts etc. (GraspProblem::graspResult())
            std::vector<ArmVector> path; ///< executable path (GraspProblem::executionPath())
            double pathLength = 0.0;     ///< rad (OMPL path length)
            std::vector<Eigen::Vector3d> treePoints;  ///< grasp-frame positions of the planner's graph vertices

            // execution (time parameterised approach, hand closing, lift)
            Trajectory trajectory;
            double executionDuration = 0.0;    ///< s, whole trajectory
            double armMotionDuration = 0.0;    ///< s, arm motion before the grasp (path)
            double executionLowerBound = 0.0;  ///< s, sum over path segments of max_j |dq_j| / v_j
            std::vector<std::string> armJointNames, handJointNames;

            // scene for drawing
            std::vector<SceneObject> objects;
            /** \brief A mesh target's approach parts (its abstraction; world frame), drawn translucent over it. */
            std::vector<ScenePrimitive> targetParts;
            std::vector<LinkTrack> links;  ///< robot primitives along the trajectory (same sampling as trajectory.points)
            /** \brief Grasps found by a failed run (best quality first, at most kMaxFoundGrasps); empty on success. */
            std::vector<FoundGrasp> foundGrasps;
            static constexpr std::size_t kMaxFoundGrasps = 12;

            /** \brief A page that is not one plan (e.g. a conveyor run): the panel shows panelTitle, reason (or
                "DONE") and these rows (label, value) instead of the plan's sections. */
            std::string panelTitle;
            std::vector<std::pair<std::string, std::string>> panelRows;

            // physics validation (filled by --validate-physics)
            bool physicsRan = false;
            bool physicsPass = false;
            bool physicsLifted = false;
            double physicsDrift = 0.0;  ///< m, largest object displacement relative to the hand frame after lift-off
            std::string physicsReason;

            // added by the plan runner (tools/PlanRunner.h)
            std::string scorer;                ///< scorer the grasp was accepted with
            long goalRoots = 0;                ///< goal roots / grasps found during the solve
            double postTime = 0.0;             ///< s, wall time of path simplification, time parameterisation, lift IK
            bool approachVerified = false;     ///< the path ends pre-grasp -> grasp (straight approach verified)
            bool liftOk = false;               ///< post-grasp motion planned, free with the target attached
            std::string certifyMode = "off";   ///< --certify
            std::string transferTiming = "blend";  ///< --timing: rest, blend or optimal
            bool certified = false;            ///< the returned trajectory is certified collision-free
            double certifyTime = 0.0;          ///< s, certification (all attempts)
            std::string certifyNote;           ///< why not certified, or that a certified re-plan was needed
            bool replanned = false;            ///< --certify final: the first plan failed certification
            std::string executionNote;         ///< warnings about the execution trajectory (empty if none)
            std::size_t rawPathStates = 0;     ///< states of GraspProblem::executionPath() before simplification
            std::vector<ArmVector> lift;       ///< lift waypoints (rad), from the grasp state
            std::vector<ArmVector> retreat;    ///< retreat waypoints (rad), from the lift's end (empty: none)
            std::vector<ArmVector> raise;      ///< raise waypoints (rad), from the retreat's end (empty: none)
            double liftHeight = 0.0, retreatDistance = 0.0, raiseHeight = 0.0;  ///< m
            std::vector<std::string> robotLinkNames;  ///< robot link names by link index (Contact::link)

            // moving target (planInterception, ompl_plugins/Interception.h); all times from the start of planning
            bool moving = false;                 ///< the target moves (a velocity from the scene or --target-velocity)
            Eigen::Vector3d targetVelocity = Eigen::Vector3d::Zero();  ///< m/s, world
            double interceptionTime = 0.0;       ///< s, the arm reaches the pre-grasp (the transfer's end)
            double modelledPlanTime = 0.0;       ///< s, the modelled planning clock at the end (0: wall time used)
            double graspTime = 0.0;              ///< s, the hand at the grasp pose relative to the target
            double executionStart = 0.0;         ///< s, the arm starts moving (>= planTime)
            double transferDuration = 0.0;       ///< s
            double trackingSpeedRatio = 0.0;     ///< largest joint speed / limit of the tracked part
            double timeInterception = 0.0;       ///< s of planTime outside the solves (setup, execution, tracking, checks)
            Eigen::Vector3d targetAtInterception = Eigen::Vector3d::Zero();  ///< m, target centre at interceptionTime
            std::vector<InterceptionAttempt> interceptionAttempts;
        };
    }  // namespace tools
}  // namespace ompl_grasp

#endif
