/* ompl_grasp: time parameterisation of joint-space paths (transfer, approach, hand close, lift) under joint
   velocity and acceleration limits, optionally with parabolic corner blends, sampled at a fixed period. */
#ifndef OMPL_GRASP_OMPL_PLUGINS_TIME_PARAMETERIZATION_H
#define OMPL_GRASP_OMPL_PLUGINS_TIME_PARAMETERIZATION_H

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ompl_grasp/state_spaces/RobotModel.h"

namespace ompl_grasp
{
    /** \brief The conservative published WAM joint velocity limits (rad/s): (0.75, 0.75, 2.0, 2.0, 2.5, 2.5, 2.5). */
    ArmVector wamConservativeVelocity();

    /** \brief The faster published WAM joint velocity limits (rad/s): (1.571, 1.047, 2.094, 2.094, 4.189, 4.189,
        1.047), the set robots/wam7_bh280.urdf states (RobotModel::armVelocity() returns the same values). */
    ArmVector wamFastVelocity();

    /** \brief Default WAM joint acceleration limits (rad/s^2): (10, 6, 10, 10, 20, 20, 20).

        Barrett publishes no acceleration limits; these are chosen, WAM-plausible values from a rough torque /
        inertia estimate (URDF efforts 60, 60, 45, 30, 10, 10, 5 N m; link masses of a few kg): J1 60 N m against
        at most ~3 kg m^2 of the stretched arm and hand (~20 rad/s^2 possible: half of it is used); J2 the same
        torque, of which gravity takes up to ~40 N m with the arm horizontal (~6 rad/s^2 left: used as is); J3 and
        J4 carry much less inertia (>= 14 rad/s^2 possible); the wrist moves only the hand (~0.05 kg m^2, far
        more than 20 rad/s^2 possible). With the fast velocities a joint reaches full speed within 0.21 s
        (J5/J6) or less. */
    ArmVector wamDefaultAcceleration();

    /** \brief The arm's acceleration limits (rad/s^2): the hand description's `acceleration`; without one the
        WAM's (wamDefaultAcceleration()) for the built-in BH8-280 description, else twice each joint's URDF velocity
        limit per second (full speed in 0.5 s). Entries past armDof() are 1 (they never move). */
    ArmVector armAccelerationLimits(const RobotModel &model);

    /** \brief BarrettHand finger closing speed (rad/s) on the proximal joint: a full close of 2.44 rad takes
        about 1.0 s. The default hand speed of graspAndLift(). */
    constexpr double kBarrettHandCloseSpeed = 2.44;

    /** \brief Per-joint limits a trajectory respects, and how closely it must follow the given path. */
    struct TrajectoryLimits
    {
        /** \brief Joint velocity limits (rad/s), each finite and > 0 (usually RobotModel::armVelocity()). */
        ArmVector maxVelocity = wamFastVelocity();
        /** \brief Joint acceleration limits (rad/s^2), each finite and > 0. */
        ArmVector maxAcceleration = wamDefaultAcceleration();
        /** \brief Largest joint-space distance (Euclidean, rad) by which the executed path may deviate from the
            given polyline, >= 0. Waypoints that lie within this distance of the straight segment joining
            their neighbours further along (in order, no backtracking) are passed through at speed instead of
            being treated as corners; waypoints closer than this to the previous one are dropped. The default
            1e-6 rad (below the WAM's encoder resolution) merges exactly collinear waypoints, such as those of
            a densified planner path, even after a round trip through text with 6+ decimals; 0 merges only
            waypoints collinear up to rounding (1e-12 rad). Raise it (e.g. 1e-3) to pass through noisy, nearly
            collinear waypoints. */
        double pathTolerance = 1e-6;

        /** \brief Throws ompl_grasp::Error naming the field ("TrajectoryLimits.maxVelocity[2]") if a limit
            is not finite and > 0, or pathTolerance is not finite and >= 0. */
        void validate() const;
    };

    /** \brief One sample of a trajectory. */
    struct TrajectoryPoint
    {
        /** \brief Time (s) from the start of the trajectory. */
        double t = 0.0;
        /** \brief Arm joint positions (rad). */
        ArmVector q = ArmVector::Zero();
        /** \brief Arm joint velocities (rad/s), exact (from the profile, not finite differences). */
        ArmVector qd = ArmVector::Zero();
        /** \brief Hand joint positions (rad), in RobotModel hand-vector order; may be empty (no hand). */
        Eigen::VectorXd hand;
    };

    /** \brief A named time interval of a trajectory, e.g. "approach", "close", "lift". */
    struct TrajectoryPhase
    {
        std::string name;
        /** \brief Start and end time (s); end >= start, equal for a phase without motion. */
        double start = 0.0, end = 0.0;
        /** \brief True for an arm path (addArmPath), false for a hand motion (addHandMotion). */
        bool armMotion = false;
        /** \brief For arm paths: the velocity-limited lower bound (s) of this phase's path (see
            Trajectory::lowerBound); 0 for hand motions. */
        double lowerBound = 0.0;
        /** \brief For arm paths built with CornerBlending::enabled: real corners passed in a parabolic blend; the
            other real corners (blend rejected by the validity callback) are full stops. 0 otherwise. */
        int blendedCorners = 0;
        /** \brief For arm paths built with CornerBlending::enabled: real corners executed as a full stop. */
        int stoppedCorners = 0;
        /** \brief For arm paths: retimed time-optimally (CornerBlending::timeOptimal, and the retiming was the
            faster one). */
        bool timeOptimal = false;
    };

    /** \brief One piece of the exact, continuous trajectory over [t0, t1]: the arm moves at constant joint
        acceleration and the hand moves linearly.

        With tau = t - t0 in [0, t1 - t0]: q(tau) = q0 + v0 tau + acc tau^2 / 2, ending exactly at q1;
        qd(tau) = v0 + acc tau; hand(tau) = hand0 + (hand1 - hand0) tau / (t1 - t0). On a straight segment v0
        and acc are parallel to the segment (acceleration, cruise or braking); in a corner blend (CornerBlending)
        they are not, and q traces a parabola (a quadratic Bezier curve whose control point is the corner). For a
        hand motion or a hold both are zero. */
    struct TrajectoryPiece
    {
        double t0 = 0.0, t1 = 0.0;                 ///< s
        ArmVector q0 = ArmVector::Zero();          ///< arm at t0 (rad)
        ArmVector q1 = ArmVector::Zero();          ///< arm at t1 (rad)
        ArmVector v0 = ArmVector::Zero();          ///< joint velocities at t0 (rad/s)
        ArmVector acc = ArmVector::Zero();         ///< constant joint accelerations (rad/s^2)
        bool blend = false;                        ///< a corner blend (leaves the straight segments)
        Eigen::VectorXd hand0, hand1;              ///< hand at t0 and t1 (rad)
    };

    /** \brief A time-parameterised arm (and hand) motion: exact pieces plus samples at a fixed period.

        Produced by timeParameterize() or TrajectoryBuilder::build(). The samples start at t = 0 and are
        spaced exactly dt apart (t_k = k dt); the last one, at ceil(duration / dt) dt >= duration, holds the
        final state (the motion ends at rest), so there are ceil(duration / dt) + 1 of them. */
    struct Trajectory
    {
        /** \brief Samples at t_k = k dt (see the class comment). */
        std::vector<TrajectoryPoint> points;
        /** \brief Sampling period (s). */
        double dt = 0.0;
        /** \brief Total duration of the motion (s), the end of the last piece (not rounded to dt). */
        double duration = 0.0;
        /** \brief Time (s) spent in arm paths (the sum of the arm phases' durations). */
        double armMotionDuration = 0.0;
        /** \brief Velocity-limited lower bound (s) of the arm paths: the sum over all path segments of
            max_j |dq_j| / v_j. No trajectory through the same waypoints that respects the velocity limits
            can be faster unless it cuts corners; armMotionDuration >= lowerBound. */
        double lowerBound = 0.0;
        /** \brief Phases in time order, contiguous (each starts where the previous one ends). */
        std::vector<TrajectoryPhase> phases;
        /** \brief The exact continuous trajectory, pieces in time order, contiguous; sample() evaluates them. */
        std::vector<TrajectoryPiece> pieces;

        /** \brief Arm position (rad) at time \a t (s), evaluated exactly on the pieces (or, for a trajectory
            with points but no pieces, linearly interpolated between points). Times before 0 give the
            start, times after duration the final state. Throws ompl_grasp::Error on an empty trajectory or
            a NaN time. Allocates nothing. */
        ArmVector sample(double t) const;
        /** \brief Arm velocity (rad/s) at time \a t (s); same rules as sample(); zero outside [0, duration]. */
        ArmVector sampleVelocity(double t) const;
        /** \brief Hand joint positions (rad) at time \a t (s); same rules as sample(). */
        Eigen::VectorXd sampleHand(double t) const;
        /** \brief The first phase called \a name, or nullptr. */
        const TrajectoryPhase *findPhase(const std::string &name) const;

        /** \brief CSV text: a header row "t,<armNames>,<handNames>", then one row per point with t (s), the
            first armNames.size() arm positions and the hand positions (rad), each line ending in '\n', numbers in
            the "C" locale with 12 significant digits. Throws ompl_grasp::Error if armNames does not have
            kMinArmDof to kArmDof entries, handNames does not match the hand size of the points, or a name is empty or contains
            a comma, quote or line break. */
        std::string toCsv(const std::vector<std::string> &armNames, const std::vector<std::string> &handNames) const;
    };

    /** \brief Time (s) of the rest-to-rest motion along the straight joint-space segment \a a -> \a b under
        \a limits: with u = (b - a) / L, vs = min_j v_j / |u_j|, as = min_j a_j / |u_j|, it is L / vs + vs / as
        when the segment is long enough to cruise (L >= vs^2 / as), else 2 sqrt(L / as); 0 for a == b. The
        same profile TrajectoryBuilder gives a segment between two real corners. Allocates nothing. */
    double segmentDuration(const ArmVector &a, const ArmVector &b, const TrajectoryLimits &limits);

    /** \brief Duration (s) of the blended motion through the polyline \a waypoints (rad) under \a limits when
        every real corner is blended (CornerBlending, no validity callback): the velocity-limited segment times
        (slowed where neighbouring blends would overlap) plus half the start and end blends. Waypoints are merged
        as TrajectoryBuilder does (TrajectoryLimits::pathTolerance). 0 for fewer than 2 distinct waypoints.
        Throws ompl_grasp::Error for invalid limits or non-finite waypoints. */
    double blendedPathDuration(const std::vector<ArmVector> &waypoints, const TrajectoryLimits &limits);

    /** \brief Corner blending of one arm path (TrajectoryBuilder::addArmPath), off by default.

        With blending, segments run at their velocity-limited speed with all joints synchronised
        (T_i = max_j |d_ij| / v_j for the segment vector d_i, slower where needed) and each real corner k is
        passed in a parabolic blend (linear segments with parabolic blends, Craig) of duration
        tb_k = max_j |v_k,j - v_k-1,j| / a_j centred on the corner's time: the joint velocities change linearly
        from v_k-1 to v_k at accelerations within the limits. The blend is the quadratic Bezier curve from
        w_k - v_k-1 tb_k / 2 over the control point w_k to w_k + v_k tb_k / 2, so it stays inside that
        triangle (and inside any joint box holding the polyline), deviating from the corner by
        |v_k - v_k-1| tb_k / 8 (rad) at mid-blend. The start and end blend from and to rest along the first and
        last segment (the path starts and ends exactly at its end points, at rest). Where the blends of
        neighbouring corners would overlap, the segment between them is slowed until they fit.

        Every blend is checked at states no more than \a resolution rad apart in any joint; when the callback
        rejects one, that corner's blend is shrunk by slowing its two segments (by 1.5x per step, at most
        maxShrinks steps, and only while that is faster than stopping), and in the end the corner becomes a
        full stop (as without blending). The straight parts are on the given polyline, so they are not checked:
        the caller validated it. */
    struct CornerBlending
    {
        /** \brief Blend the corners of this path; false: a full stop at every real corner. */
        bool enabled = false;
        /** \brief Validity of an arm configuration (rad) on a blend; required (non-empty) when enabled. Called
            only from addArmPath, in the caller's thread. */
        std::function<bool(const ArmVector &)> isValid;
        /** \brief Largest per-joint step (rad) between checked states of a blend; finite and > 0. */
        double resolution = 0.01;
        /** \brief Blend shrinks (segment slow-downs by 1.5x) tried at a rejected corner before it becomes a
            stop; 0 .. 20. */
        int maxShrinks = 2;
        /** \brief Retime the final blended path (the blends as accepted, shrunk or stopped by isValid; the
            straight segments between them) time-optimally under the limits (computeTimeOptimal(), TOPP-RA,
            TimeOptimal.h) instead of the blended timing: the same curve, passed faster where the limits allow
            (within TimeOptimalOptions::curveTolerance, 1e-6 rad, on the blends). The blended timing is already
            optimal for its curve where no segment was slowed; the retiming gains where blends overlapped or were
            shrunk (their slowed segments run at full speed again). When a corner stopped, the curve with every
            rejected blend shrunk as far as maxShrinks allows (rather than stopped where the blended timing finds
            a stop faster) is retimed too. The fastest of these and the blended timing is kept (the grid's
            discretisation can make a retiming a hair slower). Requires enabled. */
        bool timeOptimal = false;
        /** \brief Grid points of that retiming (TimeOptimalOptions::gridSize), >= 2. */
        int gridSize = 1000;

        /** \brief Throws ompl_grasp::Error naming the field ("CornerBlending.resolution") if enabled and
            isValid is empty, resolution is not finite and > 0, maxShrinks is outside 0 .. 20, timeOptimal is set
            without enabled, or gridSize < 2. */
        void validate() const;
    };

    /** \brief Builds a trajectory phase by phase: arm paths, hand motions, arm paths, ...

        Arm paths are time-optimally parameterised under the per-joint velocity and acceleration limits
        while following the given joint-space polyline exactly (straight segments between waypoints, no
        corner cutting; the approach and lift must stay straight):
        - Consecutive waypoints that are collinear within TrajectoryLimits::pathTolerance are merged into one
          straight segment, so densified planner paths are traversed without stopping at their points.
        - On a straight segment with unit direction u the joint limits project to constant path limits,
          sdot <= min_j v_j / |u_j| and |sddot| <= min_j a_j / |u_j|. At a real corner (a direction change
          larger than the tolerance) the joint velocity direction changes discontinuously, so with finite
          accelerations the path speed must be 0 there. The forward/backward pass of TOPP (time-optimal path
          parameterisation) over this path therefore yields, per segment, the rest-to-rest bang-coast-bang
          profile: accelerate at the limit, cruise at the velocity limit if the segment is long enough, brake
          at the limit. This is the exact time optimum for the path and limits (no jerk limit).
        - What makes a segment slower than its lower bound L / vs (length L, path velocity limit vs, path
          acceleration limit as): accelerating and braking add vs / as (ratio 1 + vs^2 / (as L)); segments
          shorter than vs^2 / as never reach full speed (time 2 sqrt(L / as)). So the ratio
          armMotionDuration / lowerBound grows with the number of real corners and short segments; a long
          single J1 move of 1.5 rad with the WAM defaults takes 1.125x the bound.

        With CornerBlending (addArmPath's last argument) the corners of a path are passed in parabolic blends
        instead (see CornerBlending): the duration drops to about the velocity-limited lower bound plus half a
        start and an end blend, at the price of leaving the polyline near the corners by up to
        |dv| tb / 8 rad; rejected blends fall back to stops. CornerBlending::timeOptimal retimes the blended curve
        time-optimally (TOPP-RA, TimeOptimal.h); the blended timing is already optimal on its curve except where
        blends overlapped, shrank or stopped.

        Hand motions hold the arm and move every hand joint linearly from \a from to \a to in the time the
        largest joint travel takes at \a handSpeed (the BarrettHand's one motor drives all fingers at
        constant speed).

        Phases are contiguous and the state is continuous: an arm path must start at the current arm
        configuration and both must carry the current hand (within max(pathTolerance, 1e-9) rad), otherwise
        ompl_grasp::Error is thrown. Joint position limits and collisions are the caller's business (the
        path is followed exactly, so a valid path stays valid). Not thread-safe (one builder per thread). */
    class TrajectoryBuilder
    {
    public:
        /** \brief Throws ompl_grasp::Error if \a limits are invalid (TrajectoryLimits::validate) or the
            sampling period \a dt (s) is not finite and > 0. */
        explicit TrajectoryBuilder(TrajectoryLimits limits, double dt = 0.01);

        /** \brief Append an arm motion through \a waypoints (rad) with the hand held at \a hand (rad).

            A single waypoint adds a zero-duration phase and sets the arm configuration (the way to start
            with a hand motion). Throws ompl_grasp::Error if \a waypoints is empty, a value is not finite,
            the hand size differs from the current hand, the path does not start at the current state, or
            \a blending is invalid (CornerBlending::validate). \a blending defaults to off (every real corner
            a full stop, the path followed exactly). */
        void addArmPath(const std::vector<ArmVector> &waypoints, const Eigen::VectorXd &hand, const std::string &phase,
                        const CornerBlending &blending = CornerBlending());

        /** \brief Append a hand motion from \a from to \a to (rad) at \a handSpeed (rad/s, the speed of the
            joint with the largest travel), the arm held at its current configuration. Duration
            max_i |to_i - from_i| / handSpeed (0 if equal). Throws ompl_grasp::Error if no arm configuration
            was set yet, the sizes differ (from each other or from the current hand), a value is not finite,
            handSpeed is not finite and > 0, or \a from is not the current hand. */
        void addHandMotion(const Eigen::VectorXd &from, const Eigen::VectorXd &to, double handSpeed,
                           const std::string &phase);

        /** \brief The trajectory so far, sampled at dt. Throws ompl_grasp::Error if nothing was added. */
        Trajectory build() const;

        /** \brief Limits of the arm paths added from now on (e.g. a slower carry with an object in the hand). The
            phases' and the trajectory's lowerBound keep the velocity limits the builder was constructed with.
            Throws ompl_grasp::Error for invalid limits (TrajectoryLimits::validate). */
        void setLimits(const TrajectoryLimits &limits);

        /** \brief The limits in use. */
        const TrajectoryLimits &getLimits() const
        {
            return limits_;
        }
        /** \brief The sampling period (s). */
        double getDt() const
        {
            return dt_;
        }

    private:
        TrajectoryLimits limits_;
        ArmVector boundVelocity_ = ArmVector::Zero();  // rad/s: the construction limits, for lowerBound
        double dt_;
        std::vector<TrajectoryPiece> pieces_;
        std::vector<TrajectoryPhase> phases_;
        double time_ = 0.0;
        double armMotionDuration_ = 0.0;
        double lowerBound_ = 0.0;
        bool hasState_ = false;
        ArmVector arm_ = ArmVector::Zero();
        Eigen::VectorXd hand_;
    };

    /** \brief Time-parameterise the joint-space polyline \a waypoints (rad) under \a limits, sampled every
        \a dt (s), without a hand (empty hand vectors): one phase called "path". See TrajectoryBuilder for the
        profile. Throws ompl_grasp::Error on an empty path, non-finite values, invalid limits or dt. */
    Trajectory timeParameterize(const std::vector<ArmVector> &waypoints, const TrajectoryLimits &limits,
                                double dt = 0.01);

    /** \brief The grasp execution: phases "approach" (arm along \a approach with the hand at \a preshape),
        "close" (hand from \a preshape to \a closed at \a handSpeed rad/s) and "lift" (arm along \a lift, which
        must start at the end of \a approach, with the hand at \a closed). Throws as TrajectoryBuilder does. */
    Trajectory graspAndLift(const std::vector<ArmVector> &approach, const Eigen::VectorXd &preshape,
                            const Eigen::VectorXd &closed, const std::vector<ArmVector> &lift,
                            const TrajectoryLimits &limits, double handSpeed = kBarrettHandCloseSpeed,
                            double dt = 0.01);
}  // namespace ompl_grasp

#endif
