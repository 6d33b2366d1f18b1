/* ompl_grasp: damped-least-squares inverse kinematics with joint limits and random restarts. */
#ifndef OMPL_GRASP_STATE_SPACES_IK_SOLVER_H
#define OMPL_GRASP_STATE_SPACES_IK_SOLVER_H

#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/state_spaces/RobotModel.h"

namespace ompl_grasp
{
    /** \brief A necessary reachability condition of an arm with a spherical shoulder and a spherical wrist
        (the WAM: the first three arm joint axes meet in the shoulder centre S, the last three in the wrist
        centre C).

        S is fixed in the world (it lies on every shoulder axis), C is fixed in the tool frame F, and the
        distance |C - S| depends on the middle (elbow) joint only. Over that joint's range it lies in
        [minDistance, maxDistance]; a pose X_WF whose wrist centre X_WF p_FC is farther from S than that (plus
        the IK tolerances) has no IK solution, whatever the other joints do. The test costs a few flops,
        against about a hundred FK + Jacobian iterations per restart for solveIk to find out the same.
        Computed once per model by computeArmReach(); immutable, shared across threads. */
    struct ArmReach
    {
        /** \brief False when the chain has no such structure (kArmDof != 7 or axes that do not meet); then
            mayReach() is always true. */
        bool valid = false;
        Eigen::Vector3d p_WS = Eigen::Vector3d::Zero();  ///< shoulder centre in the world (m)
        Eigen::Vector3d p_FC = Eigen::Vector3d::Zero();  ///< wrist centre in the tool frame F (m)
        double minDistance = 0.0;                        ///< m, smallest |C - S| over the elbow range
        double maxDistance = 0.0;                        ///< m, largest |C - S|
        FrameIndex frame = -1;                           ///< the tool frame F it was computed for

        /** \brief How far (m, >= 0) the wrist centre of X_WF lies outside [minDistance, maxDistance] from S;
            0 when inside or when !valid. */
        double violation(const Eigen::Isometry3d &X_WF) const;
        /** \brief False only when no configuration can put F within \a positionTolerance (m) and
            \a orientationTolerance (rad) of X_WF (a necessary condition: true does not promise a solution). */
        bool mayReach(const Eigen::Isometry3d &X_WF, double positionTolerance, double orientationTolerance) const;
        /** \brief The smallest violation() over the straight slide X_WF translated by s z_F, s in [0, travel]
            (m). */
        double violationAlong(const Eigen::Isometry3d &X_WF, double travel) const;
        /** \brief The same as mayReach() for every pose of the straight slide X_WF translated by s z_F, s in [0, travel] (m):
            false only when none of them can be reached. */
        bool mayReachAlong(const Eigen::Isometry3d &X_WF, double travel, double positionTolerance,
                           double orientationTolerance) const;
    };

    /** \brief ArmReach of \a model for \a frame (-1: the grasp frame): finds S and C from the joint axes
        (checked at several configurations to 1e-9 m) and the distance range by sampling the elbow joint
        densely (the largest change between neighbouring samples is added as margin). Returns an invalid
        ArmReach (never throws) when the chain lacks the structure. */
    ArmReach computeArmReach(const RobotModel &model, FrameIndex frame = -1);

    /** \brief An IK query: reach X_WF (world pose of \a frame) within the tolerances. */
    struct IkRequest
    {
        Eigen::Isometry3d X_WF = Eigen::Isometry3d::Identity();
        /** \brief Frame to place; -1 means the model's grasp frame. */
        FrameIndex frame = -1;
        /** \brief Optional seed for the first attempt (otherwise a random configuration). */
        const ArmVector *seed = nullptr;
        double positionTolerance = 1e-3;     ///< m
        double orientationTolerance = 1e-2;  ///< rad
        int maxIterations = 80;              ///< per attempt
        int maxAttempts = 12;                ///< 1 seeded/random attempt + random restarts
        double damping = 0.02;               ///< DLS damping lambda (m-equivalent)
        double maxStep = 0.4;                ///< rad, cap on |dq|_inf per iteration
        /** \brief An attempt whose position error is still above abandonError after abandonAfter iterations is
            given up for the next restart (0: never; the attempt runs to maxIterations or until it stalls). Most
            converging attempts are within a few centimetres after 20 iterations. GraspGoalRegion uses 20 and
            0.05 m for its grasp poses, where half of the IK iterations went into calls that failed: on random
            reachable poses with 4 restarts that costs 1.2 points of success (88.4 -> 87.2 %) for 13 % fewer
            iterations (15 and 0.02 m: 83.2 %, 22 % fewer). */
        int abandonAfter = 0;
        double abandonError = 0.05;  ///< m
        /** \brief Optional reachability prefilter for the same model and frame (computeArmReach): a pose it
            proves unreachable fails at once (positionError = its violation, q = the seed or the lower limits,
            no RNG draws) instead of after maxAttempts restarts. */
        const ArmReach *reach = nullptr;
    };

    /** \brief IK outcome. Unreachable targets come back with success = false, never an exception. */
    struct IkResult
    {
        bool success = false;
        ArmVector q = ArmVector::Zero();  ///< the solution (or the best configuration found)
        double positionError = 0.0;       ///< m, of q
        double orientationError = 0.0;    ///< rad, of q
        int iterations = 0;               ///< total over attempts
        int attempts = 0;
    };

    /** \brief Damped least squares: dq = J^T (J J^T + lambda^2 I)^-1 e, each step capped at maxStep and
        clamped into the joint limits; an attempt stops when both tolerances hold, after
        maxIterations, or when the error stops decreasing; then a restart from a uniformly random
        configuration (drawn from the caller's ompl::RNG). Allocates nothing. */
    bool solveIk(const RobotModel &model, RobotData &data, const IkRequest &request, ompl::RNG &rng, IkResult &result);
}  // namespace ompl_grasp

#endif
