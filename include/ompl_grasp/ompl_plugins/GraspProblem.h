/* ompl_grasp: one-stop setup of a grasp planning query (like OMPL's SimpleSetup / app layer). */
#ifndef OMPL_GRASP_OMPL_PLUGINS_GRASP_PROBLEM_H
#define OMPL_GRASP_OMPL_PLUGINS_GRASP_PROBLEM_H

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>

#include "ompl_grasp/goals/GraspGoalRegion.h"
#include "ompl_grasp/goals/PostGraspMotion.h"
#include "ompl_grasp/state_spaces/ArmStateSpace.h"
#include "ompl_grasp/validity/ArmValidityChecker.h"
#include "ompl_grasp/validity/Scene.h"

namespace ompl_grasp
{
    /** \brief The grasp a solution ends in. */
    struct GraspResult
    {
        bool valid = false;              ///< a solution exists and its last state is a stored, re-validated grasp
        std::string reason;              ///< why not (when !valid)
        ArmVector graspState = ArmVector::Zero();
        ArmVector preGraspState = ArmVector::Zero();
        Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
        double spread = 0.0;
        double fingerOpening = 0.0;      ///< rad the preshape opens the fingers beyond the travel hand (wide target)
        Eigen::VectorXd preshape;        ///< open hand vector
        Eigen::VectorXd handJoints;      ///< closed hand vector
        std::vector<Contact> contacts;   ///< world frame
        double quality = 0.0;            ///< scorer value
        std::string scorer;
        bool forceClosure = false;
        double formClosureMargin = 0.0;
        double internalForceMargin = 0.0;
    };

    /** \brief Wires robot (URDF), scene (YAML), target and start into a ready ompl::geometric::SimpleSetup:
        ArmStateSpace, ArmValidityChecker (hand open at spread 0 while the arm travels), GraspGoalRegion as the
        goal (which verifies, per grasp, the turn to the preshape at the pre-grasp and the straight approach).

        \code
        ompl_grasp::GraspProblem::Config cfg;
        cfg.robot = "robots/wam7_bh280.urdf"; cfg.scene = "scenes/motion_bench_maker/table.yaml"; cfg.target = "Can1";
        ompl_grasp::GraspProblem problem(cfg);
        auto &ss = problem.simpleSetup();
        ss.setPlanner(std::make_shared<ompl::geometric::RRTConnect>(ss.getSpaceInformation()));
        if (ss.solve(5.0)) { ompl_grasp::GraspResult r = problem.graspResult(); }
        \endcode */
    class GraspProblem
    {
    public:
        struct Config
        {
            std::string robot;                      ///< URDF path
            /** \brief Hand description file; empty: `<urdf without .urdf>.hand.yaml` beside the URDF if it exists,
                else the built-in BH8-280 description (docs/ROBOT.md). */
            std::string handFile;
            /** \brief Directories for the URDF's `package://` mesh names (RobotModelOptions::packagePath). */
            std::vector<std::string> packagePath;
            std::string scene;                      ///< scene YAML path
            /** \brief When set, the scene itself (e.g. built in memory by ompl_grasp_conveyor, one object at a
                time) instead of loading Config::scene, which then only names it in messages (may be empty). */
            std::shared_ptr<const Scene> sceneData;
            std::string target;                     ///< object id; empty: the scene's ompl_grasp.target
            std::optional<BasePose> basePose;       ///< default: the scene's base_pose, else the origin
            std::optional<double> handYaw;          ///< default: the scene's hand_yaw, else 0
            /** \brief Default: the scene's start; with neither the problem has no start state until
                setStartState() or simpleSetup().setStartState() gives one. */
            std::optional<std::vector<double>> start;
            GraspGoalOptions goal;                  ///< goal region options (scorer, approach, acceptance)
            /** \brief SpaceInformation::setStateValidityCheckingResolution (fraction of the space extent,
                ~13 rad for the WAM: 0.001 ~ 0.013 rad between checks). */
            double validityResolution = 0.001;
            /** \brief The target's constant linear velocity (m/s, world frame); default: the scene's
                `ompl_grasp: target_motion`, else none (a static target). Finite, |v| <= kMaxTargetSpeed (throws
                Error naming Config::targetVelocity). The problem itself plans for the target at its pose at
                targetTime() (0 until setTargetTime()); planInterception() (ompl_plugins/Interception.h) chooses
                that time. */
            std::optional<Eigen::Vector3d> targetVelocity;
            /** \brief For a moving target (setTargetTime()), the open fingertips stop at least this far (m, >= 0) before
                the surface at the pre-grasp (ApproachOptions::standoffClearance, when the stand-off is derived from
                the hand): the target keeps moving toward and past the open hand while the arm settles there. */
            double movingStandoffClearance = 0.03;
        };

        /** \brief Throws ompl_grasp::Error for bad files, unknown targets, an invalid start. A missing start is
            allowed: the goal region, validity checking and planners are usable, and solve() without a start
            state fails through OMPL's own check (ompl::Exception "<planner>: No start states specified";
            requireStartState() gives our error for tools). */
        explicit GraspProblem(const Config &config);

        ompl::geometric::SimpleSetup &simpleSetup()
        {
            return *ss_;
        }
        const ompl::geometric::SimpleSetupPtr &simpleSetupPtr() const
        {
            return ss_;
        }
        const ompl::base::SpaceInformationPtr &spaceInformation() const
        {
            return ss_->getSpaceInformation();
        }
        const Config &config() const
        {
            return config_;
        }
        const Scene &scene() const
        {
            return scene_;
        }
        const RobotModelPtr &robotModel() const
        {
            return model_;
        }
        /** \brief The scene the grasp is planned in (the target at its pose at targetTime()). */
        const CollisionScenePtr &collisionScene() const
        {
            return collision_;
        }
        /** \brief The scene the transfer (start to pre-grasp) is checked in, the planner's validity checker's:
            collisionScene() plus, after setTargetTime(), the volume the target sweeps before it (object
            sweptVolumeId()). The same pointer as collisionScene() for a static target. */
        const CollisionScenePtr &transferScene() const
        {
            return transfer_;
        }
        /** \brief The scene as loaded (the target at its pose at time 0). */
        const CollisionScenePtr &initialScene() const
        {
            return initial_;
        }
        /** \brief The target's velocity (m/s, world): Config::targetVelocity, else the scene's; none when static. */
        const std::optional<Eigen::Vector3d> &targetVelocity() const
        {
            return velocity_;
        }
        /** \brief Time (s) at whose target pose the problem plans (0 unless setTargetTime() moved it). */
        double targetTime() const
        {
            return targetTime_;
        }
        /** \brief Id of the k-th swept-volume obstacle setTargetTime() adds to transferScene(). */
        std::string sweptVolumeId(std::size_t k = 0) const
        {
            return "__swept_" + config_.target + "_" + std::to_string(k);
        }
        /** \brief Plan for the moving target at its pose at time \a time (s, from the scene's pose at 0: translated by
            v time): the goal region is rebuilt on it (stored grasps and the solution are dropped; the target there is
            an obstacle of the transfer as in the static case; Config::movingStandoffClearance applies), and the
            transfer is also checked against one static box per interval [a, b] of \a sweeps (s, a <= b <= time; an
            empty interval a == b adds none): the target's world box swept from its pose at a to its pose at b, grown
            by \a sweepMargin (m, >= 0). The goal region checks the grasp states and the approach without them. The
            start state is kept. Throws Error without a target velocity or for non-finite / inconsistent times. */
        void setTargetTime(double time, const std::vector<std::pair<double, double>> &sweeps, double sweepMargin = 0.0);
        /** \brief One swept interval of setTargetTime(): the target swept from its pose at \a from to its pose at \a to
            (s), grown by \a margin (m, >= 0). */
        struct SweptInterval
        {
            double from = 0.0, to = 0.0, margin = 0.0;
        };
        /** \brief setTargetTime() with a margin per swept interval. */
        void setTargetTimeSwept(double time, const std::vector<SweptInterval> &sweeps);
        const GraspGoalRegionPtr &goalRegion() const
        {
            return goal_;
        }
        const ArmValidityCheckerPtr &validityChecker() const
        {
            return checker_;
        }
        /** \brief Whether the problem definition holds a start state (from the config, the scene,
            setStartState() or simpleSetup().setStartState()). */
        bool hasStartState() const;
        /** \brief The first start state of the problem definition (however it was set). Throws Error when there
            is none. */
        ArmVector startState() const;
        /** \brief Throws Error naming the scene file when there is no start state ("no start configuration
            ..."); for tools that must plan at once. */
        void requireStartState() const;
        /** \brief Replace the start state (validated; throws Error if out of limits or in collision). */
        void setStartState(const ArmVector &q);

        /** \brief The grasp the current solution path ends in (re-validated). */
        GraspResult graspResult() const;
        /** \brief Grasp record for any stored grasp state. */
        GraspResult graspResultFor(const ArmVector &graspState) const;

        /** \brief The solution path made executable: it is cut at the latest state from which the grasp's
            pre-grasp state is directly reachable, then runs to the pre-grasp (hand at spread 0), where the hand
            turns to its preshape, and ends with the straight stand-off approach to the grasp state (both
            verified by the goal region). \a approachVerified (optional) tells whether that worked; if not, the
            raw solution path is returned. Empty path if there is no solution. */
        ompl::geometric::PathGeometric executionPath(bool *approachVerified = nullptr) const;

        /** \brief The motion after the hand has closed on \a grasp (planPostGrasp(), goals/PostGraspMotion.h): lift
            by the free height above, retreat and raise where something above limits the lift, with the target
            attached to the hand. \a options default to the goal region's (Config::goal.postGrasp with
            liftHeight = Config::goal.liftCheckHeight, or 0.1 m when that is 0). Deterministic. Result not ok (with
            the reason) for an invalid grasp or when no such motion exists. */
        PostGraspMotion postGraspMotion(const GraspResult &grasp) const;
        PostGraspMotion postGraspMotion(const GraspResult &grasp, const PostGraspOptions &options) const;

        /** \brief Forget stored grasps and the last solution (keeps the setup); for repeated runs. */
        void clear();

    private:
        Config config_;
        Scene scene_;
        RobotModelPtr model_;
        CollisionScenePtr collision_;
        CollisionScenePtr transfer_;  ///< collision_ (+ the swept volume of a moving target)
        CollisionScenePtr initial_;   ///< the scene at time 0
        std::optional<Eigen::Vector3d> velocity_;
        double targetTime_ = 0.0;
        std::shared_ptr<ArmStateSpace> space_;
        ompl::geometric::SimpleSetupPtr ss_;
        ArmValidityCheckerPtr checker_;
        GraspGoalRegionPtr goal_;
    };
}  // namespace ompl_grasp

#endif
