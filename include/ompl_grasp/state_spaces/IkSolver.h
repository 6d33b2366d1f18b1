/* ompl_grasp: damped-least-squares inverse kinematics with joint limits and random restarts. */
#ifndef OMPL_GRASP_STATE_SPACES_IK_SOLVER_H
#define OMPL_GRASP_STATE_SPACES_IK_SOLVER_H

#include <limits>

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

    /** \brief Closed-form inverse kinematics of a 7R arm with a spherical shoulder (arm joints 1-3 meet in S),
        an elbow (joint 4) and a spherical wrist (joints 5-7 meet in C): the WAM's structure, with its elbow
        offsets.

        Product of exponentials about the joint axes at q = 0, solved with the Paden-Kahan subproblems: the
        wrist centre C = X_WF p_FC fixes the elbow angle q4 from |C - S| (subproblem 3, up to 2 solutions);
        for a given q3 (the redundancy, chosen by the caller) q1 and q2 bring C into place (subproblem 2, up
        to 2), then q5 and q6 align the last axis and q7 turns about it (subproblems 2 and 1, up to 2). So a
        pose has at most 8 solutions per q3 value. Angles are wrapped by 2 pi into the joint limits where that
        fits; solutions outside the limits are dropped. A few microseconds per q3 value against tens for
        one damped-least-squares restart, and an unreachable pose costs no more than a reachable one.

        Built once per model and frame by computeAnalyticArmIk(), which also checks itself on a set of fixed
        configurations; immutable, shared across threads. solveIk() uses it when IkRequest::analytic points
        to a valid one for the request's frame. */
    struct AnalyticArmIk
    {
        /** \brief Largest number of solutions of solve() (2 elbows x 2 shoulders x 2 wrists). */
        static constexpr int kMaxSolutions = 8;

        /** \brief False when the chain lacks the structure (then solveIk ignores it). */
        bool valid = false;
        FrameIndex frame = -1;                  ///< the tool frame F it was built for
        Eigen::Vector3d axis[kArmDof];          ///< unit joint axes at q = 0 (world)
        Eigen::Vector3d p_WS = Eigen::Vector3d::Zero();   ///< shoulder centre (world, m)
        Eigen::Vector3d p_WC0 = Eigen::Vector3d::Zero();  ///< wrist centre at q = 0 (world, m)
        Eigen::Vector3d p_WE = Eigen::Vector3d::Zero();   ///< a point on the elbow axis at q = 0 (world, m)
        Eigen::Vector3d p_FC = Eigen::Vector3d::Zero();   ///< wrist centre in F (m)
        Eigen::Vector3d normal7 = Eigen::Vector3d::UnitX();  ///< a unit vector normal to axis[6]
        Eigen::Matrix3d R_WF0 = Eigen::Matrix3d::Identity(); ///< orientation of F at q = 0
        double reachMin = 0.0, reachMax = 0.0;  ///< m, range of |C - S| over a full turn of the elbow
        ArmVector lower = ArmVector::Zero(), upper = ArmVector::Zero();  ///< joint limits (rad)

        /** \brief Every solution within the joint limits that places F at \a X_WF with arm joint 3 at \a q3
            (rad; wrapped into its limits if possible, else no solution): writes up to kMaxSolutions
            configurations into \a out and returns how many. Exact to rounding where the pose is not
            singular; allocates nothing. */
        int solve(const Eigen::Isometry3d &X_WF, double q3, ArmVector *out) const;
    };

    /** \brief AnalyticArmIk of \a model for \a frame (-1: the grasp frame). Returns an invalid one (never
        throws) when kArmDof != 7, the shoulder or wrist axes do not meet (computeArmReach's test), axes 1-2 or
        5-6 are parallel, or the solver fails its round trip on fixed configurations (1e-9 m). */
    AnalyticArmIk computeAnalyticArmIk(const RobotModel &model, FrameIndex frame = -1);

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
            converging attempts are within a few centimetres after 20 iterations; GraspGoalRegion uses 20 and
            0.05 m for its grasp poses (docs/BENCHMARKS.md has the trade-off). */
        int abandonAfter = 0;
        double abandonError = 0.05;  ///< m
        /** \brief Optional reachability prefilter for the same model and frame (computeArmReach): a pose it
            proves unreachable fails at once (positionError = its violation, q = the seed or the lower limits,
            no RNG draws) instead of after maxAttempts restarts. */
        const ArmReach *reach = nullptr;
        /** \brief Optional closed-form solver for the same model and frame (computeAnalyticArmIk): when valid,
            solveIk tries redundancySamples values of arm joint 3 instead of the damped-least-squares
            restarts (maxIterations, maxAttempts, damping, maxStep and abandon* do not apply). With a seed the
            values start at the seed's q3 and move away from it in steps of the joint range /
            redundancySamples, and the solution nearest the seed is kept (the arm stays on the seed's
            branch); without one they are drawn uniformly and one of the pose's solutions is picked at
            random. A wrist centre no elbow angle within the limits fits fails before any q3 is tried
            (IkResult::attempts 0). On failure IkResult::q is the nearest configuration found: one of the
            solutions at the seed's (or the middle) q3 with its angles clamped into the limits, or the seed. */
        const AnalyticArmIk *analytic = nullptr;
        int redundancySamples = 16;  ///< q3 values per analytic call (>= 1)
        /** \brief With a seed: a solution farther than this from it (rad, largest joint difference) is not
            accepted (the numeric solver's result fails; the analytic one tries its next q3). Infinity (the
            default): any. For continuation steps that must stay on the seed's branch. */
        double maxSeedDistance = std::numeric_limits<double>::infinity();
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
