/* ompl_grasp: lift-and-shake validation of a planned grasp in the MuJoCo physics simulator. */
#ifndef OMPL_GRASP_VALIDITY_PHYSICS_VALIDATION_H
#define OMPL_GRASP_VALIDITY_PHYSICS_VALIDATION_H

#include <string>
#include <vector>

#include <Eigen/Core>

#include "ompl_grasp/state_spaces/RobotModel.h"
#include "ompl_grasp/validity/Scene.h"

namespace ompl_grasp
{
    /** \brief Physical parameters and the script of validateGraspPhysics(). Defaults are plausible values for the
        WAM + BH8-280 lifting a 0.3 kg can; every field is checked (Error naming the field when NaN or out of range).
        Units: kg, m, s, rad, N m. */
    struct PhysicsOptions
    {
        /** \brief Mass of the target (kg), uniform density over its primitives (> 0). */
        double objectMass = 0.3;
        /** \brief Coulomb friction coefficient of every contact (the planner's mu, HandCloseOptions::mu) (> 0). */
        double friction = 0.5;
        /** \brief Torsional (soft-finger) friction coefficient (m): |m_n| <= torsionalFriction f_n (MuJoCo condim 4);
            0.005 m is MuJoCo's default and matches the planner's b_v L = 0.1 x ~0.05 m (>= 0; 0 = point contacts,
            condim 3). */
        double torsionalFriction = 0.005;
        /** \brief Height the grasp frame is lifted along world +z after the close when no post-grasp motion is
            given (PhysicsMotion::postGrasp empty) (m, > 0). */
        double liftHeight = 0.1;
        /** \brief Mean speed (m/s of the grasp frame, > 0) of each straight run of a replayed post-grasp motion;
            0.1 m/s replays the default 0.1 m lift in liftDuration's 1 s. */
        double postGraspSpeed = 0.1;
        /** \brief Peak acceleration (m/s^2, > 0) of the grasp frame on a replayed run: short runs take longer
            than their length / postGraspSpeed so that a rest-to-rest quintic stays below it. */
        double postGraspAcceleration = 1.0;
        /** \brief Shake amplitude (m) about the lifted pose along shakeAxis, in [0, liftHeight]. */
        double shakeAmplitude = 0.05;
        /** \brief Shake frequency (Hz, > 0). */
        double shakeFrequency = 1.0;
        /** \brief Shake duration (s, >= 0); the amplitude ramps up smoothly over the first quarter period. */
        double shakeDuration = 2.0;
        /** \brief World direction of the shake (normalised; default world z; must not be zero). */
        Eigen::Vector3d shakeAxis = Eigen::Vector3d::UnitZ();
        /** \brief Fit the shake into the scene (default): its extent, shakeAmplitude + shakeClearance on both
            sides, is walked by IK (2 mm steps) and checked for collisions (CollisionScene) of the robot and of
            the object attached to the hand (AttachedObject, at the planned grasp with the planned closed hand),
            the scene's objects grown by shakeClearance. Where it does not fit about the pose after the post-grasp motion, it is
            shaken about the middle of the free interval along the axis (the arm first moves there) if that is
            long enough; else the next of shakeAxis, world z, x, y is tried; where no axis fits fully, the one
            with the largest free amplitude is shaken with that amplitude (the frequency raised by
            sqrt(shakeAmplitude / amplitude), at most 2x, to keep the peak acceleration), or there is no shake
            when none is free. PhysicsResult reports what was used. false: the configured shake, unchecked (an
            IK failure fails the run: "shake out of reach"). */
        bool adaptShake = true;
        /** \brief Margin (m, >= 0) of the shake check: the free length required beyond the amplitude along the
            axis, and how much the scene's objects are grown, for the object's drift in the hand and the
            difference between the planned and the simulated close. */
        double shakeClearance = 0.01;
        /** \brief Pass threshold (m): largest allowed displacement, in the grasp frame, of the object's origin and
            of its six extreme points (centre +- half extent along its own axes) from where they were after the
            close (> 0). */
        double maxDrift = 0.02;
        /** \brief Simulation time step (s), in (0, 0.005]. */
        double timestep = 0.002;
        /** \brief Stall torque (N m) of a finger's proximal joint (torque-limited position control). 1.5 N m gives
            ~12 N at a fingertip 0.12 m from the knuckle, below the BH8-280's ~15 N maximum; the distal joint gets
            half of it after breakaway (~15 N at its 0.05 m tip) (> 0). */
        double fingerTorque = 1.5;
        /** \brief Torque limit (N m) of the position-held spread joints, and of proximal joints locked by
            lockProximalOnBreakaway (non-backdrivable worm drives) (> 0). */
        double spreadTorque = 5.0;
        /** \brief TorqueSwitch variant. false (default, the torque-limited close of issue 7): a stalled proximal
            keeps pushing with fingerTorque while its distal closes on. true: it is locked where it stalled (worm
            drive), keeping its stall preload and resisting up to spreadTorque; this loses grip when the object
            shifts after the stall (measured: lower pass rates, see bench/physics_rate --lock). */
        bool lockProximalOnBreakaway = false;
        /** \brief Barrett-family fingers are worm-driven, so an object cannot push them open. From the start of the
            close, no finger joint can be pushed back open by more than 0.005 rad past the furthest it has closed,
            while its servo still drives it closed (a slipping object is followed). false: only the preshape bounds
            the opening, and a joint held by its torque-limited servo yields to the object (measured both ways:
            docs/BENCHMARKS.md "Non-backdrivable fingers"). */
        bool nonBackdrivableFingers = true;
        /** \brief Each finger closes at the speed that brings it to its planned contact (\a closedHand) when the
            slowest does, as the trajectory's close phase interpolates the hand, then squeezes on at closeSpeed.
            false: every finger at closeSpeed from the start, so the one with the least travel touches first and
            pushes the object alone (circle-preshape grasps then lost the ball: docs/BENCHMARKS.md "Synchronised
            close"). */
        bool synchronisedClose = true;
        /** \brief Total mass of the hand links (kg), distributed over them by collision volume (> 0). */
        double handMass = 1.2;
        /** \brief Speed of the pre-grasp -> grasp approach (m/s of the grasp frame; > 0); at least 0.3 s. */
        double approachSpeed = 0.1;
        /** \brief Commanded closing speed of the finger joints (rad/s, > 0). */
        double closeSpeed = 1.5;
        /** \brief Time the object settles on its support before the approach (s, >= 0). */
        double settleTime = 0.2;
        /** \brief Time the closed hand holds still before the reference pose is taken (s, >= 0). */
        double holdTime = 0.5;
        /** \brief Duration of the smooth (quintic) lift (s, > 0). */
        double liftDuration = 1.0;
        /** \brief MuJoCo impratio: stiffness of the frictional relative to the normal contact constraints of the
            elliptic cones (>= 1). It reduces the creep of MuJoCo's soft friction without changing mu. */
        double impratio = 10.0;
        /** \brief Time constant (s) of the contact constraints (MuJoCo solref[0]; >= 2 timestep). The default is
            2 timestep, the stiffest stable value: softer contacts let a jaw's 100 N squeeze sink a light object
            several mm into the pads, where it creeps out of the grip (docs/BENCHMARKS.md "Stiffer contacts"). */
        double contactTimeConstant = 0.004;
    };

    /** \brief What ended a validateGraspPhysics() run. */
    enum class PhysicsOutcome
    {
        Held,              ///< pass: lifted, carried through the post-grasp motion and the shake within maxDrift
        NotLifted,         ///< the object never left its support (the hand did not pick it up)
        Slipped,           ///< the object moved in the hand: drift > maxDrift, fell back onto its support, or lost
        /** the object, still held (drift <= maxDrift), touched a scene object not its support, or its support where
            the motion took it back down */
        HitObstacle,
        RobotHitObstacle,  ///< a robot link touched a scene object it was not touching at the end of the close
        OutOfReach,        ///< IK failed on the vertical lift (or, without adaptShake, on the shake)
        Unstable           ///< the simulation diverged or ran out of contact capacity
    };

    /** \brief "held", "not lifted", "slipped", "hit obstacle", "robot hit obstacle", "out of reach", "unstable". */
    const char *toString(PhysicsOutcome outcome);

    /** \brief Outcome of validateGraspPhysics(). */
    struct PhysicsResult
    {
        bool pass = false;    ///< outcome == Held
        PhysicsOutcome outcome = PhysicsOutcome::NotLifted;
        /** \brief The object left its support and rose by at least half of what the post-grasp motion (or the
            vertical lift) raises the grasp frame. */
        bool lifted = false;
        double drift = 0.0;   ///< m, largest drift in the grasp frame after the close (PhysicsOptions::maxDrift)
        /** \brief Why it failed ("" on pass), starting with "object hit an obstacle while held (<id>)", "object
            slipped in the hand (drift ...)", "object slipped out of the hand", "robot hit an obstacle", "the object
            never left its support", "lift out of reach" or "simulation ...", then when and in which phase
            ("lift", "retreat", "raise", "shake"). */
        std::string reason;
        std::string obstacle;  ///< the scene object hit (HitObstacle, RobotHitObstacle; Slipped onto a support)
        std::string phase;     ///< phase at the end of the run (e.g. "shake"; "" when it did not start)
        /** \brief The shake that was run: world axis (unit; zero for none), amplitude (m) and frequency (Hz). */
        Eigen::Vector3d shakeAxis = Eigen::Vector3d::Zero();
        double shakeAmplitude = 0.0;
        double shakeFrequency = 0.0;
        /** \brief "" when the configured shake fitted, else what was changed and why, e.g. "world z free from -0.08
            to 0.02 m (held object 'Can3' collides with object 'shelf_bottom' within 0.01 m / ... 'shelf_top' ...);
            world x free from -0.06 to 0.06 m (walk end / walk end): shaken along world x". */
        std::string shakeNote;
        int postGraspRuns = 0;           ///< straight runs replayed after the close (1 for the vertical lift)
        double postGraspDuration = 0.0;  ///< s of simulated time they take
        double simulatedTime = 0.0;  ///< s of simulated time (shorter when the run stopped at a failure)
        /** \brief s per step of the run reported: PhysicsOptions::timestep, or half of it when the first run became
            unstable (stiff contacts in a violent close) and was repeated. */
        double timestep = 0.0;
        int handContacts = 0;        ///< hand bodies touching the object at the end of the close
        /** \brief Hand vector at the end of the close and hold (model order), for comparison with the planned closed
            hand; empty when the run ended before (IK failure of the lift or shake, instability). */
        Eigen::VectorXd closedHand;
        /** \brief Simulated world poses of the object and of the grasp frame where the run ended (for a full run:
            after the shake, which ends where it started unless its frequency was raised). */
        Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
        Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
    };

    /** \brief One named piece of the motion after the close (e.g. planPostGrasp()'s "lift", "retreat", "raise"). */
    struct PhysicsSegment
    {
        std::string name;                  ///< phase name in PhysicsResult::reason / phase
        std::vector<ArmVector> waypoints;  ///< rad; the first is where the previous segment ended (or the grasp)
    };

    /** \brief The arm motion validateGraspPhysics() replays after the close. */
    struct PhysicsMotion
    {
        /** \brief Segments replayed in order, each split at corners (the grasp frame turning by more than 30 deg)
            into straight runs, each run rest-to-rest: a quintic time scaling of its arc length (postGraspSpeed,
            postGraspAcceleration) along the straight joint segments between its waypoints. The first segment
            starts at the grasp state; empty segments are skipped. All empty: a vertical lift by
            PhysicsOptions::liftHeight (IK waypoints 2 mm apart) over liftDuration. */
        std::vector<PhysicsSegment> postGrasp;
    };

    /** \brief Validate a planned grasp by lifting and shaking the object in MuJoCo.

        Model (our own MJCF, generated from \a model's link tree rather than through MuJoCo's URDF compiler, because
        the URDF has no inertials, MuJoCo ignores \<mimic\> and the BarrettHand's breakaway needs a controller
        anyway): one body per link, hinge joints for the movable joints, the links' collision primitives as geoms
        (cones and truncated cones as convex meshes), the robot placed at model.basePose(). Arm links get masses
        from their volume, the hand links share options.handMass; robot self-contacts are off. Scene objects are
        static geoms, except \a target, a free body of options.objectMass; every contact has friction
        options.friction (elliptic cone) and torsional friction options.torsionalFriction (condim 4); gravity is on.
        A run that becomes unstable (stiff contacts where a close squeezes the object out at an edge) is repeated once
        at half options.timestep (PhysicsResult::timestep).

        Script: the arm is kinematically driven (its joint positions and velocities are set every step from the
        trajectory, with computed-torque feed-forward so the contact solver sees the planned motion): settle at
        \a preGrasp with the hand at \a preshape; quintic joint-space approach to \a grasp; close; hold; replay
        \a motion's post-grasp segments (default: lift the grasp frame by liftHeight along world z); shake
        +-shakeAmplitude at shakeFrequency along shakeAxis for shakeDuration about the last pose, fitted into the
        scene (PhysicsOptions::adaptShake). Lift and shake poses come from solveIk waypoints (2 mm apart, each
        seeded by its neighbour). Close: each finger's proximal joint is driven toward its closing limit (the
        direction from \a preshape to \a closedHand) at closeSpeed by a position servo clamped to fingerTorque,
        its distal joint follows the URDF mimic coupling (1/3) until the proximal stalls (torque saturated and
        slower than 0.2 rad/s, or at its limit), then closes on its own with half the torque (TorqueSwitch
        breakaway approximated; the stalled proximal keeps pushing unless lockProximalOnBreakaway); the other hand
        joints (spread) are held at \a preshape. \a closedHand (the planner's prediction) is only checked for
        size/NaN/limits and used for the shake check: the simulated hand closes by itself (see
        PhysicsResult::closedHand).

        Pass when the object rises with the hand (lifted), never touches a static object again after it left its
        support, no robot link touches a static object it did not touch at the end of the close, and the object's
        drift in the grasp frame (relative to its pose after the close) stays <= maxDrift. Its supports are the
        static objects it touched before the lift. A touch after the lift-off is "hit an obstacle while held" (the
        motion, not the grasp, is at fault) when the object is still held (drift <= maxDrift) and either not at
        a support or at one where the motion has taken the hand back down (by more than 5 mm, to where the
        object, held as after the close, would be within its drift + 2 mm of its start height); else it is
        "slipped". A target that starts sunk into its support (scenes may allow that) is first raised out of it;
        one that floats 1 mm to 5 cm above the static object below it stands on a static pad filling the gap
        (part of that object), so that it stays where the grasp was planned (the bundled box scene's can floats
        2 cm above the floor). Expected outcomes (the vertical lift out of the arm's reach, the object not picked
        up, dropped or unstable simulation) give pass = false with a reason and an outcome, never an exception;
        the run stops at the first failure. Deterministic; thread-safe (own MuJoCo model and data per call;
        model compilation is serialised). Costs 0.1-0.5 s of CPU (3,300-5,000 steps of 2 ms).

        \throws ompl_grasp::Error for bad input: preshape / closedHand not of size model.handDof(), NaN or
        out-of-limit arm or hand values (also in \a motion's waypoints: "motion.postGrasp[k] (<name>) waypoint
        i"), a segment that does not start where the previous one ended, an unknown \a target (the message lists
        the known ids), a target without primitives, invalid shapes, bad options (the message names the field), or
        a model MuJoCo rejects. */
    PhysicsResult validateGraspPhysics(const RobotModel &model, const std::vector<SceneObject> &objects,
                                       const std::string &target, const ArmVector &preGrasp, const ArmVector &grasp,
                                       const Eigen::VectorXd &preshape, const Eigen::VectorXd &closedHand,
                                       const PhysicsMotion &motion, const PhysicsOptions &options = {});

    /** \brief The same with the default motion: a vertical lift by options.liftHeight. */
    PhysicsResult validateGraspPhysics(const RobotModel &model, const std::vector<SceneObject> &objects,
                                       const std::string &target, const ArmVector &preGrasp, const ArmVector &grasp,
                                       const Eigen::VectorXd &preshape, const Eigen::VectorXd &closedHand,
                                       const PhysicsOptions &options = {});

    /** \brief The MJCF text validateGraspPhysics() simulates (for inspection in MuJoCo's viewer or debugging).
        Robot bodies are named "link:<link>", joints "joint:<joint>", finger actuators "act:<joint>", the target's
        body "object:<target>"; all poses at joint value 0. Throws Error like validateGraspPhysics(). */
    std::string physicsModelXml(const RobotModel &model, const std::vector<SceneObject> &objects,
                                const std::string &target, const PhysicsOptions &options = {});
}  // namespace ompl_grasp

#endif
