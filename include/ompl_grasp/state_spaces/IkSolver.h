/* ompl_grasp: damped-least-squares inverse kinematics with joint limits and random restarts. */
#ifndef OMPL_GRASP_STATE_SPACES_IK_SOLVER_H
#define OMPL_GRASP_STATE_SPACES_IK_SOLVER_H

#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/state_spaces/RobotModel.h"

namespace ompl_grasp
{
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
